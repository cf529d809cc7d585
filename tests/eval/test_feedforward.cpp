// The feed-forward controller of the closed-loop runner and the open-loop bicycle option.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "asvp/emergency.hpp"
#include "asvp/params.hpp"
#include "asvp/road.hpp"
#include "asvp/sim/kinematics.hpp"
#include "eval/feedforward.hpp"

namespace asvp {
namespace {

std::shared_ptr<const ReferenceLine> straight_line() {
  return std::make_shared<const ReferenceLine>(std::vector<Vec2>{{0.0, 0.0}, {500.0, 0.0}});
}

TEST(FeedForward, ReadsAccelerationAndSteeringAtTheLookAheadTime) {
  // A stop from 10 m/s: still braking at 0.2 s, so the command is the plan's acceleration there.
  const PlannerParams params;
  const FrenetState start{50.0, 10.0, 0.0, 0.0, 0.0, 0.0};
  const Trajectory plan = emergency_trajectory(start, straight_line(), 5.0, params);
  const auto command = eval::detail::feedforward_command(plan, 0.2, params.wheelbase);
  const TrajectoryPoint p = plan.at(0.2);
  EXPECT_DOUBLE_EQ(command.accel, p.accel);
  EXPECT_DOUBLE_EQ(command.steering, std::atan(params.wheelbase * p.curvature));
  EXPECT_LT(command.accel, 0.0);
}

TEST(FeedForward, HoldsAVehicleWhosePlanStopsWithinThePeriod) {
  // From 0.08 m/s the emergency stop is over after a few centimetres of a second; the plan's
  // acceleration at 0.2 s is 0 and, applied alone, leaves a kinematic ego at 0.08 m/s forever.
  const PlannerParams params;
  const FrenetState start{50.0, 0.08, 0.0, 0.0, 0.0, 0.0};
  const Trajectory plan = emergency_trajectory(start, straight_line(), 5.0, params);
  ASSERT_NEAR(plan.at(0.2).speed, 0.0, 1e-9);
  ASSERT_NEAR(plan.at(0.2).accel, 0.0, 1e-9);
  const auto command = eval::detail::feedforward_command(plan, 0.2, params.wheelbase);
  EXPECT_LE(command.accel, -0.08 / 0.2 + 1e-12);
  // Driven for one period, the ego stands.
  sim::VehicleState ego;
  ego.x = 50.0;
  ego.speed = 0.08;
  const sim::VehicleState next = sim::bicycle_step(ego, command.accel, command.steering, 0.2,
                                                   sim::BicycleGeometry{});
  EXPECT_LT(next.speed, 1e-9);  // at rest up to rounding (0.08 - 0.4 * 0.2)
  EXPECT_LT(next.x - ego.x, 0.08 * 0.2);
}

TEST(FeedForward, AVehicleAtRestWithAPlanAtRestGetsNoPush) {
  const PlannerParams params;
  const FrenetState start{50.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const Trajectory plan = emergency_trajectory(start, straight_line(), 5.0, params);
  const auto command = eval::detail::feedforward_command(plan, 0.2, params.wheelbase);
  EXPECT_LE(command.accel, 0.0);
  EXPECT_GE(command.accel, -1e-9);
}

}  // namespace
}  // namespace asvp
