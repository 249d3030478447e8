// The crank shared by an emulated RehaStim (pulses) and an emulated RehaStim2 + MOTOmed
// (what the MOTOmed reports): the pulses one device delivers are the crank the other sees.
#include "fesctl/emulator/shared_crank_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "fesctl/devices/sm1_codec.hpp"
#include "fesctl/emulator/emulator_runner.hpp"
#include "fesctl/emulator/rehastim1_device.hpp"
#include "fesctl/emulator/rehastim2_device.hpp"

namespace fesctl::emulator {
namespace {

namespace sm1 = devices::sm1;

std::vector<std::uint8_t> bytes_of(const sm1::Init& init) {
  std::array<std::uint8_t, sm1::kMaxCommandBytes> b{};
  const std::size_t n = sm1::encode(init, b);
  return {b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n)};
}
std::vector<std::uint8_t> bytes_of(const sm1::Update& update) {
  std::array<std::uint8_t, sm1::kMaxCommandBytes> b{};
  const std::size_t n = sm1::encode(update, b);
  return {b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n)};
}

std::shared_ptr<SharedCrankModel> simple_shared() {
  return std::make_shared<SharedCrankModel>(make_crank_model("simple"));
}

TEST(SharedCrankModel, RejectsANullModel) {
  EXPECT_THROW(SharedCrankModel(nullptr), std::invalid_argument);
  EXPECT_THROW(Rehastim1Device(std::shared_ptr<CrankModel>{}), std::invalid_argument);
}

TEST(SharedCrankModel, PulsesOfTheRehaStimDriveTheCrankTheMotomedReports) {
  const std::shared_ptr<SharedCrankModel> crank = simple_shared();
  Rehastim1Device stimulator(crank);
  Rehastim2DeviceOptions o;
  o.motomed = true;
  o.crank_model = crank;
  Rehastim2Device motomed(o);
  EXPECT_EQ(&stimulator.crank(), &motomed.crank());

  // two channels (1, 2), t1 = 50 ms (MT = 98), t2 = 3 ms (GT = 3): (5.30) 3 >= 1.5 * 2,
  // (5.31) 50 >= 3 + 1.5
  sm1::Init init;
  init.channel_stim = 0x03;
  init.group_time_code = 3;
  init.main_time_code = 98;
  sm1::Update update;
  update.count = 2;
  update.channels[0] = {0, 300, 40};
  update.channels[1] = {0, 200, 30};
  const std::vector<std::uint8_t> ib = bytes_of(init), ub = bytes_of(update);
  stimulator.receive(ib, 0.0);
  stimulator.receive(ub, 0.0);
  ASSERT_EQ(stimulator.stats().acks, 2u);
  for (int k = 1; k <= 99; ++k) {  // 0.99 s in 10 ms steps; both devices on one clock
    const double t = 0.01 * k;
    stimulator.tick(t);
    motomed.tick(t);
  }
  // passes at 0, 50, ..., 950 ms: 20; charge per pass 40 mA * 300 us + 30 mA * 200 us
  // = 12 + 6 uC (hand)
  EXPECT_EQ(stimulator.stats().list_passes, 20u);
  EXPECT_NEAR(motomed.crank().total_charge_uC(), 20 * 18.0, 1e-9);
  EXPECT_GT(motomed.crank().speed_rpm(), 1.0);  // the stimulated rider moves the crank

  // the same crank without the pulses stays at rest
  Rehastim2DeviceOptions own;
  own.motomed = true;
  Rehastim2Device alone(own);
  for (int k = 1; k <= 100; ++k) alone.tick(0.01 * k);
  EXPECT_EQ(alone.crank().speed_rpm(), 0.0);
}

TEST(SharedCrankModel, TwoRunnersOnOneEpochShareTheCrank) {
  // the threaded arrangement of `fesctl emulate rehastim1 --motomed-link`: both runner
  // threads call into the model; one epoch, so neither's advance_to is ignored
  const std::shared_ptr<SharedCrankModel> crank = simple_shared();
  Rehastim2DeviceOptions o;
  o.motomed = true;
  o.crank_model = crank;
  const auto epoch = std::chrono::steady_clock::now();
  Rehastim1Emulator sm1_emu("", Rehastim1Device{crank}, epoch);
  Rehastim2Emulator sm2_emu("", Rehastim2Device{o}, epoch);
  const double t_a = sm1_emu.with_device([](Rehastim1Device&, double t) { return t; });
  const double t_b = sm2_emu.with_device([](Rehastim2Device&, double t) { return t; });
  EXPECT_NEAR(t_a, t_b, 0.05);  // the same clock, read a moment apart
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const double charge = sm2_emu.with_device([](Rehastim2Device& d, double) { return d.crank().total_charge_uC(); });
  EXPECT_EQ(charge, 0.0);  // nothing stimulated yet
  const CrankModel* a = sm1_emu.with_device([](Rehastim1Device& d, double) { return &d.crank(); });
  const CrankModel* b = sm2_emu.with_device([](Rehastim2Device& d, double) { return &d.crank(); });
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace fesctl::emulator
