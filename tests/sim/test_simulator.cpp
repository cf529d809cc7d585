// The simulator on scripted scenes and on the spawned highway scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "asvp/sim/simulator.hpp"

namespace asvp::sim {
namespace {

SimVehicle make(int id, double x, int lane, double speed, double target_speed, double lane_width = 4.0) {
  SimVehicle v;
  v.id = id;
  v.state.x = x;
  v.state.y = lane * lane_width;
  v.state.speed = speed;
  v.target_speed = target_speed;
  v.delta = 4.0;
  v.lane = lane;
  v.target_lane = lane;
  v.geometry = BicycleGeometry{5.0, 2.5};
  return v;
}

// The ego parked far away in lane 3 so it does not interact.
SimVehicle far_ego() { return make(0, -5000.0, 3, 0.0, 20.0); }

// Holds the ego's speed and lane (zero acceleration and steering).
class Coast final : public EgoController {
public:
  EgoCommand control(const SimSnapshot&) override { return EgoCommand{}; }
};

TEST(Simulator, FreeRoadReachesTargetSpeed) {
  SimConfig c;
  c.duration = 40.0;
  Simulator sim(c, {far_ego(), make(1, 0.0, 0, 10.0, 15.0)});
  Coast coast;
  run(sim, coast);
  EXPECT_EQ(sim.step_index(), 200);
  EXPECT_NEAR(sim.vehicles()[1].state.speed, 15.0, 0.05);
  EXPECT_NEAR(sim.vehicles()[1].state.y, 0.0, 1e-12);
}

// highway-env's MAX_SPEED clip: above the cap the acceleration is at most -(speed - cap) per
// second, so on a free road at its target speed a vehicle decays geometrically to the cap:
// v_{k+1} = v_k - dt (v_k - cap).
TEST(Simulator, TrafficMaxSpeedPullsFasterVehiclesBack) {
  SimConfig c;
  c.duration = 4.0;
  c.traffic_max_speed = 15.0;
  Simulator sim(c, {far_ego(), make(1, 0.0, 0, 16.0, 16.0), make(2, 0.0, 2, 10.0, 13.0)});
  Coast coast;
  std::vector<double> fast;
  double slow_max = 0.0;
  run(sim, coast, [&](const Simulator& s) {
    fast.push_back(s.vehicles()[1].state.speed);
    slow_max = std::max(slow_max, s.vehicles()[2].state.speed);
  });
  ASSERT_EQ(fast.size(), 20u);
  for (std::size_t k = 0; k < fast.size(); ++k) {
    EXPECT_NEAR(fast[k], 15.0 + std::pow(0.8, static_cast<double>(k + 1)), 1e-9) << k;
  }
  EXPECT_LT(slow_max, 13.0);  // below the cap the IDM is untouched
  // The default cap (highway-env's 40 m/s) leaves the fast vehicle at its target speed.
  Simulator free(SimConfig{}, {far_ego(), make(1, 0.0, 0, 16.0, 16.0)});
  free.step();
  EXPECT_NEAR(free.vehicles()[1].state.speed, 16.0, 1e-12);
  c.traffic_max_speed = 0.0;
  ASSERT_TRUE(c.validate().has_value());
  EXPECT_NE(c.validate()->find("traffic_max_speed"), std::string::npos);
}

// Final centre distance of a vehicle approaching a standing one from 100 m at 15 m/s.
double stop_gap(double sim_hz, double* min_distance, bool* collided) {
  SimConfig c;
  c.duration = 60.0;
  c.sim_hz = sim_hz;
  SimVehicle leader = make(2, 100.0, 0, 0.0, 15.0);
  leader.crashed = true;
  // Lane 1 blocked as well (a second standing vehicle) so MOBIL finds no way around.
  SimVehicle blocker = make(3, 100.0, 1, 0.0, 15.0);
  blocker.crashed = true;
  Simulator sim(c, {far_ego(), make(1, 0.0, 0, 15.0, 15.0), leader, blocker});
  Coast coast;
  *min_distance = 1e9;
  run(sim, coast, [&](const Simulator& s) {
    *min_distance = std::min(*min_distance, s.vehicles()[2].state.x - s.vehicles()[1].state.x);
  });
  *collided = !sim.collisions().empty();
  EXPECT_LT(sim.vehicles()[1].state.speed, 0.05);
  return sim.vehicles()[2].state.x - sim.vehicles()[1].state.x;
}

TEST(Simulator, StopsBehindStandingLeader) {
  // The IDM's standstill equilibrium is the jam distance s0 = 10 m centre to centre (5 m
  // between bumpers). Approaching it at speed the IDM stops somewhat inside it (it cannot
  // reverse to recover): about 0.75 m here in continuous time, whatever the step.
  for (const double hz : {5.0, 15.0}) {
    double min_distance = 0.0;
    bool collided = true;
    const double gap = stop_gap(hz, &min_distance, &collided);
    EXPECT_FALSE(collided) << hz;
    EXPECT_GT(gap, 9.0) << hz;
    EXPECT_LT(gap, 10.0) << hz;
    EXPECT_DOUBLE_EQ(min_distance, gap) << hz;  // a monotone approach: it never backs off
  }
  double m = 0.0;
  bool c = false;
  EXPECT_NEAR(stop_gap(5.0, &m, &c), stop_gap(15.0, &m, &c), 0.1);  // discretisation is small
}

TEST(Simulator, MobilOvertakesSlowLeader) {
  // Vehicle 1 at 15 m/s, 20 m behind a 10 m/s vehicle, lane 1 free. Own IDM now:
  // s* = 10 + 22.5 + 15 * 5 / (2 sqrt 15) = 42.18, a = -3 (42.18 / 20)^2 = -13.3; in lane 1: 0.
  // Gain 13.3 > 0.2, no follower there: it changes left at its first decision (phase 0 = step 0).
  SimConfig c;
  c.duration = 0.2;
  Simulator sim(c, {far_ego(), make(1, 0.0, 0, 15.0, 15.0), make(2, 20.0, 0, 10.0, 10.0)});
  sim.command(EgoCommand{});
  sim.step();
  EXPECT_EQ(sim.vehicles()[1].target_lane, 1);
  EXPECT_EQ(sim.vehicles()[2].target_lane, 0);  // the free-driving leader has no reason to move
  EXPECT_GT(sim.vehicles()[1].state.y, 0.0);
}

TEST(Simulator, MobilRespectsFastFollower) {
  // As above, plus a 20 m/s vehicle 8 m behind in lane 1: after the change it would need
  // 3 (1 - 1) - 3 ((10 + 30 + 20 * 5 / (2 sqrt 15)) / 8)^2 = -131 m/s^2 < -2: unsafe, no change.
  SimConfig c;
  Simulator sim(c, {far_ego(), make(1, 0.0, 0, 15.0, 15.0), make(2, 20.0, 0, 10.0, 10.0),
                    make(3, -8.0, 1, 20.0, 20.0)});
  sim.command(EgoCommand{});
  sim.step();
  EXPECT_EQ(sim.vehicles()[1].target_lane, 0);
}

TEST(Simulator, MobilDecidesOncePerSecond) {
  // Phase 2 at 5 Hz: decisions at steps 3, 8, ... (step + 2 divisible by 5); not at 0, 1, 2.
  SimConfig c;
  SimVehicle v = make(1, 0.0, 0, 15.0, 15.0);
  v.decision_phase = 2;
  Simulator sim(c, {far_ego(), v, make(2, 40.0, 0, 10.0, 10.0)});
  sim.command(EgoCommand{});
  for (int k = 0; k < 3; ++k) {
    sim.step();
    EXPECT_EQ(sim.vehicles()[1].target_lane, 0) << k;
  }
  sim.step();  // step index 3
  EXPECT_EQ(sim.vehicles()[1].target_lane, 1);
}

TEST(Simulator, LaneChangeAbortsForVehicleAheadHeadingThere) {
  // Vehicle 1 (lane 0) and vehicle 2 (lane 2, 5 m ahead) both head for lane 1. Vehicle 1 sees
  // vehicle 2 ahead within its desired gap (10 + 1.5 * 15 = 32.5 m) and aborts; vehicle 2 has
  // nobody ahead and goes on.
  SimConfig c;
  SimVehicle a = make(1, 0.0, 0, 15.0, 15.0);
  a.target_lane = 1;
  SimVehicle b = make(2, 5.0, 2, 15.0, 15.0);
  b.target_lane = 1;
  Simulator sim(c, {far_ego(), a, b});
  sim.command(EgoCommand{});
  sim.step();
  EXPECT_EQ(sim.vehicles()[1].target_lane, 0);
  EXPECT_EQ(sim.vehicles()[2].target_lane, 1);
}

TEST(Simulator, PerceptionRangeAndSeeBehind) {
  SimConfig c;
  SimVehicle ego = make(0, 0.0, 1, 15.0, 20.0);
  std::vector<SimVehicle> scene{ego, make(1, -5.0, 0, 15.0, 15.0), make(2, -15.0, 0, 15.0, 15.0),
                                make(3, 50.0, 2, 15.0, 15.0), make(4, 150.0, 1, 15.0, 15.0),
                                make(5, -100.0, 1, 15.0, 15.0)};
  const auto ids = [](const SimSnapshot& s) {
    std::vector<int> out;
    for (const auto& a : s.agents) out.push_back(a.id);
    return out;
  };
  EXPECT_TRUE(c.see_behind);  // default: vehicles behind are visible
  EXPECT_EQ(ids(Simulator(c, scene).snapshot()), (std::vector<int>{1, 2, 3, 5}));
  c.see_behind = false;  // the paper's simulator: hidden more than 10 m behind
  EXPECT_EQ(ids(Simulator(c, scene).snapshot()), (std::vector<int>{1, 3}));
}

TEST(Simulator, EgoFeedForwardAndPlacedStates) {
  SimConfig c;
  c.sim_hz = 15.0;  // three steps per 5 Hz planning period
  SimVehicle ego = make(0, 0.0, 1, 10.0, 20.0);
  ego.geometry = BicycleGeometry{2.85, 1.34};
  Simulator sim(c, {ego});
  EXPECT_EQ(c.steps_per_plan(), 3);
  ASSERT_TRUE(sim.planning_instant());
  EgoCommand cmd;
  cmd.accel = 1.5;
  sim.command(cmd);
  for (int k = 0; k < 3; ++k) sim.step();
  // 0.2 s at 1.5 m/s^2 from 10 m/s: v = 10.3, x = 2 + 0.5 * 1.5 * 0.04 = 2.03
  EXPECT_NEAR(sim.ego().state.speed, 10.3, 1e-12);
  EXPECT_NEAR(sim.ego().state.x, 2.03, 1e-12);
  ASSERT_TRUE(sim.planning_instant());

  // Perfect tracking: placed on the given states, then (out of entries) integrated.
  EgoCommand placed;
  VehicleState p1 = sim.ego().state;
  p1.x = 7.0;
  p1.y = 4.5;
  p1.speed = 11.0;
  placed.placed = {p1};
  placed.accel = 0.0;
  sim.command(placed);
  sim.step();
  EXPECT_DOUBLE_EQ(sim.ego().state.x, 7.0);
  EXPECT_DOUBLE_EQ(sim.ego().state.y, 4.5);
  EXPECT_EQ(sim.ego().lane, 1);
  sim.step();
  EXPECT_NEAR(sim.ego().state.x, 7.0 + 11.0 / 15.0, 1e-12);
}

TEST(Simulator, EgoCollisionStopsOrContinues) {
  SimConfig c;
  c.duration = 10.0;
  // Ego at 20 m/s, 20 m behind a 10 m/s vehicle in the same lane, coasting: contact when the
  // gap of 20 - 5 = 15 m is closed at 10 m/s, i.e. after 1.5 s (step 8 ends at 1.6 s).
  const std::vector<SimVehicle> scene{make(0, 0.0, 1, 20.0, 20.0), make(1, 20.0, 1, 10.0, 10.0),
                                      make(2, 2000.0, 3, 10.0, 10.0)};
  // Vehicle 1's lane changes and speed do not matter much within 1.6 s; block MOBIL by keeping
  // it at its target speed (no gain).
  Coast coast;
  Simulator stop(c, scene);
  run(stop, coast);
  ASSERT_EQ(stop.ego_collisions(), 1);
  EXPECT_TRUE(stop.done());
  EXPECT_LT(stop.time(), 2.0);
  EXPECT_EQ(stop.collisions().front().a, 0);
  EXPECT_EQ(stop.collisions().front().b, 1);

  c.collision_policy = CollisionPolicy::kContinue;
  Simulator cont(c, scene);
  run(cont, coast);
  EXPECT_DOUBLE_EQ(cont.time(), 10.0);
  EXPECT_GE(cont.ego_collisions(), 1);
  // One event per contact, not one per overlapping step.
  EXPECT_LE(cont.ego_collisions(), 2);
}

TEST(Simulator, OtherVehiclesCrashAndStop) {
  SimConfig c;
  c.duration = 10.0;
  // Vehicle 1 placed overlapping vehicle 2: both crash, brake and stay.
  Simulator sim(c, {far_ego(), make(1, 0.0, 0, 10.0, 10.0), make(2, 4.0, 0, 10.0, 10.0)});
  Coast coast;
  run(sim, coast);
  ASSERT_EQ(sim.collisions().size(), 1u);
  EXPECT_EQ(sim.collisions().front().step, 0);  // detected in the initial scene
  EXPECT_TRUE(sim.vehicles()[1].crashed);
  EXPECT_TRUE(sim.vehicles()[2].crashed);
  EXPECT_LT(sim.vehicles()[1].state.speed, 0.2);
  EXPECT_EQ(sim.ego_collisions(), 0);
}

TEST(Simulator, InvalidConfigurationThrows) {
  SimConfig c;
  c.plan_hz = 2.0;  // 5 / 2 is not an integer
  EXPECT_THROW(Simulator{c}, std::invalid_argument);
  c = SimConfig{};
  c.lanes = 0;
  EXPECT_THROW(Simulator{c}, std::invalid_argument);
  EXPECT_FALSE(SimConfig{}.validate().has_value());
}

bool same_state(const VehicleState& a, const VehicleState& b) {
  return std::memcmp(&a, &b, sizeof(VehicleState)) == 0;
}

TEST(Simulator, SeededRunIsBitIdentical) {
  SimConfig c;
  c.seed = 42;
  c.duration = 60.0;
  Coast coast;
  Simulator a(c);
  Simulator b(c);
  run(a, coast);
  run(b, coast);
  ASSERT_EQ(a.vehicles().size(), b.vehicles().size());
  for (std::size_t i = 0; i < a.vehicles().size(); ++i) {
    EXPECT_TRUE(same_state(a.vehicles()[i].state, b.vehicles()[i].state)) << i;
    EXPECT_EQ(a.vehicles()[i].lane, b.vehicles()[i].lane);
  }
  c.seed = 43;
  Simulator d(c);
  run(d, coast);
  EXPECT_FALSE(same_state(a.vehicles()[1].state, d.vehicles()[1].state));
}

TEST(Simulator, HighwayTrafficFlowsWithoutCrashes) {
  // The spawned scenario for 8 minutes with the ego coasting at 15 m/s in its lane: other
  // vehicles never collide with each other, stay on the road and keep moving.
  SimConfig c;
  c.seed = 1;
  c.collision_policy = CollisionPolicy::kContinue;
  Coast coast;
  Simulator sim(c);
  int lane_changes = 0;
  std::vector<int> lanes;
  for (const auto& v : sim.vehicles()) lanes.push_back(v.lane);
  run(sim, coast, [&](const Simulator& s) {
    for (std::size_t i = 1; i < s.vehicles().size(); ++i) {
      if (s.vehicles()[i].lane != lanes[i]) ++lane_changes;
      lanes[i] = s.vehicles()[i].lane;
    }
  });
  int npc_collisions = 0;
  for (const auto& e : sim.collisions()) {
    if (e.a != 0) ++npc_collisions;
  }
  EXPECT_EQ(npc_collisions, 0);
  EXPECT_GT(lane_changes, 0);
  for (std::size_t i = 1; i < sim.vehicles().size(); ++i) {
    const auto& v = sim.vehicles()[i];
    EXPECT_GE(v.state.y, -1.0);
    EXPECT_LE(v.state.y, 13.0);
    EXPECT_GT(v.state.speed, 5.0);
  }
}

}  // namespace
}  // namespace asvp::sim
