// Tests of the emergency stop (emergency.hpp) and of the Trajectory class (trajectory.hpp).
// Expected values: stop profiles computed by hand, time-optimality against a discretised
// feasibility problem solved by a QP solver, distances in closed form, continuity and limits
// checked on samples, Cartesian values on a straight reference line.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "asvp/bezier.hpp"
#include "asvp/emergency.hpp"
#include "asvp/frenet.hpp"
#include "asvp/params.hpp"
#include "asvp/qp.hpp"
#include "asvp/trajectory.hpp"

namespace asvp {
namespace {


/// Final speed and acceleration of a profile, by exact piecewise integration (test's own).
struct Final {
  double v;
  double a;
  double x;
};
Final integrate(const StopProfile& p) {
  double x = 0.0, v = p.v0, a = p.a0;
  for (int k = 0; k < 4; ++k) {
    const double t = p.durations[k];
    const double j = p.jerks[k];
    x += v * t + a * t * t / 2.0 + j * t * t * t / 6.0;
    v += a * t + j * t * t / 2.0;
    a += j * t;
  }
  return {v, a, x};
}

void expect_profile(const StopProfile& p, const std::array<double, 4>& durations,
                    const std::array<double, 4>& jerks) {
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(p.durations[k], durations[static_cast<std::size_t>(k)], 1e-12) << "phase " << k;
    if (durations[static_cast<std::size_t>(k)] > 0.0) {
      EXPECT_EQ(p.jerks[k], jerks[static_cast<std::size_t>(k)]) << "phase " << k;
    }
  }
}

TEST(EmergencyStopProfile, TrapezoidFromCruise) {
  // 15 m/s, a_max = j_max = 2: 1 s to -2, hold until 1 m/s is left (6.5 s), 1 s back to 0.
  const StopProfile p = stop_profile(15.0, 0.0, 2.0, 2.0);
  expect_profile(p, {1.0, 6.5, 1.0, 0.0}, {-2.0, 0.0, 2.0, 0.0});
  EXPECT_NEAR(p.stop_time(), 8.5, 1e-12);
  EXPECT_EQ(p.v0, 15.0);
  EXPECT_EQ(p.a0, 0.0);
}

TEST(EmergencyStopProfile, TriangularWhenLimitIsNeverReached) {
  // 1 m/s: j t^2 = v0 -> t = sqrt(0.5) per ramp, peak deceleration sqrt(2) < 2.
  const StopProfile p = stop_profile(1.0, 0.0, 2.0, 2.0);
  const double t = std::sqrt(0.5);
  expect_profile(p, {t, 0.0, t, 0.0}, {-2.0, 0.0, 2.0, 0.0});
  // Already braking with exactly the speed its release consumes: one ramp of 1 s.
  const StopProfile q = stop_profile(1.0, -2.0, 2.0, 2.0);
  EXPECT_NEAR(q.stop_time(), 1.0, 1e-12);
}

TEST(EmergencyStopProfile, AlreadyBraking) {
  // 10 m/s at -1: 0.5 s to -2 (loses 0.75), release loses 1, hold (10 - 1.75) / 2 = 4.125.
  const StopProfile p = stop_profile(10.0, -1.0, 2.0, 2.0);
  expect_profile(p, {0.5, 4.125, 1.0, 0.0}, {-2.0, 0.0, 2.0, 0.0});
}

TEST(EmergencyStopProfile, AccelerationBeyondLimit) {
  // Braking at -3 beyond a_max = 2: 0.5 s back to -2 (loses 1.25), release 1 s (loses 1),
  // hold (15 - 2.25) / 2 = 6.375.
  const StopProfile brake = stop_profile(15.0, -3.0, 2.0, 2.0);
  expect_profile(brake, {0.5, 6.375, 1.0, 0.0}, {2.0, 0.0, 2.0, 0.0});
  EXPECT_NEAR(brake.stop_time(), 7.875, 1e-12);
  // Accelerating at +3: 2.5 s down to -2 (gains 1.25), release 1 s, hold (10 + 0.25) / 2.
  const StopProfile accel = stop_profile(10.0, 3.0, 2.0, 2.0);
  expect_profile(accel, {2.5, 5.125, 1.0, 0.0}, {-2.0, 0.0, 2.0, 0.0});
}

TEST(EmergencyStopProfile, ZeroSpeedWithAcceleration) {
  // v0 = 0, a0 = 1: the speed rises by 0.25 while a comes down; triangular with peak
  // deceleration sqrt(a0^2 / 2) = 1/sqrt(2): ramps (1 + 1/sqrt 2) / 2 and (1/sqrt 2) / 2.
  const double r = 1.0 / std::sqrt(2.0);
  const StopProfile up = stop_profile(0.0, 1.0, 2.0, 2.0);
  expect_profile(up, {(1.0 + r) / 2.0, 0.0, r / 2.0, 0.0}, {-2.0, 0.0, 2.0, 0.0});
  // Mirror image.
  const StopProfile down = stop_profile(0.0, -1.0, 2.0, 2.0);
  expect_profile(down, {(1.0 + r) / 2.0, 0.0, r / 2.0, 0.0}, {2.0, 0.0, -2.0, 0.0});
  // At rest: nothing to do.
  EXPECT_EQ(stop_profile(0.0, 0.0, 2.0, 2.0).stop_time(), 0.0);
}

TEST(EmergencyStopProfile, SlowAndBrakingHardOvershootsThroughZero) {
  // 0.5 m/s at -2: releasing the brake takes 1 s and 1 m/s, so the speed must pass zero:
  // jerk +2 for 1.5 s (a to +1, v to -0.25), then -2 for 0.5 s.
  const StopProfile p = stop_profile(0.5, -2.0, 2.0, 2.0);
  expect_profile(p, {1.5, 0.0, 0.5, 0.0}, {2.0, 0.0, -2.0, 0.0});
}

TEST(EmergencyStopProfile, NegativeSpeedBySymmetry) {
  const StopProfile p = stop_profile(-15.0, 0.0, 2.0, 2.0);
  expect_profile(p, {1.0, 6.5, 1.0, 0.0}, {2.0, 0.0, -2.0, 0.0});
  const StopProfile q = stop_profile(-10.0, -3.0, 2.0, 2.0);
  expect_profile(q, {2.5, 5.125, 1.0, 0.0}, {2.0, 0.0, -2.0, 0.0});
}

TEST(EmergencyStopProfile, RandomStatesReachRestWithinLimits) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> speed(-25.0, 25.0);
  std::uniform_real_distribution<double> accel(-4.0, 4.0);
  std::uniform_real_distribution<double> limit(0.5, 4.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double v0 = trial % 10 == 0 ? 0.0 : speed(rng);
    const double a0 = accel(rng);
    const double a_max = limit(rng);
    const double j_max = limit(rng);
    const StopProfile p = stop_profile(v0, a0, a_max, j_max);
    const Final f = integrate(p);
    EXPECT_NEAR(f.v, 0.0, 1e-9 * std::max(1.0, std::abs(v0)));
    EXPECT_NEAR(f.a, 0.0, 1e-9);
    // Accelerations are piecewise linear: check them at the phase boundaries.
    double a = a0;
    double t = 0.0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(p.durations[k], 0.0);
      EXPECT_LE(std::abs(p.jerks[k]), j_max);
      a += p.jerks[k] * p.durations[k];
      t += p.durations[k];
      // Within the limit, or on the way back from an initial value beyond it at full jerk.
      const double envelope = std::max(a_max, std::abs(a0) - j_max * t);
      EXPECT_LE(std::abs(a), envelope + 1e-9) << "v0 " << v0 << " a0 " << a0;
    }
  }
}

