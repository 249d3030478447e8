#pragma once
// Datasets in MATLAB .mat (level 5) files through matio. Layout written and read:
//   <input name>        N x 1 double      e.g. pulse_width
//   <output name>       N x 1 double      e.g. cadence
//   Ts_s                1 x 1 double      sample time in seconds
//   <name>_unit         1 x n char        optional unit of each signal
// Octave/MATLAB: load('data.mat') gives these variables directly.
#include <optional>
#include <string>

#include "fesctl/ident/dataset.hpp"

namespace fesctl::ident {

struct MatVariables {
  std::string input = "u";
  std::string output = "y";
  /// Name of the scalar sample-time variable; used when Ts_s is not given.
  std::string sample_time = "Ts_s";
  std::optional<double> Ts_s;
};

/// Throws std::invalid_argument naming the file and the missing or malformed variable
/// (not a real numeric vector, length mismatch, NaN at an index).
Dataset read_mat(const std::string& path, const MatVariables& variables);
/// Writes the layout above (uncompressed MAT5); overwrites the file.
void write_mat(const Dataset& data, const std::string& path);

}  // namespace fesctl::ident
