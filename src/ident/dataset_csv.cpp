#include "fesctl/ident/dataset_csv.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

namespace fesctl::ident {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\"");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n\"");
  return s.substr(b, e - b + 1);
}

char detect_separator(const std::string& header) {
  for (char c : {',', ';', '\t'}) {
    if (header.find(c) != std::string::npos) return c;
  }
  return ',';
}

std::vector<std::string> split_line(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == sep) cells.emplace_back();
  return cells;
}

SignalInfo parse_header_cell(const std::string& cell) {
  const auto open = cell.find('[');
  const auto close = cell.rfind(']');
  if (open != std::string::npos && close != std::string::npos && close > open) {
    return {trim(cell.substr(0, open)), trim(cell.substr(open + 1, close - open - 1))};
  }
  return {cell, ""};
}

std::string header_cell(const SignalInfo& s) {
  return s.unit.empty() ? s.name : fmt::format("{} [{}]", s.name, s.unit);
}

std::string column_list(const CsvTable& t) {
  std::string out;
  for (const auto& c : t.columns) out += (out.empty() ? "" : ", ") + c.name;
  return out;
}

}  // namespace

void CsvColumns::validate() const {
  if (input.empty()) throw std::invalid_argument("csv: input column name is empty");
  if (output.empty()) throw std::invalid_argument("csv: output column name is empty");
  if (Ts_s && (!std::isfinite(*Ts_s) || *Ts_s <= 0.0)) {
    throw std::invalid_argument(fmt::format("csv: Ts_s must be positive, got {}", *Ts_s));
  }
  if (!(time_step_tolerance > 0.0 && time_step_tolerance < 0.5)) {
    throw std::invalid_argument(fmt::format(
        "csv: time_step_tolerance must be in (0, 0.5), got {}", time_step_tolerance));
  }
}

int CsvTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

