#pragma once
// Writes a struct's declared options (option.hpp) as a JSON object with the keys and units
// of its TOML form (the effective configuration echoed in a summary). Enums by their file
// name; an absent optional table and an unlimited_when_absent() infinity are left out.
#include <cmath>
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "fesctl/config/option.hpp"

namespace fesctl::config {

class JsonWriteArchive {
 public:
  explicit JsonWriteArchive(nlohmann::json& object) : json_(object) {}
  std::size_t array_index() const { return 0; }

  template <typename T>
  void Visit(Option<T> o) {
    if constexpr (HasValueCodec<T>) {
      json_[o.name] = ValueCodec<T>::to_json(*o.value);
    } else if constexpr (std::is_same_v<T, double>) {
      if (std::isinf(*o.value) && o.infinite_means_absent) return;
      json_[o.name] = number(*o.value, o.scale);
    } else if constexpr (is_integer_option<T> || std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      json_[o.name] = *o.value;
    } else if constexpr (std::is_enum_v<T>) {
      json_[o.name] = o.choice_name(*o.value);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      nlohmann::json a = nlohmann::json::array();
      for (double x : *o.value) a.push_back(number(x, o.scale));
      json_[o.name] = std::move(a);
    } else if constexpr (is_optional<T>::value) {
      if (o.value->has_value()) json_[o.name] = to_json_object(**o.value);
    } else if constexpr (is_vector<T>::value) {
      nlohmann::json a = nlohmann::json::array();
      for (auto& element : *o.value) a.push_back(to_json_object(element));
      json_[o.name] = std::move(a);
    } else if constexpr (SerializableWith<T, JsonWriteArchive>) {
      json_[o.name] = to_json_object(*o.value);
    } else {
      json_[o.name] = ValueCodec<T>::to_json(*o.value);
    }
  }

  template <typename Body>
  void Table(const char* name, const char* /*description*/, Body&& body) {
    nlohmann::json sub = nlohmann::json::object();
    JsonWriteArchive a(sub);
    body(a);
    json_[name] = std::move(sub);
  }

  template <typename S>
  static nlohmann::json to_json_object(S& s) {
    nlohmann::json j = nlohmann::json::object();
    JsonWriteArchive a(j);
    s.Serialize(&a);
    return j;
  }

 private:
  // JSON has no nan/inf: they become null. Converted units to 12 digits, as in TOML.
  static nlohmann::json number(double x, double scale) {
    if (!std::isfinite(x)) return nullptr;
    if (scale == 1.0) return x;
    const double v = x * scale;
    const double rounded = std::stod(toml_text12(v));
    return rounded;
  }
  static std::string toml_text12(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12);
    return std::string(buf, r.ptr);
  }

  nlohmann::json& json_;
};

/// The JSON object of every declared option of s.
template <typename T>
nlohmann::json options_to_json(T s) {
  return JsonWriteArchive::to_json_object(s);
}

}  // namespace fesctl::config