/// Is there a piecewise-constant-jerk stop from (v0, a0) to rest within `horizon`, on a grid of
/// `steps` equal steps, with |j| <= j_max and a inside the limit (or its recovery envelope)?
/// Decided by a QP solver with a tiny objective (a linear feasibility problem).
bool discrete_stop_feasible(double v0, double a0, double a_max, double j_max, double horizon,
                            int steps) {
  const double dt = horizon / steps;
  const Eigen::Index n = steps;
  QpProblem qp;
  qp.hessian = 1e-6 * Eigen::MatrixXd::Identity(n, n);
  qp.gradient = Eigen::VectorXd::Zero(n);
  // a_k = a0 + dt sum_{m < k} j_m ; v_N = v0 + sum_k (a_k dt + j_k dt^2 / 2).
  qp.eq_matrix = Eigen::MatrixXd::Zero(2, n);
  qp.eq_rhs = Eigen::VectorXd::Zero(2);
  for (Eigen::Index k = 0; k < n; ++k) {
    qp.eq_matrix(0, k) = dt;                                                 // a_N
    qp.eq_matrix(1, k) = dt * dt * (static_cast<double>(n - 1 - k) + 0.5);  // v_N
  }
  qp.eq_rhs(0) = -a0;
  qp.eq_rhs(1) = -v0 - a0 * horizon;
  qp.in_matrix = Eigen::MatrixXd::Zero(2 * n, n);
  qp.in_lower = Eigen::VectorXd::Zero(2 * n);
  qp.in_upper = Eigen::VectorXd::Zero(2 * n);
  for (Eigen::Index k = 0; k < n; ++k) {
    qp.in_matrix(k, k) = 1.0;
    qp.in_lower(k) = -j_max;
    qp.in_upper(k) = j_max;
    // Acceleration after step k: a0 + dt sum_{m <= k} j_m.
    const Eigen::Index r = n + k;
    for (Eigen::Index m = 0; m <= k; ++m) {
      qp.in_matrix(r, m) = dt;
    }
    const double t = static_cast<double>(k + 1) * dt;
    qp.in_lower(r) = std::min(-a_max, a0 + j_max * t) - a0;
    qp.in_upper(r) = std::max(a_max, a0 - j_max * t) - a0;
  }
  const auto solver = make_qp_solver(QpBackend::kClp);
  const QpSolution s = solver->solve(qp);
  return s.status == QpStatus::kSolved && qp.max_violation(s.x) < 1e-7;
}

