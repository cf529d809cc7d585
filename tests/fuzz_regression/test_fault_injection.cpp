// The simulator's fault injection (asvp/sim/simulator.hpp, FaultInjection): perception noise and
// drop-outs with the documented statistics, a pure function of the configuration; the late
// cut-in and the braking leader placed and driven as documented; bad fields rejected by name.
#include <cmath>
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "asvp/sim/simulator.hpp"

namespace {

using asvp::sim::FaultInjection;
using asvp::sim::SimConfig;
using asvp::sim::Simulator;
using asvp::sim::SimVehicle;

SimConfig base_config() {
  SimConfig c;
  c.seed = 42;
  c.ego_lane = 1;
  c.duration = 60.0;
  c.density = 1.0;
  return c;
}

const SimVehicle* find(const Simulator& sim, int id) {
  for (const auto& v : sim.vehicles()) {
    if (v.id == id) return &v;
  }
  return nullptr;
}

TEST(FaultInjection, OffByDefaultSnapshotsAreExact) {
  EXPECT_FALSE(FaultInjection{}.active());
  Simulator sim(base_config());
  const auto snap = sim.snapshot();
  ASSERT_FALSE(snap.agents.empty());
  for (const auto& a : snap.agents) {
    const SimVehicle* v = find(sim, a.id);
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(a.state.x, v->state.x);
    EXPECT_EQ(a.state.y, v->state.y);
    EXPECT_EQ(a.state.speed, v->state.speed);
  }
}

TEST(FaultInjection, NoiseHasTheConfiguredSpreadAndIsReproducible) {
  SimConfig c = base_config();
  c.faults.position_noise = 0.5;
  c.faults.speed_noise = 0.2;
  c.faults.seed = 7;
  EXPECT_TRUE(c.faults.active());
  Simulator sim(c);
  Simulator twin(c);
  double sum_x = 0.0, sum_x2 = 0.0, sum_v2 = 0.0;
  long n = 0;
  for (int k = 0; k < 200; ++k) {
    const auto snap = sim.snapshot();
    const auto again = sim.snapshot();  // a second call draws the same noise
    const auto other = twin.snapshot(); // so does an identical simulator
    ASSERT_EQ(snap.agents.size(), again.agents.size());
    ASSERT_EQ(snap.agents.size(), other.agents.size());
    for (std::size_t i = 0; i < snap.agents.size(); ++i) {
      EXPECT_EQ(snap.agents[i].state.x, again.agents[i].state.x);
      EXPECT_EQ(snap.agents[i].state.x, other.agents[i].state.x);
      const SimVehicle* v = find(sim, snap.agents[i].id);
      ASSERT_NE(v, nullptr);
      const double ex = snap.agents[i].state.x - v->state.x;
      EXPECT_EQ(snap.agents[i].state.y, v->state.y);  // lateral_noise is 0
      if (v->state.speed > 2.0) {  // away from the clamp at 0
        const double ev = snap.agents[i].state.speed - v->state.speed;
        sum_v2 += ev * ev;
      }
      sum_x += ex;
      sum_x2 += ex * ex;
      ++n;
    }
    EXPECT_EQ(snap.ego.state.x, sim.ego().state.x);  // the ego's own state stays exact
    sim.step();
    twin.step();
  }
  ASSERT_GT(n, 1000);
  const double mean = sum_x / static_cast<double>(n);
  const double sd = std::sqrt(sum_x2 / static_cast<double>(n) - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(sd, 0.5, 0.05);
  EXPECT_NEAR(std::sqrt(sum_v2 / static_cast<double>(n)), 0.2, 0.03);
}

TEST(FaultInjection, DropOutsLastTheConfiguredCycles) {
  SimConfig c = base_config();
  c.faults.drop_probability = 0.1;
  c.faults.drop_cycles = 3;
  Simulator sim(c);
  long in_range = 0, missing = 0;
  for (int k = 0; k < 200; ++k) {
    const auto snap = sim.snapshot();
    std::map<int, bool> present;
    for (const auto& a : snap.agents) present[a.id] = true;
    for (std::size_t j = 1; j < sim.vehicles().size(); ++j) {
      const SimVehicle& v = sim.vehicles()[j];
      if (std::abs(v.state.x - sim.ego().state.x) > c.perception_range) continue;
      ++in_range;
      if (!present.count(v.id)) ++missing;
    }
    sim.step();
  }
  ASSERT_GT(in_range, 1000);
  // Missing when a drop-out started in the last 3 instants: 1 - 0.9^3 = 0.271.
  EXPECT_NEAR(static_cast<double>(missing) / static_cast<double>(in_range), 0.271, 0.04);

  SimConfig all = base_config();
  all.faults.drop_probability = 1.0;
  EXPECT_TRUE(Simulator(all).snapshot().agents.empty());
}

TEST(FaultInjection, LateCutInAppearsAheadAndMovesIntoTheEgoLane) {
  SimConfig c = base_config();
  c.vehicles = 0;  // an empty road: the cut-in vehicle goes to the left lane
  c.faults.cut_in_time = 2.0;
  c.faults.cut_in_gap = 9.0;
  c.faults.cut_in_speed_offset = -2.0;
  Simulator sim(c);
  while (sim.time() < 2.0 - 1e-9) {
    EXPECT_TRUE(sim.snapshot().agents.empty());
    sim.step();
  }
  const double ego_x = sim.ego().state.x;
  const double ego_v = sim.ego().state.speed;
  sim.step();  // placed at the start of the first step at or after cut_in_time
  const auto& ev = sim.fault_events();
  ASSERT_GE(ev.cut_in_id, 1);
  EXPECT_DOUBLE_EQ(ev.cut_in_at, 2.0);
  EXPECT_EQ(ev.cut_in_lane, 2);
  const SimVehicle* v = find(sim, ev.cut_in_id);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->target_lane, 1);
  EXPECT_EQ(sim.snapshot().agents.size(), 1u);
  // Placed 9 m ahead of the ego's front bumper at 2 m/s below the ego, then one step driven
  // (less than (ego_v - 2) dt along x: it already steers towards the ego lane).
  const double placed_x = ego_x + 0.5 * c.ego_length + 9.0 + 0.5 * c.vehicle_length;
  EXPECT_GT(v->state.x, placed_x);
  EXPECT_LT(v->state.x, placed_x + (ego_v - 2.0) * sim.dt() + 1e-9);
  EXPECT_NEAR(v->state.speed, ego_v - 2.0, 6.0 * sim.dt());
  for (int k = 0; k < 40; ++k) sim.step();
  v = find(sim, ev.cut_in_id);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->lane, 1);
}

