// PlannerParams::standstill_gap (default 0, the paper): added to the front target's bumper gap
// (gamma_f), not to the occupancies. Hand-computed: with the ego and the front car at rest,
// gamma_f = s_f - (half lengths + standstill_gap) = 20 - (2.44 + 2.5 + 2.0) = 13.06 m ahead of
// the ego with a 2 m gap, 15.06 m with none.
#include <gtest/gtest.h>

#include "asvp/planner.hpp"
#include "scenes.hpp"

namespace asvp {
namespace {

TEST(StandstillGap, FrontTargetRestsTheGapBehindAStandingCar) {
  PlanningInput in = test::straight_input(1, 0, 0.0);
  test::add_agent(in, 5, 0, 20.0, 0.0);
  for (const double gap : {2.0, 0.0}) {
    PlannerParams params;
    ASSERT_EQ(PlannerParams{}.standstill_gap, 0.0);
    params.standstill_gap = gap;
    params.standstill_margin = 0.0;  // the gap alone (the margin would add its 1 m: test_standstill_margin.cpp)
    const PlanResult r = Planner(params).plan(in);
    ASSERT_EQ(r.status, Status::kSuccess) << r.message;
    const Candidate& keep = r.candidates[static_cast<int>(Behavior::kKeep)];
    int with_front = 0;
    for (const CorridorSegment& seg : keep.corridor.segments) {
      if (seg.front_agent < 0) continue;
      ++with_front;
      EXPECT_NEAR(seg.alpha_s - r.scene.ego.s, 20.0 - 4.94 - gap, 1e-9) << gap;
      // The occupancy (voxel bound) stays the collision bound.
      EXPECT_LE(seg.s.hi - r.scene.ego.s, 20.0 - 4.94 + 1e-9);
    }
    EXPECT_GT(with_front, 0);
    // The plan comes to rest no closer than the gap (within what the other objective terms pull).
    const double end = r.trajectory.frenet_at(r.trajectory.duration()).s - r.scene.ego.s;
    EXPECT_LE(end, 20.0 - 4.94 - 0.5 * gap + 1e-6) << gap;
  }
}

}  // namespace
}  // namespace asvp
