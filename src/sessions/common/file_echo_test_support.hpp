#pragma once
// Test support: every value written in a session file appears, unchanged, in the JSON echo
// of the configuration read from it. The file side is walked with toml++ directly (not
// through the option archives under test), so the comparison is independent of them.
#include <cstddef>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace fesctl::sessions::testing {

inline void expect_file_values_echoed(const toml::node& file, const nlohmann::json& echo, const std::string& key) {
  if (const toml::table* t = file.as_table()) {
    ASSERT_TRUE(echo.is_object()) << key;
    for (const auto& [k, v] : *t) {
      const std::string name(k.str());
      const std::string full = key.empty() ? name : key + "." + name;
      ASSERT_TRUE(echo.contains(name)) << full << " is not echoed";
      expect_file_values_echoed(v, echo.at(name), full);
    }
  } else if (const toml::array* a = file.as_array()) {
    ASSERT_TRUE(echo.is_array()) << key;
    ASSERT_EQ(echo.size(), a->size()) << key;
    for (std::size_t i = 0; i < a->size(); ++i) {
      expect_file_values_echoed(*a->get(i), echo.at(i), key + "[" + std::to_string(i) + "]");
    }
  } else if (const auto* s = file.as_string()) {
    EXPECT_EQ(echo, s->get()) << key;
  } else if (const auto* b = file.as_boolean()) {
    EXPECT_EQ(echo, b->get()) << key;
  } else if (const auto* i = file.as_integer()) {
    ASSERT_TRUE(echo.is_number()) << key;
    EXPECT_EQ(echo.get<double>(), static_cast<double>(i->get())) << key;
  } else if (const auto* f = file.as_floating_point()) {
    ASSERT_TRUE(echo.is_number()) << key;
    EXPECT_EQ(echo.get<double>(), f->get()) << key;
  } else {
    ADD_FAILURE() << key << ": unexpected TOML value";
  }
}

}  // namespace fesctl::sessions::testing
