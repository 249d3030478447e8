#include "fesctl/emulator/emulated_device_kinds.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "fesctl/devices/channel_list_timing.hpp"
#include "fesctl/devices/motomed/motomed_link_ergometer.hpp"
#include "fesctl/devices/rehastim1/rehastim1_check.hpp"
#include "fesctl/devices/rehastim2/rehastim2_check.hpp"
#include "fesctl/emulator/emulator_runner.hpp"
#include "fesctl/emulator/shared_crank_model.hpp"

namespace fesctl::emulator {
namespace {

std::vector<devices::DeviceOptionInfo> rider_options() {
  return {{"rider", "crank driven by the delivered stimulation: simple, or a virtual cyclist preset",
           {"simple", "S1", "S2"}, "simple"},
          {"seed", "cyclist riders: torque-noise seed", {}, "1"}};
}

std::unique_ptr<CrankModel> crank_of(const devices::DevicePart& p) {
  return make_crank_model(p.option("rider"), {}, 0.05, 0.0, static_cast<std::uint64_t>(p.number("seed")));
}

std::string describe_rider(const devices::DevicePart& p) {
  return fmt::format("emulated on a pty, rider {}, seed {}", p.option("rider"), p.option("seed"));
}

void validate_seed(const devices::DevicePart& p) {
  const double seed = p.number("seed");
  if (!(seed >= 0.0 && seed <= 1e15) || seed != static_cast<double>(static_cast<std::uint64_t>(seed))) {
    throw std::invalid_argument(fmt::format("seed={}: a whole number >= 0", p.option("seed")));
  }
}

/// A RehaStim2 + MOTOmed emulator on its own pty (the crank shared when given).
std::shared_ptr<Rehastim2Emulator> start_rehastim2(std::shared_ptr<CrankModel> crank,
                                                   std::chrono::steady_clock::time_point epoch) {
  Rehastim2DeviceOptions o;
  o.motomed = true;
  o.crank_model = std::move(crank);
  return std::make_shared<Rehastim2Emulator>("", Rehastim2Device{o}, epoch);
}

/// What both emulated kinds share: no port, a stimulator and a crank, the rider options.
devices::DeviceKindInfo emulated_kind(std::string name, std::string summary, std::string example,
                                      std::string own_crank_note) {
  devices::DeviceKindInfo k;
  k.name = std::move(name);
  k.summary = std::move(summary);
  k.example = std::move(example);
  k.takes_port = false;
  k.brings_stimulator = true;
  k.brings_crank = true;
  k.own_crank_note = std::move(own_crank_note);
  k.options = rider_options();
  k.validate = [](const devices::DevicePart& p) {
    validate_seed(p);
    (void)crank_of(p);
  };
  k.describe = describe_rider;
  return k;
}

}  // namespace

devices::DeviceKindInfo emulated_rehastim2_kind() {
  devices::DeviceKindInfo k = emulated_kind(
      "emulated-rehastim2", "RehaStim2 + MOTOmed emulator on a pty, opened by the rehastim2 driver",
      "emulated-rehastim2,rider=S1", "brings its own MOTOmed on the same link");
  k.open = [](const devices::DevicePart& p, devices::HardwareDevices& out) {
    const auto emu = start_rehastim2(std::shared_ptr<CrankModel>(crank_of(p)), std::chrono::steady_clock::now());
    const auto driver = std::make_shared<devices::Rehastim2Driver>(emu->port());
    out.rehastim2 = devices::keeping_alive(driver, emu);
    out.stimulator = devices::keeping_alive(std::make_shared<devices::Rehastim2Stimulator>(driver), emu);
    out.ergometer = devices::keeping_alive(std::make_shared<devices::MotomedErgometer>(driver), emu);
  };
  k.self_test = [](const devices::DevicePart& p, const devices::DeviceCheckSettings& s) {
    const auto emu = start_rehastim2(std::shared_ptr<CrankModel>(crank_of(p)), std::chrono::steady_clock::now());
    devices::DeviceCheckReport r = devices::check_sm2_link(emu->port(), {}, s);
    return r;
  };
  k.check_channel_list = [](const devices::ChannelListConfig& c) { (void)devices::check_sm2_channel_list(c); };
  k.stimulator_range = devices::sm2_stimulator_range();
  return k;
}

devices::DeviceKindInfo emulated_rehastim1_kind() {
  devices::DeviceKindInfo k = emulated_kind(
      "emulated-rehastim1",
      "RehaStim emulator + a RehaStim2/MOTOmed emulator sharing its crank, opened as rehastim1:A+motomed:B",
      "emulated-rehastim1,rider=S2,seed=3", "brings its own MOTOmed link");
  k.open = [](const devices::DevicePart& p, devices::HardwareDevices& out) {
    const auto crank = std::make_shared<SharedCrankModel>(crank_of(p));
    const auto epoch = std::chrono::steady_clock::now();
    const auto sm1 = std::make_shared<Rehastim1Emulator>("", Rehastim1Device{crank}, epoch);
    const auto sm2 = start_rehastim2(crank, epoch);
    // each device keeps both emulators: they share the crank
    const std::shared_ptr<void> both = std::make_shared<std::pair<std::shared_ptr<void>, std::shared_ptr<void>>>(sm1, sm2);
    const auto driver = std::make_shared<devices::Rehastim2Driver>(sm2->port());
    out.stimulator = devices::keeping_alive(std::make_shared<devices::Rehastim1Stimulator>(sm1->port()), both);
    out.rehastim2 = devices::keeping_alive(driver, both);
    out.ergometer = devices::keeping_alive(std::make_shared<devices::MotomedLinkErgometer>(driver), both);
  };
  k.self_test = [](const devices::DevicePart& p, const devices::DeviceCheckSettings& s) {
    const auto sm1 = std::make_shared<Rehastim1Emulator>("", Rehastim1Device{std::shared_ptr<CrankModel>(crank_of(p))});
    return devices::check_sm1_stimulator(sm1->port(), {}, s);
  };
  k.check_channel_list = [](const devices::ChannelListConfig& c) { (void)devices::check_sm1_channel_list(c); };
  k.stimulator_range = devices::sm1_stimulator_range();
  return k;
}

void add_emulated_device_kinds(devices::DeviceRegistry& registry) {
  if (!registry.find("emulated-rehastim2")) registry.add(emulated_rehastim2_kind());
  if (!registry.find("emulated-rehastim1")) registry.add(emulated_rehastim1_kind());
}

}  // namespace fesctl::emulator