TEST(EmergencyStopProfile, TimeOptimalAgainstDiscretisedFeasibility) {
  // No stop (even one with free jerk switching on a fine grid) is 3 % faster; one that is
  // 3 % slower exists on the grid.
  const std::vector<std::array<double, 4>> cases{
      {15.0, 0.0, 2.0, 2.0}, {1.0, 0.0, 2.0, 2.0},  {10.0, -1.0, 2.0, 2.0}, {15.0, -3.0, 2.0, 2.0},
      {10.0, 3.0, 2.0, 2.0}, {0.0, 1.0, 2.0, 2.0},  {0.5, -2.0, 2.0, 2.0},  {-7.0, 1.0, 1.5, 3.0},
      {3.0, 2.5, 1.0, 0.7},  {0.8, 0.0, 2.0, 2.0}};
  for (const auto& c : cases) {
    const double t = stop_profile(c[0], c[1], c[2], c[3]).stop_time();
    EXPECT_FALSE(discrete_stop_feasible(c[0], c[1], c[2], c[3], 0.97 * t, 150))
        << "v0 " << c[0] << " a0 " << c[1];
    EXPECT_TRUE(discrete_stop_feasible(c[0], c[1], c[2], c[3], 1.03 * t, 150))
        << "v0 " << c[0] << " a0 " << c[1];
  }
}

