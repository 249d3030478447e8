#include "fesctl/runtime/signal_recorder.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <matio.h>

namespace fesctl::runtime {

namespace {

constexpr std::size_t kCharsPerValue = 32;  // to_chars of a double needs at most 24

bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > 63) return false;
  const auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  if (!alpha(s[0])) return false;
  for (char c : s) {
    if (!(alpha(c) || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

}  // namespace

void RecorderOptions::validate() const {
  if (csv_path.empty()) throw std::invalid_argument("RecorderOptions.csv_path is empty");
  if (!(flush_interval_s > 0.0) || !std::isfinite(flush_interval_s)) {
    throw std::invalid_argument(
        fmt::format("RecorderOptions.flush_interval_s = {} must be > 0", flush_interval_s));
  }
  if (ring_rows < 1 || ring_rows > (std::size_t{1} << 20)) {
    throw std::invalid_argument(
        fmt::format("RecorderOptions.ring_rows = {} must be in [1, 1048576]", ring_rows));
  }
}

SignalRecorder::SignalRecorder(std::vector<std::string> channels, RecorderOptions options)
    : channels_(std::move(channels)),
      options_(std::move(options)),
      ring_(std::clamp<std::size_t>(options_.ring_rows, 1, std::size_t{1} << 20)) {
  options_.validate();
  if (channels_.empty()) throw std::invalid_argument("SignalRecorder: no channels");
  if (channels_.size() > kMaxRecorderChannels) {
    throw std::invalid_argument(
        fmt::format("SignalRecorder: {} channels, at most {}", channels_.size(), kMaxRecorderChannels));
  }
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (!is_identifier(channels_[i])) {
      throw std::invalid_argument(
          fmt::format("SignalRecorder: channel name '{}' is not an identifier", channels_[i]));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (channels_[j] == channels_[i]) {
        throw std::invalid_argument(
            fmt::format("SignalRecorder: channel name '{}' appears twice", channels_[i]));
      }
    }
  }
  csv_ = std::fopen(options_.csv_path.c_str(), "w");
  if (csv_ == nullptr) {
    throw std::runtime_error(fmt::format("cannot create log file '{}'", options_.csv_path));
  }
  stdio_buffer_.resize(1 << 16);
  std::setvbuf(csv_, stdio_buffer_.data(), _IOFBF, stdio_buffer_.size());
  line_.resize(channels_.size() * kCharsPerValue + 2);
  columns_.resize(channels_.size());
  for (auto& c : columns_) c.reserve(options_.capacity_rows);
  std::string header;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    header += (i ? "," : "") + channels_[i];
  }
  header += '\n';
  if (std::fputs(header.c_str(), csv_) < 0 || std::fflush(csv_) != 0) io_error_ = true;
  live_ = installed_live_feed();
  if (live_ != nullptr) {
    live_map_ = LiveRowMap(channels_);
    const std::string& path = options_.csv_path;
    const std::size_t slash = path.find_last_of('/');
    std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    if (name.size() > 4 && name.ends_with(".csv")) name.resize(name.size() - 4);
    live_trial_ = live_->begin_trial(name);
  }
  writer_ = std::thread([this] { write_loop(); });
}

SignalRecorder::~SignalRecorder() {
  try {
    close();
  } catch (...) {
    // a destructor must not throw; close() explicitly to see the error
  }
}

void SignalRecorder::append(std::span<const double> row) noexcept {
  if (closed_ || row.size() != channels_.size()) {
    size_error_.store(true, std::memory_order_relaxed);
    return;
  }
  // The in-memory columns first, here on the loop thread: they are complete whatever the
  // ring does (push_back within the capacity reserved at construction allocates nothing).
  const std::size_t n = memory_rows_.load(std::memory_order_relaxed);
  if (n < options_.capacity_rows) {
    for (std::size_t i = 0; i < row.size(); ++i) columns_[i].push_back(row[i]);
    memory_rows_.store(n + 1, std::memory_order_release);
  } else {
    dropped_rows_.fetch_add(1, std::memory_order_relaxed);
  }
  std::copy(row.begin(), row.end(), pending_.values.begin());
  // Simulated time: wait for the writer to free a slot (it polls every 2 ms when idle).
  while (options_.wait_when_full && ring_.full()) std::this_thread::sleep_for(std::chrono::microseconds(100));
  ring_.try_push(pending_);  // full: counted by the ring (ring_dropped_rows())
  if (live_ != nullptr) live_->publish(live_map_.sample(row, live_trial_));
}

void SignalRecorder::write_loop() noexcept {
  // Idle polling (2 ms) rather than a condition variable: append() must not take a lock or
  // make a system call to wake the writer.
  using std::chrono::steady_clock;
  steady_clock::time_point last_flush = steady_clock::now();
  const auto interval = std::chrono::duration_cast<steady_clock::duration>(
      std::chrono::duration<double>(options_.flush_interval_s));
  Row row;
  for (;;) {
    const bool quitting = quit_.load(std::memory_order_acquire);
    bool any = false;
    while (ring_.try_pop(row)) {
      write_row(row);
      any = true;
    }
    const steady_clock::time_point now = steady_clock::now();
    if (unflushed_ && now - last_flush >= interval) flush_file();
    if (!unflushed_) last_flush = now;
    if (quitting) return;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void SignalRecorder::write_row(const Row& r) noexcept {
  const std::span<const double> row(r.values.data(), channels_.size());
  char* p = line_.data();
  char* const end = line_.data() + line_.size();
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i) *p++ = ',';
    const double x = row[i];
    if (std::isfinite(x)) {
      const std::to_chars_result res = std::to_chars(p, end - 1, x);
      p = res.ptr;
    } else {  // to_chars spells these "nan"/"inf"; keep the reader simple and explicit
      const char* s = std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
      while (*s) *p++ = *s++;
    }
  }
  *p++ = '\n';
  if (std::fwrite(line_.data(), 1, static_cast<std::size_t>(p - line_.data()), csv_) !=
      static_cast<std::size_t>(p - line_.data())) {
    io_error_.store(true, std::memory_order_relaxed);
  }
  unflushed_ = true;
  rows_.fetch_add(1, std::memory_order_release);
  const double t = row[0];
  if (std::isfinite(t) && t - last_flush_t_ >= options_.flush_interval_s) {
    flush_file();
    last_flush_t_ = t;
  }
}

void SignalRecorder::flush_file() noexcept {
  if (csv_ == nullptr) return;
  if (std::fflush(csv_) != 0) io_error_.store(true, std::memory_order_relaxed);
  unflushed_ = false;
  flush_count_.fetch_add(1, std::memory_order_release);
}

void SignalRecorder::wait_written() const noexcept {
  // Every row the ring accepted has been written once popped() catches up with pushed()
  // (the writer pops a row only after writing the previous one; rows_ is stored after the
  // write, so also wait for it).
  const std::uint64_t target = ring_.pushed();
  while (ring_.popped() < target || rows_.load(std::memory_order_acquire) < target) {
    if (!writer_.joinable()) return;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void SignalRecorder::flush() noexcept {
  wait_written();
  if (csv_ == nullptr) return;
  // The writer may flush too; stdio locks the FILE, and the count is atomic.
  if (std::fflush(csv_) != 0) io_error_.store(true, std::memory_order_relaxed);
  flush_count_.fetch_add(1, std::memory_order_release);
}

std::size_t SignalRecorder::rows() const noexcept {
  wait_written();
  return rows_.load(std::memory_order_acquire);
}

std::size_t SignalRecorder::dropped_rows() const noexcept {
  return dropped_rows_.load(std::memory_order_relaxed);
}

std::size_t SignalRecorder::flush_count() const noexcept {
  wait_written();
  return flush_count_.load(std::memory_order_acquire);
}

bool SignalRecorder::io_error() const noexcept {
  wait_written();
  return io_error_.load(std::memory_order_acquire) || size_error_.load(std::memory_order_relaxed);
}

void SignalRecorder::close() {
  if (closed_) return;
  closed_ = true;
  if (writer_.joinable()) {  // the writer takes the rows still in the ring, then ends
    quit_.store(true, std::memory_order_release);
    writer_.join();
  }
  if (csv_ != nullptr) {
    if (std::fclose(csv_) != 0) io_error_ = true;
    csv_ = nullptr;
  }
  if (io_error_ || size_error_)
    throw std::runtime_error(fmt::format("write error on log file '{}'", options_.csv_path));
  if (!options_.mat_path.empty()) write_mat_file(options_.mat_path, channels_, columns_);
}

std::size_t SignalRecorder::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i] == name) return i;
  }
  throw std::out_of_range(fmt::format("no recorded channel named '{}'", name));
}

