// IDM, MOBIL and the lateral controller, hand-computed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "asvp/sim/traffic_models.hpp"

namespace asvp::sim {
namespace {

const IdmParams kIdm{};  // a = 3, b = 5, s0 = 10, T = 1.5

TEST(Idm, FreeRoad) {
  // a (1 - (v / v0)^delta)
  EXPECT_DOUBLE_EQ(idm_acceleration({0.0, 15.0, 4.0}, std::nullopt, kIdm), 3.0);
  EXPECT_DOUBLE_EQ(idm_acceleration({15.0, 15.0, 4.0}, std::nullopt, kIdm), 0.0);
  // v / v0 = 1/2: 3 (1 - 1/16) = 2.8125
  EXPECT_DOUBLE_EQ(idm_acceleration({10.0, 20.0, 4.0}, std::nullopt, kIdm), 2.8125);
  // Above the desired speed it brakes: 3 (1 - 2^4) = -45 (unclipped)
  EXPECT_DOUBLE_EQ(idm_acceleration({20.0, 10.0, 4.0}, std::nullopt, kIdm), -45.0);
}

TEST(Idm, DesiredGap) {
  // Same speed: s0 + v T = 10 + 15 = 25.
  EXPECT_DOUBLE_EQ(idm_desired_gap({10.0, 20.0, 4.0}, 10.0, kIdm), 25.0);
  // Closing on a standing leader: 10 + 15 + 10 * 10 / (2 sqrt(15)) = 37.9099444873...
  EXPECT_NEAR(idm_desired_gap({10.0, 20.0, 4.0}, 0.0, kIdm), 37.909944487358, 1e-9);
  // A much faster leader: 15 + 10 * (-20) / (2 sqrt 15) = -10.82 < 0, clamped: s0.
  EXPECT_DOUBLE_EQ(idm_desired_gap({10.0, 20.0, 4.0}, 30.0, kIdm), 10.0);
  // Standing: s0.
  EXPECT_DOUBLE_EQ(idm_desired_gap({0.0, 20.0, 4.0}, 0.0, kIdm), 10.0);
}

TEST(Idm, WithLeader) {
  // Same speed 10 at 50 m: 2.8125 - 3 (25 / 50)^2 = 2.0625
  EXPECT_DOUBLE_EQ(idm_acceleration({10.0, 20.0, 4.0}, IdmLeader{50.0, 10.0}, kIdm), 2.0625);
  // Approaching a stopped leader at 30 m: 2.8125 - 3 (37.90994 / 30)^2 = -1.9780463
  EXPECT_NEAR(idm_acceleration({10.0, 20.0, 4.0}, IdmLeader{30.0, 0.0}, kIdm), -1.978046303, 1e-8);
  // Standing s0 behind a standing leader: 3 - 3 (10 / 10)^2 = 0 (the equilibrium).
  EXPECT_DOUBLE_EQ(idm_acceleration({0.0, 15.0, 4.0}, IdmLeader{10.0, 0.0}, kIdm), 0.0);
  // Delta matters on the free term only: v / v0 = 1/2, delta 3: 3 (1 - 1/8) - 3 / 4 = 1.875
  EXPECT_DOUBLE_EQ(idm_acceleration({10.0, 20.0, 3.0}, IdmLeader{50.0, 10.0}, kIdm), 1.875);
}

TEST(Mobil, GainAndThreshold) {
  const MobilParams p{};  // politeness 0, min gain 0.2, max imposed braking 2
  MobilInputs in;
  in.self_now = -1.0;
  in.self_after = 0.5;
  in.new_follower_now = 0.0;
  in.new_follower_after = -1.0;  // would have to brake, but within 2 m/s^2
  ASSERT_TRUE(mobil_gain(in, p).has_value());
  EXPECT_DOUBLE_EQ(*mobil_gain(in, p), 1.5);  // politeness 0: only the own gain
  in.self_now = 0.0;
  in.self_after = 0.15;  // gain 0.15 < 0.2
  EXPECT_FALSE(mobil_gain(in, p).has_value());
  in.self_after = 0.2;  // gain 0.2: enough (not below the threshold)
  EXPECT_TRUE(mobil_gain(in, p).has_value());
}

TEST(Mobil, SafetyCriterion) {
  const MobilParams p{};
  MobilInputs in;
  in.self_now = -3.0;
  in.self_after = 1.0;
  in.new_follower_after = -2.0;  // exactly the limit: allowed
  EXPECT_TRUE(mobil_gain(in, p).has_value());
  in.new_follower_after = -2.01;  // imposes more than 2 m/s^2
  EXPECT_FALSE(mobil_gain(in, p).has_value());
}

TEST(Mobil, Politeness) {
  MobilParams p{};
  p.politeness = 0.5;
  MobilInputs in;
  in.self_now = 0.0;
  in.self_after = 1.0;
  in.new_follower_now = 0.5;
  in.new_follower_after = -1.0;   // -1.5
  in.old_follower_now = -0.5;
  in.old_follower_after = 0.0;    // +0.5
  // 1 + 0.5 (-1.5 + 0.5) = 0.5
  ASSERT_TRUE(mobil_gain(in, p).has_value());
  EXPECT_DOUBLE_EQ(*mobil_gain(in, p), 0.5);
}

TEST(LateralControl, SmallOffsetIsHandComputed) {
  // y = 0.3 above the lane at 20 m/s, heading 0, L = 5, l_r = 2.5:
  // lateral speed -0.3 / 0.6 = -0.5; heading ref asin(-0.5 / 20) = -0.0250026;
  // rate = ref / 0.2 = -0.125013; slip asin(2.5 rate / 20) = -0.0156272;
  // steering atan(2 tan slip) = -0.0312469.
  VehicleState s;
  s.y = 0.3;
  s.speed = 20.0;
  EXPECT_NEAR(lane_steering(s, 0.0, BicycleGeometry{5.0, 2.5}, LateralControlParams{}),
              -0.0312468992, 1e-9);
  s.y = 4.0 - 0.3;  // the same offset below a lane at 4 m steers left by the same amount
  EXPECT_NEAR(lane_steering(s, 4.0, BicycleGeometry{5.0, 2.5}, LateralControlParams{}),
              0.0312468992, 1e-9);
}

TEST(LateralControl, LargeOffsetSaturates) {
  // y = 4 at 10 m/s: heading ref asin(-6.67 / 10) = -0.7297; rate -3.649; slip asin(-0.912) =
  // -1.148; steering atan(2 tan(-1.148)) = -1.35 beyond the limit pi/3.
  VehicleState s;
  s.y = 4.0;
  s.speed = 10.0;
  EXPECT_DOUBLE_EQ(lane_steering(s, 0.0, BicycleGeometry{5.0, 2.5}, LateralControlParams{}),
                   -std::numbers::pi / 3.0);
}

TEST(LateralControl, OnTheLaneNothingToDo) {
  VehicleState s;
  s.y = 8.0;
  s.speed = 15.0;
  EXPECT_DOUBLE_EQ(lane_steering(s, 8.0, BicycleGeometry{5.0, 2.5}, LateralControlParams{}), 0.0);
}

TEST(LateralControl, LaneChangeConverges) {
  // Closed loop at 15 Hz from lane 0 to lane 1 (4 m): settles on the new centre, straight,
  // without overshooting by more than a few centimetres.
  const BicycleGeometry g{5.0, 2.5};
  VehicleState s;
  s.speed = 15.0;
  double max_y = 0.0;
  for (int i = 0; i < 15 * 6; ++i) {
    const double steering = lane_steering(s, 4.0, g, LateralControlParams{});
    s = bicycle_step(s, 0.0, steering, 1.0 / 15.0, g);
    max_y = std::max(max_y, s.y);
  }
  EXPECT_NEAR(s.y, 4.0, 0.01);
  EXPECT_NEAR(s.heading, 0.0, 0.01);
  EXPECT_LT(max_y, 4.1);
}

}  // namespace
}  // namespace asvp::sim