std::shared_ptr<const ReferenceLine> straight_line() {
  return std::make_shared<const ReferenceLine>(std::vector<Vec2>{{0.0, 0.0}, {500.0, 0.0}});
}

/// Checks C2 of both axes at every knot and the limits on a fine grid.
void expect_continuous_within_limits(const Trajectory& traj, const PlannerParams& params) {
  const std::vector<double>& knots = traj.s().knots();
  ASSERT_EQ(knots, traj.d().knots());
  const double eps = 1e-9;
  for (std::size_t i = 1; i + 1 < knots.size(); ++i) {
    for (const PiecewiseBezier* curve : {&traj.s(), &traj.d()}) {
      for (int r = 0; r <= 2; ++r) {
        EXPECT_NEAR(curve->evaluate(knots[i] - eps, r), curve->evaluate(knots[i] + eps, r), 1e-6)
            << "knot " << knots[i] << " order " << r;
      }
    }
  }
  for (const TrajectoryPoint& p : traj.sample(0.01)) {
    EXPECT_LE(std::abs(p.s_ddot), params.emergency_decel + 1e-9) << p.t;
    EXPECT_LE(std::abs(p.d_ddot), emergency_lateral_decel(params) + 1e-9) << p.t;
    EXPECT_LE(std::abs(p.s_jerk), params.emergency_jerk + 1e-6) << p.t;
    EXPECT_LE(std::abs(p.d_jerk), emergency_lateral_jerk(params) + 1e-6) << p.t;
  }
}

TEST(EmergencyTrajectory, DefaultStopBrakesAtTheEmergencyDeceleration) {
  // 15 m/s at 6 m/s^2 with 10 m/s^3 ramps: 0.6 s ramp (-1.8 m/s), 1.9 s at -6 (-11.4 m/s),
  // 0.6 s ramp (-1.8 m/s): at rest after 3.1 s.
  const PlannerParams params;
  ASSERT_EQ(params.emergency_decel, 6.0);
  ASSERT_EQ(params.emergency_jerk, 10.0);
  FrenetState initial;
  initial.s_dot = 15.0;
  const Trajectory traj = emergency_trajectory(initial, straight_line(), 1.0, params);
  ASSERT_FALSE(traj.empty());
  EXPECT_NEAR(traj.duration(), 3.1, 1e-12);
  // Distance: ramp 15 * 0.6 - 10 * 0.6^3 / 6 = 8.64; plateau 13.2 * 1.9 - 3 * 1.9^2 = 14.25;
  // last ramp from 1.8 m/s: 1.8 * 0.6 - 6 * 0.6^2 / 2 + 10 * 0.6^3 / 6 = 0.36.
  EXPECT_NEAR(traj.frenet_at(3.1).s, 8.64 + 14.25 + 0.36, 1e-9);
  EXPECT_NEAR(traj.frenet_at(1.0).s_ddot, -6.0, 1e-9);
  expect_continuous_within_limits(traj, params);
}

