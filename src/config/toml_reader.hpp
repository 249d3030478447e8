#pragma once
// The one strict reader for every TOML file fesctl reads (session files, design specs,
// stimulation patterns, virtual subjects).
//
// Every error is a fesctl::InputError (config/checks.hpp), a std::invalid_argument.
//
// Strict: every key that is read (or asked for with has()) is marked known; finish()
// rejects the first key of the table that is not (a misspelt "rho" must never silently
// become the default). Every error is a std::invalid_argument shaped
//
//   <source>:<line>: <full.dotted.key> = <value>: <why>      (wrong type or value)
//   <source>: <full.dotted.key> is missing (<what> is required)
//   <source>:<line>: unknown key <full.dotted.key> (known keys: a, b, c)
//   <source>:<line>:<column>: TOML syntax error: <why>
//
// where a key below an array of tables carries its index, e.g.
// "stimulation.channel[2].start_deg".
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace fesctl::config {

/// Parses TOML text; source_name names it in messages. A syntax error throws
/// std::invalid_argument "<source>:<line>:<column>: TOML syntax error: <why>".
toml::table parse_toml_text(const std::string& toml_text, const std::string& source_name);
/// Reads and parses a file; an unreadable file, a directory or a device (/dev/null) throws
/// std::invalid_argument naming the path.
toml::table parse_toml_file(const std::string& path);
/// The text of a file, refused as parse_toml_file() refuses it.
std::string toml_file_text(const std::string& path);

/// Throws std::invalid_argument "<source>:<line>: <full_key> = <value>: <why>" for a value
/// that is not read through a TomlReader getter (e.g. one element of a mixed array).
[[noreturn]] void fail_value(const std::string& source, const toml::node& value, const std::string& full_key,
                             const std::string& why);

class TomlReader {
 public:
  /// table: the table read (must outlive the reader); path: its dotted prefix ("" for the
  /// root, "stimulation.channel[2]" for an element of an array of tables); source: the
  /// file name used in messages.
  TomlReader(const toml::table& table, std::string path, std::string source);

  /// True when key is present; marks key as known.
  bool has(const std::string& key);

  /// A number (integer or floating point, finite), or fallback when absent.
  double number(const std::string& key, double fallback);
  double required_number(const std::string& key);
  /// A non-empty array of finite numbers ("den = [1, -0.985]").
  std::optional<std::vector<double>> numbers(const std::string& key);
  std::vector<double> required_numbers(const std::string& key);

  /// An integer of type Int (int, std::int64_t, ...); a value outside Int's range is
  /// rejected. The type of the fallback chooses Int: integer("nk", 3) reads an int.
  template <typename Int>
  Int integer(const std::string& key, Int fallback) {
    return static_cast<Int>(integer_in(key, static_cast<std::int64_t>(fallback), range_min<Int>(), range_max<Int>()));
  }
  template <typename Int = std::int64_t>
  Int required_integer(const std::string& key) {
    require(key, "an integer");
    return integer<Int>(key, Int{0});
  }

  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::string required_string(const std::string& key);
  /// A string that must be one of `allowed` ("mode = \"doublet\"").
  std::string choice(const std::string& key, const std::string& fallback, std::initializer_list<const char*> allowed);
  std::string required_choice(const std::string& key, std::initializer_list<const char*> allowed);

  /// A list of [t, value] pairs ("steps = [[20, 60], [40, 40]]").
  std::optional<std::vector<std::pair<double, double>>> pairs(const std::string& key);

  /// A sub-table; an empty table (every key then takes its fallback) when absent.
  TomlReader table(const std::string& key);
  TomlReader required_table(const std::string& key);
  /// An array of tables ([[stimulation.channel]]); empty if absent. Element i has the
  /// path "<full key>[i]".
  std::vector<TomlReader> tables(const std::string& key);

  /// The raw value at key (nullptr when absent), for values of several shapes (design
  /// weighting factors); marks key as known. Report its errors with fail_value().
  const toml::node* value(const std::string& key);

  /// "prbs.amplitude_us" for key "amplitude_us" in table "prbs".
  std::string full_key(const std::string& key) const;
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }
  /// Throws std::invalid_argument "<source>:<line>: <full key> = <value>: <why>" (without
  /// " = <value>" when key is absent).
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;
  /// Throws std::invalid_argument naming the first key that was never read, with the known ones.
  void finish() const;
  /// Throws "<source>: <full key> is missing (<what> is required)" when key is absent.
  void require(const std::string& key, const char* what);

 private:
  template <typename Int>
  static constexpr std::int64_t range_min() {
    static_assert(std::is_integral_v<Int> && sizeof(Int) <= sizeof(std::int64_t));
    if constexpr (std::is_signed_v<Int>) return std::numeric_limits<Int>::min();
    return 0;
  }
  template <typename Int>
  static constexpr std::int64_t range_max() {
    if constexpr (std::is_signed_v<Int> || sizeof(Int) < sizeof(std::int64_t)) {
      return static_cast<std::int64_t>(std::numeric_limits<Int>::max());
    }
    return std::numeric_limits<std::int64_t>::max();
  }

  const toml::node* node(const std::string& key);
  std::int64_t integer_in(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi);

  const toml::table* table_;
  std::string path_;
  std::string source_;
  std::set<std::string> known_;
};

}  // namespace fesctl::config
