#include "fesctl/devices/device_check.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "fesctl/devices/rehastim1_driver.hpp"
#include "fesctl/devices/rehastim2_driver.hpp"

namespace fesctl::devices {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct StepTimer {
  Clock::time_point t0 = Clock::now();
  double ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
};

ChannelListConfig one_channel(int channel) {
  ChannelListConfig c;
  c.active[static_cast<std::size_t>(channel - 1)] = true;
  c.main_period_ms = 50.0;
  c.group_period_ms = 8.0;
  return c;
}

template <class Stim>
void soak(Stim& stim, double soak_s, bool& ok) {
  const std::array<ChannelPulse, kMaxStimChannels> zero{};
  const Clock::time_point end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(soak_s));
  do {
    stim.update(zero);
    std::this_thread::sleep_for(50ms);
    if (stim.status().fault != StimulatorFault::none) {
      ok = false;
      return;
    }
  } while (Clock::now() < end);
}

void fill_sm2(Rehastim2Driver& drv, DeviceCheckReport& r) {
  const Rehastim2Diagnostics d = drv.diagnostics();
  r.low_latency = d.low_latency;
  r.realtime = d.realtime;
  r.packets_sent = d.packets_sent;
  r.updates_sent = d.updates_sent;
  r.watchdogs_sent = d.watchdogs_sent;
  r.ack_timeouts = d.ack_timeouts;
  r.resends = d.resends;
  r.decoder = d.decoder;
  r.tx_gaps = d.tx_gaps;
  const StimulatorStatus s = drv.status();
  if (s.fault != StimulatorFault::none) r.fault = std::string(s.detail());
}

void sm2_steps(const DeviceCheckOptions& o, DeviceCheckReport& r, Rehastim2Driver& drv);

void run_sm2(const DeviceCheckOptions& o, DeviceCheckReport& r) {
  StepTimer open_t;
  std::unique_ptr<Rehastim2Driver> drv;
  try {
    drv = std::make_unique<Rehastim2Driver>(o.port);
  } catch (const std::exception& e) {
    r.steps.push_back({"open port (460800 8E1)", false, e.what(), open_t.ms()});
    return;
  }
  r.steps.push_back({"open port (460800 8E1)", true, "", open_t.ms()});
  sm2_steps(o, r, *drv);
  fill_sm2(*drv, r);
}

void sm2_steps(const DeviceCheckOptions& o, DeviceCheckReport& r, Rehastim2Driver& drv_ref) {
  Rehastim2Driver* drv = &drv_ref;
  StepTimer hs;
  if (!drv->wait_connected(3000ms)) {
    r.steps.push_back({"handshake Init/InitAck", false,
                       "no Init within 3000 ms (is the device in ScienceMode2?)", hs.ms()});
    return;
  }
  r.protocol_version = drv->diagnostics().protocol_version;
  r.steps.push_back({"handshake Init/InitAck", true,
                     fmt::format("protocol version {}", r.protocol_version), hs.ms()});
  auto query = [&](const char* name, sm2::StimulationMode want) {
    StepTimer t;
    const auto mode = drv->query_stimulation_mode(1000ms);
    const bool ok = mode && *mode == want;
    r.steps.push_back({name, ok,
                       mode ? fmt::format("mode {}", sm2::to_string(*mode)) : "no answer", t.ms()});
    return ok;
  };
  if (o.idle_s > 0) {
    // An Init still in flight when we answered the previous one may arrive once more;
    // let it settle before counting.
    std::this_thread::sleep_for(600ms);
    StepTimer idle_t;
    const std::uint64_t inits_before = drv->diagnostics().inits_received;
    std::this_thread::sleep_for(std::chrono::duration<double>(o.idle_s));
    const std::uint64_t restarts = drv->diagnostics().inits_received - inits_before;
    const bool alive = drv->status().fault == StimulatorFault::none && restarts == 0;
    r.steps.push_back({"idle link kept alive by the watchdog", alive,
                       fmt::format("device restarted the handshake {} times", restarts),
                       idle_t.ms()});
    if (!alive) return;
  }
  if (!query("GetStimulationMode (expect start)", sm2::StimulationMode::start)) return;
  StepTimer init_t;
  try {
    drv->start(one_channel(o.channel));
    r.steps.push_back({"InitChannelListMode (channel, 50 ms)", true,
                       fmt::format("channel {}", o.channel), init_t.ms()});
  } catch (const std::exception& e) {
    r.steps.push_back({"InitChannelListMode (channel, 50 ms)", false, e.what(), init_t.ms()});
    return;
  }
  StepTimer upd;
  const std::array<ChannelPulse, kMaxStimChannels> zero{};
  drv->update(zero);
  bool soak_ok = true;
  std::this_thread::sleep_for(120ms);
  if (o.soak_s > 0) soak(*drv, o.soak_s, soak_ok);
  r.steps.push_back({"StartChannelListMode with 0 mA", soak_ok && drv->status().updates_sent > 0,
                     fmt::format("{} updates", drv->status().updates_sent), upd.ms()});
  if (!query("GetStimulationMode (expect started)", sm2::StimulationMode::started)) return;
  StepTimer stop_t;
  drv->stop();
  std::this_thread::sleep_for(100ms);
  r.steps.push_back({"StopChannelListMode", true, "", stop_t.ms()});
  query("GetStimulationMode (expect start)", sm2::StimulationMode::start);
}