TEST(EmergencyTrajectory, BrakesInLaneToStandstillExactly) {
  PlannerParams params;  // the emergency stop within the planning limits: hand values below
  params.emergency_decel = params.a_s_max;
  params.emergency_jerk = params.j_s_max;
  FrenetState initial;
  initial.s = 5.0;
  initial.s_dot = 15.0;
  initial.d = 0.5;
  initial.d_dot = 0.8;
  const Trajectory traj = emergency_trajectory(initial, straight_line(), 5.0, params);
  ASSERT_FALSE(traj.empty());
  // Longer than the horizon: until standstill (8.5 s).
  EXPECT_NEAR(traj.duration(), 8.5, 1e-12);
  // Knots: the lateral ramps end at sqrt(0.4) and 2 sqrt(0.4), the longitudinal phases at 1
  // and 7.5, the horizon 5 and the end 8.5.
  const double r = std::sqrt(0.4);
  const std::vector<double> expected{0.0, r, 1.0, 2.0 * r, 5.0, 7.5, 8.5};
  ASSERT_EQ(traj.s().knots().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(traj.s().knots()[i], expected[i], 1e-12);
  }
  // Initial state.
  const FrenetState f0 = traj.frenet_at(0.0);
  EXPECT_NEAR(f0.s, 5.0, 1e-12);
  EXPECT_NEAR(f0.s_dot, 15.0, 1e-12);
  EXPECT_NEAR(f0.s_ddot, 0.0, 1e-12);
  EXPECT_NEAR(f0.d, 0.5, 1e-12);
  EXPECT_NEAR(f0.d_dot, 0.8, 1e-12);
  // Stopping distance in closed form: 14 2/3 (ramp) + 48.75 (hold) + 1/3 (release) = 63.75.
  const FrenetState end = traj.frenet_at(8.5);
  EXPECT_NEAR(end.s, 5.0 + 63.75, 1e-9);
  EXPECT_NEAR(end.s_dot, 0.0, 1e-9);
  EXPECT_NEAR(end.s_ddot, 0.0, 1e-9);
  // Lateral triangular stop from 0.8 m/s covers v0 sqrt(v0 / j) and then stays.
  EXPECT_NEAR(traj.frenet_at(2.0).d, 0.5 + 0.8 * std::sqrt(0.4), 1e-12);
  EXPECT_NEAR(end.d, 0.5 + 0.8 * std::sqrt(0.4), 1e-12);
  EXPECT_NEAR(traj.frenet_at(3.0).d_dot, 0.0, 1e-12);
  // Speed along the hold: 14 - 2 (t - 1).
  EXPECT_NEAR(traj.frenet_at(4.0).s_dot, 8.0, 1e-9);
  EXPECT_NEAR(traj.frenet_at(4.0).s_ddot, -2.0, 1e-9);
  expect_continuous_within_limits(traj, params);
}

TEST(EmergencyTrajectory, StaysStillAfterRestUntilHorizon) {
  PlannerParams params;
  FrenetState initial;
  initial.s = 100.0;
  initial.s_dot = 3.0;
  initial.s_ddot = -0.5;
  initial.d = -0.2;
  initial.d_dot = -0.4;
  initial.d_ddot = 0.3;
  const Trajectory traj = emergency_trajectory(initial, straight_line(), 10.0, params);
  const double stop_s =
      stop_profile(3.0, -0.5, params.emergency_decel, params.emergency_jerk).stop_time();
  const double stop_d = stop_profile(-0.4, 0.3, params.a_d_max, params.j_d_max).stop_time();
  ASSERT_LT(std::max(stop_s, stop_d), 10.0);
  EXPECT_NEAR(traj.duration(), 10.0, 1e-12);
  const FrenetState rest = traj.frenet_at(std::max(stop_s, stop_d));
  for (double t = std::max(stop_s, stop_d); t <= 10.0; t += 0.25) {
    const FrenetState f = traj.frenet_at(t);
    EXPECT_NEAR(f.s, rest.s, 1e-12);
    EXPECT_NEAR(f.d, rest.d, 1e-12);
    EXPECT_NEAR(f.s_dot, 0.0, 1e-12);
    EXPECT_NEAR(f.d_dot, 0.0, 1e-12);
  }
  // The position is the integral of the speed (Simpson over the samples' own speed).
  const int intervals = 2000;
  const double h = stop_s / intervals;
  double sum = 0.0;
  for (int q = 0; q <= intervals; ++q) {
    const double w = (q == 0 || q == intervals) ? 1.0 : (q % 2 == 1 ? 4.0 : 2.0);
    sum += w * traj.frenet_at(q * h).s_dot;
  }
  EXPECT_NEAR(traj.frenet_at(stop_s).s - 100.0, sum * h / 3.0, 1e-6);
  expect_continuous_within_limits(traj, params);
}

