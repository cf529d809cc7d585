/// @file emergency.cpp
/// Time-optimal constant-jerk stop of one axis and the emergency trajectory built from it.

#include "asvp/emergency.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "asvp/bezier.hpp"

namespace asvp {
namespace {

/// Knots closer than this are merged (a shorter piece would make its derivative control points
/// meaningless in floating point) [s].
constexpr double kKnotMerge = 1e-6;
/// Shortest emergency trajectory, so that one always exists [s].
constexpr double kMinDuration = 1e-3;
/// Most knot candidates: 0, the end, the horizon and the 4 phase ends of each axis.
constexpr std::size_t kMaxKnotCandidates = 11;

/// Position, velocity and acceleration of one axis.
struct AxisKinematics {
  double x = 0.0;
  double v = 0.0;
  double a = 0.0;
};

/// Advances a state by `dt` under constant jerk `j`.
AxisKinematics advance(const AxisKinematics& s, double j, double dt) {
  return {s.x + s.v * dt + s.a * dt * dt / 2.0 + j * dt * dt * dt / 6.0,
          s.v + s.a * dt + j * dt * dt / 2.0, s.a + j * dt};
}

/// The profile's state at time t >= 0 from `start`; at rest after the stop time.
AxisKinematics profile_state(const StopProfile& p, const AxisKinematics& start, double t) {
  AxisKinematics state = start;
  double remaining = std::max(0.0, t);
  for (int k = 0; k < 4; ++k) {
    const double d = p.durations[k];
    if (remaining <= d) {
      return advance(state, p.jerks[k], remaining);
    }
    state = advance(state, p.jerks[k], d);
    remaining -= d;
  }
  // At rest: speed and acceleration are zero by construction (up to rounding); make it exact.
  state.v = 0.0;
  state.a = 0.0;
  return state;
}

/// The jerk of the profile at time t (0 after the stop).
double profile_jerk(const StopProfile& p, double t) {
  double begin = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double end = begin + p.durations[k];
    if (t < end) {
      return p.jerks[k];
    }
    begin = end;
  }
  return 0.0;
}

/// Quintic control points (actual positions) of the cubic x0 + v tau + a tau^2/2 + j tau^3/6 on
/// [0, h]: monomials in u = tau / h, m = {x0, v h, a h^2 / 2, j h^3 / 6, 0, 0}, and the
/// Bernstein coefficients b_k = sum_{i <= k} C(k, i) / C(5, i) m_i.
std::array<double, kBezierControlPoints> cubic_to_quintic(const AxisKinematics& s, double j,
                                                           double h) {
  const std::array<double, 4> m{s.x, s.v * h, s.a * h * h / 2.0, j * h * h * h / 6.0};
  std::array<double, kBezierControlPoints> c{};
  for (int k = 0; k < kBezierControlPoints; ++k) {
    double sum = 0.0;
    double ck_i = 1.0;
    double c5_i = 1.0;
    for (int i = 0; i <= std::min(k, 3); ++i) {
      sum += ck_i / c5_i * m[static_cast<std::size_t>(i)];
      ck_i = ck_i * static_cast<double>(k - i) / static_cast<double>(i + 1);
      c5_i = c5_i * static_cast<double>(5 - i) / static_cast<double>(i + 1);
    }
    c[static_cast<std::size_t>(k)] = sum;
  }
  return c;
}

/// The stop of a positive-direction problem, i.e. one where bringing the acceleration to zero
/// as fast as possible leaves a non-negative speed v_r = v0 + a0 |a0| / (2 j_max): brake to the
/// peak deceleration a_p (phase 0), hold it (phase 1), release it to zero (phase 2).
StopProfile braking_profile(double v0, double a0, double a_max, double j_max) {
  StopProfile p;
  p.v0 = v0;
  p.a0 = a0;
  double peak = 0.0;  // a_p <= 0
  if (a0 < -a_max) {
    // Deceleration beyond the limit: it comes back to -a_max at full jerk (never held beyond).
    peak = -a_max;
  } else {
    // Triangular profile (no hold): v0 + (a0^2 - a_p^2) / (2J) - a_p^2 / (2J) = 0.
    peak = -std::sqrt(std::max(0.0, a0 * a0 / 2.0 + j_max * v0));
    peak = std::max(peak, -a_max);
  }
  const double first = std::abs(a0 - peak) / j_max;
  const double first_jerk = a0 > peak ? -j_max : (a0 < peak ? j_max : 0.0);
  const double last = -peak / j_max;
  const double dv_first = (a0 + peak) / 2.0 * first;
  const double dv_last = peak * last / 2.0;
  double hold = 0.0;
  if (peak < 0.0) {
    hold = std::max(0.0, (v0 + dv_first + dv_last) / -peak);
  }
  p.durations[0] = first;
  p.jerks[0] = first > 0.0 ? first_jerk : 0.0;
  p.durations[1] = hold;
  p.jerks[1] = 0.0;
  p.durations[2] = last;
  p.jerks[2] = last > 0.0 ? j_max : 0.0;
  return p;
}

}  // namespace

double emergency_lateral_decel(const PlannerParams& params) {
  return std::max(params.a_d_max, params.emergency_decel);
}

double emergency_lateral_jerk(const PlannerParams& params) {
  return std::max(params.j_d_max, params.emergency_jerk);
}

