// The lateral speed tied to the longitudinal plan (PlannerParams::lateral_speed_ratio,
// couple_lateral_speed()): the bound itself against hand-computed cases, the stop profile's
// peak speed against dense sampling, and planned trajectories against the property it buys
// (no sideways motion while the plan stands still).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "asvp/emergency.hpp"
#include "asvp/planner.hpp"
#include "asvp/trajectory_qp.hpp"
#include "scenes.hpp"

namespace asvp {
namespace {

// Position control points of segments at constant speed v_i (each segment starting where the
// previous one ended): a linear function has equally spaced control points.
std::vector<double> constant_speed_points(const std::vector<double>& knots, const std::vector<double>& speeds) {
  std::vector<double> points;
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double h = knots[i + 1] - knots[i];
    for (int k = 0; k < 6; ++k) points.push_back(s + speeds[i] * h * k / 5.0);
    s += speeds[i] * h;
  }
  return points;
}

const std::vector<double> kKnots{0.0, 0.4, 0.9, 1.5, 2.2, 3.0, 4.0, 5.0};

TEST(LateralCoupling, BoundIsRatioTimesTheSlowestLongitudinalSpeed) {
  PlannerParams params;  // lateral_speed_ratio 0.35, v_d_max 2
  // Segment speeds 0, 1, 2, 4, 10 ... m/s, no initial lateral speed.
  const std::vector<double> speeds{0.0, 1.0, 2.0, 4.0, 10.0, 10.0, 10.0};
  auto limits = axis_limits(Axis::kD, kKnots, 0.0, 0.0, params);
  couple_lateral_speed(kKnots, constant_speed_points(kKnots, speeds), {0.0, 0.0, 0.0}, params, limits);
  ASSERT_EQ(limits.size(), speeds.size());
  const std::vector<double> want{0.01, 0.35, 0.70, 1.40, 2.0, 2.0, 2.0};  // max(0.35 v, 0.01), at most v_d_max
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(limits[i].velocity.hi, want[i], 1e-12) << "segment " << i;
    EXPECT_NEAR(limits[i].velocity.lo, -want[i], 1e-12) << "segment " << i;
    EXPECT_EQ(limits[i].acceleration.hi, params.a_d_max) << "segment " << i;
  }
}

TEST(LateralCoupling, ZeroRatioIsThePaper) {
  PlannerParams params;
  params.lateral_speed_ratio = 0.0;
  const auto before = axis_limits(Axis::kD, kKnots, 0.5, 0.0, params);
  auto limits = before;
  couple_lateral_speed(kKnots, constant_speed_points(kKnots, std::vector<double>(7, 0.0)), {0.0, 0.5, 0.0}, params,
                       limits);
  for (std::size_t i = 0; i < limits.size(); ++i) {
    EXPECT_EQ(limits[i].velocity.hi, before[i].velocity.hi);
    EXPECT_EQ(limits[i].velocity.lo, before[i].velocity.lo);
  }
}

TEST(LateralCoupling, StandingPlanStillLetsTheInitialLateralSpeedStop) {
  PlannerParams params;
  const double v0 = 1.0;  // m/s sideways while s stands still
  auto limits = axis_limits(Axis::kD, kKnots, v0, 0.0, params);
  couple_lateral_speed(kKnots, constant_speed_points(kKnots, std::vector<double>(7, 0.0)), {0.0, v0, 0.0}, params,
                       limits);
  // Stop from 1 m/s at a_d_max = j_d_max = 2: triangular, 1 s to reach a = -1.414 ... in total
  // 2 * sqrt(v0 / j) = 1.414 s. Speed at t: v0 - j t^2 / 2 for t <= 0.707, then symmetric.
  const StopProfile stop = stop_profile(v0, 0.0, params.a_d_max, params.j_d_max);
  ASSERT_NEAR(stop.stop_time(), 2.0 * std::sqrt(v0 / params.j_d_max), 1e-12);
  EXPECT_NEAR(limits[0].velocity.hi, 1.1 * v0 + 0.01, 1e-12);   // the peak is v0 at t = 0
  const double v_at_04 = v0 - params.j_d_max * 0.4 * 0.4 / 2.0;
  EXPECT_NEAR(limits[1].velocity.hi, 1.1 * v_at_04 + 0.01, 1e-12);  // decreasing: its start
  for (std::size_t i = 3; i < limits.size(); ++i) {                  // after the stop
    EXPECT_NEAR(limits[i].velocity.hi, 0.01, 1e-12) << "segment " << i;
  }
  for (const auto& l : limits) EXPECT_NEAR(l.velocity.lo, -l.velocity.hi, 1e-12);
}

