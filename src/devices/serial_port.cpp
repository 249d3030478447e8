#include "fesctl/devices/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>
#ifdef __linux__
#include <linux/serial.h>
#endif

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::devices {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: throw std::invalid_argument(fmt::format("SerialSettings: baud = {} unsupported", baud));
  }
}

}  // namespace

void SerialSettings::validate() const {
  (void)speed_of(baud);
  if (stop_bits != 1 && stop_bits != 2) {
    throw std::invalid_argument(fmt::format("SerialSettings: stop_bits = {} (1 or 2)", stop_bits));
  }
}

SerialPort::SerialPort(const std::string& path, const SerialSettings& s) : path_(path) {
  s.validate();
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    if (errno == EBUSY) {
      throw std::runtime_error(
          fmt::format("serial port {} is busy: another program holds it exclusively", path));
    }
    throw std::runtime_error(
        fmt::format("cannot open serial port {}: {}", path, std::strerror(errno)));
  }
  // One program per port: a second fesctl (or a terminal program that locks) would
  // otherwise read half of each answer, which looks like a device not in ScienceMode.
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(
        fmt::format("serial port {} is busy: another program has it open and locked", path));
  }

  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(
        fmt::format("{} is not a serial port (tcgetattr: {})", path, std::strerror(err)));
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8;
  if (s.parity == Parity::even) tio.c_cflag |= PARENB;
  if (s.stop_bits == 2) tio.c_cflag |= CSTOPB;
  if (s.rts_cts) tio.c_cflag |= CRTSCTS;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed_of(s.baud));
  ::cfsetospeed(&tio, speed_of(s.baud));
  int rc = ::tcsetattr(fd_, TCSANOW, &tio);
  if (rc != 0 && errno == EINVAL) {
    // Pseudo-terminals (the emulator) have no parity, stop bits or hardware handshake;
    // the C library may then refuse the settings. Retry without them.
    tio.c_cflag &= ~static_cast<tcflag_t>(PARENB | CSTOPB | CRTSCTS);
    rc = ::tcsetattr(fd_, TCSANOW, &tio);
    line_settings_ignored_ = rc == 0;
  }
  if (rc != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(
        fmt::format("cannot configure serial port {}: {}", path, std::strerror(err)));
  }
#ifdef __linux__
  if (s.low_latency) {
    serial_struct ser{};
    if (::ioctl(fd_, TIOCGSERIAL, &ser) == 0) {
      ser.flags |= ASYNC_LOW_LATENCY;
      low_latency_ = ::ioctl(fd_, TIOCSSERIAL, &ser) == 0;
    }
  }
#endif
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

void SerialPort::fail(const char* what, int err) noexcept {
  if (!ok()) return;
  std::snprintf(error_, sizeof error_, "serial port %s %s%s%s", path_.c_str(), what,
                err != 0 ? ": " : "", err != 0 ? std::strerror(err) : "");
}

long SerialPort::read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                           int wake_fd) noexcept {
  if (!ok()) return -1;
  pollfd fds[2] = {{fd_, POLLIN, 0}, {wake_fd, POLLIN, 0}};
  const int n_fds = wake_fd >= 0 ? 2 : 1;
  // poll() has millisecond resolution; round up so that we never spin.
  const long us = timeout.count() < 0 ? 0 : static_cast<long>(timeout.count());
  const int ms = static_cast<int>((us + 999) / 1000);
  const int r = ::poll(fds, static_cast<nfds_t>(n_fds), ms);
  if (r < 0) {
    if (errno == EINTR) return 0;
    fail("poll failed", errno);
    return -1;
  }
  if ((fds[0].revents & POLLIN) != 0) {
    const ssize_t got = ::read(fd_, buffer.data(), buffer.size());
    if (got > 0) return static_cast<long>(got);
    if (got == 0) {
      fail("closed (end of file)", 0);
      return -1;
    }
    if (errno == EAGAIN || errno == EINTR) return 0;
    fail("vanished", errno);
    return -1;
  }
  if ((fds[0].revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
    fail("vanished (hang-up)", 0);
    return -1;
  }
  return 0;
}

bool SerialPort::write_all(std::span<const std::uint8_t> bytes) noexcept {
  if (!ok()) return false;
  std::size_t done = 0;
  int stalls = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && (errno == EAGAIN || errno == EINTR)) {
      // Output buffer full: wait briefly for it to drain (bounded: 100 x 1 ms).
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 1);
      if (++stalls > 100) {
        fail("write stalled", 0);
        return false;
      }
      continue;
    }
    fail("write failed", w < 0 ? errno : 0);
    return false;
  }
  return true;
}

}  // namespace fesctl::devices
