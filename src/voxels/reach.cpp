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
  v0 = std::max(v0, 0.0);
  if (v0 >= v_max) return v0 * t;
  const double t_cap = (v_max - v0) / accel;
  if (t <= t_cap) return v0 * t + 0.5 * accel * t * t;
  return v0 * t_cap + 0.5 * accel * t_cap * t_cap + v_max * (t - t_cap);
}

Interval longitudinal_reach(double s0, double v0, double lt, double ut, double a_max,
                            double v_max) {
  return {s0 + braking_distance(v0, a_max, lt), s0 + accelerating_distance(v0, a_max, v_max, ut)};
}

namespace {

// Largest displacement in time t pushing towards +: start at speed w (may be negative or above
// the cap), accelerate at a towards +cap, then cruise. An initial speed above the cap is kept.
double max_displacement(double w, double t, double a, double cap) {
  if (t <= 0.0) return 0.0;
  if (w >= cap) return w * t;
  const double t_cap = (cap - w) / a;
  if (t <= t_cap) return w * t + 0.5 * a * t * t;
  return w * t_cap + 0.5 * a * t_cap * t_cap + cap * (t - t_cap);
}

}  // namespace

Interval lateral_reach(double d0, double d0_dot, double t, double a_max, double v_max) {
  return {d0 - max_displacement(-d0_dot, t, a_max, v_max),
          d0 + max_displacement(d0_dot, t, a_max, v_max)};
}

}  // namespace asvp
