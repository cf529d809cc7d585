/// @file test_qp_backends.cpp
/// The QP layer: QpProblem helpers, both backends on hand-computed problems, a cross-check of
/// the Goldfarb-Idnani solver against CLP on random planner-shaped problems, infeasible and
/// invalid problems, determinism.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "asvp/qp.hpp"
#include "qp/active_set.hpp"

namespace asvp {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::array<QpBackend, 2> kBackends{QpBackend::kActiveSet, QpBackend::kClp};

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int uniform_int(std::mt19937_64& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

/// A problem with no constraints: the 0 x 0 default matrices.
QpProblem unconstrained(const MatrixXd& h, const VectorXd& g) {
  QpProblem p;
  p.hessian = h;
  p.gradient = g;
  return p;
}

/// Adds inequality rows lower <= a x <= upper.
void add_rows(QpProblem& p, const MatrixXd& a, const VectorXd& lower, const VectorXd& upper) {
  const Index old = p.in_matrix.rows();
  MatrixXd m(old + a.rows(), p.variables());
  VectorXd lo(old + a.rows());
  VectorXd up(old + a.rows());
  if (old > 0) {
    m.topRows(old) = p.in_matrix;
    lo.head(old) = p.in_lower;
    up.head(old) = p.in_upper;
  }
  m.bottomRows(a.rows()) = a;
  lo.tail(a.rows()) = lower;
  up.tail(a.rows()) = upper;
  p.in_matrix = m;
  p.in_lower = lo;
  p.in_upper = up;
}

VectorXd vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Index>(values.size()));
  Index i = 0;
  for (const double x : values) {
    v(i++) = x;
  }
  return v;
}

// ------------------------------------------------------------------ random problems

/// Rows of the derivative control points (orders 0..3) of a degree-5 Bezier segment of
/// duration dt, written from the textbook formula: order r has 6 - r rows,
/// row k of order r+1 = (5 - r) (row k+1 - row k of order r) / dt.
MatrixXd derivative_rows(int order, double dt) {
  MatrixXd rows = MatrixXd::Identity(6, 6);
  for (int r = 0; r < order; ++r) {
    MatrixXd next(rows.rows() - 1, 6);
    for (Index k = 0; k < next.rows(); ++k) {
      next.row(k) = static_cast<double>(5 - r) * (rows.row(k + 1) - rows.row(k)) / dt;
    }
    rows = next;
  }
  return rows;
}

/// A problem and a point known to satisfy its constraints.
struct Planted {
  QpProblem qp;
  VectorXd x0;
};

