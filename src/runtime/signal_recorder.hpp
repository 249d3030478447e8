#pragma once
// The session recorder: every signal of a run, row by row, as it happens.
//
//  * CSV journal (crash-safe): the header is written and flushed at construction; rows are
//    appended to a stdio buffer allocated at construction and fflush()ed whenever the row
//    time (column 0, seconds) has advanced by flush_interval_s (default 1 s) since the last
//    flush, so a crash of the process loses at most the last second. (fflush hands the
//    data to the kernel; it survives a process crash, not a power cut.)
//  * In memory: columns with a capacity reserved at construction, for the analysis that
//    follows a test and for the MAT file. Rows beyond the capacity still go to the CSV and
//    are counted in dropped_rows().
//  * MAT (MATLAB level 5, via matio): written by close(), one n x 1 double variable per
//    channel. After a crash, recover_mat_from_csv() turns the journal into a MAT file.
//
// Real-time contract: append() allocates nothing and throws nothing (numbers are
// formatted with std::to_chars into a preallocated line buffer); I/O errors are latched
// in io_error().
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fesctl::runtime {

struct RecorderOptions {
  std::string csv_path;           ///< required
  std::string mat_path;           ///< empty: no MAT file
  double flush_interval_s = 1.0;  ///< in units of column 0 (session time)
  std::size_t capacity_rows = 0;  ///< rows kept in memory (and in the MAT file)
  void validate() const;          ///< throws std::invalid_argument naming the field
};

class SignalRecorder {
 public:
  /// channels[0] is the time column. Names must be MATLAB identifiers
  /// ([A-Za-z][A-Za-z0-9_]*, unique). Throws std::invalid_argument on a bad name and
  /// std::runtime_error when the CSV file cannot be created.
  SignalRecorder(std::vector<std::string> channels, RecorderOptions options);
  ~SignalRecorder();
  SignalRecorder(const SignalRecorder&) = delete;
  SignalRecorder& operator=(const SignalRecorder&) = delete;

  /// One row, row.size() == channel_count() (a wrong size is counted as an I/O error).
  void append(std::span<const double> row) noexcept;
  /// Forces the CSV buffer out now.
  void flush() noexcept;
  /// Flushes and closes the CSV, writes the MAT file. Throws std::runtime_error naming the
  /// path on failure. Idempotent.
  void close();

  std::size_t channel_count() const noexcept { return channels_.size(); }
  const std::vector<std::string>& channels() const noexcept { return channels_; }
  /// Index of a channel; throws std::out_of_range naming it when absent.
  std::size_t index_of(std::string_view name) const;
  /// The in-memory column (first rows(), up to the capacity).
  std::span<const double> column(std::string_view name) const;
  std::size_t rows() const noexcept { return rows_; }
  std::size_t dropped_rows() const noexcept { return dropped_rows_; }
  std::size_t flush_count() const noexcept { return flush_count_; }
  bool io_error() const noexcept { return io_error_; }
  const RecorderOptions& options() const noexcept { return options_; }

 private:
  std::vector<std::string> channels_;
  RecorderOptions options_;
  std::FILE* csv_ = nullptr;
  std::vector<char> stdio_buffer_;
  std::vector<char> line_;
  std::vector<std::vector<double>> columns_;
  std::size_t rows_ = 0;
  std::size_t dropped_rows_ = 0;
  std::size_t flush_count_ = 0;
  double last_flush_t_ = 0.0;
  bool io_error_ = false;
  bool closed_ = false;
};

/// Writes columns (all the same length) as n x 1 double variables of a MAT 5 file.
/// Throws std::runtime_error naming the path or variable on failure.
void write_mat_file(const std::string& path, const std::vector<std::string>& names,
                    const std::vector<std::vector<double>>& columns);

/// Reads a recorder CSV journal (header line + numeric rows; a truncated last line from a
/// crash is ignored) into names and columns.
void read_csv_journal(const std::string& csv_path, std::vector<std::string>& names,
                      std::vector<std::vector<double>>& columns);

/// Recovery after a crash: the journal as a MAT file. Returns the number of rows.
std::size_t recover_mat_from_csv(const std::string& csv_path, const std::string& mat_path);

}  // namespace fesctl::runtime
