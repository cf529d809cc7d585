// The closed-loop controller's track hold-over (src/eval/track_hold.hpp): an agent missing
// from the snapshot stays in the planner's input, predicted at constant velocity along the lane,
// for ClosedLoopConfig::track_hold_cycles planning instants; it is forgotten after that or when
// its prediction leaves the field of view; a re-appearing agent replaces its held copy.
// Expected positions are computed by hand from the snapshots (x + v t).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "asvp/eval/closed_loop.hpp"
#include "eval/track_hold.hpp"

namespace asvp::eval {
namespace {

using detail::EgoFootprint;
using detail::TrackHold;

sim::PerceivedVehicle agent(int id, double x, double y, double speed, double heading = 0.0) {
  sim::PerceivedVehicle a;
  a.id = id;
  a.state.x = x;
  a.state.y = y;
  a.state.speed = speed;
  a.state.heading = heading;
  a.length = 5.0;
  a.width = 2.0;
  return a;
}

// A snapshot at planning instant k (0.2 s apart) with the ego at x = 15 t in lane 1 (y = 4).
sim::SimSnapshot snapshot(int k, std::vector<sim::PerceivedVehicle> agents) {
  sim::SimSnapshot s;
  s.step = k;
  s.time = 0.2 * k;
  s.lanes = 3;
  s.lane_width = 4.0;
  s.speed_limit = 20.0;
  s.ego.id = 0;
  s.ego.state.x = 15.0 * s.time;
  s.ego.state.y = 4.0;
  s.ego.state.speed = 15.0;
  s.ego.length = 4.88;
  s.ego.width = 1.90;
  s.ego.lane = 1;
  s.agents = std::move(agents);
  return s;
}

const sim::PerceivedVehicle* find(const std::vector<sim::PerceivedVehicle>& v, int id) {
  const sim::PerceivedVehicle* found = nullptr;
  int count = 0;
  for (const auto& a : v) {
    if (a.id == id) {
      found = &a;
      ++count;
    }
  }
  return count == 1 ? found : nullptr;  // never twice
}

const EgoFootprint kEgo{4.88, 1.90};

TEST(TrackHold, DroppedAgentIsPredictedAlongTheLaneForTheHoldOver) {
  TrackHold hold(3);
  std::vector<sim::PerceivedVehicle> out;
  // Agent 7 at 10 m/s, seen at t = 0 heading 0.1 rad off the lane: along the lane it moves at
  // 10 cos(0.1) = 9.950041652780258 m/s. Agent 8 is seen throughout.
  hold.update(snapshot(0, {agent(7, 40.0, 4.3, 10.0, 0.1), agent(8, 60.0, 0.0, 12.0)}), kEgo, out);
  ASSERT_EQ(out.size(), 2u);
  for (int k = 1; k <= 3; ++k) {
    hold.update(snapshot(k, {agent(8, 60.0 + 2.4 * k, 0.0, 12.0)}), kEgo, out);
    ASSERT_EQ(out.size(), 2u) << k;
    EXPECT_EQ(hold.held(), 1);
    EXPECT_EQ(out[0].id, 8);  // the seen agents first, as the snapshot has them
    const sim::PerceivedVehicle* held = find(out, 7);
    ASSERT_NE(held, nullptr) << k;
    EXPECT_NEAR(held->state.x, 40.0 + 9.950041652780258 * 0.2 * k, 1e-9) << k;
    EXPECT_EQ(held->state.y, 4.3);        // lateral position kept
    EXPECT_EQ(held->state.heading, 0.0);  // along the lane
    EXPECT_NEAR(held->state.speed, 9.950041652780258, 1e-12);
    EXPECT_EQ(held->length, 5.0);
  }
  // A fourth missing instant: forgotten.
  hold.update(snapshot(4, {agent(8, 69.6, 0.0, 12.0)}), kEgo, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 8);
  EXPECT_EQ(hold.held(), 0);
  // ... and not brought back by a later absence.
  hold.update(snapshot(5, {}), kEgo, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 8);  // 8 is now the held one
}

TEST(TrackHold, ReappearingAgentReplacesItsHeldCopy) {
  TrackHold hold(5);
  std::vector<sim::PerceivedVehicle> out;
  hold.update(snapshot(0, {agent(3, 30.0, 4.0, 10.0)}), kEgo, out);
  hold.update(snapshot(1, {}), kEgo, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].state.x, 32.0, 1e-12);
  // Seen again elsewhere (it braked): exactly one agent 3, where it is seen now.
  hold.update(snapshot(2, {agent(3, 33.1, 4.2, 8.0)}), kEgo, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].state.x, 33.1);
  EXPECT_EQ(out[0].state.y, 4.2);
  EXPECT_EQ(out[0].state.speed, 8.0);
  EXPECT_EQ(hold.held(), 0);
  // The hold-over restarts from that sighting: 33.1 + 8 * 0.2.
  hold.update(snapshot(3, {}), kEgo, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].state.x, 34.7, 1e-12);
}

