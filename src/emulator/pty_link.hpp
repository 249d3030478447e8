#pragma once
// A pseudo-terminal that plays the device's end of a serial cable. The client (a driver,
// any third-party ScienceMode program) opens slave_path() or the symlink given to the
// constructor as if it were /dev/ttyUSB0. The emulator keeps its own handle on the slave
// so that the master does not see a hang-up while no client is connected; close_master()
// pulls the cable (the client's reads fail with EIO).
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace fesctl::emulator {

class PtyLink {
 public:
  /// Creates the pty (posix_openpt) in raw mode and, if `link_path` is not empty, a
  /// symlink to its slave there (replacing an existing symlink, refusing other files).
  /// Throws std::runtime_error naming the path on failure.
  explicit PtyLink(const std::string& link_path = "");
  ~PtyLink();
  PtyLink(const PtyLink&) = delete;
  PtyLink& operator=(const PtyLink&) = delete;

  const std::string& slave_path() const noexcept { return slave_path_; }
  const std::string& link_path() const noexcept { return link_path_; }
  /// Reads what is available within `timeout`; 0 on timeout, -1 once closed.
  long read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) noexcept;
  /// Writes the bytes (drops them when the client does not read); false once closed.
  bool write_all(std::span<const std::uint8_t> bytes) noexcept;
  /// Pulls the cable: closes the master side.
  void close_master() noexcept;
  bool closed() const noexcept { return master_ < 0; }

 private:
  // Atomic: a test pulls the link (close_master) while the emulator's thread reads and
  // writes through it.
  std::atomic<int> master_{-1};
  std::atomic<int> slave_keepalive_{-1};
  std::string slave_path_;
  std::string link_path_;
};

}  // namespace fesctl::emulator
