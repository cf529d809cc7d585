#pragma once
// Small builders of straight-road planning inputs for the planner tests.
#include <cmath>
#include <random>

#include "asvp/types.hpp"

namespace asvp::test {

inline constexpr double kLaneWidth = 3.5;

// A straight road of `lanes` lanes of `lane_width`; the ego in `ego_lane` at x = 0 with the
// given speed.
inline PlanningInput straight_input(int lanes, int ego_lane, double speed, double accel = 0.0,
                                    double lane_width = kLaneWidth) {
  PlanningInput in;
  in.road = Road::straight(lanes, lane_width);
  in.ego.cartesian = {0.0, lane_width * ego_lane, 0.0, speed, accel, 0.0};
  return in;
}

// `lane_width` must be the road's (straight_input's).
inline void add_agent(PlanningInput& in, int id, int lane, double s, double speed,
                      double length = 5.0, double width = 2.0, double d = 0.0,
                      double lane_width = kLaneWidth) {
  Agent a;
  a.id = id;
  a.x = s;
  a.y = lane_width * lane + d;
  a.speed = speed;
  a.length = length;
  a.width = width;
  a.lane = lane;
  in.agents.push_back(a);
}

// Dense traffic on a straight 4-lane road: `agents` agents within +-95 m of the ego.
inline PlanningInput dense_snapshot(std::mt19937_64& rng, int agents) {
  std::uniform_real_distribution<double> s_dist(-95.0, 95.0), v_dist(8.0, 20.0), ego_v(5.0, 20.0);
  std::uniform_int_distribution<int> lane_dist(0, 3);
  PlanningInput in = straight_input(4, lane_dist(rng), ego_v(rng));
  for (int k = 0; k < agents; ++k) {
    const int lane = lane_dist(rng);
    const double s = s_dist(rng);
    if (std::abs(s) < 7.0 && std::abs(kLaneWidth * lane - in.ego.cartesian.y) < 2.5) continue;
    add_agent(in, 1 + k, lane, s, v_dist(rng));
  }
  return in;
}

// A random traffic snapshot: 1-4 lanes, 0-25 agents, none overlapping the ego at t = 0.
inline PlanningInput random_snapshot(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> lanes_dist(1, 4), count_dist(0, 25);
  std::uniform_real_distribution<double> speed(0.0, 22.0), s_dist(-60.0, 120.0),
      d_dist(-0.6, 0.6), accel(-2.0, 2.0), len(3.5, 12.0), wid(1.6, 2.5), lat(-0.5, 0.5);
  const int lanes = lanes_dist(rng);
  const int ego_lane = std::uniform_int_distribution<int>(0, lanes - 1)(rng);
  PlanningInput in = straight_input(lanes, ego_lane, speed(rng), accel(rng));
  in.ego.cartesian.y += d_dist(rng);
  in.ego.cartesian.heading = lat(rng) * 0.1;
  const int count = count_dist(rng);
  for (int k = 0; k < count; ++k) {
    const int lane = std::uniform_int_distribution<int>(0, lanes - 1)(rng);
    const double s = s_dist(rng);
    const double length = len(rng);
    const double width = wid(rng);
    // Keep clear of the ego footprint at t = 0 (plus a margin).
    if (std::abs(s) < 0.5 * (4.88 + length) + 1.0 &&
        std::abs(kLaneWidth * lane - in.ego.cartesian.y) < 0.5 * (1.9 + width) + 0.3) {
      continue;
    }
    add_agent(in, 100 + k, lane, s, speed(rng), length, width, d_dist(rng) * 0.5);
  }
  if (std::bernoulli_distribution(0.3)(rng)) {
    in.desired_lane = std::uniform_int_distribution<int>(0, lanes - 1)(rng);
  }
  return in;
}

}  // namespace asvp::test
