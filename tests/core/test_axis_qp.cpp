// Tests of the axis QP (trajectory_qp.hpp). Expected values are computed independently:
// C2 trajectories built from monomial pieces, objective terms by Simpson integration, rows by
// the explicit difference formulas, widened limits by hand from the closed-form envelopes.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include "asvp/bezier.hpp"
#include "asvp/qp.hpp"
#include "asvp/trajectory_qp.hpp"

namespace asvp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double choose(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) {
    r = r * (n - k + i) / i;
  }
  return r;
}

/// Quintic control points of the monomial polynomial sum_i m[i] tau^i on [0, h].
std::array<double, 6> monomial_to_points(const std::array<double, 6>& m, double h) {
  std::array<double, 6> b{};
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i <= k; ++i) {
      b[static_cast<std::size_t>(k)] +=
          choose(k, i) / choose(5, i) * m[static_cast<std::size_t>(i)] * std::pow(h, i);
    }
  }
  return b;
}

double monomial_derivative(const std::array<double, 6>& m, double tau, int order) {
  double sum = 0.0;
  for (int k = order; k < 6; ++k) {
    double f = 1.0;
    for (int i = 0; i < order; ++i) {
      f *= k - i;
    }
    sum += f * m[static_cast<std::size_t>(k)] * std::pow(tau, k - order);
  }
  return sum;
}

/// A corridor over the given knots with random targets and the given boxes.
Corridor make_corridor(const std::vector<double>& knots, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Corridor corridor;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    CorridorSegment seg;
    seg.lt = knots[i];
    seg.ut = knots[i + 1];
    seg.s = {10.0 * knots[i] - 5.0 + u(rng), 20.0 * knots[i + 1] + 30.0 + u(rng)};
    seg.d = {-1.5 + 0.2 * u(rng), 5.0 + 0.2 * u(rng)};
    seg.alpha_s = 15.0 * knots[i + 1] + 3.0 * u(rng);
    seg.beta_s = 14.0 + 2.0 * u(rng);
    seg.alpha_d = 3.5 + 0.5 * u(rng);
    seg.beta_d = 0.3 * u(rng);
    seg.hard_front_limit = kInf;
    corridor.segments.push_back(seg);
  }
  return corridor;
}

const std::vector<double> kKnots{0.0, 0.4, 0.9, 1.5, 2.2, 3.0, 4.0, 5.0};

TEST(AxisQpKnots, CorridorKnotsAreSegmentStartsAndLastEnd) {
  std::mt19937 rng(1);
  const Corridor corridor = make_corridor(kKnots, rng);
  EXPECT_EQ(corridor_knots(corridor), kKnots);
  EXPECT_TRUE(corridor_knots(Corridor{}).empty());
}

TEST(AxisQpEqualities, HoldExactlyForHandMadeC2Trajectory) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Corridor corridor = make_corridor(kKnots, rng);
  const PlannerParams params;
  const AxisState initial{12.0, 14.5, -0.7};
  std::vector<double> x;
  double p = initial.position, v = initial.velocity, a = initial.accel;
  for (std::size_t i = 0; i + 1 < kKnots.size(); ++i) {
    const double h = kKnots[i + 1] - kKnots[i];
    const std::array<double, 6> m{p, v, a / 2.0, u(rng), u(rng), u(rng)};
    const auto b = monomial_to_points(m, h);
    x.insert(x.end(), b.begin(), b.end());
    p = monomial_derivative(m, h, 0);
    v = monomial_derivative(m, h, 1);
    a = monomial_derivative(m, h, 2);
  }
  const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  for (Axis axis : {Axis::kS, Axis::kD}) {
    const auto limits = axis_limits(axis, kKnots, initial.velocity, initial.accel, params);
    const QpProblem qp = build_axis_qp(axis, corridor, initial, limits, params);
    ASSERT_EQ(qp.check(), "");
    ASSERT_EQ(qp.variables(), 6 * 7);
    EXPECT_EQ(qp.eq_matrix.rows(), 3 * 7);
    const Eigen::VectorXd residual = qp.eq_matrix * xv - qp.eq_rhs;
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9);

    // A wrong initial speed shows in exactly one row, by the difference.
    AxisState wrong = initial;
    wrong.velocity += 0.25;
    const QpProblem qp_wrong = build_axis_qp(axis, corridor, wrong, limits, params);
    const Eigen::VectorXd r_wrong = qp_wrong.eq_matrix * xv - qp_wrong.eq_rhs;
    EXPECT_NEAR(r_wrong.cwiseAbs().maxCoeff(), 0.25, 1e-9);
    EXPECT_EQ((r_wrong.array().abs() > 1e-6).count(), 1);

    // Breaking C1 at the joint 2/3 (adding a linear ramp to segment 3 from its start on) is seen.
    Eigen::VectorXd kinked = xv;
    for (int k = 0; k < 6; ++k) {
      kinked(6 * 3 + k) += 0.5 * (kKnots[4] - kKnots[3]) * k / 5.0;  // + 0.5 (t - lt_3)
    }
    const Eigen::VectorXd r_kinked = qp.eq_matrix * kinked - qp.eq_rhs;
    EXPECT_NEAR(r_kinked.cwiseAbs().maxCoeff(), 0.5, 1e-9);
  }
}

