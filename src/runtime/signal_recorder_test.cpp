#include "fesctl/runtime/signal_recorder.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <thread>

#include <gtest/gtest.h>

#include "test_output_dir.hpp"
#include <matio.h>

#include "allocation_counter.hpp"

namespace fesctl::runtime {
namespace {

std::string temp_path(const std::string& name) {
  return (fesctl::test::fresh_output_dir("recorder_" + name) / name).string();
}

std::vector<double> read_mat_column(const std::string& path, const char* name) {
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  EXPECT_NE(mat, nullptr);
  if (mat == nullptr) return {};
  matvar_t* var = Mat_VarRead(mat, name);
  std::vector<double> out;
  if (var != nullptr) {
    const double* data = static_cast<const double*>(var->data);
    out.assign(data, data + var->dims[0]);
    EXPECT_EQ(var->dims[1], 1u);
    Mat_VarFree(var);
  }
  Mat_Close(mat);
  return out;
}

TEST(SignalRecorder, WritesCsvAndMatThatReadBack) {
  RecorderOptions opt;
  opt.csv_path = temp_path("roundtrip.csv");
  opt.mat_path = temp_path("roundtrip.mat");
  opt.capacity_rows = 100;
  {
    SignalRecorder rec({"t_s", "cadence_rpm", "pulse_width_us"}, opt);
    for (int k = 0; k < 40; ++k) {
      const double row[3] = {0.05 * k, 50.0 + std::sin(0.3 * k), 1.0 / 3.0 * k};
      rec.append(row);
    }
    EXPECT_EQ(rec.rows(), 40u);
    EXPECT_EQ(rec.column("cadence_rpm").size(), 40u);
    EXPECT_THROW((void)rec.column("nope"), std::out_of_range);
    rec.close();
  }
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  read_csv_journal(opt.csv_path, names, cols);
  ASSERT_EQ(names, (std::vector<std::string>{"t_s", "cadence_rpm", "pulse_width_us"}));
  ASSERT_EQ(cols[0].size(), 40u);
  // to_chars writes the shortest representation that round-trips exactly
  for (int k = 0; k < 40; ++k) {
    EXPECT_EQ(cols[1][k], 50.0 + std::sin(0.3 * k));
    EXPECT_EQ(cols[2][k], 1.0 / 3.0 * k);
  }
  const std::vector<double> mat_cadence = read_mat_column(opt.mat_path, "cadence_rpm");
  EXPECT_EQ(mat_cadence, cols[1]);
  EXPECT_EQ(read_mat_column(opt.mat_path, "t_s"), cols[0]);
}

TEST(SignalRecorder, FileIsReadableWhileOpenUpToTheLastSecond) {
  RecorderOptions opt;
  opt.csv_path = temp_path("open.csv");
  opt.flush_interval_s = 1.0;
  SignalRecorder rec({"t_s", "x"}, opt);
  // 3.5 s at 20 Hz; the last flush happens at the row with t = 3.0 s
  for (int k = 0; k <= 70; ++k) {
    const double row[2] = {0.05 * k, static_cast<double>(k)};
    rec.append(row);
  }
  rec.wait_written();  // the writer thread has taken every row (flushed by its own rule)
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  read_csv_journal(opt.csv_path, names, cols);
  ASSERT_EQ(names.size(), 2u);
  ASSERT_FALSE(cols[0].empty());
  EXPECT_GE(cols[0].back(), 3.5 - 1.0);  // at most the last second is missing
  EXPECT_LE(cols[0].back(), 3.5);
  EXPECT_GE(rec.flush_count(), 3u);
}

// The rows come in real time (100 Hz, as a loop would append them): the writer thread
// takes each within milliseconds, so what a crash loses is the unflushed last second.
TEST(SignalRecorder, AProcessCrashLosesAtMostTheLastSecond) {
  const std::string csv = temp_path("crash.csv");
  const double crash_t_s = 2.37;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    RecorderOptions opt;
    opt.csv_path = csv;
    SignalRecorder rec({"t_s", "x"}, opt);
    for (int k = 0; 0.01 * k <= crash_t_s; ++k) {
      const double row[2] = {0.01 * k, 2.0 * k};
      rec.append(row);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::abort();  // no destructor, no stdio flush: what a segfault would leave behind
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  read_csv_journal(csv, names, cols);
  ASSERT_FALSE(cols.empty());
  ASSERT_FALSE(cols[0].empty());
  EXPECT_GE(cols[0].back(), crash_t_s - 1.0);
  for (std::size_t i = 0; i < cols[0].size(); ++i) EXPECT_EQ(cols[1][i], 2.0 * static_cast<double>(i));
  // and the journal can be turned into a MAT file afterwards
  const std::string mat = temp_path("crash.mat");
  EXPECT_EQ(recover_mat_from_csv(csv, mat), cols[0].size());
  EXPECT_EQ(read_mat_column(mat, "x"), cols[1]);
}

TEST(SignalRecorder, TruncatedLastLineIsIgnored) {
  const std::string csv = temp_path("truncated.csv");
  {
    std::ofstream out(csv);
    out << "t_s,x\n0,1\n0.05,2\n0.1,3";  // the last row lost its newline
  }
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  read_csv_journal(csv, names, cols);
  ASSERT_EQ(cols[0].size(), 2u);
  EXPECT_EQ(cols[1][1], 2.0);
}

TEST(SignalRecorder, NonFiniteValuesRoundTrip) {
  RecorderOptions opt;
  opt.csv_path = temp_path("nan.csv");
  {
    SignalRecorder rec({"t_s", "x"}, opt);
    const double row[2] = {0.0, std::nan("")};
    rec.append(row);
    const double row2[2] = {0.05, -HUGE_VAL};
    rec.append(row2);
  }
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  read_csv_journal(opt.csv_path, names, cols);
  ASSERT_EQ(cols[1].size(), 2u);
  EXPECT_TRUE(std::isnan(cols[1][0]));
  EXPECT_EQ(cols[1][1], -HUGE_VAL);
}

TEST(SignalRecorder, RejectsBadChannelNamesAndPaths) {
  RecorderOptions opt;
  opt.csv_path = temp_path("bad.csv");
  EXPECT_THROW(SignalRecorder({"t_s", "cadence rpm"}, opt), std::invalid_argument);
  EXPECT_THROW(SignalRecorder({"t_s", "t_s"}, opt), std::invalid_argument);
  EXPECT_THROW(SignalRecorder({"1x"}, opt), std::invalid_argument);
  opt.csv_path = "/nonexistent-dir/x.csv";
  EXPECT_THROW(SignalRecorder({"t_s"}, opt), std::runtime_error);
  opt.csv_path.clear();
  EXPECT_THROW(SignalRecorder({"t_s"}, opt), std::invalid_argument);
}

TEST(SignalRecorder, CapacityOverflowStillJournalsTheRow) {
  RecorderOptions opt;
  opt.csv_path = temp_path("overflow.csv");
  opt.capacity_rows = 3;
  SignalRecorder rec({"t_s"}, opt);
  for (int k = 0; k < 5; ++k) {
    const double row[1] = {0.05 * k};
    rec.append(row);
  }
  EXPECT_EQ(rec.column("t_s").size(), 3u);
  EXPECT_EQ(rec.dropped_rows(), 2u);
  rec.close();
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  read_csv_journal(opt.csv_path, names, cols);
  EXPECT_EQ(cols[0].size(), 5u);
}

TEST(SignalRecorder, AppendAllocatesNothing) {
  RecorderOptions opt;
  opt.csv_path = temp_path("alloc.csv");
  opt.capacity_rows = 1000;
  SignalRecorder rec({"t_s", "a", "b", "c"}, opt);
  const double first[4] = {0.0, 1.0, 2.0, 3.0};
  rec.append(first);  // stdio may set up its state lazily on the first write
  rec.wait_written();
  fesctl::testing::AllocationCounter counter;  // counts the writer thread too
  for (int k = 1; k < 500; ++k) {  // includes 24 flushes
    const double row[4] = {0.05 * k, std::sqrt(k), -1.0 / k, 1e300 * k};
    rec.append(row);
  }
  rec.wait_written();  // the writer's formatting, writes and flushes are inside the count
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_FALSE(rec.io_error());
  EXPECT_EQ(rec.rows(), 500u);
}

// The loop never waits for the writer: 20000 rows appended at once into a ring of 4 rows
// (the writer polls every 2 ms, so most find the ring full). Every row is either in the
// journal or counted as dropped, and the journal's rows are in order. The in-memory columns
// (the analysis's data) still hold every row: they do not go through the ring.
constexpr std::size_t kBurstRows = 20000;

// kBurstRows rows (t_s, k = 0, 1, ...) appended at once, as fast as the loop can.
void append_burst(SignalRecorder& rec) {
  for (std::size_t k = 0; k < kBurstRows; ++k) {
    const double row[2] = {0.05 * static_cast<double>(k), static_cast<double>(k)};
    rec.append(row);
  }
}

TEST(SignalRecorder, AFullRingDropsAndCountsRowsInsteadOfWaiting) {
  RecorderOptions opt;
  opt.csv_path = temp_path("ring_full.csv");
  opt.capacity_rows = kBurstRows;
  opt.ring_rows = 4;
  constexpr std::size_t kRows = kBurstRows;
  SignalRecorder rec({"t_s", "k"}, opt);
  append_burst(rec);
  EXPECT_GT(rec.ring_dropped_rows(), 0u);
  EXPECT_EQ(rec.rows() + rec.ring_dropped_rows(), kRows);
  const std::span<const double> k_column = rec.column("k");
  ASSERT_EQ(k_column.size(), kRows);
  for (std::size_t i = 0; i < kRows; ++i) ASSERT_EQ(k_column[i], static_cast<double>(i)) << i;
  EXPECT_EQ(rec.dropped_rows(), 0u);
  rec.close();
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  read_csv_journal(opt.csv_path, names, cols);
  ASSERT_EQ(cols[1].size(), kRows - rec.ring_dropped_rows());
  for (std::size_t i = 1; i < cols[1].size(); ++i) ASSERT_LT(cols[1][i - 1], cols[1][i]) << i;
}

// Simulated time (wait_when_full): 20000 rows appended at once into a ring of 64 rows lose
// nothing; append() waits for the writer, and the journal holds every row in order. (64,
// not 4: the idle writer sleeps 2 ms between batches, so a ring of 4 would take 10 s.)
TEST(SignalRecorder, WaitWhenFullKeepsEveryRowInTheJournal) {
  RecorderOptions opt;
  opt.csv_path = temp_path("ring_wait.csv");
  opt.capacity_rows = kBurstRows;
  opt.ring_rows = 64;
  opt.wait_when_full = true;
  constexpr std::size_t kRows = kBurstRows;
  SignalRecorder rec({"t_s", "k"}, opt);
  append_burst(rec);
  EXPECT_EQ(rec.ring_dropped_rows(), 0u);
  EXPECT_EQ(rec.rows(), kRows);
  rec.close();
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;
  read_csv_journal(opt.csv_path, names, cols);
  ASSERT_EQ(cols[1].size(), kRows);
  for (std::size_t i = 0; i < kRows; ++i) ASSERT_EQ(cols[1][i], static_cast<double>(i)) << i;
}

TEST(SignalRecorder, RejectsAZeroRingAndTooManyChannels) {
  RecorderOptions opt;
  opt.csv_path = temp_path("ring_bad.csv");
  opt.ring_rows = 0;
  EXPECT_THROW(SignalRecorder({"t_s"}, opt), std::invalid_argument);
  opt.ring_rows = 8;
  std::vector<std::string> many;
  for (std::size_t i = 0; i <= kMaxRecorderChannels; ++i) {
    std::string name(1, 'c');
    name += std::to_string(i);
    many.push_back(name);
  }
  EXPECT_THROW(SignalRecorder(many, opt), std::invalid_argument);
}

}  // namespace
}  // namespace fesctl::runtime