TEST(LateralCoupling, SideWidenedForTheInitialStateIsKept) {
  PlannerParams params;
  const double v0 = 3.0;  // beyond v_d_max: axis_limits() widens the upper side
  const auto widened = axis_limits(Axis::kD, kKnots, v0, 0.0, params);
  ASSERT_GT(widened[0].velocity.hi, params.v_d_max);
  auto limits = widened;
  couple_lateral_speed(kKnots, constant_speed_points(kKnots, std::vector<double>(7, 0.0)), {0.0, v0, 0.0}, params,
                       limits);
  for (std::size_t i = 0; i < limits.size(); ++i) {
    if (widened[i].velocity.hi > params.v_d_max) {
      EXPECT_EQ(limits[i].velocity.hi, widened[i].velocity.hi);
    }
  }
}

TEST(LateralCoupling, MismatchedSizesAndBadStateChangeNothing) {
  PlannerParams params;
  const auto before = axis_limits(Axis::kD, kKnots, 0.0, 0.0, params);
  const auto points = constant_speed_points(kKnots, std::vector<double>(7, 0.0));
  auto limits = before;
  couple_lateral_speed(kKnots, std::span<const double>(points).first(points.size() - 1), {0.0, 0.0, 0.0}, params,
                       limits);
  couple_lateral_speed(kKnots, points, {0.0, std::nan(""), 0.0}, params, limits);
  couple_lateral_speed({0.0, 1.0}, points, {0.0, 0.0, 0.0}, params, limits);
  for (std::size_t i = 0; i < limits.size(); ++i) EXPECT_EQ(limits[i].velocity.hi, before[i].velocity.hi);
}

// bound_lateral_at_low_speed(): a 1 m/s plan with k = curvature_max = 0.16 1/m: a_stop =
// 0.16 m/s^2, so |acceleration| <= max(0.16 * 1^2, 1.1 * 0.16, 0.05) = 0.176 and |jerk| <=
// max(0.16, 0.05) = 0.16 on every segment; the first also lets the initial acceleration stand.
TEST(LowSpeedLateral, HandComputedBoundsAtOneMetrePerSecond) {
  const PlannerParams params;  // curvature_max 0.16, a_d_max = j_d_max = 2, ratio 0.35
  const std::vector<double> speeds(7, 1.0);
  auto limits = axis_limits(Axis::kD, kKnots, 0.0, 0.0, params);
  ASSERT_TRUE(bound_lateral_at_low_speed(kKnots, constant_speed_points(kKnots, speeds), {0.0, 0.0, 0.0},
                                         params, limits));
  for (std::size_t i = 0; i < limits.size(); ++i) {
    EXPECT_NEAR(limits[i].acceleration.hi, 0.176, 1e-12) << i;
    EXPECT_NEAR(limits[i].acceleration.lo, -0.176, 1e-12) << i;
    EXPECT_NEAR(limits[i].jerk.hi, 0.16, 1e-12) << i;
    EXPECT_NEAR(limits[i].jerk.lo, -0.16, 1e-12) << i;
    EXPECT_NEAR(limits[i].velocity.hi, 0.35, 1e-12) << i;  // the coupling: 0.35 * 1 m/s
  }
  // An initial lateral acceleration of 0.5 m/s^2 (inside the axis limits): segment 0 keeps
  // 0.5 + 0.05, the others the speed's bound.
  auto with_a0 = axis_limits(Axis::kD, kKnots, 0.0, 0.5, params);
  ASSERT_TRUE(bound_lateral_at_low_speed(kKnots, constant_speed_points(kKnots, speeds), {0.0, 0.0, 0.5},
                                         params, with_a0));
  EXPECT_NEAR(with_a0[0].acceleration.hi, 0.55, 1e-12);
  EXPECT_NEAR(with_a0[1].acceleration.hi, 0.176, 1e-12);
  // A slower segment (0.2 m/s) gets the stop's bound 1.1 * 0.16, and its jerk the floor 0.05
  // (0.16 * 0.04 = 0.0064 is below it).
  std::vector<double> slower = speeds;
  slower[3] = 0.2;
  auto mixed = axis_limits(Axis::kD, kKnots, 0.0, 0.0, params);
  ASSERT_TRUE(bound_lateral_at_low_speed(kKnots, constant_speed_points(kKnots, slower), {0.0, 0.0, 0.0},
                                         params, mixed));
  EXPECT_NEAR(mixed[3].acceleration.hi, 0.176, 1e-12);
  EXPECT_NEAR(mixed[3].jerk.hi, 0.05, 1e-12);
}