/// Shaped like the planner's axis QP: k segments of 6 control points, initial-state and C2
/// equalities, position / velocity / acceleration / jerk rows on every control point, the
/// bounds placed around a feasible x0 with random slacks (10 % tight, 10 % one-sided), a
/// jerk + acceleration + end-target objective with weights 0.1..10 and dT 0.4..1.
Planted planner_like(std::mt19937_64& rng, int k) {
  const Index n = 6 * k;
  std::vector<double> dts(static_cast<std::size_t>(k));
  for (double& t : dts) {
    t = uniform(rng, 0.4, 1.0);
  }
  auto seg_row = [n](int seg, const MatrixXd& rows, Index r) {
    VectorXd e = VectorXd::Zero(n);
    e.segment(6 * seg, 6) = rows.row(r).transpose();
    return e;
  };
  Planted out;
  QpProblem& p = out.qp;
  // Equalities: position, velocity, acceleration at t = 0; C2 at every joint.
  std::vector<VectorXd> eq;
  for (int o = 0; o < 3; ++o) {
    eq.push_back(seg_row(0, derivative_rows(o, dts[0]), 0));
  }
  for (int i = 0; i + 1 < k; ++i) {
    for (int o = 0; o < 3; ++o) {
      const MatrixXd left = derivative_rows(o, dts[static_cast<std::size_t>(i)]);
      const MatrixXd right = derivative_rows(o, dts[static_cast<std::size_t>(i) + 1]);
      eq.push_back(seg_row(i, left, left.rows() - 1) - seg_row(i + 1, right, 0));
    }
  }
  p.eq_matrix.resize(static_cast<Index>(eq.size()), n);
  for (Index r = 0; r < p.eq_matrix.rows(); ++r) {
    p.eq_matrix.row(r) = eq[static_cast<std::size_t>(r)].transpose();
  }
  // A rough trajectory, projected onto the joints (C2 right-hand sides 0).
  VectorXd x0(n);
  double s = uniform(rng, -50.0, 200.0);
  double v = uniform(rng, 0.0, 20.0);
  for (int i = 0; i < k; ++i) {
    const double a = uniform(rng, -2.0, 2.0);
    for (int j = 0; j < 6; ++j) {
      const double t = dts[static_cast<std::size_t>(i)] * j / 5.0;
      x0(6 * i + j) = s + v * t + 0.5 * a * t * t + uniform(rng, -0.05, 0.05);
    }
    s = x0(6 * i + 5);
    v = std::max(0.0, v + uniform(rng, -1.0, 1.0));
  }
  p.eq_rhs = p.eq_matrix * x0;
  p.eq_rhs.tail(p.eq_rhs.size() - 3).setZero();
  const MatrixXd& aeq = p.eq_matrix;
  x0 -= aeq.transpose() * (aeq * aeq.transpose()).ldlt().solve(aeq * x0 - p.eq_rhs);
  out.x0 = x0;
  // Inequalities on every derivative control point.
  std::vector<VectorXd> rows;
  for (int i = 0; i < k; ++i) {
    for (int o = 0; o < 4; ++o) {
      const MatrixXd d = derivative_rows(o, dts[static_cast<std::size_t>(i)]);
      for (Index r = 0; r < d.rows(); ++r) {
        rows.push_back(seg_row(i, d, r));
      }
    }
  }
  const auto m = static_cast<Index>(rows.size());
  p.in_matrix.resize(m, n);
  for (Index r = 0; r < m; ++r) {
    p.in_matrix.row(r) = rows[static_cast<std::size_t>(r)].transpose();
  }
  const VectorXd ax = p.in_matrix * x0;
  p.in_lower.resize(m);
  p.in_upper.resize(m);
  for (Index r = 0; r < m; ++r) {
    const double scale = std::max(1.0, 0.05 * std::abs(ax(r)));
    auto slack = [&]() {
      const int kind = uniform_int(rng, 0, 9);
      if (kind == 0) {
        return 0.0;
      }
      if (kind == 1) {
        return kInf;
      }
      return scale * std::pow(10.0, uniform(rng, -3.0, 0.5));
    };
    p.in_lower(r) = ax(r) - slack();
    p.in_upper(r) = ax(r) + slack();
  }
  // Objective: jerk, acceleration, end position and end velocity targets.
  p.hessian = MatrixXd::Zero(n, n);
  p.gradient = VectorXd::Zero(n);
  for (int i = 0; i < k; ++i) {
    const double dt = dts[static_cast<std::size_t>(i)];
    const double w_jerk = uniform(rng, 0.1, 10.0);
    const double w_acc = uniform(rng, 0.1, 10.0);
    const double w_pos = uniform(rng, 0.1, 10.0);
    const double w_vel = uniform(rng, 0.1, 10.0);
    const MatrixXd j3 = derivative_rows(3, dt);
    const MatrixXd a2 = derivative_rows(2, dt);
    const VectorXd v_end = derivative_rows(1, dt).row(4).transpose();
    auto block = p.hessian.block(6 * i, 6 * i, 6, 6);
    block += w_jerk * dt * j3.transpose() * j3 + w_acc * dt * a2.transpose() * a2;
    block(5, 5) += w_pos;
    block += w_vel * v_end * v_end.transpose();
    const double target_s = x0(6 * i + 5) + uniform(rng, -30.0, 30.0);
    const double target_v = uniform(rng, -5.0, 25.0);
    p.gradient(6 * i + 5) -= w_pos * target_s;
    p.gradient.segment(6 * i, 6) -= w_vel * target_v * v_end;
  }
  p.hessian += 1e-6 * MatrixXd::Identity(n, n);
  return out;
}

/// Dense random problem: H = M'M + 1e-6 I (M of random rank, rows scaled 0.1..10), dense
/// equality and inequality rows around a feasible x0; `tight` is the chance of a zero slack.
Planted dense_random(std::mt19937_64& rng, int n, int m_eq, int m_in, double tight) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Planted out;
  QpProblem& p = out.qp;
  const int rank = std::max(1, n - uniform_int(rng, 0, n / 2));
  MatrixXd m(rank, n);
  for (Index i = 0; i < rank; ++i) {
    const double row_scale = std::pow(10.0, uniform(rng, -1.0, 1.0));
    for (Index j = 0; j < n; ++j) {
      m(i, j) = normal(rng) * row_scale;
    }
  }
  const MatrixXd h = m.transpose() * m + 1e-6 * MatrixXd::Identity(n, n);
  p.hessian = 0.5 * (h + h.transpose());
  p.gradient.resize(n);
  for (Index j = 0; j < n; ++j) {
    p.gradient(j) = 10.0 * normal(rng);
  }
  out.x0.resize(n);
  for (Index j = 0; j < n; ++j) {
    out.x0(j) = normal(rng);
  }
  p.eq_matrix.resize(m_eq, n);
  for (Index i = 0; i < m_eq; ++i) {
    for (Index j = 0; j < n; ++j) {
      p.eq_matrix(i, j) = normal(rng);
    }
  }
  p.eq_rhs = p.eq_matrix * out.x0;
  p.in_matrix.resize(m_in, n);
  for (Index i = 0; i < m_in; ++i) {
    for (Index j = 0; j < n; ++j) {
      p.in_matrix(i, j) = normal(rng);
    }
  }
  const VectorXd ax = p.in_matrix * out.x0;
  p.in_lower.resize(m_in);
  p.in_upper.resize(m_in);
  for (Index i = 0; i < m_in; ++i) {
    auto slack = [&]() {
      const double u = uniform(rng, 0.0, 1.0);
      if (u < tight) {
        return 0.0;
      }
      if (u < tight + 0.15) {
        return kInf;
      }
      return std::pow(10.0, uniform(rng, -2.0, 1.0));
    };
    p.in_lower(i) = ax(i) - slack();
    p.in_upper(i) = ax(i) + slack();
  }
  return out;
}