/// Simpson's rule of f over [a, b] with `intervals` (even) sub-intervals.
template <typename F>
double simpson(F f, double a, double b, int intervals) {
  const double h = (b - a) / intervals;
  double sum = f(a) + f(b);
  for (int q = 1; q < intervals; ++q) {
    sum += (q % 2 == 1 ? 4.0 : 2.0) * f(a + q * h);
  }
  return sum * h / 3.0;
}

TEST(AxisQpObjective, EqualsWeightedSumOfTermsByNumericIntegration) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  const Corridor corridor = make_corridor(kKnots, rng);
  PlannerParams params;
  params.w_jerk = 0.3;
  params.w_end_pos = 2.0;
  params.w_end_vel = 5.0;
  params.w_lat_vel = 0.7;
  params.w_lon_acc = 1.3;
  const AxisState initial{0.0, 10.0, 0.0};
  for (Axis axis : {Axis::kS, Axis::kD}) {
    for (double regularizer : {0.0, 1e-3}) {
      params.hessian_regularizer = regularizer;
      const auto limits = axis_limits(axis, kKnots, initial.velocity, initial.accel, params);
      const QpProblem qp = build_axis_qp(axis, corridor, initial, limits, params);
      ASSERT_EQ(qp.check(), "");
      // The Hessian is symmetric and positive semi-definite.
      EXPECT_LT((qp.hessian - qp.hessian.transpose()).cwiseAbs().maxCoeff(), 1e-12);
      Eigen::VectorXd x(qp.variables());
      for (Eigen::Index k = 0; k < x.size(); ++k) {
        x(k) = 10.0 + u(rng);
      }
      double expected = 0.0;
      for (std::size_t i = 0; i < corridor.segments.size(); ++i) {
        const CorridorSegment& seg = corridor.segments[i];
        std::vector<double> points(x.data() + 6 * i, x.data() + 6 * i + 6);
        const PiecewiseBezier piece({seg.lt, seg.ut}, points);
        const auto squared = [&piece](int order) {
          return [&piece, order](double t) {
            const double value = piece.evaluate(t, order);
            return value * value;
          };
        };
        expected += params.w_jerk * simpson(squared(3), seg.lt, seg.ut, 400);
        if (axis == Axis::kD) {
          expected += params.w_lat_vel * simpson(squared(1), seg.lt, seg.ut, 400);
        } else {
          expected += params.w_lon_acc * simpson(squared(2), seg.lt, seg.ut, 400);
        }
        const double alpha = axis == Axis::kS ? seg.alpha_s : seg.alpha_d;
        const double beta = axis == Axis::kS ? seg.beta_s : seg.beta_d;
        const double end_pos = piece.evaluate(seg.ut, 0) - alpha;
        const double end_vel = piece.evaluate(seg.ut, 1) - beta;
        expected += params.w_end_pos * end_pos * end_pos + params.w_end_vel * end_vel * end_vel;
      }
      // The regulariser is centred on the neutral trajectory: constant speed on s (a linear
      // function's quintic control points are its values at lt + k h / 5), the held initial
      // position on d.
      Eigen::VectorXd neutral(x.size());
      for (std::size_t i = 0; i < corridor.segments.size(); ++i) {
        const CorridorSegment& seg = corridor.segments[i];
        for (int k = 0; k < 6; ++k) {
          const double t = seg.lt - corridor.segments.front().lt + (seg.ut - seg.lt) * k / 5.0;
          neutral(static_cast<Eigen::Index>(6 * i) + k) =
              initial.position + (axis == Axis::kS ? initial.velocity * t : 0.0);
        }
      }
      expected += 0.5 * regularizer * (x - neutral).squaredNorm();
      double constant = 0.5 * regularizer * neutral.squaredNorm();
      for (const CorridorSegment& seg : corridor.segments) {
        const double alpha = axis == Axis::kS ? seg.alpha_s : seg.alpha_d;
        const double beta = axis == Axis::kS ? seg.beta_s : seg.beta_d;
        constant += params.w_end_pos * alpha * alpha + params.w_end_vel * beta * beta;
      }
      const double actual = qp.objective(x) + constant;
      EXPECT_NEAR(actual, expected, 1e-9 * std::abs(expected))
          << "axis " << static_cast<int>(axis) << " reg " << regularizer;
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(qp.hessian);
      EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9);
    }
  }
}

