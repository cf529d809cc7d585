// The braking-reserve pass (PlannerParams::braking_reserve): when no behaviour succeeds within
// the comfort limits, lane keeping is planned once more with the emergency stop's braking
// limits before the emergency stop itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "asvp/planner.hpp"
#include "asvp/verification.hpp"
#include "scenes.hpp"

namespace asvp {
namespace {

using test::add_agent;
using test::straight_input;

// One lane, the ego at `speed`, a stopped car `gap` metres ahead (centre to centre).
PlanningInput stopped_car_ahead(double speed, double gap) {
  PlanningInput in = straight_input(1, 0, speed);
  add_agent(in, 3, 0, gap, 0.0);
  return in;
}

struct Extremes {
  double min_accel = 0.0, max_accel = 0.0, max_s = -1e300;
};

Extremes extremes(const Trajectory& t) {
  Extremes e;
  for (double time = 0.0; time <= t.duration() + 1e-9; time += 0.01) {
    const FrenetState f = t.frenet_at(std::min(time, t.duration()));
    e.min_accel = std::min(e.min_accel, f.s_ddot);
    e.max_accel = std::max(e.max_accel, f.s_ddot);
    e.max_s = std::max(e.max_s, f.s);
  }
  return e;
}

TEST(BrakingReserve, StopsBehindACarTheComfortLimitsCannotStopFor) {
  // From 15 m/s, 2 m/s^2 with a 2 m/s^3 ramp needs about 60 m; 6 m/s^2 about 25 m. The car's
  // rear is 32.5 m ahead of the ego's centre, 30 m ahead of its front bumper.
  const PlanningInput in = stopped_car_ahead(15.0, 35.0);
  PlannerParams paper;
  paper.braking_reserve = false;
  const PlanResult without = Planner(paper).plan(in);
  // Within the comfort limits only a shortened horizon is collision-free: a plan into a
  // collision after its end.
  ASSERT_EQ(without.status, Status::kSuccess) << without.message;
  EXPECT_FALSE(without.braking_reserve);
  const int full = static_cast<int>(paper.effective_knots().size()) - 1;
  EXPECT_LT(without.candidates[static_cast<int>(Behavior::kKeep)].layers_used, full);

  const PlannerParams params;
  ASSERT_TRUE(params.braking_reserve);
  const PlanResult r = Planner(params).plan(in);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_FALSE(r.fallback);
  EXPECT_TRUE(r.braking_reserve);
  EXPECT_EQ(r.behavior, Behavior::kKeep);
  EXPECT_NE(r.message.find("braking reserve"), std::string::npos) << r.message;
  EXPECT_EQ(r.candidates[static_cast<int>(Behavior::kKeep)].layers_used, full);
  EXPECT_NEAR(r.trajectory.frenet_at(r.trajectory.duration()).s_dot, 0.0, 0.5);
  // It brakes beyond the comfort limit, within the reserve, never accelerates beyond comfort.
  const Extremes e = extremes(r.trajectory);
  EXPECT_LT(e.min_accel, -params.a_s_max);
  EXPECT_GE(e.min_accel, -params.emergency_decel - 1e-3);
  EXPECT_LE(e.max_accel, params.a_s_max + 1e-3);
  // And it stays clear of the car.
  EXPECT_LT(first_collision_time(r.trajectory, r.scene, 0.01), 0.0);
  EXPECT_LT(e.max_s - r.scene.ego.s, 35.0 - 0.5 * (params.ego_length + 5.0));
  // The chosen sequence indexes the reserve pass's voxels, which the result carries.
  const Candidate& keep = r.candidates[static_cast<int>(Behavior::kKeep)];
  ASSERT_TRUE(keep.sequence.has_value());
  ASSERT_LE(keep.sequence->voxels.size(), r.voxels.layers.size());
  for (std::size_t i = 0; i < keep.sequence->voxels.size(); ++i) {
    const int k = keep.sequence->voxels[i];
    ASSERT_GE(k, 0);
    ASSERT_LT(static_cast<std::size_t>(k), r.voxels.layers[i].voxels.size());
  }
}

TEST(BrakingReserve, BrakesNoHarderThanTheSituationNeeds) {
  // 47.5 m of room from 15 m/s: about 2.6 m/s^2 suffices, so the first reserve level
  // (2 + 4 / 3 m/s^2) plans it, and the trajectory stays within that level.
  const PlannerParams params;
  const PlanResult r = Planner(params).plan(stopped_car_ahead(15.0, 50.0));
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  ASSERT_TRUE(r.braking_reserve);
  const Extremes e = extremes(r.trajectory);
  const double first_level = params.a_s_max + (params.emergency_decel - params.a_s_max) / 3.0;
  EXPECT_LT(e.min_accel, -params.a_s_max);
  EXPECT_GE(e.min_accel, -first_level - 1e-3);
}

TEST(BrakingReserve, NotUsedWhenTheComfortLimitsSuffice) {
  const PlanResult r = Planner().plan(stopped_car_ahead(15.0, 120.0));
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_FALSE(r.braking_reserve);
  const Extremes e = extremes(r.trajectory);
  EXPECT_GE(e.min_accel, -PlannerParams{}.a_s_max - 1e-3);
}

TEST(BrakingReserve, TooCloseEvenForTheReserveFallsBackToTheEmergencyStop) {
  // 10 m of room at 20 m/s: nothing within 6 m/s^2 stops in time.
  const PlanResult r = Planner().plan(stopped_car_ahead(20.0, 15.0));
  ASSERT_TRUE(r.has_trajectory());
  EXPECT_TRUE(r.fallback);
  EXPECT_FALSE(r.braking_reserve);
}

TEST(BrakingReserve, FinerTimeLayersPlanBehindACloseCutIn) {
  // A car 11 m ahead (centre to centre: 6.1 m between the bumpers) at the ego's 15 m/s, as
  // after a cut-in. Layer 1 (0.4-0.9 s) keeps the ego behind where the car is at 0.4 s; by
  // 0.9 s the ego covers 13.5 m at constant speed and still about 11 m braking at 6 m/s^2 after
  // a 10 m/s^3 ramp, more than the 6.1 + 6 m it has: no plan on the planner's layers, at any
  // braking level. With layers of 0.2 s the box needs only 3 m.
  PlanningInput in = straight_input(1, 0, 15.0);
  add_agent(in, 3, 0, 11.0, 15.0);
  PlannerParams off;
  off.reserve_fine_layers = false;
  const PlanResult before = Planner(off).plan(in);
  EXPECT_TRUE(before.fallback) << before.message;

  const PlannerParams params;
  ASSERT_TRUE(params.reserve_fine_layers);
  const PlanResult r = Planner(params).plan(in);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_FALSE(r.fallback);
  EXPECT_TRUE(r.braking_reserve);
  EXPECT_NE(r.message.find("on finer time layers"), std::string::npos) << r.message;
  // The first two of the 7 layers split in halves, and the whole horizon planned.
  const std::size_t fine_layers = params.effective_knots().size() - 1 + 2;
  EXPECT_EQ(r.voxels.layers.size(), fine_layers);
  EXPECT_EQ(r.candidates[static_cast<int>(Behavior::kKeep)].layers_used, static_cast<int>(fine_layers));
  EXPECT_NEAR(r.trajectory.duration(), params.effective_knots().back(), 1e-9);
  EXPECT_NEAR(r.voxels.layers[1].lt, 0.2, 1e-12);
  EXPECT_NEAR(r.voxels.layers[3].ut, 0.9, 1e-12);
  // It stays behind the car (front bumper behind its rear at every instant), brakes harder
  // than the comfort limit but within the emergency one, and never accelerates beyond a_s_max.
  const Extremes e = extremes(r.trajectory);
  EXPECT_LT(e.min_accel, -params.a_s_max);
  EXPECT_GE(e.min_accel, -params.emergency_decel - 1e-6);
  EXPECT_LE(e.max_accel, params.a_s_max + 1e-6);
  const double s0 = r.trajectory.frenet_at(0.0).s;  // the ego at x = 0, the car at x = 11
  for (double t = 0.0; t <= r.trajectory.duration() + 1e-9; t += 0.01) {
    const FrenetState f = r.trajectory.frenet_at(std::min(t, r.trajectory.duration()));
    EXPECT_LE(f.s - s0 + 0.5 * params.ego_length, 11.0 + 15.0 * t - 2.5) << "t = " << t;
  }
}

TEST(BrakingReserve, PlansAreReproducibleBitForBit) {
  const PlanningInput in = stopped_car_ahead(15.0, 35.0);
  const PlanResult a = Planner().plan(in);
  const PlanResult b = Planner().plan(in);
  ASSERT_EQ(a.trajectory.s().control_points(), b.trajectory.s().control_points());
  ASSERT_EQ(a.trajectory.d().control_points(), b.trajectory.d().control_points());
  EXPECT_EQ(a.braking_reserve, b.braking_reserve);
}

}  // namespace
}  // namespace asvp