// Both neighbour lanes taken where the cut-in vehicle would land: it waits until one is free
// instead of being placed next to a vehicle (fault soak seed 5008: placed 0.1 m ahead of a
// faster follower, rammed at once, and the two crashed vehicles slid into the ego lane).
TEST(FaultInjection, CutInWaitsForAFreeNeighbourLane) {
  SimConfig c = base_config();
  c.faults.cut_in_time = 0.0;
  c.faults.cut_in_gap = 9.0;
  const auto vehicle = [&](int id, double x, int lane, double speed) {
    SimVehicle v;
    v.id = id;
    v.state.x = x;
    v.state.y = c.lane_centre(lane);
    v.state.speed = speed;
    v.target_speed = speed;
    v.lane = lane;
    v.target_lane = lane;
    v.length = c.vehicle_length;
    v.width = c.vehicle_width;
    v.geometry = asvp::sim::BicycleGeometry{c.vehicle_length, 0.5 * c.vehicle_length};
    return v;
  };
  SimVehicle ego = vehicle(0, 0.0, 1, 15.0);
  ego.length = c.ego_length;
  ego.width = c.ego_width;
  ego.geometry = c.ego_geometry;
  // The landing spot is x = 2.5 + 9 + 2.5 = 14. Left: a vehicle 1 m behind it, faster (it
  // drives away ahead at 25 m/s); right: one level with it at the ego's speed, then slower.
  Simulator sim(c, {ego, vehicle(1, 13.0, 2, 25.0), vehicle(2, 14.0, 0, 15.0)});
  sim.step();
  EXPECT_EQ(sim.fault_events().cut_in_id, -1) << "placed next to another vehicle";
  EXPECT_EQ(sim.vehicles().size(), 3u);
  int steps = 1;
  while (sim.fault_events().cut_in_id < 0 && steps < 50) {
    sim.step();
    ++steps;
  }
  const auto& ev = sim.fault_events();
  ASSERT_GE(ev.cut_in_id, 3);
  EXPECT_GT(ev.cut_in_at, 0.0);
  // Placed in a lane whose vehicle is now clear of it: more than 2 m between the bumpers.
  const SimVehicle* v = find(sim, ev.cut_in_id);
  ASSERT_NE(v, nullptr);
  for (const auto& o : sim.vehicles()) {
    if (o.id == 0 || o.id == v->id || o.lane != ev.cut_in_lane) continue;
    EXPECT_GT(std::abs(o.state.x - v->state.x) - 0.5 * (o.length + v->length), 2.0) << o.id;
  }
  // And nobody but possibly the (uncommanded) ego runs into it.
  for (int k = 0; k < 25; ++k) sim.step();
  for (const auto& col : sim.collisions()) {
    EXPECT_FALSE(col.a != 0 && (col.a == v->id || col.b == v->id)) << col.a << "-" << col.b << " at " << col.time;
  }
}

