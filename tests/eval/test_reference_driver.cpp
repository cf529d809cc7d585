// The reference driver (IdmMobilController): IDM acceleration and MOBIL decisions on
// hand-built snapshots, checked against hand-computed values, and a seeded run.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "asvp/eval/closed_loop.hpp"

namespace asvp::eval {
namespace {

sim::PerceivedVehicle car(int id, double x, int lane, double speed) {
  sim::PerceivedVehicle v;
  v.id = id;
  v.state.x = x;
  v.state.y = 4.0 * lane;
  v.state.speed = speed;
  v.lane = lane;
  return v;
}

// The ego at x = 0 in `lane` at `speed`, step 0, on 4 lanes of 4 m with limit 20 m/s.
sim::SimSnapshot snapshot(int lane, double speed) {
  sim::SimSnapshot s;
  s.ego = car(0, 0.0, lane, speed);
  return s;
}

TEST(IdmMobilController, FreeRoadAcceleratesByTheIdm) {
  // a (1 - (v / v0)^delta) with a = 3, v = 15, v0 = 20, delta = 4 (the mean of U(3.5, 4.5)):
  // 3 (1 - 0.75^4) = 3 (1 - 0.31640625) = 2.05078125.
  IdmMobilController driver{sim::SimConfig{}};
  CycleRecord record;
  const sim::EgoCommand c = driver.plan(snapshot(1, 15.0), record, false);
  EXPECT_NEAR(c.accel, 2.05078125, 1e-12);
  EXPECT_NEAR(c.steering, 0.0, 1e-12);
  EXPECT_EQ(record.behavior, "keep");
  EXPECT_EQ(record.target_lane, 1);
  EXPECT_EQ(record.status_name, "success");
}

TEST(IdmMobilController, BrakingBehindAStoppedCarIsClippedAtTheLimit) {
  // Stopped car 30 m ahead (centre to centre), ego at 15 m/s: desired gap
  // s0 + v T + v dv / (2 sqrt(a b)) = 10 + 22.5 + 225 / (2 sqrt(15)) = 61.547 m, so the IDM
  // wants 2.0508 - 3 (61.547 / 30)^2 = -10.58 m/s^2, clipped to -6. The other lanes hold cars
  // level with the ego, so MOBIL has nowhere to go.
  IdmMobilController driver{sim::SimConfig{}};
  sim::SimSnapshot s = snapshot(1, 15.0);
  s.agents = {car(1, 30.0, 1, 0.0), car(2, 0.5, 0, 15.0), car(3, 0.5, 2, 15.0)};
  CycleRecord record;
  const sim::EgoCommand c = driver.plan(s, record, false);
  EXPECT_DOUBLE_EQ(c.accel, -6.0);
  EXPECT_EQ(record.behavior, "keep");
  // Further away the IDM term itself: 60 m -> 2.05078 - 3 (61.547 / 60)^2 = -1.1058.
  IdmMobilController far{sim::SimConfig{}};
  s.agents = {car(1, 60.0, 1, 0.0), car(2, 0.5, 0, 15.0), car(3, 0.5, 2, 15.0)};
  const double gap = 10.0 + 22.5 + 225.0 / (2.0 * std::sqrt(15.0));
  EXPECT_NEAR(far.plan(s, record, false).accel, 2.05078125 - 3.0 * std::pow(gap / 60.0, 2), 1e-9);
}

TEST(IdmMobilController, ChangesToTheFreeLaneAndSteersTowardsIt) {
  // A slow car 25 m ahead, the left lane (index 2) free, the right lane (0) blocked just as
  // badly: left gains, right does not beat it.
  IdmMobilController driver{sim::SimConfig{}};
  sim::SimSnapshot s = snapshot(1, 15.0);
  s.agents = {car(1, 25.0, 1, 10.0), car(2, 20.0, 0, 10.0)};
  CycleRecord record;
  const sim::EgoCommand c = driver.plan(s, record, false);
  EXPECT_EQ(record.behavior, "left");
  EXPECT_EQ(c.target_lane, 2);
  EXPECT_GT(c.steering, 0.0);  // towards +y
  // While the change runs, the acceleration is the lower of both lanes' IDM: the slow car still
  // counts.
  sim::SimSnapshot alone = snapshot(1, 15.0);
  IdmMobilController free_driver{sim::SimConfig{}};
  EXPECT_LT(c.accel, free_driver.plan(alone, record, false).accel);
}

TEST(IdmMobilController, DoesNotCutInFrontOfAFasterFollower) {
  // The same, but a car in the left lane 8 m behind at 20 m/s: behind the ego it would have to
  // brake far harder than max_imposed_braking (2 m/s^2), so MOBIL keeps the lane.
  IdmMobilController driver{sim::SimConfig{}};
  sim::SimSnapshot s = snapshot(1, 15.0);
  s.agents = {car(1, 25.0, 1, 10.0), car(2, 20.0, 0, 10.0), car(3, -8.0, 2, 20.0)};
  CycleRecord record;
  const sim::EgoCommand c = driver.plan(s, record, false);
  EXPECT_EQ(record.behavior, "keep");
  EXPECT_EQ(c.target_lane, 1);
}

TEST(IdmMobilController, GivesUpWhenACarAheadHeadsForTheSameLane) {
  // Changing left into lane 2; then a car 6 m ahead in lane 3 turns towards lane 2 (course
  // -0.3 rad), closer than the desired gap: the change ends, the ego steers back to lane 1. The
  // same car driving straight, or turning away (to lane 4), changes nothing.
  const auto run = [](double other_heading) {
    IdmMobilController driver{sim::SimConfig{}};
    sim::SimSnapshot s = snapshot(1, 15.0);
    s.agents = {car(1, 25.0, 1, 10.0), car(2, 20.0, 0, 10.0)};
    CycleRecord record;
    (void)driver.plan(s, record, false);
    EXPECT_EQ(record.behavior, "left");
    s.step = 1;
    s.ego.state.y = 4.5;
    s.ego.state.heading = 0.1;
    sim::PerceivedVehicle other = car(3, 6.0, 3, 15.0);
    other.state.heading = other_heading;
    s.agents.push_back(other);
    const sim::EgoCommand c = driver.plan(s, record, false);
    return std::make_pair(record.behavior, c);
  };
  const auto [aborted, back] = run(-0.3);
  EXPECT_EQ(aborted, "keep");
  EXPECT_EQ(back.target_lane, 1);
  EXPECT_LT(back.steering, 0.0);  // towards lane 1's centre at y = 4, below the ego
  EXPECT_EQ(run(0.0).first, "left");
  EXPECT_EQ(run(0.3).first, "left");
}

TEST(IdmMobilController, DecidesOncePerDecisionPeriod) {
  // Blocked at step 0 (keep), the left lane frees up at step 1: the next decision waits for
  // step decision_steps() = 5 (1 s at 5 Hz).
  const sim::SimConfig config;
  ASSERT_EQ(config.decision_steps(), 5);
  IdmMobilController driver{config};
  sim::SimSnapshot s = snapshot(1, 15.0);
  s.agents = {car(1, 25.0, 1, 10.0), car(2, 20.0, 0, 10.0), car(3, -8.0, 2, 20.0)};
  CycleRecord record;
  (void)driver.plan(s, record, false);
  EXPECT_EQ(record.behavior, "keep");
  s.agents.pop_back();
  for (long step = 1; step < 5; ++step) {
    s.step = step;
    (void)driver.plan(s, record, false);
    EXPECT_EQ(record.behavior, "keep") << step;
  }
  s.step = 5;
  (void)driver.plan(s, record, false);
  EXPECT_EQ(record.behavior, "left");
}

TEST(IdmMobilController, SeededRunsThroughTheRunner) {
  // Driver::kIdmMobil in run_many: 60 s, 2 seeds; same seeds, same runs; the ego drives and
  // changes lanes, and summary.json names the driver.
  ClosedLoopConfig config;
  config.minutes = 1.0;
  config.episode_log = false;
  config.driver = Driver::kIdmMobil;
  const auto a = run_many(config, 3, 2, 2);
  const auto b = run_many(config, 3, 2, 1);
  ASSERT_EQ(a.size(), 2u);
  int lane_changes = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].metrics.completed);
    EXPECT_GT(a[i].metrics.mean_speed, 12.0);
    EXPECT_EQ(a[i].metrics.distance, b[i].metrics.distance);
    EXPECT_EQ(a[i].v_lat, b[i].v_lat);
    lane_changes += a[i].metrics.lane_changes;
  }
  EXPECT_GT(lane_changes, 0);
  EXPECT_NE(summary_json(config, a, false).find("\"driver\": \"idm-mobil\""), std::string::npos);
  EXPECT_EQ(parse_driver("idm-mobil"), Driver::kIdmMobil);
  EXPECT_EQ(parse_driver("planner"), Driver::kPlanner);
  EXPECT_FALSE(parse_driver("idm"));
}

}  // namespace
}  // namespace asvp::eval
