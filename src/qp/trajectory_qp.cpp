/// @file trajectory_qp.cpp
/// The QP of one axis over a corridor (paper III-D, method-notes 5).
///
/// Variables: the 6 actual position control points c_{i,0..5} of every segment i (c = dT * p of
/// the paper), segment after segment. Every derivative row comes from derivative_map(); every
/// integral term is D_r' G D_r * dT with G = bernstein_gram(5 - r).

#include "asvp/trajectory_qp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "asvp/bezier.hpp"
#include "qp/axis_qp_builder.hpp"

namespace asvp {
namespace {

constexpr int kCp = kBezierControlPoints;

/// Relative margin added to a widened bound. The recovery reference attains the widened bounds
/// at the knots, so without a margin the feasible set would be a single degenerate point in
/// those directions; 1e-9 proved too little for the dual active-set solver (it failed on about
/// one in eight reach-bounded corridors with v0 > v_max that CLP solved), 1e-7 and more solved
/// all of them.
constexpr double kWidenMargin = 1e-6;

double widen_up(double value) { return value + kWidenMargin * std::max(1.0, std::abs(value)); }
double widen_down(double value) { return value - kWidenMargin * std::max(1.0, std::abs(value)); }

/// Pulls the regulariser towards a neutral trajectory instead of towards position 0: with
/// hessian_regularizer * I alone, 0.5 reg |x|^2 drags every s control point back to the ego's
/// position (s = 0), which, when the objective leaves the speed free (the jerk-only ablation,
/// STV), made the planner decelerate every cycle to a standstill. The neutral trajectory is
/// the constant-speed extrapolation on s and the initial lateral position on d, so
/// 0.5 reg |x - r|^2 adds g -= reg r (the constant is dropped).
void add_regularizer_reference(Axis axis, const Corridor& corridor, const AxisState& initial,
                               double regularizer, Eigen::VectorXd& gradient) {
  if (regularizer == 0.0) {
    return;
  }
  const double t0 = corridor.segments.front().lt;
  const double speed = axis == Axis::kS ? initial.velocity : 0.0;
  for (std::size_t i = 0; i < corridor.segments.size(); ++i) {
    const double lt = corridor.segments[i].lt;
    const double h = corridor.segments[i].ut - lt;
    for (int k = 0; k < kCp; ++k) {
      const double t = (lt - t0) + h * static_cast<double>(k) / static_cast<double>(kCp - 1);
      gradient(kCp * static_cast<Eigen::Index>(i) + k) -=
          regularizer * (initial.position + speed * t);
    }
  }
}

/// Normal limits of an axis from the parameters.
SegmentLimits normal_limits(Axis axis, const PlannerParams& params) {
  if (axis == Axis::kS) {
    return {{params.v_min, params.v_max},
            {-params.a_s_max, params.a_s_max},
            {-params.j_s_max, params.j_s_max}};
  }
  return {{-params.v_d_max, params.v_d_max},
          {-params.a_d_max, params.a_d_max},
          {-params.j_d_max, params.j_d_max}};
}

/// Quartic Bernstein control points of the velocity v + a tau + j tau^2 / 2 on [0, h] of a
/// constant-jerk piece: the piece's position (origin 0) as quintic control points, mapped by
/// derivative_map(1, h). Position monomials in x = tau / h: m1 = v h, m2 = a h^2 / 2,
/// m3 = j h^3 / 6; Bernstein coefficient k = sum_i C(k, i) / C(5, i) m_i.
Eigen::VectorXd constant_jerk_velocity_points(double v, double a, double j, double h) {
  const std::array<double, 4> m{0.0, v * h, a * h * h / 2.0, j * h * h * h / 6.0};
  // C(k, i) / C(5, i) for i = 0..3.
  Eigen::Matrix<double, kCp, 1> c;
  for (int k = 0; k < kCp; ++k) {
    double sum = 0.0;
    double ck_i = 1.0;  // C(k, i)
    double c5_i = 1.0;  // C(5, i)
    for (int i = 0; i <= std::min(k, 3); ++i) {
      sum += ck_i / c5_i * m[static_cast<std::size_t>(i)];
      ck_i = ck_i * static_cast<double>(k - i) / static_cast<double>(i + 1);
      c5_i = c5_i * static_cast<double>(5 - i) / static_cast<double>(i + 1);
    }
    c(k) = sum;
  }
  return derivative_map(1, h) * c;
}

/// Widens one velocity side along the knot-aligned fastest-return reference from (v0, a0).
/// `down` = true: the reference lowers the speed (for the upper bound); false: raises it.
void widen_velocity_side(bool down, const std::vector<double>& knots, double v0, double a0,
                         double a_max, double j_max, std::vector<SegmentLimits>& limits) {
  const std::size_t n = limits.size();
  double v = v0;
  double a = a0;
  for (std::size_t i = 0; i < n; ++i) {
    Interval& bound = limits[i].velocity;
    const bool back_inside = down ? (v <= bound.hi && a <= 0.0) : (v >= bound.lo && a >= 0.0);
    if (back_inside) {
      return;
    }
    const double h = knots[i + 1] - knots[i];
    // Constant jerk on the segment, moving the acceleration towards -a_max (down) / +a_max (up)
    // as fast as the jerk limit allows and landing on it when it is reached within the segment.
    const double target = down ? -a_max : a_max;
    const double jerk = std::clamp((target - a) / h, -j_max, j_max);
    const Eigen::VectorXd points = constant_jerk_velocity_points(v, a, jerk, h);
    if (down) {
      const double peak = points.maxCoeff();
      if (peak > bound.hi) {
        bound.hi = widen_up(peak);
      }
    } else {
      const double low = points.minCoeff();
      if (low < bound.lo) {
        bound.lo = widen_down(low);
      }
    }
    v += a * h + jerk * h * h / 2.0;
    a += jerk * h;
  }
}

/// A problem that QpProblem::check() rejects (for arguments outside the preconditions).
QpProblem invalid_problem() {
  QpProblem problem;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  problem.hessian = Eigen::MatrixXd::Constant(1, 1, nan);
  problem.gradient = Eigen::VectorXd::Constant(1, nan);
  problem.eq_matrix = Eigen::MatrixXd::Zero(0, 1);
  problem.eq_rhs = Eigen::VectorXd::Zero(0);
  problem.in_matrix = Eigen::MatrixXd::Zero(0, 1);
  problem.in_lower = Eigen::VectorXd::Zero(0);
  problem.in_upper = Eigen::VectorXd::Zero(0);
  return problem;
}

}  // namespace

std::vector<double> corridor_knots(const Corridor& corridor) {
  std::vector<double> knots;
  if (corridor.segments.empty()) {
    return knots;
  }
  knots.reserve(corridor.segments.size() + 1);
  for (const CorridorSegment& segment : corridor.segments) {
    knots.push_back(segment.lt);
  }
  knots.push_back(corridor.segments.back().ut);
  return knots;
}

std::vector<SegmentLimits> axis_limits(Axis axis, const std::vector<double>& knots, double v0,
                                       double a0, const PlannerParams& params) {
  std::vector<SegmentLimits> limits;
  detail::axis_limits_into(axis, knots, v0, a0, params, limits);
  return limits;
}

void detail::axis_limits_into(Axis axis, const std::vector<double>& knots, double v0, double a0,
                              const PlannerParams& params, std::vector<SegmentLimits>& limits) {
  limits.clear();
  if (knots.size() < 2) {
    return;
  }
  const std::size_t n = knots.size() - 1;
  const SegmentLimits normal = normal_limits(axis, params);
  limits.assign(n, normal);
  const double a_max = normal.acceleration.hi;
  const double j_max = normal.jerk.hi;
  bool usable = std::isfinite(v0) && std::isfinite(a0) && std::isfinite(a_max) &&
                std::isfinite(j_max) && a_max > 0.0 && j_max > 0.0;
  for (std::size_t i = 0; usable && i < n; ++i) {
    usable = std::isfinite(knots[i]) && std::isfinite(knots[i + 1]) && knots[i + 1] > knots[i];
  }
  if (!usable) {
    return;
  }

  // Acceleration: the envelope a0 -/+ j_max (t - t0) of the fastest return, at each segment
  // start (the envelope is monotone, so its value at lt_i bounds the whole segment).
  const double t0 = knots.front();
  for (std::size_t i = 0; i < n; ++i) {
    const double elapsed = knots[i] - t0;
    if (a0 > a_max) {
      const double envelope = a0 - j_max * elapsed;
      if (envelope > a_max) {
        limits[i].acceleration.hi = widen_up(envelope);
      }
    } else if (a0 < -a_max) {
      const double envelope = a0 + j_max * elapsed;
      if (envelope < -a_max) {
        limits[i].acceleration.lo = widen_down(envelope);
      }
    }
  }

  // Velocity: both sides along their knot-aligned fastest-return references.
  widen_velocity_side(true, knots, v0, a0, a_max, j_max, limits);
  widen_velocity_side(false, knots, v0, a0, a_max, j_max, limits);
}

QpProblem build_axis_qp(Axis axis, const Corridor& corridor, const AxisState& initial,
                        const std::vector<SegmentLimits>& limits, const PlannerParams& params) {
  const std::size_t n = corridor.segments.size();
  bool valid = n > 0 && limits.size() == n && std::isfinite(initial.position) &&
               std::isfinite(initial.velocity) && std::isfinite(initial.accel);
  for (std::size_t i = 0; valid && i < n; ++i) {
    const double h = corridor.segments[i].ut - corridor.segments[i].lt;
    valid = std::isfinite(h) && h > 0.0;
  }
  if (!valid) {
    return invalid_problem();
  }

  const int segments = static_cast<int>(n);
  const int variables = kCp * segments;
  const std::vector<double> weights = params.effective_weights();
  const auto weight = [&weights](std::size_t k) { return k < weights.size() ? weights[k] : 0.0; };
  const double w_jerk = weight(0);
  const double w_end_pos = weight(1);
  const double w_end_vel = weight(2);
  const double w_lat_vel = axis == Axis::kD ? weight(3) : 0.0;
  const double w_lon_acc = axis == Axis::kS ? weight(4) : 0.0;
  const bool hard_front = axis == Axis::kS && params.front_agent == FrontAgentMode::kHardDistance;

  const Eigen::MatrixXd gram_jerk = bernstein_gram(kBezierDegree - 3);
  const Eigen::MatrixXd gram_acc = bernstein_gram(kBezierDegree - 2);
  const Eigen::MatrixXd gram_vel = bernstein_gram(kBezierDegree - 1);

  QpProblem problem;
  problem.hessian = Eigen::MatrixXd::Zero(variables, variables);
  problem.gradient = Eigen::VectorXd::Zero(variables);
  problem.eq_matrix = Eigen::MatrixXd::Zero(3 * segments, variables);
  problem.eq_rhs = Eigen::VectorXd::Zero(3 * segments);
  const int rows_per_segment = kCp + (kCp - 1) + (kCp - 2) + (kCp - 3);
  problem.in_matrix = Eigen::MatrixXd::Zero(rows_per_segment * segments, variables);
  problem.in_lower = Eigen::VectorXd::Zero(rows_per_segment * segments);
  problem.in_upper = Eigen::VectorXd::Zero(rows_per_segment * segments);

  // Derivative maps of every segment, orders 0..3.
  std::vector<std::array<Eigen::MatrixXd, 4>> maps(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double h = corridor.segments[i].ut - corridor.segments[i].lt;
    for (int r = 0; r < 4; ++r) {
      maps[i][static_cast<std::size_t>(r)] = derivative_map(r, h);
    }
  }

  // ---- equalities: initial value, velocity, acceleration; C2 at every joint.
  int eq = 0;
  const std::array<double, 3> initial_values{initial.position, initial.velocity, initial.accel};
  for (std::size_t r = 0; r < 3; ++r) {
    problem.eq_matrix.block(eq, 0, 1, kCp) = maps[0][r].row(0);
    problem.eq_rhs(eq) = initial_values[r];
    ++eq;
  }
  for (int i = 0; i + 1 < segments; ++i) {
    const auto left = static_cast<std::size_t>(i);
    for (std::size_t r = 0; r < 3; ++r) {
      const Eigen::MatrixXd& end_map = maps[left][r];
      problem.eq_matrix.block(eq, kCp * i, 1, kCp) = end_map.row(end_map.rows() - 1);
      problem.eq_matrix.block(eq, kCp * (i + 1), 1, kCp) = -maps[left + 1][r].row(0);
      problem.eq_rhs(eq) = 0.0;
      ++eq;
    }
  }

  // ---- inequalities: position control points in the corridor, derivative control points in
  // the limits; per segment 6 position, 5 velocity, 4 acceleration and 3 jerk rows.
  int in = 0;
  for (int i = 0; i < segments; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const CorridorSegment& segment = corridor.segments[si];
    const SegmentLimits& limit = limits[si];
    Interval position = axis == Axis::kS ? segment.s : segment.d;
    if (hard_front && std::isfinite(segment.hard_front_limit)) {
      position.hi = std::min(position.hi, segment.hard_front_limit);
    }
    const std::array<Interval, 4> bounds{position, limit.velocity, limit.acceleration,
                                         limit.jerk};
    for (std::size_t r = 0; r < 4; ++r) {
      const Eigen::MatrixXd& map = maps[si][r];
      for (Eigen::Index k = 0; k < map.rows(); ++k) {
        problem.in_matrix.block(in, kCp * i, 1, kCp) = map.row(k);
        problem.in_lower(in) = bounds[r].lo;
        problem.in_upper(in) = bounds[r].hi;
        ++in;
      }
    }
  }

  // ---- objective: the sum of quadratic forms x'Qx + q'x (+ constant); H = 2 Q + reg I, g = q.
  for (int i = 0; i < segments; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const CorridorSegment& segment = corridor.segments[si];
    const double h = segment.ut - segment.lt;
    const Eigen::MatrixXd& d1 = maps[si][1];
    const Eigen::MatrixXd& d2 = maps[si][2];
    const Eigen::MatrixXd& d3 = maps[si][3];
    Eigen::Matrix<double, kCp, kCp> quad = Eigen::Matrix<double, kCp, kCp>::Zero();
    Eigen::Matrix<double, kCp, 1> lin = Eigen::Matrix<double, kCp, 1>::Zero();
    if (w_jerk != 0.0) {
      quad += w_jerk * h * (d3.transpose() * gram_jerk * d3);
    }
    if (w_lat_vel != 0.0) {
      quad += w_lat_vel * h * (d1.transpose() * gram_vel * d1);
    }
    if (w_lon_acc != 0.0) {
      quad += w_lon_acc * h * (d2.transpose() * gram_acc * d2);
    }
    if (w_end_pos != 0.0) {
      const double alpha = axis == Axis::kS ? segment.alpha_s : segment.alpha_d;
      quad(kCp - 1, kCp - 1) += w_end_pos;
      lin(kCp - 1) += -2.0 * w_end_pos * alpha;
    }
    if (w_end_vel != 0.0) {
      const double beta = axis == Axis::kS ? segment.beta_s : segment.beta_d;
      const Eigen::Matrix<double, kCp, 1> end_velocity = d1.row(d1.rows() - 1).transpose();
      quad += w_end_vel * (end_velocity * end_velocity.transpose());
      lin += -2.0 * w_end_vel * beta * end_velocity;
    }
    problem.hessian.block(kCp * i, kCp * i, kCp, kCp) += 2.0 * quad;
    problem.gradient.segment(kCp * i, kCp) += lin;
  }
  problem.hessian.diagonal().array() += params.hessian_regularizer;
  add_regularizer_reference(axis, corridor, initial, params.hessian_regularizer,
                            problem.gradient);
  // Exact symmetry for the solvers (the blocks are symmetric up to rounding).
  const Eigen::MatrixXd symmetric = 0.5 * (problem.hessian + problem.hessian.transpose());
  problem.hessian = symmetric;
  return problem;
}

// ---------------------------------------------------------------------------------------------

namespace detail {

const QpProblem& AxisQpBuilder::build(Axis axis, const Corridor& corridor, const AxisState& initial,
                                      const std::vector<SegmentLimits>& limits,
                                      const PlannerParams& params) {
  // build_axis_qp()'s preconditions; outside them, its own (invalid) problem.
  const std::size_t n = corridor.segments.size();
  bool valid = n > 0 && limits.size() == n && std::isfinite(initial.position) &&
               std::isfinite(initial.velocity) && std::isfinite(initial.accel);
  for (std::size_t i = 0; valid && i < n; ++i) {
    const double h = corridor.segments[i].ut - corridor.segments[i].lt;
    valid = std::isfinite(h) && h > 0.0;
  }
  if (!valid) {
    fallback_ = build_axis_qp(axis, corridor, initial, limits, params);
    return fallback_;
  }
  auto& by_length = entries_[static_cast<std::size_t>(axis)];
  if (by_length.size() <= n) {
    by_length.resize(n + 1);
  }
  Entry& entry = by_length[n];
  const std::array<double, 6> weights{params.w_jerk,    params.w_end_pos,
                                      params.w_end_vel, params.w_lat_vel,
                                      params.w_lon_acc, params.hessian_regularizer};
  const int mode = static_cast<int>(params.objective);
  bool same = entry.filled && entry.weights == weights && entry.mode == mode &&
              entry.durations.size() == n;
  for (std::size_t i = 0; same && i < n; ++i) {
    same = entry.durations[i] == corridor.segments[i].ut - corridor.segments[i].lt;
  }
  if (!same) {
    // The matrices are build_axis_qp()'s own; remember what they were built for.
    entry.problem = build_axis_qp(axis, corridor, initial, limits, params);
    entry.durations.resize(n);
    entry.end_velocity.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double h = corridor.segments[i].ut - corridor.segments[i].lt;
      entry.durations[i] = h;
      const Eigen::MatrixXd d1 = derivative_map(1, h);
      entry.end_velocity[i] = d1.row(d1.rows() - 1).transpose();
    }
    const std::vector<double> effective = params.effective_weights();
    entry.w_end_pos = effective.size() > 1 ? effective[1] : 0.0;
    entry.w_end_vel = effective.size() > 2 ? effective[2] : 0.0;
    entry.weights = weights;
    entry.mode = mode;
    entry.filled = true;
    return entry.problem;
  }

