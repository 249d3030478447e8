#pragma once
// A serial port opened with the line settings of a ScienceMode device (POSIX termios).
//
//   RehaStim2 (ScienceMode2): 460800 baud, 8 data bits, even parity, 1 stop bit, no flow
//   control. RehaStim (ScienceMode1): 115200 baud, 8 data bits, no parity, 2 stop bits,
//   RTS/CTS hardware handshake.
//
// FTDI adapters buffer up to 16 ms by default; the ASYNC_LOW_LATENCY flag (TIOCSSERIAL)
// makes the kernel driver flush at once. It is requested where the driver supports it and
// reported otherwise (pseudo-terminals do not). A port that vanishes (USB cable pulled,
// emulator gone) makes read/write return an error instead of blocking, with the reason in
// error(). read_some/write_all allocate nothing and throw nothing.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace fesctl::devices {

enum class Parity : std::uint8_t { none, even };

struct SerialSettings {
  int baud = 460800;
  Parity parity = Parity::even;
  int stop_bits = 1;
  bool rts_cts = false;
  bool low_latency = true;  ///< request ASYNC_LOW_LATENCY
  static SerialSettings sciencemode2() noexcept { return {}; }
  static SerialSettings sciencemode1() noexcept { return {115200, Parity::none, 2, true, true}; }
  void validate() const;  ///< throws std::invalid_argument naming the field
};

class SerialPort {
 public:
  /// Opens and configures `path`; throws std::runtime_error naming the path and the OS
  /// error when the port cannot be opened or configured. Stale input is flushed.
  SerialPort(const std::string& path, const SerialSettings& settings);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Waits up to `timeout` for input (or for `wake_fd`, if >= 0, to become readable) and
  /// reads what is there. Returns the byte count (0 on timeout / wake-up) or -1 when the
  /// port is gone (then ok() is false and error() says why).
  long read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                 int wake_fd = -1) noexcept;
  /// Writes every byte (retrying partial writes); false when the port is gone.
  bool write_all(std::span<const std::uint8_t> bytes) noexcept;

  bool ok() const noexcept { return error_[0] == '\0'; }
  const char* error() const noexcept { return error_; }
  bool low_latency_enabled() const noexcept { return low_latency_; }
  /// True when the port refused parity / stop bits / RTS-CTS (a pseudo-terminal).
  bool line_settings_ignored() const noexcept { return line_settings_ignored_; }
  const std::string& path() const noexcept { return path_; }

 private:
  void fail(const char* what, int err) noexcept;
  std::string path_;
  int fd_ = -1;
  bool low_latency_ = false;
  bool line_settings_ignored_ = false;
  char error_[160] = {};
};

}  // namespace fesctl::devices
