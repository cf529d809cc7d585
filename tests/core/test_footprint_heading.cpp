// Footprints at an angle: agents turned against the lane (a crash, a lane change) reach farther
// along s than length / 2, and an ego standing at an angle keeps that angle while its plan
// creeps. Closed-loop seed 1032 (density 1.5): the ego, at 0.04 rad, stopped 9 cm behind a
// stopped car at -0.06 rad; the voxels took both as aligned with the lane and verification
// took the creeping plan's heading from its velocity (~0), so plan after plan moved it a few
// millimetres forward until the boxes overlapped.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "asvp/geometry.hpp"
#include "asvp/planner.hpp"
#include "asvp/verification.hpp"
#include "asvp/voxels.hpp"
#include "scenes.hpp"

namespace asvp {
namespace {

using test::add_agent;
using test::kLaneWidth;
using test::straight_input;

constexpr double kEgoLength = 4.88;  // PlannerParams defaults
constexpr double kEgoWidth = 1.90;

TEST(FootprintHeading, AgentAtAnAngleOccupiesItsRotatedExtentAlongS) {
  const double heading = 0.3;
  PlanningInput in = straight_input(3, 1, 10.0);
  add_agent(in, 7, 1, 30.0, 0.0);
  in.agents.back().heading = heading;
  const PlannerParams params;
  const SceneBuild built = build_scene(in, params);
  ASSERT_EQ(built.status, Status::kSuccess) << built.message;
  ASSERT_EQ(built.scene.agents.size(), 1u);
  const FrenetAgent& f = built.scene.agents[0];
  EXPECT_NEAR(f.heading, heading, 1e-9);
  // Hand geometry: a 5 x 2 rectangle turned by 0.3 rad spans 5 cos 0.3 + 2 sin 0.3 along x.
  const double half = 0.5 * (5.0 * std::cos(heading) + 2.0 * std::sin(heading));
  EXPECT_NEAR(f.half_extent_s(), half, 1e-12);
  EXPECT_GT(half, 2.5);
  const Occupancy o = agent_occupancy(f, 0, 0.0, 1.0, kEgoLength, 0.0);
  EXPECT_NEAR(o.s.lo, f.s - 0.5 * kEgoLength - half, 1e-9);
  EXPECT_NEAR(o.s.hi, f.s + 0.5 * kEgoLength + half, 1e-9);
}

TEST(FootprintHeading, EgoHeadingAgainstTheLaneIsKeptInTheScene) {
  PlanningInput in = straight_input(3, 1, 0.0);
  in.ego.cartesian.heading = 0.04;
  const SceneBuild built = build_scene(in, PlannerParams{});
  ASSERT_EQ(built.status, Status::kSuccess) << built.message;
  EXPECT_NEAR(built.scene.ego_heading, 0.04, 1e-9);
}

// The ego at rest at heading `ego_heading`, a stopped car ahead in its lane at `agent_heading`,
// centre distance `gap`: whatever the planner returns never brings the ego's footprint (at its
// standing heading: a vehicle that hardly moves cannot turn) into the car's.
void expect_no_creep_into(double ego_heading, double agent_heading, double gap) {
  PlanningInput in = straight_input(3, 1, 0.0);
  in.ego.cartesian.heading = ego_heading;
  add_agent(in, 9, 1, gap, 0.0);
  in.agents.back().heading = agent_heading;
  const OrientedBox car{gap, kLaneWidth, agent_heading, 5.0, 2.0};
  const OrientedBox start{0.0, kLaneWidth, ego_heading, kEgoLength, kEgoWidth};
  ASSERT_FALSE(overlaps(start, car)) << "bad test input";
  Planner planner;
  const PlanResult r = planner.plan(in);
  ASSERT_TRUE(r.has_trajectory()) << r.message;
  for (double t = 0.0; t <= r.trajectory.duration(); t += 0.05) {
    const TrajectoryPoint p = r.trajectory.at(t);
    ASSERT_TRUE(p.cartesian_valid);
    // The plan's own heading where it moves, the standing heading where it creeps.
    const double heading = p.speed > 0.5 ? p.heading : ego_heading;
    EXPECT_FALSE(overlaps(OrientedBox{p.x, p.y, heading, kEgoLength, kEgoWidth}, car))
        << "t = " << t << " x = " << p.x << " speed = " << p.speed << " status "
        << to_string(r.status) << " (ego " << ego_heading << ", car " << agent_heading
        << ", gap " << gap << ")";
  }
}

TEST(FootprintHeading, EgoStandingAtAnAngleDoesNotCreepIntoACarAtAnAngle) {
  // Seed 1032's state.
  expect_no_creep_into(0.037, -0.061, 5.03);
}

TEST(FootprintHeading, NoCreepIntoTurnedCarsOverRandomAngles) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> angle(-0.3, 0.3);
  int tried = 0;
  for (int k = 0; k < 60; ++k) {
    const double ego_heading = angle(rng) * 0.3;
    const double agent_heading = angle(rng);
    // Between touching along the lane and 1 m beyond the turned footprints' reach.
    const double reach = 0.5 * (kEgoLength * std::cos(ego_heading) + kEgoWidth * std::abs(std::sin(ego_heading))) +
                         0.5 * (5.0 * std::cos(agent_heading) + 2.0 * std::abs(std::sin(agent_heading)));
    const double gap = reach + std::uniform_real_distribution<double>(0.005, 1.0)(rng);
    if (overlaps(OrientedBox{0.0, kLaneWidth, ego_heading, kEgoLength, kEgoWidth},
                 OrientedBox{gap, kLaneWidth, agent_heading, 5.0, 2.0})) {
      continue;
    }
    ++tried;
    expect_no_creep_into(ego_heading, agent_heading, gap);
  }
  EXPECT_GT(tried, 40);
}

TEST(FootprintHeading, VerificationSeesTheTurnedCarAlongACreepingPlan) {
  // A plan creeping 10 cm forward at < 0.5 m/s with the velocity along the lane: a car 5.12 m
  // ahead at -0.06 rad does not touch the velocity-aligned box but does touch the ego standing
  // at 0.04 rad (hand check of the corners below).
  PlanningInput in = straight_input(3, 1, 0.0);
  in.ego.cartesian.heading = 0.04;
  add_agent(in, 9, 1, 5.12, 0.0);
  in.agents.back().heading = -0.06;
  const SceneBuild built = build_scene(in, PlannerParams{});
  ASSERT_EQ(built.status, Status::kSuccess) << built.message;
  ASSERT_EQ(built.scene.agents.size(), 1u);
  const OrientedBox car{5.12, 0.0, -0.06, 5.0, 2.0};
  ASSERT_FALSE(overlaps(OrientedBox{0.1, 0.0, 0.0, kEgoLength, kEgoWidth}, car));
  ASSERT_TRUE(overlaps(OrientedBox{0.1, 0.0, 0.04, kEgoLength, kEgoWidth}, car));
  // Constant 0.05 m/s for 2 s along the lane, from the ego's s.
  const double s0 = built.scene.ego.s;
  std::vector<double> knots{0.0, 2.0};
  std::vector<double> s_cp{s0, s0 + 0.02, s0 + 0.04, s0 + 0.06, s0 + 0.08, s0 + 0.1};
  std::vector<double> d_cp(6, built.scene.ego.d);
  const Trajectory plan(PiecewiseBezier(knots, s_cp), PiecewiseBezier(knots, d_cp),
                        built.reference);
  int agent = -1;
  const double hit = first_collision_time(plan, built.scene, 0.05, &agent);
  EXPECT_GE(hit, 0.0);
  EXPECT_EQ(agent, 0);
}

}  // namespace
}  // namespace asvp