void run_sm1(const DeviceCheckOptions& o, DeviceCheckReport& r) {
  StepTimer open_t;
  std::unique_ptr<Rehastim1Stimulator> stim;
  try {
    stim = std::make_unique<Rehastim1Stimulator>(o.port);
  } catch (const std::exception& e) {
    r.steps.push_back({"open port (115200 8N2 RTS/CTS)", false, e.what(), open_t.ms()});
    return;
  }
  r.steps.push_back({"open port (115200 8N2 RTS/CTS)", true, "", open_t.ms()});
  StepTimer init_t;
  try {
    ChannelListConfig c = one_channel(o.channel);
    c.group_period_ms = 3.0;
    stim->start(c);
    r.steps.push_back({"channel-list init (acknowledged)", true, "", init_t.ms()});
  } catch (const std::exception& e) {
    r.steps.push_back({"channel-list init (acknowledged)", false, e.what(), init_t.ms()});
    return;
  }
  StepTimer upd;
  const std::array<ChannelPulse, kMaxStimChannels> zero{};
  stim->update(zero);
  bool soak_ok = true;
  std::this_thread::sleep_for(150ms);
  if (o.soak_s > 0) soak(*stim, o.soak_s, soak_ok);
  const Rehastim1Diagnostics d1 = stim->diagnostics();
  r.steps.push_back({"channel-list update with 0 mA (acknowledged)",
                     soak_ok && d1.acks >= 2 && d1.nacks == 0,
                     fmt::format("{} acks, {} nacks", d1.acks, d1.nacks), upd.ms()});
  StepTimer stop_t;
  stim->stop();
  std::this_thread::sleep_for(100ms);
  const Rehastim1Diagnostics d = stim->diagnostics();
  r.steps.push_back({"channel-list stop (acknowledged)", d.acks > d1.acks, "", stop_t.ms()});
  r.low_latency = d.low_latency;
  r.realtime = d.realtime;
  r.packets_sent = d.commands_sent;
  r.updates_sent = stim->status().updates_sent;
  r.ack_timeouts = d.missed_acks;
  r.nacks = d.nacks;
  r.tx_gaps = d.tx_gaps;
  const StimulatorStatus s = stim->status();
  if (s.fault != StimulatorFault::none) r.fault = std::string(s.detail());
}

}  // namespace

void DeviceCheckOptions::validate() const {
  if (port.empty()) throw std::invalid_argument("--port: empty serial port path");
  if (protocol != 1 && protocol != 2) {
    throw std::invalid_argument(fmt::format("--protocol: sm{} (sm1 or sm2)", protocol));
  }
  if (!(idle_s >= 0.0 && idle_s <= 24 * 3600.0)) {
    throw std::invalid_argument(fmt::format("--idle-s = {} outside 0..86400", idle_s));
  }
  if (!(soak_s >= 0.0 && soak_s <= 24 * 3600.0)) {
    throw std::invalid_argument(fmt::format("--soak-s = {} outside 0..86400", soak_s));
  }
  if (channel < 1 || channel > 8) {
    throw std::invalid_argument(fmt::format("--channel = {} outside 1..8", channel));
  }
}

DeviceCheckReport run_device_check(const DeviceCheckOptions& options) {
  options.validate();
  DeviceCheckReport r;
  if (options.protocol == 2) {
    run_sm2(options, r);
  } else {
    run_sm1(options, r);
  }
  r.passed = !r.steps.empty() && r.fault.empty();
  for (const DeviceCheckStep& s : r.steps) r.passed = r.passed && s.ok;
  return r;
}

}  // namespace fesctl::devices
