#pragma once
// The session recorder: every signal of a run, row by row, as it happens.
//
//  * Two threads: append() (the loop thread) copies the row into a preallocated lock-free
//    ring (base/spsc_ring.hpp) and returns; the recorder's own writer thread takes rows out,
//    formats and writes them and does every fflush, so the loop never waits for a file. On
//    hardware a row that finds the ring full (the writer was held up for ring_rows rows) is
//    dropped from the journal and counted (ring_dropped_rows(); the sessions report it in
//    their summary and log): a dropped row never blocks the loop. A simulated run has no
//    deadline, so there append() waits for a free slot instead (wait_when_full) and the
//    journal is complete however busy the machine is.
//  * CSV journal (crash-safe): the header is written and flushed at construction; rows are
//    appended to a stdio buffer allocated at construction and fflush()ed whenever the row
//    time (column 0, seconds) has advanced by flush_interval_s (default 1 s) since the last
//    flush, and also after flush_interval_s of wall time with rows unflushed, so a crash of
//    the process loses at most the last second (plus the rows still in the ring: the
//    writer takes them within a few ms). (fflush hands the data to the kernel; it survives
//    a process crash, not a power cut.)
//  * In memory: columns with a capacity reserved at construction, filled by append() itself
//    (not by the writer), for the analysis that follows a test and for the MAT file. They
//    hold every row up to the capacity whatever the ring did, so a session's analysis never
//    depends on how the writer thread was scheduled. Rows beyond the capacity still go to
//    the CSV and are counted in dropped_rows().
//  * MAT (MATLAB level 5, via matio): written by close(), one n x 1 double variable per
//    channel. After a crash, recover_mat_from_csv() turns the journal into a MAT file.
//  * Live view: when a LiveFeed is installed (live_feed.hpp, `--live`), append() also
//    publishes the row to it (non-blocking, like the ring); the trial is the CSV's name.
//
// Real-time contract: append() allocates nothing, takes no lock, waits for nothing and
// throws nothing; the writer thread allocates nothing either after its first write
// (numbers are formatted with std::to_chars into a preallocated line buffer). I/O errors
// are latched in io_error(). The accessors below that report rows (rows(), column(),
// dropped_rows(), flush_count(), io_error()) first wait until the writer has taken every
// row appended so far; call them after the loop, not from it. (With wait_when_full,
// append() may wait for the writer: that is for simulated time only.)
#include <array>
#include <atomic>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "fesctl/base/spsc_ring.hpp"
#include "fesctl/runtime/live_feed.hpp"

namespace fesctl::runtime {

struct RecorderOptions {
  std::string csv_path;           ///< required
  std::string mat_path;           ///< empty: no MAT file
  double flush_interval_s = 1.0;  ///< in units of column 0 (session time)
  std::size_t capacity_rows = 0;  ///< rows kept in memory (and in the MAT file)
  /// Rows the loop -> writer ring holds (4096: 3.4 min at 20 Hz of a stalled disk).
  std::size_t ring_rows = 4096;
  /// Simulated time (no deadline): append() waits for the writer instead of dropping a row,
  /// so the journal is complete on a loaded machine. Hardware runs keep false.
  bool wait_when_full = false;
  void validate() const;          ///< throws std::invalid_argument naming the field
};

/// Most channels a recorder row holds (a ring slot is a fixed-size row).
inline constexpr std::size_t kMaxRecorderChannels = 32;

class SignalRecorder {
 public:
  /// channels[0] is the time column, at most kMaxRecorderChannels of them. Names must be MATLAB identifiers
  /// ([A-Za-z][A-Za-z0-9_]*, unique). Throws std::invalid_argument on a bad name and
  /// std::runtime_error when the CSV file cannot be created.
  SignalRecorder(std::vector<std::string> channels, RecorderOptions options);
  ~SignalRecorder();
  SignalRecorder(const SignalRecorder&) = delete;
  SignalRecorder& operator=(const SignalRecorder&) = delete;

  /// One row, row.size() == channel_count() (a wrong size is counted as an I/O error).
  /// Hands the row to the writer thread; never waits (a full ring drops and counts it).
  void append(std::span<const double> row) noexcept;
  /// Waits until the writer has written every row appended so far (not flushed: the
  /// journal's flush rule is unchanged).
  void wait_written() const noexcept;
  /// Waits for the writer, then forces the CSV buffer out now.
  void flush() noexcept;
  /// Flushes and closes the CSV, writes the MAT file. Throws std::runtime_error naming the
  /// path on failure. Idempotent.
  void close();

  std::size_t channel_count() const noexcept { return channels_.size(); }
  const std::vector<std::string>& channels() const noexcept { return channels_; }
  /// Index of a channel; throws std::out_of_range naming it when absent.
  std::size_t index_of(std::string_view name) const;
  /// The in-memory column: every row appended so far, up to the capacity (also the rows the
  /// ring dropped from the journal).
  std::span<const double> column(std::string_view name) const;
  /// Rows written (journal), after wait_written().
  std::size_t rows() const noexcept;
  /// Rows appended beyond capacity_rows (not in memory or the MAT file; in the journal
  /// unless the ring dropped them too).
  std::size_t dropped_rows() const noexcept;
  /// Rows append() could not hand over because the ring was full (in no file at all).
  std::size_t ring_dropped_rows() const noexcept { return static_cast<std::size_t>(ring_.dropped()); }
  std::size_t flush_count() const noexcept;
  bool io_error() const noexcept;
  const RecorderOptions& options() const noexcept { return options_; }

 private:
  struct Row {
    std::array<double, kMaxRecorderChannels> values;
  };
  void write_loop() noexcept;
  void write_row(const Row& row) noexcept;
  void flush_file() noexcept;

  std::vector<std::string> channels_;
  RecorderOptions options_;
  std::FILE* csv_ = nullptr;
  std::vector<char> stdio_buffer_;
  std::vector<char> line_;
  std::vector<std::vector<double>> columns_;
  base::SpscRing<Row> ring_;
  Row pending_{};  ///< append()'s staging row (loop thread)
  /// Rows in columns_ (written by append(), read by column() after the loop).
  std::atomic<std::size_t> memory_rows_{0};
  std::atomic<std::size_t> dropped_rows_{0};
  // --- the writer thread's, published through atomics ---
  std::atomic<std::size_t> rows_{0};
  std::atomic<std::size_t> flush_count_{0};
  std::atomic<bool> io_error_{false};
  std::atomic<bool> size_error_{false};  ///< append() got a row of the wrong size
  double last_flush_t_ = 0.0;
  bool unflushed_ = false;
  std::atomic<bool> quit_{false};
  std::thread writer_;
  bool closed_ = false;
  LiveFeed* live_ = nullptr;  ///< the installed feed at construction, if any
  LiveRowMap live_map_;
  std::uint32_t live_trial_ = 0;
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
