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

/// Per-segment limits of an axis. Normally the parameter limits (s: v in [v_min, v_max],
/// a in +-a_s_max, jerk in +-j_s_max; d: v +-v_d_max, a +-a_d_max, jerk +-j_d_max). Where the
/// initial state forces the trajectory outside them, the bound on that side is widened for the
/// first segments to the fastest return permitted by the acceleration / jerk limits
/// (method-notes 5), so the QP stays feasible and the trajectory comes back inside as fast as
/// allowed. Exactly (t measured from knots.front(), lt_i the start of segment i):
/// - Acceleration: for a0 > a_max the upper bound of segment i is max(a_max, a0 - j_max lt_i)
///   (mirrored, a0 + j_max lt_i, for a0 < -a_max). The envelope decreases, so its value at lt_i
///   bounds the whole segment, and a0 - j_max t is itself a feasible acceleration.
/// - Velocity, upper side: a recovery reference from (v0, a0) with one constant jerk per
///   segment, jerk = clamp((-a_max - a(lt_i)) / dT_i, -j_max, j_max) (the acceleration moves to
///   -a_max as fast as allowed and stays there), run while v(lt_i) > upper limit or
///   a(lt_i) > 0. Each such segment's upper bound is max(limit, largest velocity control point
///   of the reference on that segment) -- for a decreasing reference its speed at lt_i. Lower
///   side mirrored (towards +a_max, while v < lower limit or a < 0). This also widens when v0
///   lies inside but a0 makes leaving unavoidable (v0 near v_max with a0 > 0, or slow with hard
///   braking). The reference switches jerk only at knots because the continuous-time optimum,
///   switching inside a segment, cannot be followed by a quintic segment exactly: bounds taken
///   from it would leave the QP infeasible by a hair at the knots. Every widened bound is
///   attained by the reference, so the limits are feasible by construction, and the QP brakes
///   at the knots at least as fast as the reference.
/// - Every widened bound gets a margin of 1e-6 * max(1, |bound|) (a smaller one leaves the
///   knot constraints degenerate for the active-set solver); jerk bounds never widen.
/// Non-finite v0 / a0 or knots that are not increasing give the normal limits; fewer than two
/// knots give no segments.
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
/// Variables: the 6 position control points of every segment (actual positions, the paper's
/// dT * p). Equalities (3 n rows): c_{0,0} = position, first velocity / acceleration control
/// point = velocity / accel, then for every joint value, first and second derivative of the
/// end of segment i = those of the start of i + 1. Inequalities (18 rows per segment): the 6
/// position control points in the corridor box (s also <= hard_front_limit with
/// FrontAgentMode::kHardDistance when finite), the 5 velocity, 4 acceleration and 3 jerk
/// control points in `limits`. Objective (weights params.effective_weights()): w0 int jerk^2
/// + w1 (end position - alpha)^2 + w2 (end velocity - beta)^2 + w3 int d_dot^2 (d only)
/// + w4 int s_ddot^2 (s only) over every segment, in real time; H = 2 * that quadratic form
/// + hessian_regularizer * I, g its linear part (the constant sum of w1 alpha^2 + w2 beta^2
/// is dropped). The regulariser is centred on a neutral trajectory, not on 0: g also holds
/// -hessian_regularizer * r with r the control points of the constant-speed extrapolation
/// (s: position + velocity * t) or of the held initial position (d), so that an objective
/// that leaves the speed free (jerk only) keeps it instead of braking towards position 0. Arguments outside the preconditions (no segments, limits.size() != segments,
/// a segment without positive duration, a non-finite initial state) give a problem that
/// QpProblem::check() rejects.
[[nodiscard]] QpProblem build_axis_qp(Axis axis, const Corridor& corridor, const AxisState& initial,
                                      const std::vector<SegmentLimits>& limits,
                                      const PlannerParams& params);

/// Knots of a corridor: lt of every segment and ut of the last.
[[nodiscard]] std::vector<double> corridor_knots(const Corridor& corridor);

}  // namespace asvp
