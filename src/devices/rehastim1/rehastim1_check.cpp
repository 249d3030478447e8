#include "fesctl/devices/rehastim1/rehastim1_check.hpp"

#include <chrono>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "fesctl/devices/check_steps.hpp"

namespace fesctl::devices {

using namespace check_steps;
using namespace std::chrono_literals;

DeviceCheckReport check_sm1_stimulator(const std::string& port, const Rehastim1Options& options,
                                       const DeviceCheckSettings& o) {
  o.validate();
  DeviceCheckReport r;
  r.port = port;
  r.protocol = "sm1";
  StepTimer open_t;
  std::unique_ptr<Rehastim1Stimulator> stim;
  try {
    stim = std::make_unique<Rehastim1Stimulator>(port, options);
  } catch (const std::exception& e) {
    r.steps.push_back({"open port (115200 8N2 RTS/CTS)", false, e.what(), open_t.ms()});
    finish_report(r);
    return r;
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
    finish_report(r);
    return r;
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
  finish_report(r);
  return r;
}

}  // namespace fesctl::devices
