#include "asvp/sim/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace asvp::sim {

namespace {
// Wraps to (-pi, pi].
double wrap(double a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, two_pi);
  if (a <= 0.0) {
    a += two_pi;
  }
  return a - std::numbers::pi;
}
}  // namespace

double slip_angle(double steering, const BicycleGeometry& geometry) {
  return std::atan(geometry.rear_to_centre / geometry.wheelbase * std::tan(steering));
}

double path_curvature(double steering, const BicycleGeometry& geometry) {
  return std::tan(steering) * std::cos(slip_angle(steering, geometry)) / geometry.wheelbase;
}

VehicleState bicycle_step(const VehicleState& state, double accel, double steering, double dt,
                          const BicycleGeometry& geometry) {
  VehicleState next = state;
  next.accel = accel;
  next.steering = steering;
  next.slip = slip_angle(steering, geometry);

  const double v0 = std::max(state.speed, 0.0);
  double distance = 0.0;
  double v1 = v0 + accel * dt;
  if (v1 >= 0.0) {
    distance = v0 * dt + 0.5 * accel * dt * dt;
  } else {
    // Stops within the step: covers v0^2 / (2 |a|), then stands.
    distance = -v0 * v0 / (2.0 * accel);
    v1 = 0.0;
  }

  const double k = path_curvature(steering, geometry);
  next.curvature = k;
  const double course0 = state.heading + next.slip;
  const double turn = k * distance;
  if (std::abs(turn) < 1e-9) {
    // Straight (to second order in the turn angle: mid-course direction).
    const double mid = course0 + 0.5 * turn;
    next.x = state.x + distance * std::cos(mid);
    next.y = state.y + distance * std::sin(mid);
  } else {
    const double course1 = course0 + turn;
    next.x = state.x + (std::sin(course1) - std::sin(course0)) / k;
    next.y = state.y + (std::cos(course0) - std::cos(course1)) / k;
  }
  next.heading = wrap(state.heading + turn);
  next.speed = v1;
  return next;
}

}  // namespace asvp::sim
