#pragma once
// Test helper (header only, used by the *_test.cpp files): the Markov parameters of the
// drop-foot model G(z) = (1.0494 z - 1.0174)/(z - 0.9816) z^-10 of Seel/Schauer/Raisch
// 2013 (7), written out by hand so the tests do not depend on the model module:
//   h_d = 0 (d < 10), h_10 = 1.0494, h_11 = 0.9816 * 1.0494 - 1.0174,
//   h_d = 0.9816 h_{d-1} (d >= 12).
#include <vector>

namespace fesctl::ilc::test {

inline std::vector<double> seed_model_markov(int count) {
  std::vector<double> h(static_cast<std::size_t>(count), 0.0);
  for (int d = 10; d < count; ++d) {
    const auto i = static_cast<std::size_t>(d);
    if (d == 10) h[i] = 1.0494;
    else if (d == 11) h[i] = 0.9816 * 1.0494 - 1.0174;
    else h[i] = 0.9816 * h[i - 1];
  }
  return h;
}

}  // namespace fesctl::ilc::test
