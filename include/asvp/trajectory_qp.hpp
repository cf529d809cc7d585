#pragma once
/// @file trajectory_qp.hpp
/// The paper's QP for one axis (s or d) over a corridor: initial-state and C2 equalities,
/// corridor and v / a / jerk inequalities on control points, the five objective terms.
/// Variables: the 6 position control points of every segment, segment after segment.

#include <vector>

#include "asvp/corridor.hpp"
#include "asvp/frenet.hpp"
#include "asvp/interval.hpp"
#include "asvp/params.hpp"
#include "asvp/qp.hpp"

namespace asvp {

/// The two independent axes.
enum class Axis : int {
  kS = 0, ///< Longitudinal.
  kD = 1, ///< Lateral.
};

/// Bounds on the derivative control points of one segment.
struct SegmentLimits {
  Interval velocity;     ///< [m/s]
  Interval acceleration; ///< [m/s^2]
  Interval jerk;         ///< [m/s^3]
};

/// Per-segment limits of an axis. Normally the parameter limits; when the initial velocity or
/// acceleration lies outside them, the bound on that side is widened for the first segments
/// to the fastest return permitted by the acceleration / jerk limits (method-notes 5), so the
/// QP stays feasible and the trajectory comes back inside as fast as allowed.
[[nodiscard]] std::vector<SegmentLimits> axis_limits(Axis axis, const std::vector<double>& knots,
                                                     double v0, double a0,
                                                     const PlannerParams& params);

/// Initial value, speed and acceleration of an axis.
struct AxisState {
  double position = 0.0; ///< [m]
  double velocity = 0.0; ///< [m/s]
  double accel = 0.0;    ///< [m/s^2]
};

/// The QP of one axis. `limits` as returned by axis_limits() for the corridor's knots.
[[nodiscard]] QpProblem build_axis_qp(Axis axis, const Corridor& corridor, const AxisState& initial,
                                      const std::vector<SegmentLimits>& limits,
                                      const PlannerParams& params);

/// Knots of a corridor: lt of every segment and ut of the last.
[[nodiscard]] std::vector<double> corridor_knots(const Corridor& corridor);

}  // namespace asvp