// ------------------------------------------------------------------ QpProblem helpers

TEST(QpProblem, ObjectiveAndViolationByHand) {
  QpProblem p = unconstrained((MatrixXd(2, 2) << 2, 1, 1, 4).finished(), vec({-1, 3}));
  p.eq_matrix = (MatrixXd(1, 2) << 1, 1).finished();
  p.eq_rhs = vec({1});
  add_rows(p, (MatrixXd(2, 2) << 1, 0, 0, 1).finished(), vec({0, -kInf}), vec({kInf, 0.5}));
  const VectorXd x = vec({2, 1});
  // 0.5 (2*4 + 2*1*2*1 + 4*1) - 2 + 3 = 0.5 * 16 + 1 = 9
  EXPECT_DOUBLE_EQ(p.objective(x), 9.0);
  // equality: |3 - 1| = 2; x2 <= 0.5 violated by 0.5; x1 >= 0 fine.
  EXPECT_DOUBLE_EQ(p.max_violation(x), 2.0);
  EXPECT_DOUBLE_EQ(p.max_violation(vec({0.5, 0.5})), 0.0);
  EXPECT_DOUBLE_EQ(p.max_violation(vec({1.25, -0.25})), 0.0);
  EXPECT_DOUBLE_EQ(p.max_violation(vec({-0.25, 1.25})), 0.75);  // x1 >= 0 and x2 <= 0.5
  EXPECT_TRUE(std::isinf(p.max_violation(vec({1, 2, 3}))));     // wrong size
  EXPECT_TRUE(std::isinf(p.max_violation(vec({kNaN, 0.0}))));
  EXPECT_TRUE(std::isnan(p.objective(vec({1}))));
  EXPECT_TRUE(p.check().empty()) << p.check();
}

TEST(QpProblem, StatusNamesAndFactory) {
  const std::array<QpStatus, 5> all{QpStatus::kSolved, QpStatus::kInfeasible,
                                    QpStatus::kMaxIterations, QpStatus::kNumericalError,
                                    QpStatus::kInvalidProblem};
  EXPECT_STREQ(to_string(QpStatus::kSolved), "solved");
  EXPECT_STREQ(to_string(QpStatus::kInfeasible), "infeasible");
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      EXPECT_STRNE(to_string(all[i]), to_string(all[j]));
    }
  }
  auto as = make_qp_solver(QpBackend::kActiveSet);
  auto clp = make_qp_solver(QpBackend::kClp);
  ASSERT_NE(as, nullptr);
  ASSERT_NE(clp, nullptr);
  EXPECT_STREQ(as->name(), "active-set");
  EXPECT_STREQ(clp->name(), "clp");
}

// ------------------------------------------------------------------ hand-computed problems

/// Solves with both backends and compares with the analytic minimiser.
void expect_minimiser(const QpProblem& p, const VectorXd& expected_x, double expected_f,
                      const std::string& what) {
  for (const QpBackend backend : kBackends) {
    auto solver = make_qp_solver(backend);
    const QpSolution s = solver->solve(p);
    ASSERT_EQ(s.status, QpStatus::kSolved) << what << " " << solver->name();
    ASSERT_EQ(s.x.size(), expected_x.size()) << what << " " << solver->name();
    for (Index i = 0; i < expected_x.size(); ++i) {
      EXPECT_NEAR(s.x(i), expected_x(i), 1e-6) << what << " " << solver->name() << " x" << i;
    }
    EXPECT_NEAR(s.objective, expected_f, 1e-6) << what << " " << solver->name();
    EXPECT_NEAR(p.objective(s.x), s.objective, 1e-12) << what << " " << solver->name();
  }
}

TEST(QpHandComputed, Unconstrained) {
  // 0.5 (2 x1^2 + 4 x2^2) - 2 x1 - 8 x2: x = (1, 2), f = 0.5 (2 + 16) - 18 = -9.
  expect_minimiser(unconstrained((MatrixXd(2, 2) << 2, 0, 0, 4).finished(), vec({-2, -8})),
                   vec({1, 2}), -9.0, "diagonal");
  // Coupled: H = [[4, 2], [2, 2]], g = (-2, 0): x = H^{-1}(2, 0) = (1, -1), f = -1.
  expect_minimiser(unconstrained((MatrixXd(2, 2) << 4, 2, 2, 2).finished(), vec({-2, 0})),
                   vec({1, -1}), -1.0, "coupled");
}

