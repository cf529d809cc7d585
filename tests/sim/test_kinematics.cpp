// Kinematic bicycle against closed-form circular motion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "asvp/sim/kinematics.hpp"

namespace asvp::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Bicycle, StraightLineWithAcceleration) {
  VehicleState s;
  s.speed = 10.0;
  const BicycleGeometry g{2.85, 1.34};
  // x = v t + a t^2 / 2 = 10 * 2 + 0.5 * 1.5 * 4 = 23; v = 10 + 3 = 13.
  const VehicleState n = bicycle_step(s, 1.5, 0.0, 2.0, g);
  EXPECT_NEAR(n.x, 23.0, 1e-12);
  EXPECT_NEAR(n.y, 0.0, 1e-12);
  EXPECT_NEAR(n.speed, 13.0, 1e-12);
  EXPECT_NEAR(n.heading, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(n.accel, 1.5);
}

TEST(Bicycle, BrakingStopsWithoutReversing) {
  VehicleState s;
  s.speed = 10.0;
  // Stops after 5 s having covered v^2 / (2 a) = 100 / 4 = 25 m, then stands.
  const VehicleState n = bicycle_step(s, -2.0, 0.0, 10.0, BicycleGeometry{});
  EXPECT_NEAR(n.x, 25.0, 1e-12);
  EXPECT_DOUBLE_EQ(n.speed, 0.0);
}

TEST(Bicycle, RearAxleReferenceQuarterCircle) {
  // l_r = 0, L = 2, tan(delta) = 0.2: curvature tan(delta) / L = 0.1, radius 10 m. Speed
  // 5 pi / 2 for 2 s covers the quarter circle 5 pi: from (0, 0) heading 0 to (10, 10), heading
  // pi / 2.
  const BicycleGeometry g{2.0, 0.0};
  const double delta = std::atan(0.2);
  EXPECT_NEAR(path_curvature(delta, g), 0.1, 1e-15);
  EXPECT_NEAR(slip_angle(delta, g), 0.0, 1e-15);
  VehicleState one;
  one.speed = 2.5 * kPi;
  VehicleState many = one;
  one = bicycle_step(one, 0.0, delta, 2.0, g);
  for (int i = 0; i < 20; ++i) {
    many = bicycle_step(many, 0.0, delta, 0.1, g);
  }
  for (const VehicleState& s : {one, many}) {
    EXPECT_NEAR(s.x, 10.0, 1e-9);
    EXPECT_NEAR(s.y, 10.0, 1e-9);
    EXPECT_NEAR(s.heading, kPi / 2.0, 1e-9);
    EXPECT_NEAR(s.speed, 2.5 * kPi, 1e-12);
  }
}

TEST(Bicycle, CentreReferenceHalfAndFullCircle) {
  // L = 2, l_r = 1, tan(delta) = 0.2: tan(beta) = l_r / L tan(delta) = 0.1, the centre's
  // curvature sin(beta) / l_r = 0.1 / sqrt(1.01), radius R = 10 sqrt(1.01). The circle's centre
  // is R (-sin beta, cos beta) = (-1, 10) from the start, so half a turn ends at (-2, 20) with
  // the body heading rotated by pi; a full turn comes back to (0, 0).
  const BicycleGeometry g{2.0, 1.0};
  const double delta = std::atan(0.2);
  const double radius = 10.0 * std::sqrt(1.01);
  EXPECT_NEAR(slip_angle(delta, g), std::atan(0.1), 1e-15);
  EXPECT_NEAR(path_curvature(delta, g), 1.0 / radius, 1e-15);

  VehicleState s;
  s.speed = radius;  // 1 rad/s around the circle
  for (int i = 0; i < 50; ++i) {
    s = bicycle_step(s, 0.0, delta, kPi / 50.0, g);
  }
  EXPECT_NEAR(s.x, -2.0, 1e-9);
  EXPECT_NEAR(s.y, 20.0, 1e-9);
  EXPECT_NEAR(std::abs(s.heading), kPi, 1e-9);
  EXPECT_NEAR(s.slip, std::atan(0.1), 1e-15);
  for (int i = 0; i < 50; ++i) {
    s = bicycle_step(s, 0.0, delta, kPi / 50.0, g);
  }
  EXPECT_NEAR(s.x, 0.0, 1e-9);
  EXPECT_NEAR(s.y, 0.0, 1e-9);
  EXPECT_NEAR(s.heading, 0.0, 1e-9);
}

TEST(Bicycle, RightTurnMirrorsLeftTurn) {
  const BicycleGeometry g{2.85, 1.34};
  VehicleState s;
  s.speed = 12.0;
  const VehicleState left = bicycle_step(s, 0.5, 0.05, 1.0, g);
  const VehicleState right = bicycle_step(s, 0.5, -0.05, 1.0, g);
  EXPECT_DOUBLE_EQ(left.x, right.x);
  EXPECT_DOUBLE_EQ(left.y, -right.y);
  EXPECT_DOUBLE_EQ(left.heading, -right.heading);
  EXPECT_GT(left.y, 0.0);
}

}  // namespace
}  // namespace asvp::sim
