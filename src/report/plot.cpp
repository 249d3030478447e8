#include "fesctl/report/plot.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::report {

void Figure::validate() const {
  if (name.empty()) throw std::invalid_argument("Figure.name is empty");
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) throw std::invalid_argument(fmt::format("Figure.name '{}' has the character '{}'", name, c));
  }
  if (panels.empty()) throw std::invalid_argument(fmt::format("Figure '{}' has no panels", name));
  if (width_px < 100 || height_px < 100) {
    throw std::invalid_argument(
        fmt::format("Figure '{}' size {}x{} px is too small", name, width_px, height_px));
  }
  for (const Panel& p : panels) {
    for (const Series& s : p.series) {
      if (s.x.size() != s.y.size()) {
        throw std::invalid_argument(fmt::format("Figure '{}' series '{}': {} x values but {} y values",
                                                name, s.title, s.x.size(), s.y.size()));
      }
      if (p.log_x) {
        for (double x : s.x) {
          if (!(x > 0.0)) {
            throw std::invalid_argument(fmt::format(
                "Figure '{}' series '{}': x = {} on a logarithmic axis", name, s.title, x));
          }
        }
      }
    }
  }
}

}  // namespace fesctl::report