TEST(QpHandComputed, InactiveConstraintsLeaveTheMinimiser) {
  QpProblem p = unconstrained((MatrixXd(2, 2) << 2, 0, 0, 4).finished(), vec({-2, -8}));
  add_rows(p, (MatrixXd(3, 2) << 1, 0, 0, 1, 1, 1).finished(), vec({-5, -kInf, -kInf}),
           vec({5, 10, kInf}));
  expect_minimiser(p, vec({1, 2}), -9.0, "inactive");
}

TEST(QpHandComputed, OneActiveBound) {
  // (x1 - 1)^2 + (x2 - 2)^2 - 5 = 0.5 x'(2I)x - 2 x1 - 4 x2.
  const MatrixXd h = 2.0 * MatrixXd::Identity(2, 2);
  const VectorXd g = vec({-2, -4});
  {
    // x1 + x2 <= 1: the projection of (1, 2) onto x1 + x2 = 1 is (0, 1), f = 2 - 5 = -3.
    QpProblem p = unconstrained(h, g);
    add_rows(p, (MatrixXd(1, 2) << 1, 1).finished(), vec({-kInf}), vec({1}));
    expect_minimiser(p, vec({0, 1}), -3.0, "upper row");
  }
  {
    // x1 >= 3 (one-sided): x = (3, 2), f = 4 - 5 = -1.
    QpProblem p = unconstrained(h, g);
    add_rows(p, (MatrixXd(1, 2) << 1, 0).finished(), vec({3}), vec({kInf}));
    expect_minimiser(p, vec({3, 2}), -1.0, "lower bound");
  }
  {
    // -1 <= x2 <= 0.5 two-sided, upper side active: x = (1, 0.5), f = 2.25 - 5 = -2.75.
    QpProblem p = unconstrained(h, g);
    add_rows(p, (MatrixXd(1, 2) << 0, 1).finished(), vec({-1}), vec({0.5}));
    expect_minimiser(p, vec({1, 0.5}), -2.75, "two-sided");
  }
  {
    // The same bound scaled by 1000 (row units must not matter): 1000 x2 <= 500.
    QpProblem p = unconstrained(h, g);
    add_rows(p, (MatrixXd(1, 2) << 0, 1000).finished(), vec({-1000}), vec({500}));
    expect_minimiser(p, vec({1, 0.5}), -2.75, "scaled row");
  }
}

TEST(QpHandComputed, EqualityOnly) {
  // min 0.5 x' diag(1, 2, 4) x s.t. x1 + x2 + x3 = 3: x_i = lambda / h_i with
  // lambda (1 + 1/2 + 1/4) = 3, lambda = 12/7: x = (12/7, 6/7, 3/7), f = lambda * 3 / 2 = 18/7.
  QpProblem p = unconstrained(VectorXd(vec({1, 2, 4})).asDiagonal(), VectorXd::Zero(3));
  p.eq_matrix = (MatrixXd(1, 3) << 1, 1, 1).finished();
  p.eq_rhs = vec({3});
  expect_minimiser(p, vec({12.0 / 7, 6.0 / 7, 3.0 / 7}), 18.0 / 7, "equality");

  // The same equality given as an inequality row with lower == upper.
  QpProblem q = unconstrained(VectorXd(vec({1, 2, 4})).asDiagonal(), VectorXd::Zero(3));
  add_rows(q, (MatrixXd(1, 3) << 1, 1, 1).finished(), vec({3}), vec({3}));
  expect_minimiser(q, vec({12.0 / 7, 6.0 / 7, 3.0 / 7}), 18.0 / 7, "row with lower == upper");

  // Two equalities pinning x1 = 1, x3 = 2 and a redundant third (their sum): x2 free, = 0.
  QpProblem r = unconstrained(MatrixXd::Identity(3, 3), VectorXd::Zero(3));
  r.eq_matrix = (MatrixXd(3, 3) << 1, 0, 0, 0, 0, 1, 1, 0, 1).finished();
  r.eq_rhs = vec({1, 2, 3});
  expect_minimiser(r, vec({1, 0, 2}), 2.5, "redundant equality");
}

TEST(QpHandComputed, EqualityAndActiveInequality) {
  // min 0.5 |x|^2 - x3 s.t. x1 + x2 = 2, x3 <= 0.5, x1 - x2 >= 1:
  // x3 wants 1 -> 0.5; x1 = x2 = 1 violates x1 - x2 >= 1 -> x1 = 1.5, x2 = 0.5.
  // f = 0.5 (2.25 + 0.25 + 0.25) - 0.5 = 0.875.
  QpProblem p = unconstrained(MatrixXd::Identity(3, 3), vec({0, 0, -1}));
  p.eq_matrix = (MatrixXd(1, 3) << 1, 1, 0).finished();
  p.eq_rhs = vec({2});
  add_rows(p, (MatrixXd(2, 3) << 0, 0, 1, 1, -1, 0).finished(), vec({-kInf, 1}),
           vec({0.5, kInf}));
  expect_minimiser(p, vec({1.5, 0.5, 0.5}), 0.875, "mixed");
}

// ------------------------------------------------------------------ the cross-check