std::span<const double> SignalRecorder::column(std::string_view name) const {
  const std::vector<double>& c = columns_[index_of(name)];
  // append() fills the columns within the reserved capacity (data() never moves); read only
  // the rows it has published.
  return {c.data(), memory_rows_.load(std::memory_order_acquire)};
}

void write_mat_file(const std::string& path, const std::vector<std::string>& names,
                    const std::vector<std::vector<double>>& columns) {
  if (names.size() != columns.size()) {
    throw std::invalid_argument("write_mat_file: names and columns differ in number");
  }
  mat_t* mat = Mat_CreateVer(path.c_str(), "fesctl session log", MAT_FT_MAT5);
  if (mat == nullptr) throw std::runtime_error(fmt::format("cannot create MAT file '{}'", path));
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<double> data = columns[i];  // matio takes a non-const pointer
    std::size_t dims[2] = {data.size(), 1};
    matvar_t* var = Mat_VarCreate(names[i].c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                  data.data(), 0);
    const bool ok = var != nullptr && Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE) == 0;
    if (var != nullptr) Mat_VarFree(var);
    if (!ok) {
      Mat_Close(mat);
      throw std::runtime_error(fmt::format("cannot write variable '{}' to '{}'", names[i], path));
    }
  }
  Mat_Close(mat);
}

