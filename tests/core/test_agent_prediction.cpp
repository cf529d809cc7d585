// Agents moving sideways (cut-ins, merges): the lateral prediction of build_scene, the lanes
// they occupy from their entry time on, and what the planner does with it.
#include <gtest/gtest.h>

#include <cmath>

#include "asvp/geometry.hpp"
#include "asvp/planner.hpp"
#include "asvp/voxels.hpp"
#include "scenes.hpp"

namespace asvp {
namespace {

using test::add_agent;
using test::kLaneWidth;
using test::straight_input;

constexpr double kLength = 5.0;
constexpr double kWidth = 2.0;

// Lateral half extent of a kLength x kWidth rectangle turned by `heading` (hand geometry).
double half_extent(double heading) {
  return 0.5 * kLength * std::abs(std::sin(heading)) + 0.5 * kWidth * std::abs(std::cos(heading));
}

double overlap(double centre, double half, const Interval& band) {
  return std::min(centre + half, band.hi) - std::max(centre - half, band.lo);
}

// Ego in the middle of three lanes at 20 m/s; one agent in the left lane `ahead` metres ahead,
// heading `heading` (negative: towards the ego lane) at `speed`.
PlanningInput cut_in_input(double ahead, double speed, double heading) {
  PlanningInput in = straight_input(3, 1, 20.0);
  add_agent(in, 7, 2, ahead, speed);
  in.agents.back().heading = heading;
  return in;
}

TEST(AgentPrediction, SidewaysAgentEntersTheEgoLaneWhenItsFootprintOverlapsIt) {
  const double heading = -0.1;
  const PlannerParams params;
  const SceneBuild built = build_scene(cut_in_input(15.0, 20.0, heading), params);
  ASSERT_EQ(built.status, Status::kSuccess) << built.message;
  ASSERT_EQ(built.scene.agents.size(), 1u);
  const FrenetAgent& f = built.scene.agents[0];
  EXPECT_NEAR(f.d, kLaneWidth, 1e-9);
  EXPECT_NEAR(f.d_speed, 20.0 * std::sin(heading), 1e-9);
  // It moves until the ego lane's centre (d = 0): 3.5 m at 1.997 m/s.
  EXPECT_NEAR(f.lateral_time, kLaneWidth / (20.0 * std::sin(0.1)), 1e-9);
  EXPECT_NEAR(f.d_at(f.lateral_time + 1.0), 0.0, 1e-9);
  // Its own lane from t = 0, the ego lane from the moment the overlap passes lane_overlap_min.
  const auto kLeft = static_cast<std::size_t>(LaneTag::kLeft);
  const auto kCurrent = static_cast<std::size_t>(LaneTag::kCurrent);
  const auto kRight = static_cast<std::size_t>(LaneTag::kRight);
  EXPECT_TRUE(f.in_lane[kLeft]);
  EXPECT_EQ(f.lane_from[kLeft], 0.0);
  ASSERT_TRUE(f.in_lane[kCurrent]);
  EXPECT_FALSE(f.in_lane[kRight]);
  const double entry = f.lane_from[kCurrent];
  EXPECT_GT(entry, 0.0);
  const Interval band = built.scene.lanes[kCurrent].d;
  const double half = half_extent(heading);
  EXPECT_LE(overlap(f.d_at(entry - 1e-6), half, band), params.lane_overlap_min);
  EXPECT_GT(overlap(f.d_at(entry + 1e-6), half, band), params.lane_overlap_min);
}

TEST(AgentPrediction, SlowDriftMovingAwayAndSwitchedOffKeepD) {
  PlannerParams params;
  {  // 20 m/s * sin(0.01) = 0.2 m/s < lateral_prediction_min_speed
    const SceneBuild built = build_scene(cut_in_input(15.0, 20.0, -0.01), params);
    ASSERT_EQ(built.status, Status::kSuccess);
    EXPECT_EQ(built.scene.agents[0].d_speed, 0.0);
    EXPECT_FALSE(built.scene.agents[0].in_lane[static_cast<std::size_t>(LaneTag::kCurrent)]);
  }
  {  // moving away from the ego lane: no lane centre ahead in its direction
    const SceneBuild built = build_scene(cut_in_input(15.0, 20.0, 0.1), params);
    ASSERT_EQ(built.status, Status::kSuccess);
    const FrenetAgent& f = built.scene.agents[0];
    EXPECT_GT(f.d_speed, 0.0);
    EXPECT_EQ(f.lateral_time, params.lateral_prediction_time);
    EXPECT_FALSE(f.in_lane[static_cast<std::size_t>(LaneTag::kCurrent)]);
  }
  params.lateral_prediction_time = 0.0;  // the paper's constant-d prediction
  const SceneBuild built = build_scene(cut_in_input(15.0, 20.0, -0.1), params);
  ASSERT_EQ(built.status, Status::kSuccess);
  EXPECT_EQ(built.scene.agents[0].d_speed, 0.0);
  EXPECT_EQ(built.scene.agents[0].d_at(2.0), built.scene.agents[0].d);
  EXPECT_FALSE(built.scene.agents[0].in_lane[static_cast<std::size_t>(LaneTag::kCurrent)]);
}

TEST(AgentPrediction, EgoLaneVoxelsAreBoundedByTheCutInOnlyFromItsEntry) {
  const PlannerParams params;
  const SceneBuild built = build_scene(cut_in_input(15.0, 20.0, -0.1), params);
  ASSERT_EQ(built.status, Status::kSuccess);
  const double entry = built.scene.agents[0].lane_from[static_cast<std::size_t>(LaneTag::kCurrent)];
  const VoxelSet set = generate_voxels(built.scene, params.effective_knots(), params);
  int before = 0;
  int after = 0;
  for (const VoxelLayer& layer : set.layers) {
    for (const Voxel& v : layer.voxels) {
      if (v.lane != LaneTag::kCurrent) continue;
      const bool bounded = v.front_agent == 0 || v.rear_agent == 0;
      if (layer.ut <= entry) {
        EXPECT_FALSE(bounded) << "layer " << layer.layer << " ends before the entry";
        ++before;
      } else {
        EXPECT_TRUE(v.front_agent == 0 || v.rear_agent == 0 || v.s.hi < 15.0)
            << "layer " << layer.layer;
        after += bounded ? 1 : 0;
      }
    }
  }
  EXPECT_GT(before, 0);
  EXPECT_GT(after, 0);
}

// The agent as it really moves in this test: straight towards the ego lane's centre at its
// lateral speed, then along it (hand-written, independent of the planner's prediction).
bool collides_with_true_cut_in(const Trajectory& trajectory, double ahead, double speed,
                               double heading) {
  const double lateral = speed * std::sin(heading);
  const double s0 = trajectory.frenet_at(0.0).s;  // the ego at x = 0
  for (double t = 0.0; t <= trajectory.duration(); t += 0.02) {
    const FrenetState e = trajectory.frenet_at(t);
    const double d = std::max(0.0, kLaneWidth + lateral * t);
    const double ego_heading = std::atan2(e.d_dot, e.s_dot);
    if (overlaps(OrientedBox{e.s - s0, e.d, ego_heading, 4.88, 1.90},
                 OrientedBox{ahead + speed * std::cos(heading) * t, d, 0.0, kLength, kWidth})) {
      return true;
    }
  }
  return false;
}

TEST(AgentPrediction, PlannerMakesRoomForACutInThatConstantDWouldHit) {
  // A slower car 20 m ahead in the left lane starts moving into the ego lane.
  const double ahead = 20.0;
  const double speed = 15.0;
  const double heading = -0.15;
  const PlanningInput in = cut_in_input(ahead, speed, heading);
  PlannerParams constant_d;
  constant_d.lateral_prediction_time = 0.0;
  const PlanResult blind = Planner(constant_d).plan(in);
  ASSERT_EQ(blind.status, Status::kSuccess) << blind.message;
  EXPECT_TRUE(collides_with_true_cut_in(blind.trajectory, ahead, speed, heading))
      << "the scene no longer tests the prediction: constant d already avoids the cut-in ("
      << to_string(blind.behavior) << ", speed at 1 s " << blind.trajectory.at(1.0).s_dot
      << ", d at 1.5 s " << blind.trajectory.at(1.5).d << ")";
  const PlanResult seen = Planner().plan(in);
  ASSERT_FALSE(seen.trajectory.empty()) << seen.message;
  EXPECT_FALSE(collides_with_true_cut_in(seen.trajectory, ahead, speed, heading))
      << to_string(seen.status) << " " << seen.message;
}

}  // namespace
}  // namespace asvp
