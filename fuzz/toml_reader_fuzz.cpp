// Fuzzes the strict TOML reader (src/config/toml_reader.hpp) with hostile files: the input
// is the file's text. Every key of every table is read through the typed getters of its
// node's kind, and through the other getters too (the wrong type must be an error, not a
// crash). Invariant: the only exception is std::invalid_argument (fesctl::InputError),
// and its message names the source.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fesctl/config/toml_reader.hpp"

using fesctl::config::TomlReader;

namespace {

void read_all(TomlReader& reader, const toml::table& table, int depth) {
  for (const auto& [key_view, node] : table) {
    const std::string key(key_view.str());
    reader.has(key);
    try {
      if (node.is_table() && depth < 8) {
        TomlReader sub = reader.table(key);
        read_all(sub, *node.as_table(), depth + 1);
        sub.finish();
      } else if (node.is_array_of_tables() && depth < 8) {
        std::vector<TomlReader> subs = reader.tables(key);
        const toml::array& array = *node.as_array();
        for (std::size_t i = 0; i < subs.size() && i < array.size(); ++i) {
          read_all(subs[i], *array[i].as_table(), depth + 1);
          subs[i].finish();
        }
      }
    } catch (const std::invalid_argument&) {}
    // every getter on every key: a wrong type is an InputError
    const auto attempt = [](auto&& read) {
      try {
        read();
      } catch (const std::invalid_argument& e) {
        if (std::strstr(e.what(), "fuzz") == nullptr) __builtin_trap();  // names the source
      }
    };
    attempt([&] { reader.number(key, 0.0); });
    attempt([&] { reader.numbers(key); });
    attempt([&] { reader.integer(key, 0); });
    attempt([&] { reader.integer(key, std::int64_t{0}); });
    attempt([&] { reader.boolean(key, false); });
    attempt([&] { reader.string(key, ""); });
    attempt([&] { reader.choice(key, "a", {"a", "b"}); });
    attempt([&] { reader.pairs(key); });
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const toml::table root = fesctl::config::parse_toml_text(text, "fuzz.toml");
    TomlReader reader(root, "", "fuzz.toml");
    read_all(reader, root, 0);
    reader.finish();
  } catch (const std::invalid_argument& e) {
    if (std::strstr(e.what(), "fuzz.toml") == nullptr) __builtin_trap();
  }
  return 0;
}