struct CrossCheckStats {
  int problems = 0;
  double worst_relative = 0.0;
  double worst_violation = 0.0;
};

/// Both backends must solve; objectives within 1e-6 relative, both points feasible to 1e-7,
/// neither worse than the planted feasible point.
void cross_check(const Planted& planted, QpSolver& active_set, QpSolver& clp,
                 CrossCheckStats& stats, const std::string& what) {
  const QpProblem& p = planted.qp;
  ASSERT_LE(p.max_violation(planted.x0), 1e-9) << what << ": generator bug";
  const QpSolution a = active_set.solve(p);
  const QpSolution b = clp.solve(p);
  ASSERT_EQ(a.status, QpStatus::kSolved) << what << ": active-set " << to_string(a.status);
  ASSERT_EQ(b.status, QpStatus::kSolved) << what << ": clp " << to_string(b.status);
  const double va = p.max_violation(a.x);
  const double vb = p.max_violation(b.x);
  EXPECT_LE(va, 1e-7) << what;
  EXPECT_LE(vb, 1e-7) << what;
  const double fa = p.objective(a.x);
  const double fb = p.objective(b.x);
  const double scale = std::max(1.0, std::abs(fa));
  const double rel = std::abs(fa - fb) / scale;
  EXPECT_LE(rel, 1e-6) << what << ": f active-set " << fa << " clp " << fb;
  const double f0 = p.objective(planted.x0);
  EXPECT_LE(fa, f0 + 1e-9 * std::max(1.0, std::abs(f0))) << what;
  ++stats.problems;
  stats.worst_relative = std::max(stats.worst_relative, rel);
  stats.worst_violation = std::max({stats.worst_violation, va, vb});
}

TEST(QpCrossCheck, PlannerShapedProblemsAgreeWithClp) {
  auto active_set = make_qp_solver(QpBackend::kActiveSet);
  auto clp = make_qp_solver(QpBackend::kClp);
  CrossCheckStats stats;
  for (const std::uint64_t seed : {11ULL, 2024ULL, 777ULL, 31337ULL}) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < 270; ++i) {
      const int k = 2 + i % 6;  // n = 12 .. 42
      const Planted planted = planner_like(rng, k);
      cross_check(planted, *active_set, *clp, stats,
                  "seed " + std::to_string(seed) + " problem " + std::to_string(i));
      if (HasFatalFailure()) {
        return;
      }
    }
  }
  EXPECT_GE(stats.problems, 1000);
  RecordProperty("worst_relative_objective_difference", std::to_string(stats.worst_relative));
}

TEST(QpCrossCheck, DenseAndDegenerateProblemsAgreeWithClp) {
  // Dense rows; a quarter of them with many zero slacks, so that more constraints than
  // variables pass through x0 (degenerate vertices).
  auto active_set = make_qp_solver(QpBackend::kActiveSet);
  auto clp = make_qp_solver(QpBackend::kClp);
  CrossCheckStats stats;
  for (const std::uint64_t seed : {5ULL, 99ULL}) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < 60; ++i) {
      const int n = 6 * (2 + i % 6);
      const Planted planted = dense_random(rng, n, n / 3, 4 * n, 0.05 * (i % 4));
      cross_check(planted, *active_set, *clp, stats,
                  "seed " + std::to_string(seed) + " problem " + std::to_string(i));
      if (HasFatalFailure()) {
        return;
      }
    }
  }
  EXPECT_EQ(stats.problems, 120);
}

// ------------------------------------------------------------------ infeasible problems

void expect_infeasible(const QpProblem& p, const std::string& what) {
  ASSERT_TRUE(p.check().empty()) << what << ": " << p.check();
  for (const QpBackend backend : kBackends) {
    auto solver = make_qp_solver(backend);
    const QpSolution s = solver->solve(p);
    EXPECT_EQ(s.status, QpStatus::kInfeasible)
        << what << " " << solver->name() << ": " << to_string(s.status);
    EXPECT_EQ(s.x.size(), 0) << what << " " << solver->name();
  }
}

TEST(QpInfeasible, HandMadeContradictions) {
  const MatrixXd h = MatrixXd::Identity(2, 2);
  const VectorXd g = vec({1, -1});
  {
    QpProblem p = unconstrained(h, g);  // x1 >= 1 and x1 <= 0 in two rows
    add_rows(p, (MatrixXd(2, 2) << 1, 0, 1, 0).finished(), vec({1, -kInf}), vec({kInf, 0}));
    expect_infeasible(p, "opposite bounds");
  }
  {
    QpProblem p = unconstrained(h, g);  // x1 + x2 >= 3 with x1 <= 1, x2 <= 1
    add_rows(p, (MatrixXd(3, 2) << 1, 1, 1, 0, 0, 1).finished(), vec({3, -kInf, -kInf}),
             vec({kInf, 1, 1}));
    expect_infeasible(p, "sum");
  }
  {
    QpProblem p = unconstrained(h, g);  // x1 = 1 and x1 = 2
    p.eq_matrix = (MatrixXd(2, 2) << 1, 0, 2, 0).finished();
    p.eq_rhs = vec({1, 4});
    expect_infeasible(p, "inconsistent equalities");
  }
  {
    QpProblem p = unconstrained(h, g);  // x1 + x2 = 4 with x1, x2 in [0, 1]
    p.eq_matrix = (MatrixXd(1, 2) << 1, 1).finished();
    p.eq_rhs = vec({4});
    add_rows(p, MatrixXd::Identity(2, 2), vec({0, 0}), vec({1, 1}));
    expect_infeasible(p, "equality against bounds");
  }
  {
    QpProblem p = unconstrained(h, g);  // an all-zero row 0 >= 1
    add_rows(p, MatrixXd::Zero(1, 2), vec({1}), vec({kInf}));
    expect_infeasible(p, "zero row");
  }
}

