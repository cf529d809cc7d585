#pragma once
// The feed-forward controller shared by the closed-loop runner and the open-loop replay's
// bicycle option: acceleration and steering read from the plan at one look-ahead time.

#include "asvp/trajectory.hpp"

namespace asvp::eval::detail {

/// Command for a kinematic bicycle over the next control period.
struct FeedForwardCommand {
  double accel = 0.0;    ///< Longitudinal acceleration [m/s^2].
  double steering = 0.0; ///< Front-wheel angle [rad].
};

/// The paper's feed-forward: acceleration and steering atan(wheelbase * curvature) of the plan
/// at t = min(feedforward_time, duration). Where the Frenet -> Cartesian conversion failed
/// there, the longitudinal acceleration s_ddot and no steering.
/// One exception, because the plan's acceleration alone cannot hold a vehicle at rest: when the
/// plan stands still at the look-ahead time (an emergency stop completed within the period,
/// or a stop behind a blocked lane), the command is the deceleration that brings the plan's
/// initial speed to rest at that time. With the plan's a = 0 there, a kinematic ego keeps
/// whatever small speed it had when the stop began (e.g. 0.08 m/s) and creeps on forever into
/// the obstacle it stopped for (closed-loop seeds 11 and 1032, docs/results.md).
/// @pre feedforward_time > 0, wheelbase > 0.
[[nodiscard]] FeedForwardCommand feedforward_command(const Trajectory& plan, double feedforward_time,
                                                     double wheelbase);

/// Heading [rad] and curvature [1/m] of the ego that perfect tracking places on plan sample p.
struct PlacedOrientation {
  double heading = 0.0;
  double curvature = 0.0;
};

/// p's heading and curvature, or, where p is slower than kFootprintHeadingMinSpeed, the heading
/// `previous` (the ego's heading before the sample) and no curvature. A vehicle turns by
/// v * curvature, so near standstill it keeps its heading, while the plan's heading there is
/// the direction of a velocity of centimetres per second and its curvature the ratio of such
/// rounding (-1102 1/m seen): placed along them the footprint turned 0.14 rad in 0.1 s at
/// 0.07 m/s and touched a car passing beside (US-101 `15_1:v451:s0`, docs/results.md).
/// Verification checks a slow plan's footprint at the initial heading the same way.
[[nodiscard]] PlacedOrientation placed_orientation(const TrajectoryPoint& p, double previous);

}  // namespace asvp::eval::detail
