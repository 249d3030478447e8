#pragma once
// Strict reading of one TOML table into a settings struct: typed getters with defaults,
// errors that name the table, key and value, and a check that no unknown key (a typo)
// was left unread. Used by the pattern files here and by the subject files in plants/.
#include <toml++/toml.h>

#include <set>
#include <string>

namespace fesctl::stim {

class TomlTableReader {
 public:
  /// context names the table in error messages, e.g. "pattern.channel[2]".
  TomlTableReader(const toml::table& table, std::string context);

  double number(const std::string& key, double default_value);
  double required_number(const std::string& key);
  int integer(const std::string& key, int default_value);
  bool boolean(const std::string& key, bool default_value);
  std::string text(const std::string& key, const std::string& default_value);
  std::string required_text(const std::string& key);
  bool has(const std::string& key) const;
  /// The sub-table at key (nullptr when absent); throws when key is not a table.
  const toml::table* table(const std::string& key);
  /// The array of tables at key (nullptr when absent); throws when it is something else.
  const toml::array* table_array(const std::string& key);
  /// Throws std::invalid_argument naming every key that was never read.
  void finish() const;
  const std::string& context() const { return context_; }

 private:
  const toml::node* get(const std::string& key);
  const toml::table& table_;
  std::string context_;
  std::set<std::string> read_;
};

/// Parses a whole TOML file; throws std::invalid_argument naming the file, line and reason.
toml::table parse_toml_file(const std::string& path);
/// Parses TOML text; source names it in errors.
toml::table parse_toml_text(const std::string& text, const std::string& source);

}  // namespace fesctl::stim