TEST(AxisQpObjective, JerkOnlyModeKeepsOnlyTheJerkIntegral) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  const Corridor corridor = make_corridor(kKnots, rng);
  PlannerParams params;
  params.objective = ObjectiveMode::kJerkOnly;
  params.hessian_regularizer = 0.0;
  const auto limits = axis_limits(Axis::kS, kKnots, 10.0, 0.0, params);
  const QpProblem qp = build_axis_qp(Axis::kS, corridor, {0.0, 10.0, 0.0}, limits, params);
  EXPECT_LT(qp.gradient.cwiseAbs().maxCoeff(), 1e-15);
  // A quadratic (zero jerk) trajectory costs nothing, a cubic one costs w0 * jerk^2 * T.
  Eigen::VectorXd x(qp.variables());
  for (std::size_t i = 0; i < corridor.segments.size(); ++i) {
    const CorridorSegment& seg = corridor.segments[i];
    const double h = seg.ut - seg.lt;
    const double jerk = 1.5;
    const std::array<double, 6> m{u(rng), u(rng), u(rng), jerk / 6.0, 0.0, 0.0};
    const auto b = monomial_to_points(m, h);
    for (int k = 0; k < 6; ++k) {
      x(static_cast<Eigen::Index>(6 * i) + k) = b[static_cast<std::size_t>(k)];
    }
  }
  EXPECT_NEAR(qp.objective(x), params.w_jerk * 1.5 * 1.5 * 5.0, 1e-9);
}

/// One expected inequality row: coefficients over the 6n variables and bounds.
struct Row {
  Eigen::VectorXd coeff;
  double lo;
  double hi;
};

std::vector<Row> expected_rows(Axis axis, const Corridor& corridor,
                               const std::vector<SegmentLimits>& limits, bool hard_front) {
  const auto n = static_cast<Eigen::Index>(6 * corridor.segments.size());
  std::vector<Row> rows;
  for (std::size_t i = 0; i < corridor.segments.size(); ++i) {
    const CorridorSegment& seg = corridor.segments[i];
    const double h = seg.ut - seg.lt;
    const auto o = static_cast<Eigen::Index>(6 * i);
    Interval box = axis == Axis::kS ? seg.s : seg.d;
    if (hard_front && std::isfinite(seg.hard_front_limit)) {
      box.hi = std::min(box.hi, seg.hard_front_limit);
    }
    for (int k = 0; k < 6; ++k) {
      Row r{Eigen::VectorXd::Zero(n), box.lo, box.hi};
      r.coeff(o + k) = 1.0;
      rows.push_back(r);
    }
    for (int k = 0; k < 5; ++k) {  // 5 (c_{k+1} - c_k) / h
      Row r{Eigen::VectorXd::Zero(n), limits[i].velocity.lo, limits[i].velocity.hi};
      r.coeff(o + k) = -5.0 / h;
      r.coeff(o + k + 1) = 5.0 / h;
      rows.push_back(r);
    }
    for (int k = 0; k < 4; ++k) {  // 20 (c_k - 2 c_{k+1} + c_{k+2}) / h^2
      Row r{Eigen::VectorXd::Zero(n), limits[i].acceleration.lo, limits[i].acceleration.hi};
      r.coeff(o + k) = 20.0 / (h * h);
      r.coeff(o + k + 1) = -40.0 / (h * h);
      r.coeff(o + k + 2) = 20.0 / (h * h);
      rows.push_back(r);
    }
    for (int k = 0; k < 3; ++k) {  // 60 (c_{k+3} - 3 c_{k+2} + 3 c_{k+1} - c_k) / h^3
      Row r{Eigen::VectorXd::Zero(n), limits[i].jerk.lo, limits[i].jerk.hi};
      const double f = 60.0 / (h * h * h);
      r.coeff(o + k) = -f;
      r.coeff(o + k + 1) = 3.0 * f;
      r.coeff(o + k + 2) = -3.0 * f;
      r.coeff(o + k + 3) = f;
      rows.push_back(r);
    }
  }
  return rows;
}

