// The planner in the loop against the soak's scripted hazards (docs/robustness.md, "Fault
// injection"), on scripted scenes: a leader braking at 6 m/s^2 to a stop, which the physics
// allows to avoid with a reaction at the next planning instant.
#include <gtest/gtest.h>

#include <cmath>

#include "asvp/eval/closed_loop.hpp"
#include "eval/sim_vehicles.hpp"

namespace asvp::eval {
namespace {

using test::vehicle;

// One lane (no way round), the ego at 16 m/s and its leader `gap` m ahead (centre to centre) at
// 15.9 m/s; from t = 0.4 s the leader brakes at 6 m/s^2 to a stop; 12 s.
sim::SimConfig braking_leader_config(const ClosedLoopConfig& config) {
  sim::SimConfig c = config.sim_config(0);
  c.lanes = 1;
  c.duration = 12.0;
  c.faults.brake_time = 0.4;
  c.faults.brake_decel = 6.0;
  return c;
}

sim::Simulator braking_leader_scene(const sim::SimConfig& c, double gap) {
  sim::SimVehicle ego = vehicle(0, 0.0, 0, 16.0, c.ego_length, c.ego_width);
  ego.geometry = c.ego_geometry;  // the planner's wheelbase (ClosedLoopConfig::ego_from_planner)
  return sim::Simulator(c, {ego, vehicle(1, gap, 0, 15.9, 5.0, 2.0)});
}

// The soak's braking leader (seed 5011) on one lane (no way round): the ego and its leader at
// 16 m/s, 18 m apart centre to centre (13.06 m between the bumpers); at t = 0.4 s the leader
// brakes at 6 m/s^2 to a stop. Braking from the next planning instant at the emergency stop's
// 6 m/s^2 (10 m/s^3 ramp) needs 16 x 0.4 + 4.8 = 11.2 m of the gap (docs/robustness.md). With
// the constant-speed prediction the ego braked comfortably behind a leader that seemed to
// drive on, and hit it at 4.1 m/s.
TEST(ScriptedHazards, BrakingLeaderIsNotHit) {
  ClosedLoopConfig config;
  const PlannerParams params = *config.planner_params();
  sim::Simulator sim = braking_leader_scene(braking_leader_config(config), 18.0);
  PlannerController controller(params, config);
  const RunOutput out = run_closed_loop(config, sim, controller);
  EXPECT_EQ(sim.fault_events().braking_id, 1);
  EXPECT_TRUE(out.metrics.collisions.empty()) << "contact at t = " << out.metrics.collisions[0].time
                                              << " s, ego at " << out.metrics.collisions[0].ego_speed << " m/s";
  EXPECT_TRUE(out.metrics.completed);
  // The ego ends at rest behind the stopped leader.
  EXPECT_LT(sim.ego().state.speed, 0.1);
  EXPECT_LT(sim.ego().state.x + 0.5 * params.ego_length, sim.vehicles()[1].state.x - 2.5);
}

// The same leader 20 m ahead (15.06 m between the bumpers): the stop is tight enough that the
// plans end on the voxel's end. Before the standstill margin the plan then rested at the
// collision bound itself, the feed-forward (which holds the plan's acceleration at 0.2 s while
// the plan releases the brake) closed the last centimetres and touched the leader at 0.06 m/s
// at t = 6.0 s; with perfect tracking the ego crept on towards the bound at millimetres per
// second (1.4 cm behind it at 12 s). Now both stop at least half a metre behind it (the margin is 1 m).
TEST(ScriptedHazards, StopsBehindTheStoppedLeaderWithRoomToSpare) {
  for (const Tracking tracking : {Tracking::kFeedForward, Tracking::kPerfect}) {
    ClosedLoopConfig config;
    config.tracking = tracking;
    const sim::SimConfig c = braking_leader_config(config);
    const PlannerParams params = *config.planner_params();
    sim::Simulator sim = braking_leader_scene(c, 20.0);
    PlannerController controller(params, config);
    const RunOutput out = run_closed_loop(config, sim, controller);
    const char* name = to_string(tracking);
    EXPECT_TRUE(out.metrics.collisions.empty())
        << name << ": contact at t = " << out.metrics.collisions[0].time << " s, ego at "
        << out.metrics.collisions[0].ego_speed << " m/s";
    EXPECT_TRUE(out.metrics.completed) << name;
    const double gap = (sim.vehicles()[1].state.x - 2.5) - (sim.ego().state.x + 0.5 * c.ego_length);
    EXPECT_GT(gap, 0.5) << name;
    EXPECT_LT(sim.ego().state.speed, 0.05) << name;  // at rest but for the asymptotic approach
  }
}

}  // namespace
}  // namespace asvp::eval
