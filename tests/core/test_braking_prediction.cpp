// PlannerParams::braking_prediction: an agent braking harder than braking_prediction_min_decel
// (Agent::accel) is predicted braking at that deceleration to a stop, in the voxels, the
// corridor and verification; every other agent at constant speed (the paper). Expected values
// by hand: s(t) = s0 + v t + a t^2 / 2 until t = v / |a|.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "asvp/planner.hpp"
#include "asvp/voxels.hpp"
#include "scenes.hpp"

namespace asvp {
namespace {

using test::add_agent;
using test::straight_input;

TEST(BrakingPrediction, FrenetAgentBrakesToAStopAndStands) {
  FrenetAgent a;
  a.s = 10.0;
  a.speed = 12.0;
  a.accel = -6.0;  // stands after 2 s, 12 m on
  EXPECT_DOUBLE_EQ(a.s_at(0.0), 10.0);
  EXPECT_DOUBLE_EQ(a.s_at(1.0), 19.0);
  EXPECT_DOUBLE_EQ(a.s_at(2.0), 22.0);
  EXPECT_DOUBLE_EQ(a.s_at(3.5), 22.0);
  EXPECT_DOUBLE_EQ(a.speed_at(1.0), 6.0);
  EXPECT_DOUBLE_EQ(a.speed_at(3.0), 0.0);
  // Occupancy over [2.2, 3.0] of the ego (4.88 m) behind this 5 m agent: where it stands.
  const Occupancy o = agent_occupancy(a, 0, 2.2, 3.0, 4.88, 0.0);
  EXPECT_NEAR(o.s.lo, 22.0 - 4.94, 1e-12);
  EXPECT_NEAR(o.s.hi, 22.0 + 4.94, 1e-12);
  // accel 0: the paper's constant speed.
  a.accel = 0.0;
  EXPECT_DOUBLE_EQ(a.s_at(3.0), 46.0);
  EXPECT_DOUBLE_EQ(a.speed_at(3.0), 12.0);
}

TEST(BrakingPrediction, OnlyHardBrakingEntersTheScene) {
  PlanningInput in = straight_input(2, 0, 15.0);
  add_agent(in, 1, 0, 40.0, 12.0);
  add_agent(in, 2, 1, 30.0, 12.0);
  add_agent(in, 3, 1, 70.0, 12.0);
  in.agents[0].accel = -6.0;  // hard braking
  in.agents[1].accel = -1.5;  // below the 2 m/s^2 threshold
  in.agents[2].accel = 3.0;   // accelerating: constant speed
  const PlannerParams params;
  ASSERT_TRUE(params.braking_prediction);
  ASSERT_EQ(params.braking_prediction_min_decel, 2.0);
  const SceneBuild built = build_scene(in, params);
  ASSERT_EQ(built.status, Status::kSuccess) << built.message;
  ASSERT_EQ(built.scene.agents.size(), 3u);
  EXPECT_NEAR(built.scene.agents[0].accel, -6.0, 1e-12);
  EXPECT_EQ(built.scene.agents[1].accel, 0.0);
  EXPECT_EQ(built.scene.agents[2].accel, 0.0);

  PlannerParams paper;
  paper.braking_prediction = false;
  EXPECT_EQ(build_scene(in, paper).scene.agents[0].accel, 0.0);
}

TEST(BrakingPrediction, BadAccelerationsAreNamed) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -1e9}) {
    PlanningInput in = straight_input(1, 0, 15.0);
    add_agent(in, 4, 0, 40.0, 12.0);
    in.agents[0].accel = bad;
    const PlanResult r = Planner(PlannerParams{}).plan(in);
    EXPECT_EQ(r.status, Status::kInvalidAgent) << bad;
    EXPECT_NE(r.message.find("agents[0] (id 4).accel"), std::string::npos) << r.message;
    EXPECT_TRUE(r.has_trajectory());  // the emergency trajectory
  }
}

// The fault soak's braking leader (seed 5011 at t = 20.2 s): the ego at 13.5 m/s, the leader
// 24.6 m ahead (centre to centre) at 11.85 m/s braking at 6 m/s^2. It stands 11.85^2 / 12 =
// 11.70 m on, its rear bumper at 24.6 + 11.70 - 2.5 = 33.80 m: the ego's centre must stay
// behind 33.80 - 2.44 = 31.36 m. At constant speed the leader seemed to drive on, and the
// plan went past that point while comfortable braking was still "enough".
TEST(BrakingPrediction, PlanStopsBehindWhereABrakingLeaderStands) {
  PlanningInput in = straight_input(1, 0, 13.5);
  add_agent(in, 1, 0, 24.6, 11.85);
  in.agents[0].accel = -6.0;
  const PlanResult r = Planner(PlannerParams{}).plan(in);
  ASSERT_TRUE(r.has_trajectory()) << r.message;
  const Trajectory& t = r.trajectory;
  double max_s = -1e300;
  for (double time = 0.0; time <= t.duration() + 1e-9; time += 0.01) {
    max_s = std::max(max_s, t.frenet_at(std::min(time, t.duration())).s);
  }
  EXPECT_LE(max_s - r.scene.ego.s, 31.36) << to_string(r.status) << " " << r.message;
  // It brakes at once, harder than the comfort limit allows to follow at constant speed.
  EXPECT_LT(t.frenet_at(0.2).s_ddot, -0.5);
}

}  // namespace
}  // namespace asvp
