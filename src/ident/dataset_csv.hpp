#pragma once
// Datasets as CSV text: one header row naming the columns, one row per sample, comma
// separated (';' and tab are accepted too). A header cell may carry its unit in square
// brackets, "cadence [rpm]"; columns are chosen by the bare name. Lines starting with '#'
// are comments.
//
//   t_s,pulse_width [us],cadence [rpm]
//   0,200,41.3
//   0.05,200,41.5
//
// The sample time comes from a time column (checked to be uniform) or from the caller.
#include <optional>
#include <string>
#include <vector>

#include "fesctl/ident/dataset.hpp"

namespace fesctl::ident {

struct CsvColumns {
  std::string input = "u";
  std::string output = "y";
  /// Time column in seconds; when empty or absent from the file, Ts_s must be given.
  std::string time = "t_s";
  /// Sample time; when a time column is present too, both must agree.
  std::optional<double> Ts_s;
  /// Allowed deviation of each time step from Ts_s, as a fraction of Ts_s.
  double time_step_tolerance = 0.01;
  void validate() const;
};

/// A whole CSV table: column names/units and columns of numbers.
struct CsvTable {
  std::vector<SignalInfo> columns;
  std::vector<std::vector<double>> data;  ///< data[column][row]
  std::vector<int> line_numbers;          ///< file line (1-based) of each data row
  /// Index of the column with this bare name, or -1.
  int find(const std::string& name) const;
};

/// Parses CSV text. Throws std::invalid_argument naming source, line, column and the
/// offending cell for a non-numeric, NaN or missing value and for ragged rows.
CsvTable parse_csv(const std::string& text, const std::string& source_name = "csv");
CsvTable read_csv_table(const std::string& path);

/// Dataset from CSV text / a CSV file. Throws naming the missing column (and listing the
/// columns found), the row of a non-uniform time stamp, or a NaN cell.
Dataset dataset_from_csv_text(const std::string& text, const CsvColumns& columns,
                              const std::string& source_name = "csv");
Dataset read_csv(const std::string& path, const CsvColumns& columns);

/// Writes columns "t_s,<input> [unit],<output> [unit]" with full double precision.
std::string dataset_to_csv_text(const Dataset& data);
void write_csv(const Dataset& data, const std::string& path);

}  // namespace fesctl::ident