TEST(EmergencyTrajectory, RandomStatesAreContinuousAndEndAtRest) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> speed(0.0, 25.0);
  std::uniform_real_distribution<double> lat(-2.5, 2.5);
  std::uniform_real_distribution<double> accel(-3.0, 3.0);
  PlannerParams params;
  for (int trial = 0; trial < 50; ++trial) {
    FrenetState initial;
    initial.s = 20.0;
    initial.s_dot = speed(rng);
    initial.s_ddot = accel(rng);
    initial.d = 0.3;
    initial.d_dot = lat(rng);
    initial.d_ddot = accel(rng);
    const Trajectory traj = emergency_trajectory(initial, straight_line(), 5.0, params);
    ASSERT_FALSE(traj.empty());
    const FrenetState end = traj.frenet_at(traj.duration());
    EXPECT_NEAR(end.s_dot, 0.0, 1e-9);
    EXPECT_NEAR(end.s_ddot, 0.0, 1e-9);
    EXPECT_NEAR(end.d_dot, 0.0, 1e-9);
    EXPECT_NEAR(end.d_ddot, 0.0, 1e-9);
    EXPECT_GE(traj.duration(), 5.0);
    // Acceleration limits after the recovery envelope; jerk limits everywhere.
    for (const TrajectoryPoint& p : traj.sample(0.02)) {
      EXPECT_LE(std::abs(p.s_ddot), std::max(params.emergency_decel,
                                             std::abs(initial.s_ddot) - params.emergency_jerk * p.t) +
                                        1e-9);
      EXPECT_LE(std::abs(p.s_jerk), params.emergency_jerk + 1e-6);
      EXPECT_LE(std::abs(p.d_jerk), emergency_lateral_jerk(params) + 1e-6);
    }
    // Phase ends of the two axes closer than kKnotMerge (1e-6 s) share one knot, so a piece
    // may hold its jerk up to 1e-6 s past a jerk change (|dj| <= 2 x 10 m/s^3): 2e-5 m/s^2.
    const std::vector<double>& knots = traj.s().knots();
    for (std::size_t i = 1; i + 1 < knots.size(); ++i) {
      for (int r = 0; r <= 2; ++r) {
        EXPECT_NEAR(traj.s().evaluate(knots[i] - 1e-9, r), traj.s().evaluate(knots[i] + 1e-9, r), 2e-5);
        EXPECT_NEAR(traj.d().evaluate(knots[i] - 1e-9, r), traj.d().evaluate(knots[i] + 1e-9, r), 2e-5);
      }
    }
  }
}

// The lateral speed of a lane change that is given up is stopped with the emergency limits
// (6 m/s^2, 10 m/s^3 by default), not the lateral comfort limits (2, 2). Hand values from
// 1.3 m/s at a = 0: triangular profiles (the peak sqrt(j v0) stays below the limit), each
// half lasting sqrt(v0 / j), and the symmetric S-curve covers v0 * T / 2 over its duration T.
TEST(EmergencyTrajectory, LateralSpeedIsStoppedWithTheEmergencyLimits) {
  FrenetState initial;
  initial.s_dot = 12.0;
  initial.d_dot = 1.3;
  const PlannerParams params;
  EXPECT_EQ(emergency_lateral_decel(params), 6.0);
  EXPECT_EQ(emergency_lateral_jerk(params), 10.0);
  const double t_emergency = 2.0 * std::sqrt(1.3 / 10.0);  // 0.721 s
  const Trajectory traj = emergency_trajectory(initial, straight_line(), 5.0, params);
  ASSERT_FALSE(traj.empty());
  EXPECT_NEAR(traj.frenet_at(traj.duration()).d, 1.3 * t_emergency / 2.0, 1e-9);  // 0.469 m
  EXPECT_NEAR(traj.frenet_at(t_emergency).d_dot, 0.0, 1e-9);
  // Within the comfort limits (emergency limits set to them) the drift is 1.05 m.
  PlannerParams comfort;
  comfort.emergency_decel = comfort.a_s_max;
  comfort.emergency_jerk = comfort.j_s_max;
  EXPECT_EQ(emergency_lateral_decel(comfort), comfort.a_d_max);
  const double t_comfort = 2.0 * std::sqrt(1.3 / 2.0);  // 1.612 s
  const Trajectory soft = emergency_trajectory(initial, straight_line(), 5.0, comfort);
  EXPECT_NEAR(soft.frenet_at(soft.duration()).d, 1.3 * t_comfort / 2.0, 1e-9);
  // Never softer than the lateral comfort limits.
  PlannerParams weak;
  weak.emergency_decel = 1.0;
  weak.emergency_jerk = 1.0;
  EXPECT_EQ(emergency_lateral_decel(weak), weak.a_d_max);
  EXPECT_EQ(emergency_lateral_jerk(weak), weak.j_d_max);
}

