#include "fesctl/emulator/pty_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::emulator {

PtyLink::PtyLink(const std::string& link_path) {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_ < 0) throw std::runtime_error(fmt::format("posix_openpt: {}", std::strerror(errno)));
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    const int err = errno;
    ::close(master_);
    throw std::runtime_error(fmt::format("grantpt/unlockpt: {}", std::strerror(err)));
  }
  char name[128] = {};
  if (::ptsname_r(master_, name, sizeof name) != 0) {
    const int err = errno;
    ::close(master_);
    throw std::runtime_error(fmt::format("ptsname: {}", std::strerror(err)));
  }
  slave_path_ = name;
  slave_keepalive_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave_keepalive_ < 0) {
    const int err = errno;
    ::close(master_);
    throw std::runtime_error(fmt::format("open {}: {}", slave_path_, std::strerror(err)));
  }
  // Raw mode on both ends: no echo, no CR/LF translation, 8 bit clean.
  termios tio{};
  if (::tcgetattr(slave_keepalive_, &tio) == 0) {
    ::cfmakeraw(&tio);
    ::tcsetattr(slave_keepalive_, TCSANOW, &tio);
  }
  if (!link_path.empty()) {
    struct stat st {};
    if (::lstat(link_path.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        ::close(slave_keepalive_);
        ::close(master_);
        throw std::runtime_error(
            fmt::format("--link {}: exists and is not a symlink; not replacing it", link_path));
      }
      ::unlink(link_path.c_str());
    }
    if (::symlink(slave_path_.c_str(), link_path.c_str()) != 0) {
      const int err = errno;
      ::close(slave_keepalive_);
      ::close(master_);
      throw std::runtime_error(fmt::format("symlink {} -> {}: {}", link_path, slave_path_,
                                           std::strerror(err)));
    }
    link_path_ = link_path;
  }
}

PtyLink::~PtyLink() {
  close_master();
  if (slave_keepalive_ >= 0) ::close(slave_keepalive_);
  if (!link_path_.empty()) ::unlink(link_path_.c_str());
}

void PtyLink::close_master() noexcept {
  const int master = master_.exchange(-1);
  if (master >= 0) ::close(master);
  // Drop our own slave handle too, so that the client sees the hang-up.
  const int slave = slave_keepalive_.exchange(-1);
  if (slave >= 0) ::close(slave);
}

long PtyLink::read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) noexcept {
  const int master = master_.load();
  if (master < 0) return -1;
  pollfd p{master, POLLIN, 0};
  const int ms = static_cast<int>((timeout.count() + 999) / 1000);
  const int r = ::poll(&p, 1, ms < 0 ? 0 : ms);
  if (r <= 0) return 0;
  if ((p.revents & POLLIN) != 0) {
    const ssize_t n = ::read(master, buffer.data(), buffer.size());
    if (n > 0) return static_cast<long>(n);
    return 0;
  }
  if ((p.revents & POLLHUP) != 0) {
    // No client right now (keepalive handle missing): wait a little instead of spinning.
    ::poll(nullptr, 0, ms < 0 ? 0 : ms);
  }
  return 0;
}

bool PtyLink::write_all(std::span<const std::uint8_t> bytes) noexcept {
  const int master = master_.load();
  if (master < 0) return false;
  std::size_t done = 0;
  int stalls = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(master, bytes.data() + done, bytes.size() - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
    } else if (w < 0 && (errno == EAGAIN || errno == EINTR) && ++stalls < 5) {
      pollfd p{master, POLLOUT, 0};
      ::poll(&p, 1, 1);
    } else {
      return true;  // the client is not reading: the bytes are lost, as on a real line
    }
  }
  return true;
}

}  // namespace fesctl::emulator
