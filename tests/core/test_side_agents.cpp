// Vehicles of a neighbour lane that reach into the ego lane (PlannerParams::pass_side_agents):
// they narrow the C voxels beside them instead of blocking the lane, when the ego fits.
// The US-101 open loop's most frequent lane-keeping failure (docs/results.md, "Open loop").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "asvp/planner.hpp"
#include "asvp/voxels.hpp"
#include "scenes.hpp"

namespace asvp {
namespace {

using test::add_agent;
using test::kLaneWidth;
using test::straight_input;

constexpr auto kC = static_cast<std::size_t>(LaneTag::kCurrent);
constexpr auto kL = static_cast<std::size_t>(LaneTag::kLeft);

// Ego at 20 m/s in the middle lane of three 3.5 m lanes (d = 0); one left-lane vehicle of
// width `width`, 1.2 m right of its lane centre (centre d = 2.3: outside the ego lane, whose
// left boundary is at 1.75), `ahead` metres ahead at 20 m/s. Width 2: its right edge at
// d = 1.3 reaches 0.45 m into the ego lane (more than lane_overlap_min = 0.3).
PlanningInput beside_input(double ahead, double width = 2.0, double offset = -1.2) {
  PlanningInput in = straight_input(3, 1, 20.0);
  add_agent(in, 7, 2, ahead, 20.0, 5.0, width, offset);
  in.desired_lane = 1;
  return in;
}

TEST(SideAgents, AVehicleReachingIntoTheLaneBesideTheEgoNarrowsTheLaneInsteadOfBlockingIt) {
  const PlannerParams params;  // pass_side_agents = true, side_agent_clearance = 0.3
  const SceneBuild built = build_scene(beside_input(3.0), params);
  ASSERT_EQ(built.status, Status::kSuccess) << built.message;
  ASSERT_EQ(built.scene.agents.size(), 1u);
  const FrenetAgent& f = built.scene.agents[0];
  EXPECT_NEAR(f.d, 2.3, 1e-9);
  EXPECT_TRUE(f.in_lane[kL]);
  EXPECT_FALSE(f.in_lane[kC]);
  EXPECT_EQ(f.beside, 1);
  // Hand bounds: near edge 2.3 - 1.0 = 1.3, ego half width 0.95, clearance 0.3 -> 0.05 (layers
  // >= 1; the root keeps the reachable band around d = 0).
  const VoxelSet voxels = generate_voxels(built.scene, params.effective_knots(), params);
  ASSERT_FALSE(voxels.layers.empty());
  for (const VoxelLayer& layer : voxels.layers) {
    int c_voxels = 0;
    for (const Voxel& v : layer.voxels) {
      if (v.lane != LaneTag::kCurrent) continue;
      ++c_voxels;
      EXPECT_EQ(v.front_agent, -1) << "layer " << layer.layer;  // no longer the lane's front agent
      // The agent's s occupancy over the layer (same speed as the ego: 3 +- 4.94 m ahead plus
      // its travel) always meets the voxel, which starts at the ego.
      if (layer.layer > 0) {
        EXPECT_LE(v.d.hi, 0.05 + 1e-9) << "layer " << layer.layer;
      }
      EXPECT_LE(v.d.lo, v.d.hi) << "layer " << layer.layer;
    }
    EXPECT_EQ(c_voxels, 1) << "layer " << layer.layer;  // one free range: nothing blocks C
  }
}

TEST(SideAgents, TheEgoKeepsItsLaneAtSpeedBesideTheVehicleAndKeepsClearOfIt) {
  const PlanningInput in = beside_input(3.0);
  PlannerParams params;
  Planner planner(params);
  const PlanResult r = planner.plan(in);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_FALSE(r.fallback);
  EXPECT_EQ(r.behavior, Behavior::kKeep);
  // No braking for a vehicle that is not in the way, and the ego stays right of d = 0.35
  // (where its left side would touch the vehicle's right side at 1.3).
  for (double t = 0.0; t <= 2.0; t += 0.1) {
    const TrajectoryPoint p = r.trajectory.at(t);
    EXPECT_LE(p.d, 0.35) << "t = " << t;
    EXPECT_GT(p.s_dot, 19.0) << "t = " << t;
  }
  // The paper's lane assignment (the option off): the vehicle blocks the lane at the ego.
  params.pass_side_agents = false;
  Planner paper(params);
  const PlanResult blocked = paper.plan(in);
  EXPECT_NE(blocked.status, Status::kSuccess);
  EXPECT_TRUE(blocked.fallback);
}

TEST(SideAgents, AVehicleOnlyNearTheLineDoesNotNarrowTheLane) {
  // Offset -0.6: centre d = 2.9, right edge 1.9, 0.15 m outside the ego lane: not in it, not
  // beside it; the C voxels keep the lane corridor 1.75 - 0.95 = 0.8.
  const PlannerParams params;
  const SceneBuild built = build_scene(beside_input(3.0, 2.0, -0.6), params);
  ASSERT_EQ(built.status, Status::kSuccess) << built.message;
  ASSERT_EQ(built.scene.agents.size(), 1u);
  EXPECT_FALSE(built.scene.agents[0].in_lane[kC]);
  EXPECT_EQ(built.scene.agents[0].beside, 0);
  const VoxelSet voxels = generate_voxels(built.scene, params.effective_knots(), params);
  ASSERT_GE(voxels.layers.size(), 2u);
  for (std::size_t i = 1; i < voxels.layers.size(); ++i) {
    for (const Voxel& v : voxels.layers[i].voxels) {
      if (v.lane == LaneTag::kCurrent) {
        EXPECT_NEAR(v.d.hi, 0.8, 1e-9) << "layer " << i;
      }
    }
  }
}

TEST(SideAgents, AVehicleLeavingTooLittleRoomStillBlocksTheLane) {
  // Width 3.0 at d = 1.8 (offset -1.7): near edge 0.3, room to the right boundary 2.05 m, less
  // than ego width 1.9 + clearance 0.3.
  const PlannerParams params;
  const SceneBuild built = build_scene(beside_input(20.0, 3.0, -1.7), params);
  ASSERT_EQ(built.status, Status::kSuccess) << built.message;
  ASSERT_EQ(built.scene.agents.size(), 1u);
  EXPECT_TRUE(built.scene.agents[0].in_lane[kC]);
  EXPECT_EQ(built.scene.agents[0].beside, 0);
  // With clearance 0.1 the 2.05 m are enough (>= 2.0).
  PlannerParams loose = params;
  loose.side_agent_clearance = 0.1;
  const SceneBuild passing = build_scene(beside_input(20.0, 3.0, -1.7), loose);
  ASSERT_EQ(passing.status, Status::kSuccess) << passing.message;
  EXPECT_FALSE(passing.scene.agents[0].in_lane[kC]);
  EXPECT_EQ(passing.scene.agents[0].beside, 1);
}

TEST(SideAgents, AVehicleWhoseCentreIsInTheEgoLaneOrThatMovesSidewaysStillBlocksIt) {
  const PlannerParams params;
  {  // centre at d = 1.5 (offset -2.0), inside the ego lane
    const SceneBuild built = build_scene(beside_input(20.0, 2.0, -2.0), params);
    ASSERT_EQ(built.status, Status::kSuccess) << built.message;
    EXPECT_TRUE(built.scene.agents[0].in_lane[kC]);
    EXPECT_EQ(built.scene.agents[0].beside, 0);
  }
  {  // drifting right at 20 m/s * sin(0.05) = 1 m/s: a cut-in, predicted as before
    PlanningInput in = beside_input(20.0);
    in.agents[0].heading = -0.05;
    const SceneBuild built = build_scene(in, params);
    ASSERT_EQ(built.status, Status::kSuccess) << built.message;
    EXPECT_TRUE(built.scene.agents[0].in_lane[kC]);
    EXPECT_EQ(built.scene.agents[0].beside, 0);
  }
}

}  // namespace
}  // namespace asvp