TEST(QpInfeasible, RandomFarkasContradictions) {
  // A feasible planner-shaped problem plus one row contradicting a positive combination of
  // its rows: sum_i l_i a_i'x <= sum_i l_i lower_i - margin while every feasible x has
  // sum_i l_i a_i'x >= sum_i l_i lower_i.
  int count = 0;
  for (const std::uint64_t seed : {3ULL, 42ULL, 4242ULL}) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < 12; ++i) {
      Planted planted = planner_like(rng, 2 + i % 6);
      QpProblem& p = planted.qp;
      VectorXd combo = VectorXd::Zero(p.variables());
      double bound = 0.0;
      int used = 0;
      for (Index r = 0; r < p.in_matrix.rows() && used < 1 + i % 4; ++r) {
        if (std::isfinite(p.in_lower(r)) && uniform(rng, 0.0, 1.0) < 0.3) {
          const double l = uniform(rng, 0.5, 2.0);
          combo += l * p.in_matrix.row(r).transpose();
          bound += l * p.in_lower(r);
          ++used;
        }
      }
      if (used == 0) {
        continue;
      }
      const double margin = uniform(rng, 0.01, 1.0) * std::max(1.0, std::abs(bound));
      add_rows(p, combo.transpose(), vec({-kInf}), vec({bound - margin}));
      expect_infeasible(p, "seed " + std::to_string(seed) + " problem " + std::to_string(i));
      ++count;
    }
  }
  EXPECT_GE(count, 25);
}

// ------------------------------------------------------------------ invalid problems

TEST(QpInvalid, DimensionsAndValues) {
  const QpProblem good = [] {
    QpProblem p = unconstrained(MatrixXd::Identity(2, 2), vec({1, 1}));
    p.eq_matrix = (MatrixXd(1, 2) << 1, 1).finished();
    p.eq_rhs = vec({1});
    add_rows(p, MatrixXd::Identity(2, 2), vec({0, 0}), vec({1, 1}));
    return p;
  }();
  ASSERT_TRUE(good.check().empty()) << good.check();
  std::vector<std::pair<std::string, QpProblem>> bad;
  auto variant = [&](const std::string& what, auto&& change) {
    QpProblem p = good;
    change(p);
    bad.emplace_back(what, p);
  };
  variant("no variables", [](QpProblem& p) { p = QpProblem{}; });
  variant("hessian 3x3", [](QpProblem& p) { p.hessian = MatrixXd::Identity(3, 3); });
  variant("hessian 2x3", [](QpProblem& p) { p.hessian = MatrixXd::Zero(2, 3); });
  variant("gradient size", [](QpProblem& p) { p.gradient = vec({1}); });
  variant("eq columns", [](QpProblem& p) { p.eq_matrix = MatrixXd::Ones(1, 3); });
  variant("eq rhs size", [](QpProblem& p) { p.eq_rhs = vec({1, 2}); });
  variant("in columns", [](QpProblem& p) { p.in_matrix = MatrixXd::Ones(2, 1); });
  variant("lower size", [](QpProblem& p) { p.in_lower = vec({0}); });
  variant("upper size", [](QpProblem& p) { p.in_upper = vec({0, 1, 2}); });
  variant("NaN hessian", [](QpProblem& p) { p.hessian(0, 0) = kNaN; });
  variant("inf hessian", [](QpProblem& p) { p.hessian(1, 0) = p.hessian(0, 1) = kInf; });
  variant("NaN gradient", [](QpProblem& p) { p.gradient(1) = kNaN; });
  variant("NaN eq matrix", [](QpProblem& p) { p.eq_matrix(0, 1) = kNaN; });
  variant("inf eq rhs", [](QpProblem& p) { p.eq_rhs(0) = kInf; });
  variant("NaN in matrix", [](QpProblem& p) { p.in_matrix(1, 1) = kNaN; });
  variant("NaN lower", [](QpProblem& p) { p.in_lower(0) = kNaN; });
  variant("NaN upper", [](QpProblem& p) { p.in_upper(1) = kNaN; });
  variant("lower > upper", [](QpProblem& p) { p.in_lower(0) = 2.0; });
  variant("lower = +inf", [](QpProblem& p) {
    p.in_lower(0) = kInf;
    p.in_upper(0) = kInf;
  });
  variant("upper = -inf", [](QpProblem& p) {
    p.in_lower(1) = -kInf;
    p.in_upper(1) = -kInf;
  });
  variant("asymmetric hessian", [](QpProblem& p) { p.hessian(0, 1) = 0.5; });
  for (const auto& [what, p] : bad) {
    EXPECT_FALSE(p.check().empty()) << what;
    for (const QpBackend backend : kBackends) {
      auto solver = make_qp_solver(backend);
      const QpSolution s = solver->solve(p);
      EXPECT_EQ(s.status, QpStatus::kInvalidProblem) << what << " " << solver->name();
      EXPECT_EQ(s.x.size(), 0) << what << " " << solver->name();
    }
  }
}