/// Every actual row matches a distinct expected row (in any order) and vice versa.
void expect_same_rows(const QpProblem& qp, const std::vector<Row>& expected) {
  ASSERT_EQ(qp.in_matrix.rows(), static_cast<Eigen::Index>(expected.size()));
  std::vector<bool> used(expected.size(), false);
  for (Eigen::Index r = 0; r < qp.in_matrix.rows(); ++r) {
    bool found = false;
    for (std::size_t e = 0; e < expected.size() && !found; ++e) {
      if (used[e]) {
        continue;
      }
      const double scale = std::max(1.0, expected[e].coeff.cwiseAbs().maxCoeff());
      const bool same = (qp.in_matrix.row(r).transpose() - expected[e].coeff).cwiseAbs().maxCoeff() <=
                            1e-12 * scale &&
                        qp.in_lower(r) == expected[e].lo && qp.in_upper(r) == expected[e].hi;
      if (same) {
        used[e] = true;
        found = true;
      }
    }
    EXPECT_TRUE(found) << "row " << r << " matches no expected row";
  }
}

TEST(AxisQpInequalities, RowsMatchCorridorAndLimits) {
  std::mt19937 rng(5);
  const Corridor corridor = make_corridor(kKnots, rng);
  PlannerParams params;
  for (Axis axis : {Axis::kS, Axis::kD}) {
    const auto limits = axis_limits(axis, kKnots, 1.0, 0.0, params);
    const QpProblem qp = build_axis_qp(axis, corridor, {0.0, 1.0, 0.0}, limits, params);
    expect_same_rows(qp, expected_rows(axis, corridor, limits, false));
  }
}

TEST(AxisQpInequalities, HardFrontLimitCapsLongitudinalPositionsOnly) {
  std::mt19937 rng(6);
  Corridor corridor = make_corridor(kKnots, rng);
  corridor.segments[2].hard_front_limit = 40.0;  // below that segment's s.hi
  corridor.segments[4].hard_front_limit = 1e6;   // above: no effect
  ASSERT_LT(40.0, corridor.segments[2].s.hi);
  PlannerParams params;
  params.front_agent = FrontAgentMode::kHardDistance;
  const auto limits_s = axis_limits(Axis::kS, kKnots, 1.0, 0.0, params);
  const QpProblem qp_s = build_axis_qp(Axis::kS, corridor, {0.0, 1.0, 0.0}, limits_s, params);
  expect_same_rows(qp_s, expected_rows(Axis::kS, corridor, limits_s, true));
  int capped = 0;
  for (Eigen::Index r = 0; r < qp_s.in_upper.size(); ++r) {
    capped += qp_s.in_upper(r) == 40.0 ? 1 : 0;
  }
  EXPECT_EQ(capped, 6);
  const auto limits_d = axis_limits(Axis::kD, kKnots, 0.0, 0.0, params);
  const QpProblem qp_d = build_axis_qp(Axis::kD, corridor, {0.0, 0.0, 0.0}, limits_d, params);
  expect_same_rows(qp_d, expected_rows(Axis::kD, corridor, limits_d, false));
  // Soft-target mode ignores the limit.
  params.front_agent = FrontAgentMode::kSoftTarget;
  const QpProblem qp_soft = build_axis_qp(Axis::kS, corridor, {0.0, 1.0, 0.0}, limits_s, params);
  expect_same_rows(qp_soft, expected_rows(Axis::kS, corridor, limits_s, false));
}