TEST(TrackHold, ZeroCyclesIsNoMemory) {
  TrackHold hold(0);
  std::vector<sim::PerceivedVehicle> out;
  hold.update(snapshot(0, {agent(3, 30.0, 4.0, 10.0), agent(4, 50.0, 8.0, 10.0)}), kEgo, out);
  ASSERT_EQ(out.size(), 2u);
  hold.update(snapshot(1, {agent(4, 52.0, 8.0, 10.0)}), kEgo, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 4);
}

TEST(TrackHold, TracksLeavingTheFieldOfViewOrOverlappingTheEgoAreForgotten) {
  TrackHold hold(5);
  std::vector<sim::PerceivedVehicle> out;
  // 9 (ahead, faster) drives out of the 100 m range; 10 falls more than 10 m behind, where
  // the sensor does not see; 11 stands in the ego lane ahead, so the ego reaches it.
  const auto with_hidden_rear = [](sim::SimSnapshot s) {
    s.see_behind = false;
    return s;
  };
  hold.update(with_hidden_rear(snapshot(0, {agent(9, 99.0, 0.0, 25.0), agent(10, -9.0, 8.0, 5.0),
                                           agent(11, 8.5, 4.0, 0.0)})),
              kEgo, out);
  ASSERT_EQ(out.size(), 3u);
  // Ego at x = 3: 9 predicted at 104 (101 ahead), 10 at -8 (11 behind), 11 at 8.5 (its rear
  // bumper 6.0, the ego's front 5.44: no contact yet).
  hold.update(with_hidden_rear(snapshot(1, {})), kEgo, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 11);
  // Ego at x = 6: its footprint overlaps where 11 is predicted: forgotten, not handed on.
  hold.update(with_hidden_rear(snapshot(2, {})), kEgo, out);
  EXPECT_TRUE(out.empty());
}

// ------------------------------------------------------------------ in the controller

// The planner's scene (CycleRecord::agents, the scene's agents in the ego lane's Frenet frame)
// keeps a dropped agent for the hold-over, at s advanced by v t; without memory it is gone.
TEST(TrackHold, PlannerControllerPlansWithTheHeldAgent) {
  for (const int cycles : {0, 2}) {
    ClosedLoopConfig config;
    config.minutes = 1.0;
    config.track_hold_cycles = cycles;
    PlannerController controller(*config.planner_params(), config);
    const auto agent_in_scene = [](const CycleRecord& r, int id) -> const LogAgent* {
      for (const LogAgent& a : r.agents)
        if (a.id == id) return &a;
      return nullptr;
    };
    CycleRecord r0;
    (void)controller.plan(snapshot(0, {agent(7, 40.0, 4.0, 10.0)}), r0, true);
    const LogAgent* seen = agent_in_scene(r0, 7);
    ASSERT_NE(seen, nullptr);
    const double s0 = seen->s;
    for (int k = 1; k <= 3; ++k) {
      CycleRecord r;
      (void)controller.plan(snapshot(k, {}), r, true);
      const LogAgent* held = agent_in_scene(r, 7);
      if (k <= cycles) {
        ASSERT_NE(held, nullptr) << "cycles " << cycles << " k " << k;
        EXPECT_NEAR(held->s - s0, 10.0 * 0.2 * k, 1e-9);
        EXPECT_NEAR(held->speed, 10.0, 1e-9);
        EXPECT_EQ(r.status_name, "success");
      } else {
        EXPECT_EQ(held, nullptr) << "cycles " << cycles << " k " << k;
      }
    }
  }
}

// With drop-outs the held tracks change what the planner does, and the run stays a pure
// function of the configuration.
TEST(TrackHold, RunsWithDropOutsAreBitIdenticalAndTheHoldOverActs) {
  ClosedLoopConfig config;
  config.minutes = 0.5;
  config.sim.density = 1.5;
  config.sim.faults.drop_probability = 0.1;
  config.sim.faults.drop_cycles = 3;
  config.fault_seed_per_run = true;
  std::string logs[3];
  for (int i = 0; i < 3; ++i) {
    ClosedLoopConfig c = config;
    c.track_hold_cycles = i < 2 ? 5 : 0;
    PlannerController controller(*c.planner_params(), c);
    std::ostringstream out;
    (void)run_closed_loop(c, 11, controller, &out);
    logs[i] = out.str();
  }
  ASSERT_FALSE(logs[0].empty());
  EXPECT_EQ(logs[0], logs[1]);
  EXPECT_NE(logs[0], logs[2]);
}

}  // namespace
}  // namespace asvp::eval