TEST(QpInvalid, IndefiniteHessianIsNotSolved) {
  // Valid numbers, but no minimum: the dual method needs H positive definite.
  QpProblem p = unconstrained((MatrixXd(2, 2) << 1, 0, 0, -1).finished(), vec({0, 0}));
  add_rows(p, MatrixXd::Identity(2, 2), vec({-1, -1}), vec({1, 1}));
  ASSERT_TRUE(p.check().empty());
  auto solver = make_qp_solver(QpBackend::kActiveSet);
  EXPECT_EQ(solver->solve(p).status, QpStatus::kNumericalError);
}

// ------------------------------------------------------------------ limits and determinism

TEST(QpActiveSet, IterationLimit) {
  std::mt19937_64 rng(8);
  const Planted planted = planner_like(rng, 7);
  detail::ActiveSetSolver solver;
  const QpSolution full = solver.solve(planted.qp);
  ASSERT_EQ(full.status, QpStatus::kSolved);
  ASSERT_GT(full.iterations, 5);
  solver.max_iterations = 5;
  const QpSolution limited = solver.solve(planted.qp);
  EXPECT_EQ(limited.status, QpStatus::kMaxIterations);
  EXPECT_EQ(limited.x.size(), 0);
  solver.max_iterations = 0;
  const QpSolution again = solver.solve(planted.qp);
  ASSERT_EQ(again.status, QpStatus::kSolved);
  EXPECT_EQ(again.iterations, full.iterations);
}