TEST(EmergencyTrajectory, AtRestAndInvalidInput) {
  PlannerParams params;
  FrenetState still;
  still.s = 7.0;
  still.d = 1.0;
  const Trajectory traj = emergency_trajectory(still, straight_line(), 5.0, params);
  ASSERT_FALSE(traj.empty());
  EXPECT_NEAR(traj.duration(), 5.0, 1e-12);
  EXPECT_EQ(traj.s().segment_count(), 1);
  EXPECT_NEAR(traj.frenet_at(3.0).s, 7.0, 1e-12);
  EXPECT_NEAR(traj.frenet_at(3.0).d, 1.0, 1e-12);
  FrenetState bad = still;
  bad.s_dot = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(emergency_trajectory(bad, straight_line(), 5.0, params).empty());
  EXPECT_TRUE(Trajectory().empty());
}

/// A trajectory from monomial quintics on [0, 1] and [1, 2.5].
Trajectory monomial_trajectory(std::shared_ptr<const ReferenceLine> line) {
  const std::vector<double> knots{0.0, 1.0, 2.5};
  // s(t) = 2 + 10 t + 0.5 t^2 + 0.1 t^3 on both pieces (one polynomial), d(t) = 0.2 t^2 - 0.05 t^3.
  const auto to_points = [](const std::array<double, 4>& m, double lt, double h) {
    // Shift to local time: p(lt + tau) coefficients, then Bernstein of degree 5.
    std::array<double, 4> local{};
    local[0] = m[0] + m[1] * lt + m[2] * lt * lt + m[3] * lt * lt * lt;
    local[1] = m[1] + 2.0 * m[2] * lt + 3.0 * m[3] * lt * lt;
    local[2] = m[2] + 3.0 * m[3] * lt;
    local[3] = m[3];
    const std::array<double, 6> c5{1, 5, 10, 10, 5, 1};
    const std::array<std::array<double, 6>, 6> ck{{{1, 0, 0, 0, 0, 0},
                                                   {1, 1, 0, 0, 0, 0},
                                                   {1, 2, 1, 0, 0, 0},
                                                   {1, 3, 3, 1, 0, 0},
                                                   {1, 4, 6, 4, 1, 0},
                                                   {1, 5, 10, 10, 5, 1}}};
    std::vector<double> b(6, 0.0);
    for (std::size_t k = 0; k < 6; ++k) {
      for (std::size_t i = 0; i <= std::min<std::size_t>(k, 3); ++i) {
        b[k] += ck[k][i] / c5[i] * local[i] * std::pow(h, static_cast<double>(i));
      }
    }
    return b;
  };
  const std::array<double, 4> s{2.0, 10.0, 0.5, 0.1};
  const std::array<double, 4> d{0.0, 0.0, 0.2, -0.05};
  std::vector<double> sp = to_points(s, 0.0, 1.0);
  std::vector<double> dp = to_points(d, 0.0, 1.0);
  const std::vector<double> s2 = to_points(s, 1.0, 1.5);
  const std::vector<double> d2 = to_points(d, 1.0, 1.5);
  sp.insert(sp.end(), s2.begin(), s2.end());
  dp.insert(dp.end(), d2.begin(), d2.end());
  return Trajectory(PiecewiseBezier(knots, sp), PiecewiseBezier(knots, dp), std::move(line));
}

