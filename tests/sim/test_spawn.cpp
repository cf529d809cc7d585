// Spawning as highway-env: counts, spacing, speeds, lanes.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "asvp/sim/simulator.hpp"

namespace asvp::sim {
namespace {

// exp(-5/40 * 4) = exp(-0.5)
constexpr double kLaneFactor4 = 0.60653065971263342;

TEST(Spawn, CountsIdsAndEgo) {
  SimConfig c;  // 50 vehicles, density 0.5, 4 lanes, limit 20, ego 15 m/s
  c.seed = 7;
  const auto v = spawn_vehicles(c);
  ASSERT_EQ(v.size(), 51u);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(v[i].id, static_cast<int>(i));
  }
  // Ego: offset 2 (12 + 15) exp(-0.5) = 32.7527; x = 3 offset + offset U(0.9, 1.1).
  const double offset = 2.0 * 27.0 * kLaneFactor4;
  EXPECT_GE(v[0].state.x, 3.9 * offset);
  EXPECT_LT(v[0].state.x, 4.1 * offset);
  EXPECT_DOUBLE_EQ(v[0].state.speed, 15.0);
  EXPECT_GE(v[0].lane, 0);
  EXPECT_LT(v[0].lane, 4);
  EXPECT_DOUBLE_EQ(v[0].state.y, 4.0 * v[0].lane);
}

TEST(Spawn, EachVehicleAheadWithHighwayEnvSpacing) {
  SimConfig c;
  c.seed = 11;
  const auto v = spawn_vehicles(c);
  for (std::size_t i = 1; i < v.size(); ++i) {
    const SimVehicle& s = v[i];
    EXPECT_GE(s.state.speed, 14.0);  // U(0.7, 0.8) x 20
    EXPECT_LT(s.state.speed, 16.0);
    EXPECT_DOUBLE_EQ(s.target_speed, s.state.speed);
    EXPECT_GE(s.delta, 3.5);
    EXPECT_LT(s.delta, 4.5);
    EXPECT_GE(s.lane, 0);
    EXPECT_LT(s.lane, 4);
    EXPECT_DOUBLE_EQ(s.state.y, 4.0 * s.lane);
    EXPECT_DOUBLE_EQ(s.state.heading, 0.0);
    EXPECT_DOUBLE_EQ(s.length, 5.0);
    EXPECT_DOUBLE_EQ(s.width, 2.0);
    // Gap to the previous one (the farthest so far): (1 / 0.5) (12 + v) exp(-0.5) U(0.9, 1.1).
    const double nominal = 2.0 * (12.0 + s.state.speed) * kLaneFactor4;
    const double ratio = (s.state.x - v[i - 1].state.x) / nominal;
    EXPECT_GE(ratio, 0.9 - 1e-12) << i;
    EXPECT_LT(ratio, 1.1 + 1e-12) << i;
  }
}

TEST(Spawn, StatisticsOverSeeds) {
  // 40 seeds x 50 vehicles = 2000 draws. Speeds U(14, 16): mean 15, sd 0.577, standard error
  // 0.013; lanes uniform over 4: share 0.25, standard error 0.0097; spacing factor U(0.9, 1.1):
  // mean 1, standard error 0.0013; delta U(3.5, 4.5): mean 4, standard error 0.0065.
  double speed_sum = 0.0;
  double factor_sum = 0.0;
  double delta_sum = 0.0;
  int lane_count[4] = {0, 0, 0, 0};
  int n = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    SimConfig c;
    c.seed = seed;
    const auto v = spawn_vehicles(c);
    for (std::size_t i = 1; i < v.size(); ++i) {
      speed_sum += v[i].state.speed;
      delta_sum += v[i].delta;
      factor_sum += (v[i].state.x - v[i - 1].state.x) / (2.0 * (12.0 + v[i].state.speed) * kLaneFactor4);
      ++lane_count[v[i].lane];
      ++n;
    }
  }
  ASSERT_EQ(n, 2000);
  EXPECT_NEAR(speed_sum / n, 15.0, 0.06);
  EXPECT_NEAR(factor_sum / n, 1.0, 0.006);
  EXPECT_NEAR(delta_sum / n, 4.0, 0.03);
  for (const int count : lane_count) {
    EXPECT_NEAR(count / static_cast<double>(n), 0.25, 0.04);
  }
}

TEST(Spawn, DensityAndLanesScaleTheSpacing) {
  SimConfig a;
  a.seed = 3;
  SimConfig b = a;
  b.density = 1.0;  // same draws, half the spacing of the other vehicles
  SimConfig l3 = a;
  l3.lanes = 3;  // exp(-3/8) instead of exp(-4/8)
  const auto va = spawn_vehicles(a);
  const auto vb = spawn_vehicles(b);
  ASSERT_EQ(va.size(), vb.size());
  EXPECT_DOUBLE_EQ(va[0].state.x, vb[0].state.x);  // the ego uses ego_spacing, not density
  for (std::size_t i = 1; i < va.size(); ++i) {
    EXPECT_NEAR(vb[i].state.x - vb[i - 1].state.x, 0.5 * (va[i].state.x - va[i - 1].state.x), 1e-9);
    EXPECT_DOUBLE_EQ(vb[i].state.speed, va[i].state.speed);
  }
  const auto v3 = spawn_vehicles(l3);
  for (std::size_t i = 1; i < v3.size(); ++i) {
    const double nominal = 2.0 * (12.0 + v3[i].state.speed) * std::exp(-3.0 / 8.0);
    const double ratio = (v3[i].state.x - v3[i - 1].state.x) / nominal;
    EXPECT_GE(ratio, 0.9 - 1e-12);
    EXPECT_LT(ratio, 1.1 + 1e-12);
    EXPECT_LT(v3[i].lane, 3);
  }
}

TEST(Spawn, SeedDeterminesEverything) {
  SimConfig c;
  c.seed = 5;
  const auto a = spawn_vehicles(c);
  const auto b = spawn_vehicles(c);
  c.seed = 6;
  const auto d = spawn_vehicles(c);
  bool any_difference = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].state.x, b[i].state.x);
    EXPECT_EQ(a[i].state.speed, b[i].state.speed);
    EXPECT_EQ(a[i].lane, b[i].lane);
    EXPECT_EQ(a[i].delta, b[i].delta);
    any_difference = any_difference || a[i].state.x != d[i].state.x;
  }
  EXPECT_TRUE(any_difference);
}

TEST(Spawn, FixedEgoLaneAndZeroVehicles) {
  SimConfig c;
  c.vehicles = 0;
  c.ego_lane = 2;
  const auto v = spawn_vehicles(c);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].lane, 2);
  EXPECT_DOUBLE_EQ(v[0].state.y, 8.0);
}

}  // namespace
}  // namespace asvp::sim