TEST(AxisQpProblem, InvalidArgumentsGiveRejectedProblem) {
  std::mt19937 rng(7);
  const Corridor corridor = make_corridor(kKnots, rng);
  const PlannerParams params;
  const auto limits = axis_limits(Axis::kS, kKnots, 1.0, 0.0, params);
  std::vector<SegmentLimits> short_limits(limits.begin(), limits.end() - 1);
  EXPECT_NE(build_axis_qp(Axis::kS, corridor, {0.0, 1.0, 0.0}, short_limits, params).check(), "");
  EXPECT_NE(build_axis_qp(Axis::kS, Corridor{}, {0.0, 1.0, 0.0}, {}, params).check(), "");
  Corridor degenerate = corridor;
  degenerate.segments[3].ut = degenerate.segments[3].lt;
  EXPECT_NE(build_axis_qp(Axis::kS, degenerate, {0.0, 1.0, 0.0}, limits, params).check(), "");
}

TEST(AxisQpLimits, NormalLimitsFromParameters) {
  PlannerParams params;
  params.v_min = 1.0;
  params.v_max = 25.0;
  params.a_s_max = 2.5;
  params.j_s_max = 3.0;
  params.v_d_max = 1.5;
  params.a_d_max = 1.2;
  params.j_d_max = 0.9;
  const auto s = axis_limits(Axis::kS, kKnots, 10.0, 0.5, params);
  const auto d = axis_limits(Axis::kD, kKnots, 0.2, -0.1, params);
  ASSERT_EQ(s.size(), 7u);
  ASSERT_EQ(d.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(s[i].velocity, (Interval{1.0, 25.0}));
    EXPECT_EQ(s[i].acceleration, (Interval{-2.5, 2.5}));
    EXPECT_EQ(s[i].jerk, (Interval{-3.0, 3.0}));
    EXPECT_EQ(d[i].velocity, (Interval{-1.5, 1.5}));
    EXPECT_EQ(d[i].acceleration, (Interval{-1.2, 1.2}));
    EXPECT_EQ(d[i].jerk, (Interval{-0.9, 0.9}));
  }
  EXPECT_TRUE(axis_limits(Axis::kS, {0.0}, 10.0, 0.0, params).empty());
}

TEST(AxisQpLimits, AccelerationBeyondLimitWidensAlongJerkEnvelope) {
  const PlannerParams params;  // a_s_max = j_s_max = 2
  // a0 = 3: envelope 3 - 2 t at lt = 0, 0.4, 0.9 is 3, 2.2, 1.2 (< 2: normal).
  const auto up = axis_limits(Axis::kS, kKnots, 10.0, 3.0, params);
  const std::array<double, 7> hi{3.0, 2.2, 2.0, 2.0, 2.0, 2.0, 2.0};
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_GE(up[i].acceleration.hi, hi[i]);
    EXPECT_NEAR(up[i].acceleration.hi, hi[i], 1e-5);
    EXPECT_EQ(up[i].acceleration.lo, -2.0);
    EXPECT_EQ(up[i].jerk, (Interval{-2.0, 2.0}));
  }
  // v grows by at most a0^2 / (2 j) = 2.25 < v_max - 10: no velocity widening.
  for (const SegmentLimits& l : up) {
    EXPECT_EQ(l.velocity, (Interval{0.0, 20.0}));
  }
  // a0 = -3.5 on d: envelope -3.5 + 2 t: -3.5, -2.7, -1.7 -> normal from segment 2 on.
  const auto down = axis_limits(Axis::kD, kKnots, 0.0, -3.5, params);
  const std::array<double, 7> lo{-3.5, -2.7, -2.0, -2.0, -2.0, -2.0, -2.0};
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_LE(down[i].acceleration.lo, lo[i]);
    EXPECT_NEAR(down[i].acceleration.lo, lo[i], 1e-5);
    EXPECT_EQ(down[i].acceleration.hi, 2.0);
  }
}

