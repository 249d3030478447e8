#pragma once
// A small deterministic random generator for virtual patients: SplitMix64 for the bits and
// Box-Muller for normal deviates, so a seed gives the same run on every platform and
// standard library (std::normal_distribution is implementation-defined).
#include <cstdint>

namespace fesctl::plants {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) noexcept : state_(seed) {}
  /// Next 64 random bits (SplitMix64, Steele, Lea & Flood 2014).
  std::uint64_t next_bits() noexcept;
  /// Uniform in (0, 1).
  double uniform() noexcept;
  /// Standard normal N(0, 1).
  double normal() noexcept;

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace fesctl::plants
