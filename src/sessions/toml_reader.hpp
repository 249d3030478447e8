#pragma once
// Strict reading of a TOML session file: every key that is read is marked; finish()
// rejects any key that was not (a misspelt "rho" must not silently become the default).
// Every error names the full dotted key and the offending value, and the file:line.
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace fesctl::sessions {

/// Parses a session file; a syntax error throws std::invalid_argument "<source>:<line>: ...".
toml::table parse_toml_text(const std::string& toml_text, const std::string& source_name);

class TomlReader {
 public:
  /// path: the dotted prefix of this table ("" for the root); source: the file name.
  TomlReader(const toml::table& table, std::string path, std::string source);

  bool has(const std::string& key) const;
  double number(const std::string& key, double fallback);
  double required_number(const std::string& key);
  std::int64_t integer(const std::string& key, std::int64_t fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::string required_string(const std::string& key);
  /// A list of [t, value] pairs ("steps = [[20, 60], [40, 40]]").
  std::optional<std::vector<std::pair<double, double>>> pairs(const std::string& key);
  /// A sub-table (empty table if absent, when optional).
  TomlReader table(const std::string& key);
  /// An array of tables ([[stimulation.channel]]); empty if absent.
  std::vector<TomlReader> tables(const std::string& key);

  /// "prbs.amplitude_us" for key "amplitude_us".
  std::string full_key(const std::string& key) const;
  /// Throws std::invalid_argument "<source>: <full key> = <value>: <why>".
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;
  /// Throws std::invalid_argument naming the first key that was never read.
  void finish() const;

 private:
  const toml::node* node(const std::string& key);
  std::string where(const toml::node* n) const;

  const toml::table* table_;
  std::string path_;
  std::string source_;
  std::set<std::string> used_;
};

}  // namespace fesctl::sessions
