// The lane-change corridor: the switch revision and the early crossing window, on hand-made
// voxel sets whose answers follow from the rules in docs/pipeline.md.
#include <gtest/gtest.h>

#include <vector>

#include "asvp/corridor.hpp"

namespace asvp {
namespace {

constexpr double kKnots[] = {0.0, 0.4, 0.9, 1.5, 2.2, 3.0};

Scene two_lane_scene() {
  Scene scene;
  scene.ego.s = 0.0;
  scene.ego.s_dot = 15.0;
  scene.lanes[static_cast<int>(LaneTag::kCurrent)] = LaneBand{true, 0, 0.0, {-2.0, 2.0}};
  scene.lanes[static_cast<int>(LaneTag::kLeft)] = LaneBand{true, 1, 4.0, {2.0, 6.0}};
  return scene;
}

Voxel voxel(LaneTag lane, int layer, int index, Interval s, Interval d) {
  Voxel v;
  v.lane = lane;
  v.layer = layer;
  v.index = index;
  v.lt = kKnots[layer];
  v.ut = kKnots[layer + 1];
  v.s = s;
  v.d = d;
  return v;
}

// Five layers; C voxels everywhere, the left lane free over `left_free[i]` in layer i (empty:
// no left voxel in that layer; Interval{1, 0} is empty). The sequence stays in C up to layer 2 and changes in layer 3.
struct Case {
  VoxelSet set;
  VoxelSequence sequence;
};

Case lane_change_case(const std::vector<Interval>& left_free) {
  const Interval c_corridor{-1.05, 1.05};
  const Interval l_corridor{2.95, 5.05};
  Case c;
  c.set.layers.resize(5);
  c.sequence.behavior = Behavior::kLeft;
  c.sequence.switch_layer = 2;
  for (int i = 0; i < 5; ++i) {
    VoxelLayer& layer = c.set.layers[i];
    layer.layer = i;
    layer.lt = kKnots[i];
    layer.ut = kKnots[i + 1];
    const Interval s{15.0 * kKnots[i] - 1.0, 15.0 * kKnots[i + 1] + 1.0};
    layer.voxels.push_back(voxel(LaneTag::kCurrent, i, 0, s, i == 0 ? Interval{-0.1, 0.1} : c_corridor));
    if (!left_free[i].empty()) {
      layer.voxels.push_back(voxel(LaneTag::kLeft, i, 1, left_free[i], l_corridor));
    }
    c.sequence.voxels.push_back(i <= 2 ? 0 : 1);
  }
  return c;
}

TEST(Corridor, CrossingOpensEarlyWhereTheTargetLaneIsFreeAlongside) {
  const std::vector<Interval> wide(5, Interval{-100.0, 200.0});
  const Case c = lane_change_case(wide);
  const PlannerParams params;
  const Corridor corridor = build_corridor(c.set, c.sequence, two_lane_scene(), params);
  ASSERT_EQ(corridor.segments.size(), 5u);
  // Layer 0 keeps its band; layers 1 .. 3 span both lanes (1 by the early window, 2 and 3 by
  // the switch revision); layer 4 [2.2, 3.0] is the target corridor stretched down to where the
  // ego at rest in d = 0 cannot avoid being: the motion pushing up hardest at 40 % of the
  // limits (jerk 0.8 to a = 0.8 at t = 1, v = 0.4; held until the ease-off towards v = 2 at
  // t = 2.5) is at 0.8 / 6 + 0.4 * 1.2 + 0.4 * 1.2^2 at t = 2.2 (hand-integrated).
  EXPECT_NEAR(corridor.segments[0].d.hi, 0.1, 1e-12);
  for (int i = 1; i <= 3; ++i) {
    EXPECT_NEAR(corridor.segments[i].d.lo, -1.05, 1e-12) << "layer " << i;
    EXPECT_NEAR(corridor.segments[i].d.hi, 5.05, 1e-12) << "layer " << i;
  }
  EXPECT_NEAR(corridor.segments[4].d.lo, 0.8 / 6.0 + 0.48 + 0.576, 1e-6);
  EXPECT_NEAR(corridor.segments[4].d.hi, 5.05, 1e-12);
  // The window does not touch s.
  EXPECT_EQ(corridor.segments[1].s.lo, c.set.layers[1].voxels[0].s.lo);
  EXPECT_EQ(corridor.segments[1].s.hi, c.set.layers[1].voxels[0].s.hi);
}

TEST(Corridor, CrossingWindowStopsWhereTheTargetLaneIsOccupiedAlongside) {
  // Layer 1: the left lane's free range ends inside the C voxel's s range (an agent alongside).
  std::vector<Interval> free(5, Interval{-100.0, 200.0});
  free[1] = Interval{-100.0, 10.0};
  const Case c = lane_change_case(free);
  const Corridor corridor = build_corridor(c.set, c.sequence, two_lane_scene(), PlannerParams{});
  EXPECT_NEAR(corridor.segments[1].d.hi, 1.05, 1e-12);
  EXPECT_NEAR(corridor.segments[2].d.hi, 5.05, 1e-12);
  // No left voxel at all in layer 1: the same.
  free[1] = Interval{1.0, 0.0};  // empty
  const Case none = lane_change_case(free);
  EXPECT_NEAR(build_corridor(none.set, none.sequence, two_lane_scene(), PlannerParams{}).segments[1].d.hi,
              1.05, 1e-12);
}

TEST(Corridor, TargetSegmentsAfterTheSwitchAreOnlyStretchedAsFarAsTheEgoIsForced) {
  // The same case with the ego already 2.5 m left of its lane centre, moving left at 1 m/s:
  // the motion pushing up hardest is above the target corridor's lower edge by layer 4, so
  // layer 4 keeps the target corridor; with the ego far right and moving away the stretch is
  // larger than at rest.
  const std::vector<Interval> wide(5, Interval{-100.0, 200.0});
  const Case c = lane_change_case(wide);
  const PlannerParams params;
  Scene near = two_lane_scene();
  near.ego.d = 2.5;
  near.ego.d_dot = 1.0;
  EXPECT_NEAR(build_corridor(c.set, c.sequence, near, params).segments[4].d.lo, 2.95, 1e-12);
  Scene away = two_lane_scene();
  away.ego.d = -1.0;
  away.ego.d_dot = -0.5;
  const double at_rest = 0.8 / 6.0 + 0.48 + 0.576;
  EXPECT_LT(build_corridor(c.set, c.sequence, away, params).segments[4].d.lo, -1.0 + at_rest - 0.1);
}

TEST(Corridor, NoCrossingWindowWithoutLateralReachability) {
  const std::vector<Interval> wide(5, Interval{-100.0, 200.0});
  const Case c = lane_change_case(wide);
  PlannerParams stv;
  stv.lateral_reachability = false;
  const Corridor corridor = build_corridor(c.set, c.sequence, two_lane_scene(), stv);
  EXPECT_NEAR(corridor.segments[1].d.hi, 1.05, 1e-12);
  EXPECT_NEAR(corridor.segments[2].d.hi, 5.05, 1e-12);
}

TEST(Corridor, LateralTargetRules) {
  const std::vector<Interval> wide(5, Interval{-100.0, 200.0});
  const Case c = lane_change_case(wide);
  PlannerParams params;  // default: the final lane's centre everywhere
  const Corridor final_lane = build_corridor(c.set, c.sequence, two_lane_scene(), params);
  for (const auto& seg : final_lane.segments) EXPECT_EQ(seg.alpha_d, 4.0);
  params.lateral_target = LateralTarget::kVoxelLane;
  const Corridor voxel_lane = build_corridor(c.set, c.sequence, two_lane_scene(), params);
  EXPECT_EQ(voxel_lane.segments[2].alpha_d, 0.0);
  EXPECT_EQ(voxel_lane.segments[3].alpha_d, 4.0);
}

}  // namespace
}  // namespace asvp