bool bit_identical(const VectorXd& a, const VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

TEST(QpDeterminism, SameProblemSameBits) {
  for (const QpBackend backend : kBackends) {
    for (const std::uint64_t seed : {1ULL, 17ULL, 123456789ULL}) {
      std::mt19937_64 rng(seed);
      const Planted first = planner_like(rng, 7);
      const Planted other = dense_random(rng, 24, 8, 96, 0.1);
      auto solver = make_qp_solver(backend);
      const QpSolution a = solver->solve(first.qp);
      ASSERT_EQ(a.status, QpStatus::kSolved) << solver->name() << " seed " << seed;
      const QpSolution b = solver->solve(first.qp);
      // A different problem in between must not leave traces in the reused workspaces.
      ASSERT_EQ(solver->solve(other.qp).status, QpStatus::kSolved);
      const QpSolution c = solver->solve(first.qp);
      const QpSolution d = make_qp_solver(backend)->solve(first.qp);
      EXPECT_TRUE(bit_identical(a.x, b.x)) << solver->name() << " seed " << seed;
      EXPECT_TRUE(bit_identical(a.x, c.x)) << solver->name() << " seed " << seed;
      EXPECT_TRUE(bit_identical(a.x, d.x)) << solver->name() << " seed " << seed;
      EXPECT_EQ(a.iterations, c.iterations);
    }
  }
}

// The same matrices and bound pattern with new vectors, as the planner's axis QPs change from
// one cycle to the next: a new gradient (targets), and the feasible set moved by a constant
// position offset (initial position and position bounds shifted; planner_like() has 18 rows per
// segment, the first 6 on positions), so it stays non-empty.
QpProblem new_vectors(const QpProblem& base, std::mt19937_64& rng) {
  QpProblem q = base;
  for (Index j = 0; j < q.gradient.size(); ++j) {
    q.gradient(j) += uniform(rng, -5.0, 5.0);
  }
  const double offset = uniform(rng, -3.0, 3.0);
  q.eq_rhs(0) += offset;
  for (Index r = 0; r < q.in_lower.size(); ++r) {
    if (r % 18 < 6) {
      // Both sides: finite bounds stay finite, equal ones equal.
      q.in_lower(r) += offset;
      q.in_upper(r) += offset;
    }
  }
  return q;
}

TEST(QpActiveSet, StructureReuseIsBitIdentical) {
  std::mt19937_64 rng(31);
  // Fewer structures than the cache holds, then more (entries get evicted and rebuilt), each
  // solved again and again with new vectors, against a solver that never reuses and against a
  // fresh solver.
  constexpr int kCache = static_cast<int>(detail::ActiveSetSolver::kStructureCache);
  for (const int structures : {kCache - 2, kCache + 4}) {
    std::vector<Planted> bases;
    for (int b = 0; b < structures; ++b) {
      bases.push_back(planner_like(rng, 2 + b % 6));
    }
    detail::ActiveSetSolver warm;
    detail::ActiveSetSolver cold;
    cold.reuse_structure = false;
    int solved = 0;
    int infeasible = 0;
    for (int round = 0; round < 8; ++round) {
      for (const Planted& base : bases) {
        const QpProblem q = new_vectors(base.qp, rng);
        QpSolution a;
        (void)warm.solve_into(q, a);
        const QpSolution b = cold.solve(q);
        const QpSolution c = detail::ActiveSetSolver().solve(q);
        const std::string where = std::to_string(structures) + " structures, round " +
                                  std::to_string(round) + ", " + std::to_string(q.variables()) +
                                  " variables";
        ASSERT_EQ(a.status, b.status) << where;
        ASSERT_EQ(a.status, c.status) << where;
        EXPECT_EQ(a.iterations, b.iterations) << where;
        EXPECT_EQ(a.iterations, c.iterations) << where;
        EXPECT_TRUE(bit_identical(a.x, b.x)) << where;
        EXPECT_TRUE(bit_identical(a.x, c.x)) << where;
        EXPECT_EQ(std::memcmp(&a.objective, &b.objective, sizeof(double)), 0) << where;
        solved += a.status == QpStatus::kSolved ? 1 : 0;
        infeasible += a.status == QpStatus::kInfeasible ? 1 : 0;
      }
    }
    // Most shifted problems stay feasible; the reuse must have happened.
    EXPECT_GT(solved, 4 * structures) << structures;
    if (structures <= static_cast<int>(detail::ActiveSetSolver::kStructureCache)) {
      EXPECT_EQ(warm.structure_reuses(), 7 * structures);
    } else {
      EXPECT_EQ(warm.structure_reuses(), 0);  // cyclic access to more than the cache holds
    }
    EXPECT_EQ(cold.structure_reuses(), 0);
    (void)infeasible;
  }
}

TEST(QpActiveSet, SolveIntoEqualsSolveAndKeepsItsStorage) {
  std::mt19937_64 rng(32);
  const Planted base = planner_like(rng, 7);
  detail::ActiveSetSolver solver;
  QpSolution into;
  ASSERT_EQ(solver.solve_into(base.qp, into), QpStatus::kSolved);
  const double* storage = into.x.data();
  for (int k = 0; k < 5; ++k) {
    const QpProblem q = new_vectors(base.qp, rng);
    const QpStatus status = solver.solve_into(q, into);
    const QpSolution fresh = make_qp_solver(QpBackend::kActiveSet)->solve(q);
    ASSERT_EQ(status, fresh.status);
    ASSERT_EQ(into.status, fresh.status);
    if (status == QpStatus::kSolved) {
      EXPECT_TRUE(bit_identical(into.x, fresh.x));
    }
    EXPECT_EQ(into.x.data(), storage);
  }
  // A failed solve keeps the storage (NaN values), so the next solve does not allocate;
  // solve() returns no x.
  QpProblem infeasible = base.qp;
  const Eigen::Index n = infeasible.variables();
  const Eigen::Index rows = infeasible.in_matrix.rows();
  infeasible.in_matrix.conservativeResize(rows + 2, n);
  infeasible.in_matrix.bottomRows(2).setZero();
  infeasible.in_matrix(rows, 0) = 1.0;  // x0 >= 1e3 and x0 <= -1e3
  infeasible.in_matrix(rows + 1, 0) = 1.0;
  infeasible.in_lower.conservativeResize(rows + 2);
  infeasible.in_upper.conservativeResize(rows + 2);
  infeasible.in_lower.tail(2) << 1e3, -kInf;
  infeasible.in_upper.tail(2) << kInf, -1e3;
  ASSERT_TRUE(infeasible.check().empty()) << infeasible.check();
  ASSERT_EQ(solver.solve_into(base.qp, into), QpStatus::kSolved);
  EXPECT_EQ(solver.solve_into(infeasible, into), QpStatus::kInfeasible);
  EXPECT_EQ(into.x.data(), storage);
  ASSERT_EQ(into.x.size(), n);
  for (Eigen::Index k = 0; k < n; ++k) EXPECT_TRUE(std::isnan(into.x(k))) << k;
  EXPECT_EQ(solver.solve(infeasible).x.size(), 0);
  ASSERT_EQ(solver.solve_into(base.qp, into), QpStatus::kSolved);
  EXPECT_EQ(into.x.data(), storage);
  EXPECT_TRUE(bit_identical(into.x, make_qp_solver(QpBackend::kActiveSet)->solve(base.qp).x));
  // The CLP backend through the interface's default.
  auto clp = make_qp_solver(QpBackend::kClp);
  QpSolution by_clp;
  EXPECT_EQ(clp->solve_into(base.qp, by_clp), QpStatus::kSolved);
  EXPECT_LE(base.qp.max_violation(by_clp.x), 1e-6);
}

}  // namespace
}  // namespace asvp