/// Speed of the continuous time-optimal braking from (v0, 0) with limits a, j at time t
/// (valid while braking: jerk -j until -a, then hold).
double optimal_braking_speed(double v0, double a, double j, double t) {
  const double ramp = a / j;
  if (t <= ramp) {
    return v0 - j * t * t / 2.0;
  }
  return v0 - a * ramp / 2.0 - a * (t - ramp);
}

TEST(AxisQpLimits, SpeedAboveLimitWidensForFirstSegmentsOnly) {
  const PlannerParams params;
  const double v0 = 24.0;
  const auto limits = axis_limits(Axis::kS, kKnots, v0, 0.0, params);
  ASSERT_EQ(limits.size(), 7u);
  // The first velocity control point is v0 itself.
  EXPECT_GE(limits[0].velocity.hi, v0);
  EXPECT_NEAR(limits[0].velocity.hi, v0, 1e-4);
  for (std::size_t i = 0; i < 7; ++i) {
    const double lt = kKnots[i];
    const double fastest = optimal_braking_speed(v0, 2.0, 2.0, lt);
    // Necessary: no trajectory is slower than the fastest braking at lt_i.
    EXPECT_GE(limits[i].velocity.hi, std::max(20.0, fastest) - 1e-12) << i;
    // Fast return: at most 0.1 m/s above it.
    EXPECT_LE(limits[i].velocity.hi, std::max(20.0, fastest + 0.1)) << i;
    EXPECT_EQ(limits[i].velocity.lo, 0.0);
    EXPECT_EQ(limits[i].acceleration, (Interval{-2.0, 2.0}));
    if (i > 0) {
      EXPECT_LE(limits[i].velocity.hi, limits[i - 1].velocity.hi);
    }
  }
  // The fastest braking reaches 20 m/s at t = 2.5 s: from lt = 3 s on the limit is normal.
  EXPECT_EQ(limits[5].velocity.hi, 20.0);
  EXPECT_EQ(limits[6].velocity.hi, 20.0);
  // Lateral speed beyond its limit widens the upper side the same way (v_d_max = 2).
  const auto lateral = axis_limits(Axis::kD, kKnots, 2.6, 0.0, params);
  EXPECT_NEAR(lateral[0].velocity.hi, 2.6, 1e-5);
  EXPECT_EQ(lateral[6].velocity.hi, 2.0);
  EXPECT_EQ(lateral[0].velocity.lo, -2.0);
}

/// The corridor for the feasibility tests: wide boxes around the reach of (s0, v0).
Corridor wide_corridor(double s0, double v0, double alpha_speed) {
  Corridor corridor;
  for (std::size_t i = 0; i + 1 < kKnots.size(); ++i) {
    CorridorSegment seg;
    seg.lt = kKnots[i];
    seg.ut = kKnots[i + 1];
    seg.s = {s0 - 5.0, s0 + (v0 + 10.0) * seg.ut + 5.0};
    seg.d = {-15.0, 25.0};
    seg.alpha_s = s0 + alpha_speed * seg.ut;
    seg.beta_s = alpha_speed;
    seg.alpha_d = 0.0;
    seg.beta_d = 0.0;
    seg.hard_front_limit = kInf;
    corridor.segments.push_back(seg);
  }
  return corridor;
}

struct InitialCase {
  Axis axis;
  double v0;
  double a0;
};

