#include "fesctl/devices/input_stream_check.hpp"

#include <chrono>
#include <exception>
#include <thread>

#include <fmt/format.h>

namespace fesctl::devices {

DeviceCheckReport check_input_stream(const std::string& part_text, const std::string& port,
                                     const std::string& protocol, const std::string& unit,
                                     const std::function<std::function<InputPoll()>()>& open, double wait_s) {
  DeviceCheckReport r;
  r.part = part_text;
  r.port = port;
  r.protocol = protocol;
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed_ms = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  std::function<InputPoll()> poll;
  try {
    poll = open();
  } catch (const std::exception& e) {
    r.steps.push_back({"open port", false, e.what(), elapsed_ms()});
    return r;
  }
  r.steps.push_back({"open port", true, port, elapsed_ms()});
  InputPoll p;
  while (elapsed_ms() < wait_s * 1000.0) {
    p = poll();
    if (p.valid) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (p.valid) {
    r.steps.push_back(
        {"samples", true, fmt::format("{} samples, last {:.3f} {}", p.samples, p.value, unit), elapsed_ms()});
    r.passed = true;
  } else {
    r.steps.push_back({"samples", false,
                       fmt::format("no valid sample within {} s on {} ({} lines)", wait_s, port, p.samples),
                       elapsed_ms()});
  }
  return r;
}

}  // namespace fesctl::devices
