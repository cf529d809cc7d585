#pragma once
// A simulated vehicle placed on a lane of the straight 4 m-lane road, shared by the closed-loop
// tests that build their scenes by hand.

#include "asvp/sim/simulator.hpp"

namespace asvp::eval::test {

/// Vehicle `id` at x [m] on the centre of `lane`, driving (and targeting) `speed` [m/s].
inline sim::SimVehicle vehicle(int id, double x, int lane, double speed, double length, double width) {
  sim::SimVehicle v;
  v.id = id;
  v.state.x = x;
  v.state.y = 4.0 * lane;
  v.state.speed = speed;
  v.target_speed = speed;
  v.length = length;
  v.width = width;
  v.lane = lane;
  v.target_lane = lane;
  v.geometry = sim::BicycleGeometry{length, 0.5 * length};
  return v;
}

}  // namespace asvp::eval::test