TEST(AxisQpFeasibility, InitialStateOutsideLimitsIsFeasibleOnlyWithWidening) {
  const PlannerParams params;
  // Beyond: speed, acceleration, both, a lateral state beyond both, and a slow braking state
  // whose speed must dip below v_min = 0 whatever the jerk does.
  const std::vector<InitialCase> cases{{Axis::kS, 24.0, 0.0},  {Axis::kS, 15.0, 3.0},
                                       {Axis::kS, 15.0, -3.5}, {Axis::kS, 22.0, 1.5},
                                       {Axis::kS, 23.0, -3.0}, {Axis::kD, 2.6, 2.5},
                                       {Axis::kD, -2.4, 0.5},  {Axis::kS, 0.3, -2.0}};
  for (const InitialCase& c : cases) {
    const Corridor corridor = wide_corridor(0.0, std::abs(c.v0), 15.0);
    const AxisState initial{0.0, c.v0, c.a0};
    const auto widened = axis_limits(c.axis, kKnots, c.v0, c.a0, params);
    const std::vector<SegmentLimits> normal(7, axis_limits(c.axis, kKnots, 1.0, 0.0, params)[0]);
    const QpProblem qp = build_axis_qp(c.axis, corridor, initial, widened, params);
    const QpProblem qp_normal = build_axis_qp(c.axis, corridor, initial, normal, params);
    ASSERT_EQ(qp.check(), "");
    for (QpBackend backend : {QpBackend::kClp, QpBackend::kActiveSet}) {
      const auto solver = make_qp_solver(backend);
      ASSERT_NE(solver, nullptr);
      const QpSolution solution = solver->solve(qp);
      ASSERT_EQ(solution.status, QpStatus::kSolved)
          << solver->name() << " v0 " << c.v0 << " a0 " << c.a0 << ": " << to_string(solution.status);
      EXPECT_LT(qp.max_violation(solution.x), 1e-6);
      // The solution starts at the initial state and is back inside the normal limits at the
      // last knots.
      std::vector<double> points(solution.x.data(), solution.x.data() + solution.x.size());
      const PiecewiseBezier curve(kKnots, points);
      EXPECT_NEAR(curve.evaluate(0.0, 1), c.v0, 1e-6);
      EXPECT_NEAR(curve.evaluate(0.0, 2), c.a0, 1e-6);
      const SegmentLimits& n = normal[0];
      for (double t : {4.0, 5.0}) {
        const double v = curve.evaluate(t, 1);
        const double a = curve.evaluate(t, 2);
        EXPECT_GE(v, n.velocity.lo - 1e-6) << t;
        EXPECT_LE(v, n.velocity.hi + 1e-6) << t;
        EXPECT_GE(a, n.acceleration.lo - 1e-6) << t;
        EXPECT_LE(a, n.acceleration.hi + 1e-6) << t;
      }
      // Without widening the same problem has no solution.
      const QpSolution none = solver->solve(qp_normal);
      EXPECT_NE(none.status, QpStatus::kSolved) << solver->name() << " v0 " << c.v0 << " a0 " << c.a0;
    }
  }
}

/// Distance braking at `decel` from v0 (>= 0) for t, stopping at rest.
double braking_distance_by_hand(double v0, double decel, double t) {
  const double stop = v0 / decel;
  return t >= stop ? v0 * stop / 2.0 : v0 * t - decel * t * t / 2.0;
}

TEST(AxisQpFeasibility, SpeedAboveLimitInReachCorridorSolvesWithBothBackends) {
  // The corridor of an empty road: s between braking at a_max from t = 0 (at lt) and keeping
  // v0 (at ut). The widened speed bounds are attained by the recovery reference at the knots,
  // which is degenerate without a margin; both backends must solve every case.
  const PlannerParams params;
  const double s0 = 500.0;
  for (double v0 : {20.5, 21.0, 22.0, 23.0, 24.5, 26.0}) {
    for (double a0 : {0.0, -0.6, -1.5}) {
      Corridor corridor;
      for (std::size_t i = 0; i + 1 < kKnots.size(); ++i) {
        CorridorSegment seg;
        seg.lt = kKnots[i];
        seg.ut = kKnots[i + 1];
        seg.s = {s0 + braking_distance_by_hand(v0, 2.0, seg.lt), s0 + v0 * seg.ut};
        seg.alpha_s = seg.s.hi;
        seg.beta_s = 20.0;
        seg.hard_front_limit = kInf;
        corridor.segments.push_back(seg);
      }
      const auto limits = axis_limits(Axis::kS, kKnots, v0, a0, params);
      const QpProblem qp = build_axis_qp(Axis::kS, corridor, {s0, v0, a0}, limits, params);
      for (QpBackend backend : {QpBackend::kClp, QpBackend::kActiveSet}) {
        const auto solver = make_qp_solver(backend);
        const QpSolution solution = solver->solve(qp);
        EXPECT_EQ(solution.status, QpStatus::kSolved)
            << solver->name() << " v0 " << v0 << " a0 " << a0 << ": " << to_string(solution.status);
      }
    }
  }
}

}  // namespace
}  // namespace asvp