TEST(FaultInjection, LeaderBrakesAtTheConfiguredDecelerationToAStop) {
  SimConfig c = base_config();
  c.vehicles = 0;
  c.lanes = 1;  // one lane: the leader cannot change lanes (MOBIL keeps right otherwise)
  c.ego_lane = 0;
  c.faults.brake_time = 1.0;
  c.faults.brake_decel = 6.0;
  SimVehicle ego;
  ego.id = 0;
  ego.state.x = 0.0;
  ego.state.y = c.lane_centre(0);
  ego.state.speed = 10.0;
  SimVehicle leader;
  leader.id = 1;
  leader.state.x = 60.0;
  leader.state.y = c.lane_centre(0);
  leader.state.speed = 15.0;
  leader.target_speed = 15.0;
  Simulator sim(c, {ego, leader});
  while (sim.time() < 1.0 - 1e-9) sim.step();
  const double v0 = find(sim, 1)->state.speed;
  EXPECT_NEAR(v0, 15.0, 0.5);
  for (int k = 0; k < 5; ++k) sim.step();  // 1 s of braking
  EXPECT_EQ(sim.fault_events().braking_id, 1);
  EXPECT_NEAR(find(sim, 1)->state.speed, v0 - 6.0, 1e-9);
  for (int k = 0; k < 20; ++k) sim.step();
  EXPECT_EQ(find(sim, 1)->state.speed, 0.0);

  // Without a leader the braking fault is reported as missed.
  SimConfig lonely = c;
  Simulator alone(lonely, {ego});
  for (int k = 0; k < 10; ++k) alone.step();
  EXPECT_TRUE(alone.fault_events().brake_missed);
  EXPECT_EQ(alone.fault_events().braking_id, -1);
}

TEST(FaultInjection, RunsWithFaultsAreBitForBitReproducible) {
  SimConfig c = base_config();
  c.faults.position_noise = 0.3;
  c.faults.drop_probability = 0.05;
  c.faults.cut_in_time = 3.0;
  c.faults.brake_time = 5.0;
  Simulator a(c), b(c);
  for (int k = 0; k < 100; ++k) {
    a.step();
    b.step();
  }
  ASSERT_EQ(a.vehicles().size(), b.vehicles().size());
  for (std::size_t i = 0; i < a.vehicles().size(); ++i) {
    EXPECT_EQ(a.vehicles()[i].state.x, b.vehicles()[i].state.x);
    EXPECT_EQ(a.vehicles()[i].state.y, b.vehicles()[i].state.y);
    EXPECT_EQ(a.vehicles()[i].state.speed, b.vehicles()[i].state.speed);
  }
  EXPECT_EQ(a.vehicles().size(), static_cast<std::size_t>(c.vehicles) + 2);  // ego + cut-in
}

TEST(FaultInjection, BadFieldsAreRejectedByName) {
  const auto error_of = [](auto edit) {
    SimConfig c = base_config();
    edit(c.faults);
    const auto e = c.validate();
    return e ? *e : std::string();
  };
  EXPECT_NE(error_of([](FaultInjection& f) { f.position_noise = -1.0; }).find("faults.position_noise"),
            std::string::npos);
  EXPECT_NE(error_of([](FaultInjection& f) { f.speed_noise = std::nan(""); }).find("faults.speed_noise"),
            std::string::npos);
  EXPECT_NE(error_of([](FaultInjection& f) { f.drop_probability = 1.5; }).find("faults.drop_probability"),
            std::string::npos);
  EXPECT_NE(error_of([](FaultInjection& f) { f.drop_cycles = 0; }).find("faults.drop_cycles"), std::string::npos);
  EXPECT_NE(error_of([](FaultInjection& f) { f.cut_in_time = INFINITY; }).find("faults.cut_in_time"),
            std::string::npos);
  EXPECT_NE(error_of([](FaultInjection& f) { f.brake_decel = 0.0; }).find("faults.brake_decel"), std::string::npos);
  SimConfig c = base_config();
  c.faults.heading_noise = -0.1;
  EXPECT_THROW(Simulator{c}, std::invalid_argument);
}

}  // namespace
