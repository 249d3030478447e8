// Fuzzes the CSV dataset reader (src/ident/dataset_csv.hpp) with hostile files: the input
// is the file's text. Invariants: the only exception is std::invalid_argument naming the
// source; a table that parses is rectangular (every column as long as the row numbers);
// a dataset that parses holds finite samples, equally many inputs and outputs, and a
// positive sample time.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fesctl/ident/dataset_csv.hpp"

using namespace fesctl::ident;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const CsvTable table = parse_csv(text, "fuzz.csv");
    if (table.data.size() != table.columns.size()) __builtin_trap();
    for (const std::vector<double>& column : table.data) {
      if (column.size() != table.line_numbers.size()) __builtin_trap();
      for (double v : column) {
        if (!std::isfinite(v)) __builtin_trap();
      }
    }
  } catch (const std::invalid_argument& e) {
    if (std::strstr(e.what(), "fuzz.csv") == nullptr) __builtin_trap();
  }
  for (const bool given_Ts : {false, true}) {
    CsvColumns columns;
    if (given_Ts) columns.Ts_s = 0.05;
    try {
      const Dataset d = dataset_from_csv_text(text, columns, "fuzz.csv");
      if (d.u().size() != d.y().size() || !(d.Ts_s() > 0.0) || !std::isfinite(d.Ts_s())) __builtin_trap();
      for (std::size_t k = 0; k < d.u().size(); ++k) {
        if (!std::isfinite(d.u()[k]) || !std::isfinite(d.y()[k])) __builtin_trap();
      }
    } catch (const std::invalid_argument& e) {
      if (std::strstr(e.what(), "fuzz.csv") == nullptr) __builtin_trap();
    }
  }
  return 0;
}
