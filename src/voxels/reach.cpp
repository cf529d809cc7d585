#include "asvp/reach.hpp"

#include <algorithm>
#include <cmath>

namespace asvp {

double braking_distance(double v0, double decel, double t) {
  v0 = std::max(v0, 0.0);
  if (t <= 0.0) return 0.0;
  const double t_stop = v0 / decel;
  if (t >= t_stop) return 0.5 * v0 * t_stop;
  return v0 * t - 0.5 * decel * t * t;
}

double accelerating_distance(double v0, double accel, double v_max, double t) {
  if (t <= 0.0) return 0.0;
  if (v0 >= v_max) return v0 * t;
  const double t_cap = (v_max - v0) / accel;
  if (t <= t_cap) return v0 * t + 0.5 * accel * t * t;
  return v0 * t_cap + 0.5 * accel * t_cap * t_cap + v_max * (t - t_cap);
}

namespace {

// Displacement and speed after time t of a ramp a(tau) = a0 - j tau (j > 0).
void ramp(double w0, double a0, double j, double t, double& x, double& w) {
  x = w0 * t + 0.5 * a0 * t * t - j * t * t * t / 6.0;
  w = w0 + a0 * t - 0.5 * j * t * t;
}

}  // namespace

double reach_displacement(double w0, double a0, double t, double a_max, double j_max, double cap) {
  if (t <= 0.0) return 0.0;
  // (1) The method's bound: full acceleration up to the cap.
  double ideal;
  if (a0 > a_max) {
    const double t1 = std::min(t, (a0 - a_max) / j_max);
    double x1, w1;
    ramp(w0, a0, j_max, t1, x1, w1);
    ideal = x1 + accelerating_distance(w1, a_max, std::max(cap, w1), t - t1);
  } else {
    ideal = accelerating_distance(w0, a_max, cap, t);
  }
  // (2) What the initial acceleration forces under the jerk limit.
  double forced = w0 * t;
  if (a0 > 0.0) {
    const double t1 = std::min(t, a0 / j_max);
    double x1, w1;
    ramp(w0, a0, j_max, t1, x1, w1);
    forced = x1 + w1 * (t - t1);
  }
  return std::max(ideal, forced);
}

Interval longitudinal_reach(double s0, double v0, double a0, double lt, double ut, double a_max,
                            double j_max, double v_min, double v_max) {
  return {s0 - reach_displacement(-v0, -a0, lt, a_max, j_max, -v_min),
          s0 + reach_displacement(v0, a0, ut, a_max, j_max, v_max)};
}

Interval lateral_reach(double d0, double d0_dot, double d0_ddot, double t, double a_max,
                       double j_max, double v_max) {
  return {d0 - reach_displacement(-d0_dot, -d0_ddot, t, a_max, j_max, v_max),
          d0 + reach_displacement(d0_dot, d0_ddot, t, a_max, j_max, v_max)};
}

}  // namespace asvp