double stop_profile_peak_speed(const StopProfile& p, double t0, double t1) {
  const AxisKinematics start{0.0, p.v0, p.a0};
  double peak = std::max(std::abs(profile_state(p, start, t0).v), std::abs(profile_state(p, start, t1).v));
  // Inside [t0, t1] the speed (C1, piecewise quadratic) has its extrema where a = 0: within a
  // phase of non-zero jerk at tau = -a / j.
  AxisKinematics state = start;
  double begin = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double d = p.durations[k];
    const double j = p.jerks[k];
    if (j != 0.0) {
      const double tau = -state.a / j;
      if (tau >= 0.0 && tau <= d && begin + tau >= t0 && begin + tau <= t1) {
        peak = std::max(peak, std::abs(advance(state, j, tau).v));
      }
    }
    state = advance(state, j, d);
    begin += d;
  }
  return peak;
}

StopProfile stop_profile(double v0, double a0, double a_max, double j_max) {
  StopProfile p;
  p.v0 = v0;
  p.a0 = a0;
  if (!std::isfinite(v0) || !std::isfinite(a0) || !std::isfinite(a_max) ||
      !std::isfinite(j_max) || !(a_max > 0.0) || !(j_max > 0.0)) {
    return p;
  }
  // Speed left after releasing the acceleration as fast as possible decides the direction.
  const double residual = v0 + a0 * std::abs(a0) / (2.0 * j_max);
  if (residual >= 0.0) {
    return braking_profile(v0, a0, a_max, j_max);
  }
  StopProfile mirrored = braking_profile(-v0, -a0, a_max, j_max);
  mirrored.v0 = v0;
  mirrored.a0 = a0;
  for (double& jerk : mirrored.jerks) {
    jerk = -jerk;
  }
  return mirrored;
}

Trajectory emergency_trajectory(const FrenetState& initial,
                                std::shared_ptr<const ReferenceLine> reference, double horizon,
                                const PlannerParams& params) {
  Trajectory out;
  emergency_trajectory_into(initial, reference, horizon, params, out);
  return out;
}

void emergency_trajectory_into(const FrenetState& initial,
                               const std::shared_ptr<const ReferenceLine>& reference,
                               double horizon, const PlannerParams& params, Trajectory& out) {
  if (!std::isfinite(initial.s) || !std::isfinite(initial.s_dot) ||
      !std::isfinite(initial.s_ddot) || !std::isfinite(initial.d) ||
      !std::isfinite(initial.d_dot) || !std::isfinite(initial.d_ddot)) {
    out.clear();
    return;
  }
  const StopProfile lon =
      stop_profile(initial.s_dot, initial.s_ddot, params.emergency_decel, params.emergency_jerk);
  // The lateral speed is stopped with the emergency limits too (never softer than the lateral
  // comfort limits): within a_d_max / j_d_max a lane change given up at 1.3 m/s drifted
  // another metre sideways (0.9 m into the neighbour lane, fault soak seed 5004).
  const StopProfile lat =
      stop_profile(initial.d_dot, initial.d_ddot, emergency_lateral_decel(params), emergency_lateral_jerk(params));
  const AxisKinematics lon_start{initial.s, initial.s_dot, initial.s_ddot};
  const AxisKinematics lat_start{initial.d, initial.d_dot, initial.d_ddot};

  const double valid_horizon = std::isfinite(horizon) ? std::max(0.0, horizon) : 0.0;
  const double duration =
      std::max({valid_horizon, lon.stop_time(), lat.stop_time(), kMinDuration});

  // Knots: 0, every phase boundary of both axes and the horizon inside (0, duration), the end.
  // At most 0, the end, the horizon and 4 boundaries per axis: fixed arrays, no allocation.
  std::array<double, kMaxKnotCandidates> candidates{};
  std::size_t count = 0;
  candidates[count++] = 0.0;
  candidates[count++] = duration;
  if (valid_horizon > 0.0 && valid_horizon < duration) {
    candidates[count++] = valid_horizon;
  }
  for (const StopProfile* p : {&lon, &lat}) {
    double t = 0.0;
    for (double d : p->durations) {
      t += d;
      if (t > 0.0 && t < duration) {
        candidates[count++] = t;
      }
    }
  }
  std::sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(count));
  std::array<double, kMaxKnotCandidates> knots{};
  std::size_t knot_count = 1;
  knots[0] = 0.0;
  for (std::size_t c = 0; c < count; ++c) {
    if (candidates[c] - knots[knot_count - 1] > kKnotMerge) {
      knots[knot_count++] = candidates[c];
    }
  }
  // duration is the largest candidate (> kKnotMerge), so the last knot is it or within
  // kKnotMerge of it: end exactly at duration.
  if (knot_count < 2) {
    knots[knot_count++] = duration;
  }
  knots[knot_count - 1] = duration;

  const std::size_t pieces = knot_count - 1;
  std::array<double, kBezierControlPoints * (kMaxKnotCandidates - 1)> s_points{};
  std::array<double, kBezierControlPoints * (kMaxKnotCandidates - 1)> d_points{};
  for (std::size_t i = 0; i < pieces; ++i) {
    const double begin = knots[i];
    const double h = knots[i + 1] - begin;
    const double middle = begin + h / 2.0;
    const auto s_piece = cubic_to_quintic(profile_state(lon, lon_start, begin),
                                          profile_jerk(lon, middle), h);
    const auto d_piece = cubic_to_quintic(profile_state(lat, lat_start, begin),
                                          profile_jerk(lat, middle), h);
    std::copy(s_piece.begin(), s_piece.end(), s_points.begin() + static_cast<std::ptrdiff_t>(kBezierControlPoints * i));
    std::copy(d_piece.begin(), d_piece.end(), d_points.begin() + static_cast<std::ptrdiff_t>(kBezierControlPoints * i));
  }
  const std::size_t points = kBezierControlPoints * pieces;
  out.assign(std::span<const double>(knots.data(), knot_count),
             std::span<const double>(s_points.data(), points),
             std::span<const double>(d_points.data(), points), reference);
}

}  // namespace asvp
