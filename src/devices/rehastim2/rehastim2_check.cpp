#include "fesctl/devices/rehastim2/rehastim2_check.hpp"

#include <chrono>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "fesctl/devices/check_steps.hpp"

namespace fesctl::devices {
namespace {

using namespace check_steps;
using namespace std::chrono_literals;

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

void sm2_steps(const DeviceCheckSettings& o, DeviceCheckReport& r, Rehastim2Driver& drv_ref) {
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

}  // namespace

DeviceCheckReport check_sm2_link(const std::string& port, const Rehastim2Options& link,
                                 const DeviceCheckSettings& o) {
  o.validate();
  DeviceCheckReport r;
  r.port = port;
  r.protocol = "sm2";
  StepTimer open_t;
  std::unique_ptr<Rehastim2Driver> drv;
  try {
    drv = std::make_unique<Rehastim2Driver>(port, link);
  } catch (const std::exception& e) {
    r.steps.push_back({"open port (460800 8E1)", false, e.what(), open_t.ms()});
    finish_report(r);
    return r;
  }
  r.steps.push_back({"open port (460800 8E1)", true, "", open_t.ms()});
  sm2_steps(o, r, *drv);
  fill_sm2(*drv, r);
  finish_report(r);
  return r;
}


}  // namespace fesctl::devices