  // Only the vectors change, computed with build_axis_qp()'s arithmetic.
  QpProblem& problem = entry.problem;
  const int segments = static_cast<int>(n);
  const bool hard_front = axis == Axis::kS && params.front_agent == FrontAgentMode::kHardDistance;

  problem.eq_rhs.setZero();
  problem.eq_rhs(0) = initial.position;
  problem.eq_rhs(1) = initial.velocity;
  problem.eq_rhs(2) = initial.accel;

  int in = 0;
  for (int i = 0; i < segments; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const CorridorSegment& segment = corridor.segments[si];
    const SegmentLimits& limit = limits[si];
    Interval position = axis == Axis::kS ? segment.s : segment.d;
    if (hard_front && std::isfinite(segment.hard_front_limit)) {
      position.hi = std::min(position.hi, segment.hard_front_limit);
    }
    const std::array<Interval, 4> bounds{position, limit.velocity, limit.acceleration,
                                         limit.jerk};
    for (std::size_t r = 0; r < 4; ++r) {
      for (int k = 0; k < kCp - static_cast<int>(r); ++k) {
        problem.in_lower(in) = bounds[r].lo;
        problem.in_upper(in) = bounds[r].hi;
        ++in;
      }
    }
  }

  problem.gradient.setZero();
  for (int i = 0; i < segments; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const CorridorSegment& segment = corridor.segments[si];
    Eigen::Matrix<double, kCp, 1> lin = Eigen::Matrix<double, kCp, 1>::Zero();
    if (entry.w_end_pos != 0.0) {
      const double alpha = axis == Axis::kS ? segment.alpha_s : segment.alpha_d;
      lin(kCp - 1) += -2.0 * entry.w_end_pos * alpha;
    }
    if (entry.w_end_vel != 0.0) {
      const double beta = axis == Axis::kS ? segment.beta_s : segment.beta_d;
      lin += -2.0 * entry.w_end_vel * beta * entry.end_velocity[si];
    }
    problem.gradient.segment(kCp * i, kCp) += lin;
  }
  add_regularizer_reference(axis, corridor, initial, params.hessian_regularizer,
                            problem.gradient);
  return problem;
}

}  // namespace detail

}  // namespace asvp
