#include "feedforward.hpp"

#include <algorithm>
#include <cmath>

#include "asvp/verification.hpp"

namespace asvp::eval::detail {

namespace {
/// A planned speed below this counts as standing still [m/s]: the emergency stop holds exactly
/// 0, a QP stop ends within rounding of it.
constexpr double kStandstillSpeed = 1e-3;
}  // namespace

FeedForwardCommand feedforward_command(const Trajectory& plan, double feedforward_time, double wheelbase) {
  const double t = std::min(feedforward_time, plan.duration());
  const TrajectoryPoint ff = plan.at(t);
  FeedForwardCommand command;
  if (ff.cartesian_valid) {
    command.accel = ff.accel;
    command.steering = std::atan(wheelbase * ff.curvature);
  } else {
    command.accel = ff.s_ddot;
  }
  const double v_end = ff.cartesian_valid ? ff.speed : ff.s_dot;
  const TrajectoryPoint start = plan.at(0.0);
  const double v_start = start.cartesian_valid ? start.speed : start.s_dot;
  if (t > 0.0 && std::abs(v_end) < kStandstillSpeed && v_start > 0.0) {
    command.accel = std::min(command.accel, -v_start / t);
  }
  return command;
}

PlacedOrientation placed_orientation(const TrajectoryPoint& p, double previous) {
  if (p.speed < kFootprintHeadingMinSpeed) return {previous, 0.0};
  return {p.heading, p.curvature};
}

}  // namespace asvp::eval::detail
