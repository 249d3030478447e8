// fesctl: identification, design and real-time control of FES neuroprostheses.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "fesctl/version.hpp"

namespace {

// CLI11 reports an unknown subcommand as "A subcommand is required"; name the word instead.
// Walks the words that select subcommands; returns "" when every one of them exists.
std::string unknown_subcommand(CLI::App& root, int argc, char** argv) {
  CLI::App* app = &root;
  std::string path = "fesctl";
  for (int i = 1; i < argc && argv[i][0] != '-'; ++i) {
    const std::string word = argv[i];
    if (app->get_require_subcommand_min() == 0) return {};  // positional arguments from here on
    CLI::App* next = nullptr;
    std::string known;
    for (CLI::App* sub : app->get_subcommands([](CLI::App*) { return true; })) {
      if (sub->check_name(word)) next = sub;
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (next == nullptr) return "'" + word + "' is not a command of '" + path + "' (commands: " + known + ")";
    app = next;
    path += " " + word;
  }
  return {};
}

std::string command_line(int argc, char** argv) {
  std::string text = "fesctl";
  for (int i = 1; i < argc; ++i) text += std::string(" ") + argv[i];
  return text;
}

// A closed standard output (`fesctl ... >&-`) would make the first file fesctl opens fd 1,
// and the answers would land in it. Fd 1 is parked on /dev/full instead, which refuses
// every write, so that output is reported as not written (finish_output) and nothing else.
bool park_closed_stdout() {
  if (fcntl(STDOUT_FILENO, F_GETFD) != -1 || errno != EBADF) return false;
  const int fd = open("/dev/full", O_WRONLY | O_CLOEXEC);
  if (fd >= 0 && fd != STDOUT_FILENO) {
    dup2(fd, STDOUT_FILENO);
    close(fd);
  }
  return true;
}

bool g_stdout_closed = false;  // set once at the start of main, before any thread

// Where standard output goes, for the message when it cannot be written ("standard output
// (/path/file)", "standard output (closed)").
std::string stdout_name() {
  if (g_stdout_closed) return "standard output (closed)";
  std::array<char, 4096> target{};
  const ssize_t n = readlink("/proc/self/fd/1", target.data(), target.size() - 1);
  if (n <= 0) return "standard output (closed)";
  return "standard output ('" + std::string(target.data(), static_cast<std::size_t>(n)) + "')";
}

// Output that was not written is an error, not exit 0: a full disk, a closed stdout. Every
// answer goes through std::cout, which writes into C's stdout; flushing and closing it
// reports what the kernel refused.
int finish_output(int code) {
  std::cout.flush();
  const bool stream_failed = !std::cout;
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  const int flush_errno = errno;
  const std::string name = stdout_name();  // before fclose, while fd 1 still names it
  errno = 0;
  const bool close_failed = std::fclose(stdout) != 0;
  const int err = g_stdout_closed ? 0 : (flush_failed ? flush_errno : errno);
  if (stream_failed || flush_failed || close_failed) {
    std::cerr << "fesctl: error: cannot write " << name
              << (err != 0 ? std::string(": ") + std::strerror(err) : "") << '\n';
    return code == 0 ? 1 : code;
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  g_stdout_closed = park_closed_stdout();
  CLI::App app{"fesctl: model-based control of functional electrical stimulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fesctl " + std::string(fesctl::kVersion));
  auto& registry = fesctl::app::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& registration : registry) registration.install(app);
  if (const std::string unknown = unknown_subcommand(app, argc, argv); !unknown.empty()) {
    std::cerr << "fesctl: error: " << unknown << "\n";
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error (unknown flag, missing or bad
    // value) exits 1 like any other bad input (README "Exit codes"), not CLI11's 100-114.
    return finish_output(app.exit(e) == 0 ? 0 : 1);
  } catch (const std::bad_alloc&) {
    // Every size and count an option or key sets is bounded; this names the command line
    // should one still reach past the memory there is.
    std::cerr << "fesctl: error: out of memory running '" << command_line(argc, argv)
              << "': a size, count or duration in its options or files is too large\n";
    return finish_output(1);
  } catch (const std::length_error& e) {
    std::cerr << "fesctl: error: a size is too large running '" << command_line(argc, argv) << "' ("
              << e.what() << ")\n";
    return finish_output(1);
  } catch (const std::exception& e) {
    std::cerr << "fesctl: error: " << e.what() << '\n';
    return finish_output(1);
  }
  return finish_output(fesctl::app::exit_code());
}