TEST(TrajectoryFrenet, ValuesAndDerivativesMatchPolynomials) {
  const Trajectory traj = monomial_trajectory(straight_line());
  EXPECT_NEAR(traj.duration(), 2.5, 1e-15);
  for (double t : {0.0, 0.3, 1.0, 1.7, 2.5}) {
    const TrajectoryPoint p = traj.at(t);
    EXPECT_EQ(p.t, t);
    EXPECT_NEAR(p.s, 2.0 + 10.0 * t + 0.5 * t * t + 0.1 * t * t * t, 1e-10);
    EXPECT_NEAR(p.s_dot, 10.0 + t + 0.3 * t * t, 1e-10);
    EXPECT_NEAR(p.s_ddot, 1.0 + 0.6 * t, 1e-9);
    EXPECT_NEAR(p.s_jerk, 0.6, 1e-8);
    EXPECT_NEAR(p.d, 0.2 * t * t - 0.05 * t * t * t, 1e-10);
    EXPECT_NEAR(p.d_dot, 0.4 * t - 0.15 * t * t, 1e-10);
    EXPECT_NEAR(p.d_ddot, 0.4 - 0.3 * t, 1e-9);
    EXPECT_NEAR(p.d_jerk, -0.3, 1e-8);
    const FrenetState f = traj.frenet_at(t);
    EXPECT_EQ(f.s, p.s);
    EXPECT_EQ(f.d_ddot, p.d_ddot);
  }
}

TEST(TrajectoryCartesian, StraightReferenceLine) {
  const Trajectory traj = monomial_trajectory(straight_line());
  for (double t : {0.2, 1.0, 2.4}) {
    const TrajectoryPoint p = traj.at(t);
    ASSERT_TRUE(p.cartesian_valid);
    EXPECT_NEAR(p.x, p.s, 1e-9);
    EXPECT_NEAR(p.y, p.d, 1e-9);
    EXPECT_NEAR(p.heading, std::atan2(p.d_dot, p.s_dot), 1e-9);
    EXPECT_NEAR(p.speed, std::hypot(p.s_dot, p.d_dot), 1e-9);
  }
  const Trajectory no_line = monomial_trajectory(nullptr);
  EXPECT_FALSE(no_line.at(1.0).cartesian_valid);
  EXPECT_NEAR(no_line.at(1.0).s, 12.6, 1e-10);
}

TEST(TrajectorySample, IncludesBothEndsAtEveryStep) {
  const Trajectory traj = monomial_trajectory(straight_line());
  const std::vector<TrajectoryPoint> fine = traj.sample(0.1);
  ASSERT_EQ(fine.size(), 26u);
  for (std::size_t k = 0; k < fine.size(); ++k) {
    EXPECT_NEAR(fine[k].t, 0.1 * static_cast<double>(k), 1e-12);
  }
  const std::vector<TrajectoryPoint> coarse = traj.sample(0.7);
  ASSERT_EQ(coarse.size(), 5u);  // 0, 0.7, 1.4, 2.1, 2.5
  EXPECT_NEAR(coarse[3].t, 2.1, 1e-12);
  EXPECT_EQ(coarse.back().t, 2.5);
  EXPECT_EQ(coarse.front().t, 0.0);
  const std::vector<TrajectoryPoint> longer = traj.sample(10.0);
  ASSERT_EQ(longer.size(), 2u);
  EXPECT_TRUE(Trajectory().sample(0.1).empty());
}

}  // namespace
}  // namespace asvp
