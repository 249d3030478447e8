#pragma once
// Checks the declared bounds (option.hpp) of a struct filled in code, not read from a
// file: the validation half of the declaration. Throws fesctl::InputError
// "<prefix><full.key> = <value>: <why>" for the first value outside its bounds, for
// nan, and for +-inf (unless the option is unlimited_when_absent()).
#include <cmath>
#include <cstddef>
#include <string>

#include "fesctl/config/option.hpp"

namespace fesctl::config {

class CheckArchive {
 public:
  explicit CheckArchive(std::string prefix) : prefix_(std::move(prefix)) {}
  std::size_t array_index() const { return 0; }

  template <typename T>
  void Visit(Option<T> o) {
    // The key only on failure or for nested prefixes: the checks pass far more often.
    auto key = [&] { return prefix_ + o.name; };
    if constexpr (HasValueCodec<T>) {
      // custom shapes check themselves
    } else if constexpr (std::is_same_v<T, double>) {
      check_number(key, o, *o.value);
    } else if constexpr (is_integer_option<T>) {
      const std::string why = o.bounds.violation(static_cast<double>(*o.value));
      if (!why.empty()) input_error(key(), *o.value, why);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      if (o.value->size() > o.max_items) {
        input_error(key(), o.value->size(), "entries, at most " + std::to_string(o.max_items));
      }
      for (std::size_t i = 0; i < o.value->size(); ++i) {
        check_number([&] { return key() + "[" + std::to_string(i) + "]"; }, o, (*o.value)[i]);
      }
    } else if constexpr (is_optional<T>::value) {
      if (o.value->has_value()) {
        CheckArchive a(key() + ".");
        (**o.value).Serialize(&a);
      }
    } else if constexpr (is_vector<T>::value) {
      for (std::size_t i = 0; i < o.value->size(); ++i) {
        CheckArchive a(key() + "[" + std::to_string(i) + "].");
        (*o.value)[i].Serialize(&a);
      }
    } else if constexpr (SerializableWith<T, CheckArchive>) {
      CheckArchive a(key() + ".");
      o.value->Serialize(&a);
    }
  }

  template <typename Body>
  void Table(const char* name, const char* /*description*/, Body&& body) {
    CheckArchive a(prefix_ + name + ".");
    body(a);
  }

 private:
  template <typename Key, typename T>
  static void check_number(const Key& key, const Option<T>& o, double value) {
    if (std::isinf(value) && o.infinite_means_absent) return;
    const double x = value * o.scale;
    if (!std::isfinite(x)) input_error(key(), x, "must be finite");
    const std::string why = o.bounds.violation(x);
    if (!why.empty()) input_error(key(), x, why);
  }

  std::string prefix_;
};

/// Throws InputError naming "<prefix><key> = <value>" for the first option of s outside
/// its declared bounds. Takes a copy: Serialize hands out pointers to the fields.
template <typename T>
void check_options(T s, const std::string& prefix = "") {
  CheckArchive a(prefix);
  s.Serialize(&a);
}

}  // namespace fesctl::config