void read_csv_journal(const std::string& csv_path, std::vector<std::string>& names,
                      std::vector<std::vector<double>>& columns) {
  std::ifstream in(csv_path);
  if (!in) throw std::runtime_error(fmt::format("cannot open log file '{}'", csv_path));
  std::string line;
  if (!std::getline(in, line) || line.empty()) {
    throw std::runtime_error(fmt::format("log file '{}' has no header", csv_path));
  }
  names.clear();
  std::stringstream hs(line);
  for (std::string name; std::getline(hs, name, ',');) names.push_back(name);
  columns.assign(names.size(), {});
  std::vector<double> row(names.size());
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no trailing newline: a row cut off by a crash
    std::size_t field = 0;
    const char* p = line.data();
    const char* const end = line.data() + line.size();
    bool ok = true;
    while (ok && field < names.size()) {
      const char* comma = p;
      while (comma < end && *comma != ',') ++comma;
      const std::string_view token(p, static_cast<std::size_t>(comma - p));
      double x = 0.0;
      if (token == "nan") {
        x = std::nan("");
      } else if (token == "inf" || token == "-inf") {
        x = token[0] == '-' ? -HUGE_VAL : HUGE_VAL;
      } else {
        const std::from_chars_result r = std::from_chars(token.data(), token.data() + token.size(), x);
        ok = r.ec == std::errc() && r.ptr == token.data() + token.size();
      }
      row[field++] = x;
      p = comma + 1;
      if (comma == end) break;
    }
    if (!ok || field != names.size()) break;  // malformed tail
    for (std::size_t i = 0; i < names.size(); ++i) columns[i].push_back(row[i]);
  }
}

std::size_t recover_mat_from_csv(const std::string& csv_path, const std::string& mat_path) {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  read_csv_journal(csv_path, names, columns);
  write_mat_file(mat_path, names, columns);
  return columns.empty() ? 0 : columns[0].size();
}

}  // namespace fesctl::runtime
