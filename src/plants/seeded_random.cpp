#include "fesctl/plants/seeded_random.hpp"

#include <cmath>
#include <numbers>

namespace fesctl::plants {

std::uint64_t SeededRandom::next_bits() noexcept {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SeededRandom::uniform() noexcept {
  // 53 random bits, shifted off zero.
  return (static_cast<double>(next_bits() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double SeededRandom::normal() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double t = 2.0 * std::numbers::pi * uniform();
  spare_ = r * std::sin(t);
  has_spare_ = true;
  return r * std::cos(t);
}

}  // namespace fesctl::plants
