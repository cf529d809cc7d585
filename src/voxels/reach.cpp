#include "asvp/reach.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

double forced_excursion(double w0, double a0, double t0, double t1, double a_max, double j_max,
                        double cap) {
  // Integrate the push with a jerk held constant over each step (exact cubic per step). Every
  // change of phase splits the step exactly and the peak is found where the speed crosses
  // zero, so the step length only bounds how far apart the evaluated points lie.
  constexpr double kStep = 0.1;
  double x = 0.0, v = w0, a = a0, t = 0.0;
  double best = -std::numeric_limits<double>::infinity();
  const auto consider = [&](double value) { best = std::max(best, value); };
  if (t0 <= 0.0) consider(0.0);
  // At most three target crossings per grid step; the bound only guards against chatter.
  const int max_steps = 4 * static_cast<int>(std::ceil(t1 / kStep)) + 16;
  for (int step = 0; t < t1 && step < max_steps; ++step) {
    const double h = std::min(kStep, t1 - t);
    // Ease off when the remaining ramp to zero acceleration would carry the speed past -cap
    // (or it already is past: an initial state beyond the limit); an initial acceleration
    // beyond -a_max decays to it.
    double jerk = 0.0;
    double a_target = a;
    if (v <= -cap + 1e-9 || (a < 0.0 && v - 0.5 * a * a / j_max <= -cap + 1e-9)) {
      if (a < 0.0) jerk = j_max;
      a_target = 0.0;
    } else if (a > -a_max) {
      jerk = -j_max;
      a_target = -a_max;
    } else if (a < -a_max) {
      jerk = j_max;
      a_target = -a_max;
    }
    // Split the step where the acceleration reaches its target.
    double hh = h;
    bool reaches_target = false;
    if (jerk != 0.0) {
      const double r = (a_target - a) / jerk;
      if (r >= 0.0 && r <= hh) {
        hh = std::max(r, 1e-12);
        reaches_target = true;
      }
    }
    // While pushing, split it where the ease-off has to begin.
    if (a_target != 0.0) {
      const auto late = [&](double r) {  // the ease-off would overshoot the cap from r on
        const double vr = v + a * r + 0.5 * jerk * r * r;
        const double ar = a + jerk * r;
        return ar < 0.0 && vr - 0.5 * ar * ar / j_max <= -cap + 1e-9;
      };
      if (late(hh)) {
        double lo = 0.0, hi = hh;
        for (int it = 0; it < 50; ++it) {
          const double mid = 0.5 * (lo + hi);
          (late(mid) ? hi : lo) = mid;
        }
        hh = std::max(hi, 1e-12);
        reaches_target = false;
      }
    }
    const double x1 = x + v * hh + 0.5 * a * hh * hh + jerk * hh * hh * hh / 6.0;
    const double v1 = v + a * hh + 0.5 * jerk * hh * hh;
    const double a1 = a + jerk * hh;
    // The position peaks where the speed crosses zero inside the step.
    if (t + hh > t0 && v > 0.0 && v1 < 0.0) {
      double lo = 0.0, hi = hh;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (v + a * mid + 0.5 * jerk * mid * mid > 0.0 ? lo : hi) = mid;
      }
      if (t + lo >= t0) consider(x + v * lo + 0.5 * a * lo * lo + jerk * lo * lo * lo / 6.0);
    }
    if (t < t0 && t + hh >= t0) {
      const double r = t0 - t;
      consider(x + v * r + 0.5 * a * r * r + jerk * r * r * r / 6.0);
    }
    x = x1;
    v = v1;
    a = reaches_target ? a_target : a1;
    t += hh;
    if (t >= t0) consider(x);
  }
  if (t1 <= 0.0) consider(0.0);
  return std::isfinite(best) ? best : 0.0;
}

}  // namespace asvp