CsvTable parse_csv(const std::string& text_in, const std::string& source_name) {
  // A UTF-8 byte-order mark (spreadsheet exports) is no part of the first column's name.
  const std::string_view bom = "\xEF\xBB\xBF";
  const std::string text = text_in.starts_with(bom) ? text_in.substr(bom.size()) : text_in;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  CsvTable table;
  char sep = ',';
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (!have_header) {
      sep = detect_separator(line);
      for (const auto& cell : split_line(line, sep)) {
        SignalInfo info = parse_header_cell(cell);
        if (info.name.empty()) {
          throw std::invalid_argument(
              fmt::format("{}: line {}: empty column name in the header", source_name, line_no));
        }
        if (table.find(info.name) >= 0) {
          throw std::invalid_argument(fmt::format("{}: line {}: column '{}' appears twice",
                                                  source_name, line_no, info.name));
        }
        table.columns.push_back(info);
      }
      table.data.resize(table.columns.size());
      have_header = true;
      continue;
    }
    const auto cells = split_line(line, sep);
    if (cells.size() != table.columns.size()) {
      throw std::invalid_argument(fmt::format("{}: line {}: {} cells but the header has {} columns",
                                              source_name, line_no, cells.size(),
                                              table.columns.size()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      double value = 0.0;
      std::size_t used = 0;
      bool ok = !cell.empty();
      if (ok) {
        try {
          value = std::stod(cell, &used);
        } catch (const std::exception&) {
          ok = false;
        }
      }
      // decimal numbers only: strtod would also read hex floats ("0x1p5" as 32)
      if (cell.find_first_of("xX") != std::string::npos) ok = false;
      if (!ok || used != cell.size() || !std::isfinite(value)) {
        throw std::invalid_argument(fmt::format("{}: line {}, column '{}': value '{}' is not a finite number",
                                                source_name, line_no, table.columns[c].name, cell));
      }
      table.data[c].push_back(value);
    }
    table.line_numbers.push_back(line_no);
  }
  if (!have_header) throw std::invalid_argument(fmt::format("{}: no header row", source_name));
  return table;
}

CsvTable read_csv_table(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument(fmt::format("csv: cannot open '{}'", path));
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_csv(ss.str(), path);
}

Dataset dataset_from_csv_text(const std::string& text, const CsvColumns& columns,
                              const std::string& source_name) {
  columns.validate();
  const CsvTable table = parse_csv(text, source_name);
  const int iu = table.find(columns.input);
  const int iy = table.find(columns.output);
  if (iu < 0 || iy < 0) {
    throw std::invalid_argument(fmt::format("{}: no column named '{}' (columns: {})", source_name,
                                            iu < 0 ? columns.input : columns.output,
                                            column_list(table)));
  }
  // One column as both signals would "fit" perfectly, the time column as a signal is a ramp.
  if (columns.input == columns.output) {
    throw std::invalid_argument(
        fmt::format("{}: input and output are the same column '{}'", source_name, columns.input));
  }
  if (!columns.time.empty() && (columns.input == columns.time || columns.output == columns.time)) {
    throw std::invalid_argument(fmt::format("{}: the time column '{}' cannot be the {}", source_name,
                                            columns.time,
                                            columns.input == columns.time ? "input" : "output"));
  }
  const std::size_t n = table.data[static_cast<std::size_t>(iu)].size();
  if (n < 2) {
    throw std::invalid_argument(
        fmt::format("{}: {} data rows are too few (need at least 2)", source_name, n));
  }
  const int it = columns.time.empty() ? -1 : table.find(columns.time);
  double Ts = 0.0;
  if (it >= 0) {
    const auto& t = table.data[static_cast<std::size_t>(it)];
    // The median step is the file's sample time; a gap or jitter then shows as the outlier.
    std::vector<double> steps(n - 1);
    for (std::size_t k = 1; k < n; ++k) steps[k - 1] = t[k] - t[k - 1];
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    const double Ts_file = steps[steps.size() / 2];
    Ts = columns.Ts_s.value_or(Ts_file);
    if (!(Ts > 0.0)) {
      throw std::invalid_argument(fmt::format(
          "{}: time column '{}' does not increase (median step {} s)", source_name,
          columns.time, Ts));
    }
    for (std::size_t k = 1; k < n; ++k) {
      const double dt = t[k] - t[k - 1];
      if (std::abs(dt - Ts) > columns.time_step_tolerance * Ts) {
        throw std::invalid_argument(fmt::format(
            "{}: line {}: non-uniform time stamps in column '{}': t = {} follows t = {}, "
            "a step of {} s instead of Ts = {} s",
            source_name, table.line_numbers[k], columns.time, t[k], t[k - 1], dt, Ts));
      }
    }
    // Uniform: the mean step is the most accurate sample time (printed stamps are rounded).
    if (!columns.Ts_s) Ts = (t.back() - t.front()) / static_cast<double>(n - 1);
  } else if (columns.Ts_s) {
    Ts = *columns.Ts_s;
  } else {
    throw std::invalid_argument(fmt::format(
        "{}: no time column '{}' and no sample time given (columns: {})", source_name,
        columns.time, column_list(table)));
  }
  return Dataset(table.data[static_cast<std::size_t>(iu)], table.data[static_cast<std::size_t>(iy)],
                 Ts, table.columns[static_cast<std::size_t>(iu)],
                 table.columns[static_cast<std::size_t>(iy)]);
}

Dataset read_csv(const std::string& path, const CsvColumns& columns) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument(fmt::format("csv: cannot open '{}'", path));
  std::ostringstream ss;
  ss << f.rdbuf();
  return dataset_from_csv_text(ss.str(), columns, path);
}

std::string dataset_to_csv_text(const Dataset& data) {
  std::string out = fmt::format("t_s,{},{}\n", header_cell(data.input()), header_cell(data.output()));
  for (std::size_t k = 0; k < data.size(); ++k) {
    out += fmt::format("{},{},{}\n", static_cast<double>(k) * data.Ts_s(), data.u()[k], data.y()[k]);
  }
  return out;
}

void write_csv(const Dataset& data, const std::string& path) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::invalid_argument(fmt::format("csv: cannot write '{}'", path));
  f << dataset_to_csv_text(data);
  f.close();  // a full disk shows when the buffer is written out
  if (!f) throw std::runtime_error(fmt::format("csv: writing '{}' failed", path));
}

}  // namespace fesctl::ident