TEST(LowSpeedLateral, StopFromTheInitialLateralSpeedRunsAtTheTurningLimit) {
  // 0.2 m/s with 0.15 m/s lateral speed: a_stop = 0.16 * 0.2^2 = 0.0064 m/s^2, below the floor,
  // so the stop runs at 0.05 m/s^2 (about 3 s) instead of a_d_max = j_d_max = 2 (0.55 s), and
  // the speed bound of every segment is max(0.35 * 0.2, 1.1 * that stop's peak there + 0.01);
  // acceleration max(0.0064, 1.1 * 0.05, 0.05) = 0.055, jerk the floor 0.05.
  const PlannerParams params;
  const std::vector<double> speeds(7, 0.2);
  const AxisState d0{0.0, 0.15, 0.0};
  auto coupled = axis_limits(Axis::kD, kKnots, 0.15, 0.0, params);
  auto low = coupled;
  couple_lateral_speed(kKnots, constant_speed_points(kKnots, speeds), d0, params, coupled);
  ASSERT_TRUE(bound_lateral_at_low_speed(kKnots, constant_speed_points(kKnots, speeds), d0, params, low));
  const StopProfile gentle = stop_profile(0.15, 0.0, 0.05, params.j_d_max);
  const StopProfile hard = stop_profile(0.15, 0.0, params.a_d_max, params.j_d_max);
  EXPECT_NEAR(hard.stop_time(), 2.0 * std::sqrt(0.15 / 2.0), 1e-9);  // triangle: 2 sqrt(v / j)
  EXPECT_NEAR(gentle.stop_time(), 0.15 / 0.05 + 0.05 / 2.0, 1e-9);   // trapezoid: v / a + a / j
  for (std::size_t i = 0; i < low.size(); ++i) {
    const double want = std::max(0.35 * 0.2, 1.1 * stop_profile_peak_speed(gentle, kKnots[i], kKnots[i + 1]) + 0.01);
    EXPECT_NEAR(low[i].velocity.hi, want, 1e-12) << i;
    EXPECT_NEAR(low[i].acceleration.hi, 0.055, 1e-12) << i;
    EXPECT_NEAR(low[i].jerk.hi, 0.05, 1e-12) << i;
  }
  // After 0.55 s the hard stop is over and the coupling alone allows 0.07 m/s; the gentle stop
  // still needs more, so the low-speed set is looser in speed there and tighter in acceleration.
  EXPECT_NEAR(coupled[2].velocity.hi, 0.07, 1e-12);
  EXPECT_GT(low[2].velocity.hi, coupled[2].velocity.hi + 0.05);
  EXPECT_EQ(coupled[2].acceleration.hi, params.a_d_max);
}

TEST(LowSpeedLateral, NothingAboveTheSpeedOrWhenSwitchedOff) {
  PlannerParams params;
  // sqrt(2 / 0.16) = 3.54 m/s: at 4 m/s the car can turn as fast as a_d_max allows.
  const auto before = axis_limits(Axis::kD, kKnots, 0.0, 0.0, params);
  auto fast = before;
  EXPECT_FALSE(bound_lateral_at_low_speed(kKnots, constant_speed_points(kKnots, std::vector<double>(7, 4.0)),
                                          {0.0, 0.0, 0.0}, params, fast));
  params.low_speed_lateral_bounds = false;
  auto off = before;
  EXPECT_FALSE(bound_lateral_at_low_speed(kKnots, constant_speed_points(kKnots, std::vector<double>(7, 1.0)),
                                          {0.0, 0.0, 0.0}, params, off));
  params.low_speed_lateral_bounds = true;
  params.lateral_speed_ratio = 0.0;  // the paper's independent axes: no coupling, no bounds
  auto paper = before;
  EXPECT_FALSE(bound_lateral_at_low_speed(kKnots, constant_speed_points(kKnots, std::vector<double>(7, 1.0)),
                                          {0.0, 0.0, 0.0}, params, paper));
  for (const auto* l : {&fast, &off, &paper}) {
    for (std::size_t i = 0; i < before.size(); ++i) {
      EXPECT_EQ((*l)[i].acceleration.hi, before[i].acceleration.hi);
      EXPECT_EQ((*l)[i].jerk.hi, before[i].jerk.hi);
      EXPECT_EQ((*l)[i].velocity.hi, before[i].velocity.hi);
    }
  }
}

