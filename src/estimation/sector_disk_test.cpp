#include "fesctl/estimation/sector_disk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "allocation_counter.hpp"

namespace fesctl::estimation {
namespace {

/// Sector under the sensor at angle phi (deg), from the geometry written out by hand.
int sector_at(const SectorDiskParameters& p, double phi_deg) {
  double a = std::fmod(phi_deg - p.first_border_deg, 360.0);
  if (a < 0.0) a += 360.0;
  double edge = 0.0;
  for (int i = 0; i < kSectorCount; ++i) {
    edge += p.sector_sizes_deg[static_cast<std::size_t>(i)];
    if (a < edge) return i;
  }
  return kSectorCount - 1;
}

struct Emitted {
  double t_s, angle_deg, true_deg;
};

/// Polls the disk every 10 ms along phi(t) and feeds colour changes to the decoder.
template <typename Phi, typename Direction>
std::vector<Emitted> run(SectorDiskDecoder& d, Phi phi, Direction direction, double duration_s,
                         int drop_event = -1) {
  std::vector<Emitted> out;
  const SectorDiskParameters& p = d.parameters();
  int last = sector_at(p, phi(0.0));
  int events = 0;
  for (int k = 1; k * 0.01 <= duration_s; ++k) {
    const double t = k * 0.01;
    const int s = sector_at(p, phi(t));
    if (p.sector_white(s) == p.sector_white(last)) {
      last = s;
      continue;
    }
    last = s;
    if (events++ == drop_event) continue;
    const SectorAngle a = d.on_sector_change(t, p.sector_white(s), direction(t));
    if (a.valid) out.push_back({t, a.angle_deg, std::fmod(phi(t) + 3600.0, 360.0)});
  }
  return out;
}

TEST(SectorDisk, DefaultSizesAreIdentifiableAndBordersFollowThem) {
  const SectorDiskParameters p;
  EXPECT_NO_THROW(p.validate());
  // Borders by hand: cumulative sums of 20, 40, 60, 80, 70, 90.
  const double borders[] = {0.0, 20.0, 60.0, 120.0, 200.0, 270.0};
  for (int i = 0; i < kSectorCount; ++i) EXPECT_DOUBLE_EQ(p.border_deg(i), borders[i]);
  EXPECT_TRUE(p.sector_white(0));
  EXPECT_FALSE(p.sector_white(1));
}

TEST(SectorDisk, RejectsSizesThatCannotBeIdentified) {
  SectorDiskParameters p;
  p.sector_sizes_deg = {60, 60, 60, 60, 60, 60};
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.sector_sizes_deg = {20, 40, 60, 80, 70, 80};
  try {
    p.validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sum to 350"), std::string::npos) << e.what();
  }
}

TEST(SectorDisk, ConstantSpeedForwardIdentifiesWithinATurnAndEmitsTrueBorders) {
  for (const double start_deg : {0.0, 33.0, 150.0, 301.0}) {
    SectorDiskDecoder d{SectorDiskParameters{}};
    const double speed = 240.0;  // 40 rpm in deg/s
    const auto out = run(d, [&](double t) { return start_deg + speed * t; }, [](double) { return 1; }, 6.0);
    ASSERT_FALSE(out.empty());
    EXPECT_LT(out.front().t_s, 2.0 * 360.0 / speed) << "start " << start_deg;
    for (const Emitted& e : out) {
      // The event is seen at the first poll after the crossing: at most 10 ms * 240 deg/s late.
      const double late = std::fmod(e.true_deg - e.angle_deg + 720.0, 360.0);
      EXPECT_GE(late, 0.0);
      EXPECT_LE(late, 2.4 + 1e-9);
    }
    EXPECT_EQ(d.synchronisation_losses(), 0u);
  }
}

TEST(SectorDisk, BackwardCyclingEmitsTheBorderCrossedBackwards) {
  SectorDiskDecoder d{SectorDiskParameters{}};
  const auto out = run(d, [](double t) { return 200.0 - 180.0 * t; }, [](double) { return -1; }, 6.0);
  ASSERT_FALSE(out.empty());
  for (const Emitted& e : out) {
    const double late = std::fmod(e.angle_deg - e.true_deg + 720.0, 360.0);  // behind, going down
    EXPECT_LE(late, 1.8 + 1e-9);
  }
}

TEST(SectorDisk, KeepsTheAngleAcrossSpeedChangesAndAReversal) {
  // Identify at 40 rpm, then slow down, reverse at t = 5 s and come back: once
  // synchronised the disk is incremental and speed no longer matters.
  SectorDiskDecoder d{SectorDiskParameters{}};
  auto phi = [](double t) {
    if (t < 3.0) return 10.0 + 240.0 * t;
    if (t < 5.0) return 10.0 + 720.0 + 240.0 * (t - 3.0) - 50.0 * (t - 3.0) * (t - 3.0);  // speed 240 -> 40
    return 10.0 + 720.0 + 280.0 - 20.0 * (t - 5.0) * (t - 5.0);  // reverses at t = 5
  };
  auto direction = [](double t) { return t < 5.0 ? 1 : -1; };
  const auto out = run(d, phi, direction, 9.0);
  int after_reversal = 0;
  for (const Emitted& e : out) {
    const double err = std::abs(std::remainder(e.true_deg - e.angle_deg, 360.0));
    EXPECT_LT(err, 3.0) << "t " << e.t_s;
    if (e.t_s > 5.0) ++after_reversal;
  }
  EXPECT_GT(after_reversal, 3);
}

TEST(SectorDisk, AMissedEventLosesSynchronisationAndItIsRegained) {
  SectorDiskDecoder d{SectorDiskParameters{}};
  const auto out = run(d, [](double t) { return 240.0 * t; }, [](double) { return 1; }, 8.0, 12);
  EXPECT_EQ(d.synchronisation_losses(), 1u);
  EXPECT_TRUE(d.synchronised());
  for (const Emitted& e : out) EXPECT_LT(std::abs(std::remainder(e.true_deg - e.angle_deg, 360.0)), 2.5);
}

TEST(SectorDisk, EventAllocatesNothing) {
  SectorDiskDecoder d{SectorDiskParameters{}};
  fesctl::testing::AllocationCounter counter;
  for (int k = 0; k < 50; ++k) d.on_sector_change(0.1 * k, k % 2 == 0, 1);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace fesctl::estimation