TEST(StopProfilePeakSpeed, MatchesDenseSampling) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> v(-3.0, 3.0), a(-3.0, 3.0), t(0.0, 3.0);
  for (int n = 0; n < 300; ++n) {
    const StopProfile p = stop_profile(v(rng), a(rng), 2.0, 2.0);
    double t0 = t(rng), t1 = t(rng);
    if (t0 > t1) std::swap(t0, t1);
    // The speed by exact integration phase by phase, sampled every 1e-4 s.
    double sampled = 0.0;
    for (double tau = t0;; tau += 1e-4) {
      const double at = std::min(tau, t1);
      double vv = p.v0, aa = p.a0, rest = at;
      for (int k = 0; k < 4 && rest > 0.0; ++k) {
        const double d = std::min(rest, p.durations[k]);
        vv += aa * d + p.jerks[k] * d * d / 2.0;
        aa += p.jerks[k] * d;
        rest -= d;
      }
      if (rest > 0.0) vv = 0.0;
      sampled = std::max(sampled, std::abs(vv));
      if (at >= t1) break;
    }
    const double peak = stop_profile_peak_speed(p, t0, t1);
    EXPECT_GE(peak, sampled - 1e-9) << n;
    EXPECT_LE(peak, sampled + 1e-6) << n;  // within the sampling step's change of speed
  }
}

// An ego at rest, off its lane centre, on a free road: the keep plan starts moving and
// re-centres. The paper's axes move it sideways while s_dot is still about 0.
PlanningInput standing_off_centre() {
  PlanningInput in = test::straight_input(3, 1, 0.0);
  in.ego.cartesian.y += 0.6;
  return in;
}

double worst_sideways_excess(const PlanResult& r, double ratio) {
  double worst = -1e9;
  for (double t = 0.0; t <= r.trajectory.duration(); t += 0.01) {
    const TrajectoryPoint p = r.trajectory.at(t);
    worst = std::max(worst, std::abs(p.d_dot) - std::max(ratio * p.s_dot, 0.01));
  }
  return worst;
}

TEST(LateralCoupling, StandingEgoDoesNotMoveSideways) {
  PlannerParams params;
  Planner planner(params);
  const PlanResult r = planner.plan(standing_off_centre());
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_FALSE(r.fallback);
  ASSERT_FALSE(r.candidates[static_cast<std::size_t>(r.behavior)].lateral_coupling_dropped);
  EXPECT_LE(worst_sideways_excess(r, params.lateral_speed_ratio), 1e-6);
  // It does re-centre, once it moves.
  EXPECT_LT(std::abs(r.trajectory.at(r.trajectory.duration()).d), 0.3);

  PlannerParams paper = params;
  paper.lateral_speed_ratio = 0.0;
  Planner paper_planner(paper);
  const PlanResult q = paper_planner.plan(standing_off_centre());
  ASSERT_TRUE(q.ok()) << q.message;
  EXPECT_GT(worst_sideways_excess(q, params.lateral_speed_ratio), 0.05)
      << "the scene no longer shows the paper's sideways motion at standstill";
}

// Every verified candidate of random (and slow) snapshots keeps |d_dot| within the bound
// wherever the coupling was applied.
TEST(LateralCoupling, PlannedTrajectoriesKeepTheBound) {
  PlannerParams params;
  Planner planner(params);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> slow(0.0, 4.0);
  int checked = 0, slow_checked = 0;
  for (int n = 0; n < 160; ++n) {
    PlanningInput in = test::random_snapshot(rng);
    if (n % 2 == 0) in.ego.cartesian.speed = slow(rng);
    const PlanResult r = planner.plan(in);
    if (!r.has_trajectory() || r.fallback) continue;
    const FrenetState& e = r.scene.ego;
    if (std::abs(e.d_dot) > params.v_d_max) continue;  // widened side: not coupled
    const StopProfile stop = stop_profile(e.d_dot, e.d_ddot, params.a_d_max, params.j_d_max);
    for (const Candidate& c : r.candidates) {
      if (c.failure != CandidateFailure::kNone || c.lateral_coupling_dropped) continue;
      const Trajectory& tr = c.trajectory;
      const auto& knots = tr.s().knots();
      for (double t = 0.0; t <= tr.duration(); t += 0.02) {
        const int seg = tr.s().segment_at(t);
        const double need = stop_profile_peak_speed(stop, knots[static_cast<std::size_t>(seg)] - knots.front(),
                                                    knots[static_cast<std::size_t>(seg) + 1] - knots.front());
        const double bound = std::max(params.lateral_speed_ratio * tr.s().evaluate(t, 1), 1.1 * need + 0.01);
        ASSERT_LE(std::abs(tr.d().evaluate(t, 1)), std::min(bound, params.v_d_max) + 1e-5)
            << "input " << n << " behaviour " << static_cast<int>(c.behavior) << " t " << t;
      }
      ++checked;
      if (e.s_dot < 4.0) ++slow_checked;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(slow_checked, 30);
}

}  // namespace
}  // namespace asvp
