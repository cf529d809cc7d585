// Tests of the piecewise quintic Bezier curves and the derivative map (bezier.hpp).
// Expected values come from independent computations: finite differences, polynomials in
// monomial form with their analytic derivatives, explicit Bernstein sums and Simpson's rule.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "asvp/bezier.hpp"

namespace asvp {
namespace {

double choose(int n, int k) {
  if (k < 0 || k > n) {
    return 0.0;
  }
  double r = 1.0;
  for (int i = 1; i <= k; ++i) {
    r = r * (n - k + i) / i;
  }
  return r;
}

/// Bernstein basis polynomial b_k^m(x) from its definition.
double bernstein(int m, int k, double x) {
  return choose(m, k) * std::pow(x, k) * std::pow(1.0 - x, m - k);
}

/// Random piecewise curve with the given knots (control points in [-10, 10]).
PiecewiseBezier random_curve(const std::vector<double>& knots, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<double> points(6 * (knots.size() - 1));
  for (double& p : points) {
    p = u(rng);
  }
  return PiecewiseBezier(knots, points);
}

/// A quintic in monomial form on one segment, in local time tau = t - lt.
struct Monomial {
  std::array<double, 6> c{};
  [[nodiscard]] double derivative(double tau, int order) const {
    double sum = 0.0;
    for (int k = order; k < 6; ++k) {
      double factor = 1.0;
      for (int i = 0; i < order; ++i) {
        factor *= k - i;
      }
      sum += factor * c[static_cast<std::size_t>(k)] * std::pow(tau, k - order);
    }
    return sum;
  }
};

/// Bernstein control points of a monomial quintic on [0, h], via the change of variable
/// tau = h x and b_k = sum_{i <= k} C(k, i) / C(5, i) * (c_i h^i).
std::array<double, 6> to_control_points(const Monomial& m, double h) {
  std::array<double, 6> b{};
  for (int k = 0; k < 6; ++k) {
    double sum = 0.0;
    for (int i = 0; i <= k; ++i) {
      sum += choose(k, i) / choose(5, i) * m.c[static_cast<std::size_t>(i)] * std::pow(h, i);
    }
    b[static_cast<std::size_t>(k)] = sum;
  }
  return b;
}

TEST(BezierDerivativeMap, Order0IsIdentityAndShapes) {
  for (int r = 0; r <= 5; ++r) {
    const Eigen::MatrixXd map = derivative_map(r, 0.7);
    EXPECT_EQ(map.rows(), 6 - r);
    EXPECT_EQ(map.cols(), 6);
  }
  const Eigen::MatrixXd identity = derivative_map(0, 0.3);
  EXPECT_LT((identity - Eigen::MatrixXd::Identity(6, 6)).norm(), 1e-15);
}

TEST(BezierDerivativeMap, DocumentedRowsForOrders1To3) {
  const double h = 0.6;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  Eigen::VectorXd c(6);
  for (int k = 0; k < 6; ++k) {
    c(k) = u(rng);
  }
  const Eigen::VectorXd v = derivative_map(1, h) * c;
  const Eigen::VectorXd a = derivative_map(2, h) * c;
  const Eigen::VectorXd j = derivative_map(3, h) * c;
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(v(k), 5.0 * (c(k + 1) - c(k)) / h, 1e-12);
  }
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(a(k), 20.0 * (c(k) - 2.0 * c(k + 1) + c(k + 2)) / (h * h), 1e-11);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j(k), 60.0 * (c(k + 3) - 3.0 * c(k + 2) + 3.0 * c(k + 1) - c(k)) / (h * h * h),
                1e-10);
  }
}

TEST(BezierDerivativeMap, MatchesFiniteDifferencesOfEvaluateForAllOrders) {
  std::mt19937 rng(11);
  const std::vector<double> knots{0.0, 0.4, 0.9, 1.5};
  const PiecewiseBezier curve = random_curve(knots, rng);
  std::uniform_real_distribution<double> frac(0.05, 0.95);
  const double eps = 1e-5;
  for (int seg = 0; seg < curve.segment_count(); ++seg) {
    const double lt = knots[static_cast<std::size_t>(seg)];
    const double h = knots[static_cast<std::size_t>(seg) + 1] - lt;
    for (int trial = 0; trial < 10; ++trial) {
      const double t = lt + frac(rng) * h;
      for (int r = 1; r <= 5; ++r) {
        const double fd = (curve.evaluate(t + eps, r - 1) - curve.evaluate(t - eps, r - 1)) / (2 * eps);
        const double exact = curve.evaluate(t, r);
        EXPECT_NEAR(exact, fd, 1e-5 * std::max(1.0, std::abs(exact)))
            << "segment " << seg << " order " << r << " t " << t;
      }
    }
  }
}

TEST(BezierDerivativeMap, MatchesAnalyticDerivativesOfMonomialQuintic) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const double lt = 1.2;
  const double h = 0.8;
  Monomial m;
  for (double& c : m.c) {
    c = u(rng);
  }
  const std::array<double, 6> b = to_control_points(m, h);
  const PiecewiseBezier curve({lt, lt + h}, std::vector<double>(b.begin(), b.end()));
  for (int i = 0; i <= 20; ++i) {
    const double tau = h * i / 20.0;
    for (int r = 0; r <= 5; ++r) {
      const double expected = m.derivative(tau, r);
      EXPECT_NEAR(curve.evaluate(lt + tau, r), expected, 1e-10 * std::max(1.0, std::abs(expected)))
          << "order " << r << " tau " << tau;
    }
  }
  // Derivatives beyond the degree vanish.
  EXPECT_EQ(curve.evaluate(lt + 0.3, 6), 0.0);
}

TEST(BezierValue, DeCasteljauEqualsBernsteinSum) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int count = 1; count <= 8; ++count) {
    std::vector<double> points(static_cast<std::size_t>(count));
    for (double& p : points) {
      p = u(rng);
    }
    for (int i = 0; i <= 10; ++i) {
      const double x = i / 10.0;
      double expected = 0.0;
      for (int k = 0; k < count; ++k) {
        expected += points[static_cast<std::size_t>(k)] * bernstein(count - 1, k, x);
      }
      EXPECT_NEAR(bezier_value(points.data(), count, x), expected, 1e-12);
    }
  }
}

TEST(BezierConvexHull, SamplesOfEveryDerivativeLieWithinItsControlPoints) {
  std::mt19937 rng(23);
  const std::vector<double> knots{0.0, 0.5, 1.0, 2.0};
  for (int trial = 0; trial < 5; ++trial) {
    const PiecewiseBezier curve = random_curve(knots, rng);
    for (int seg = 0; seg < curve.segment_count(); ++seg) {
      const double lt = knots[static_cast<std::size_t>(seg)];
      const double h = knots[static_cast<std::size_t>(seg) + 1] - lt;
      for (int r = 0; r <= 3; ++r) {
        const Eigen::VectorXd cp = curve.derivative_control_points(seg, r);
        ASSERT_EQ(cp.size(), 6 - r);
        const double lo = cp.minCoeff();
        const double hi = cp.maxCoeff();
        for (int i = 0; i <= 200; ++i) {
          // Stay inside the segment (a knot belongs to the next one).
          const double t = lt + h * (i / 200.0) * (1.0 - 1e-12);
          const double value = curve.evaluate(t, r);
          EXPECT_GE(value, lo - 1e-9);
          EXPECT_LE(value, hi + 1e-9);
        }
        // The end control points are the end values.
        EXPECT_NEAR(cp(0), curve.evaluate(lt, r), 1e-9 * std::max(1.0, std::abs(cp(0))));
      }
    }
  }
}

TEST(BezierPiecewise, JointsBuiltC2AreContinuousThroughSecondDerivative) {
  // Each segment is a monomial quintic whose value, first and second derivative at its start
  // equal those of the previous segment's end; the third to fifth coefficients are random.
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const std::vector<double> knots{0.0, 0.4, 0.9, 1.5, 2.2};
  std::vector<double> points;
  std::vector<Monomial> pieces;
  double x = 3.0, v = 10.0, a = -0.5;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double h = knots[i + 1] - knots[i];
    Monomial m;
    m.c = {x, v, a / 2.0, u(rng), u(rng), u(rng)};
    const std::array<double, 6> b = to_control_points(m, h);
    points.insert(points.end(), b.begin(), b.end());
    pieces.push_back(m);
    x = m.derivative(h, 0);
    v = m.derivative(h, 1);
    a = m.derivative(h, 2);
  }
  const PiecewiseBezier curve(knots, points);
  ASSERT_EQ(curve.segment_count(), 4);
  const double eps = 1e-9;
  bool jerk_jumps = false;
  for (std::size_t i = 1; i + 1 < knots.size(); ++i) {
    const double t = knots[i];
    for (int r = 0; r <= 2; ++r) {
      const double before = curve.evaluate(t - eps, r);
      const double after = curve.evaluate(t + eps, r);
      EXPECT_NEAR(before, after, 1e-6) << "joint " << i << " order " << r;
      // And the left segment's end value by its control points equals the right one's start.
      const Eigen::VectorXd left = curve.derivative_control_points(static_cast<int>(i) - 1, r);
      const Eigen::VectorXd right = curve.derivative_control_points(static_cast<int>(i), r);
      EXPECT_NEAR(left(left.size() - 1), right(0), 1e-9 * std::max(1.0, std::abs(right(0))));
    }
    jerk_jumps = jerk_jumps ||
                 std::abs(curve.evaluate(t - eps, 3) - curve.evaluate(t + eps, 3)) > 1e-3;
  }
  // The construction is only C2: the third derivative jumps somewhere (the test sees joints).
  EXPECT_TRUE(jerk_jumps);
  // Values agree with the monomial pieces.
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double tau = 0.3 * (knots[i + 1] - knots[i]);
    EXPECT_NEAR(curve.evaluate(knots[i] + tau, 0), pieces[i].derivative(tau, 0), 1e-10);
  }
}

TEST(BezierPiecewise, SegmentAtAgreesWithLinearScan) {
  const std::vector<double> knots{-1.0, 0.0, 0.4, 0.9, 1.5, 2.2, 3.0, 4.0, 5.0};
  const PiecewiseBezier curve(knots, std::vector<double>(6 * (knots.size() - 1), 0.0));
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-2.0, 6.0);
  std::vector<double> times;
  for (int i = 0; i < 500; ++i) {
    times.push_back(u(rng));
  }
  times.insert(times.end(), knots.begin(), knots.end());
  const int last = static_cast<int>(knots.size()) - 2;
  for (double t : times) {
    int expected = 0;
    for (int i = 0; i <= last; ++i) {
      if (t >= knots[static_cast<std::size_t>(i)]) {
        expected = i;
      }
    }
    EXPECT_EQ(curve.segment_at(t), expected) << "t " << t;
  }
  EXPECT_EQ(curve.segment_at(-5.0), 0);
  EXPECT_EQ(curve.segment_at(100.0), last);
  EXPECT_EQ(curve.segment_at(5.0), last);
}

TEST(BezierPiecewise, InvalidArgumentsGiveEmptyCurve) {
  const PiecewiseBezier empty;
  EXPECT_EQ(empty.segment_count(), 0);
  EXPECT_EQ(empty.segment_at(0.0), -1);
  EXPECT_EQ(empty.evaluate(0.0, 1), 0.0);
  const PiecewiseBezier wrong_size({0.0, 1.0}, std::vector<double>(5, 0.0));
  EXPECT_EQ(wrong_size.segment_count(), 0);
  const PiecewiseBezier not_increasing({0.0, 1.0, 1.0}, std::vector<double>(12, 0.0));
  EXPECT_EQ(not_increasing.segment_count(), 0);
  EXPECT_EQ(not_increasing.evaluate(0.5), 0.0);
  EXPECT_EQ(not_increasing.segment_at(0.5), -1);
  EXPECT_EQ(not_increasing.derivative_control_points(0, 1).size(), 0);
}

TEST(BezierGram, MatchesSimpsonIntegrationOfBasisProducts) {
  for (int m = 0; m <= 5; ++m) {
    const Eigen::MatrixXd gram = bernstein_gram(m);
    ASSERT_EQ(gram.rows(), m + 1);
    ASSERT_EQ(gram.cols(), m + 1);
    const int intervals = 2000;  // even
    const double step = 1.0 / intervals;
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; j <= m; ++j) {
        double sum = 0.0;
        for (int q = 0; q <= intervals; ++q) {
          const double x = q * step;
          const double weight = (q == 0 || q == intervals) ? 1.0 : (q % 2 == 1 ? 4.0 : 2.0);
          sum += weight * bernstein(m, i, x) * bernstein(m, j, x);
        }
        const double integral = sum * step / 3.0;
        EXPECT_NEAR(gram(i, j), integral, 1e-12) << "degree " << m << " (" << i << "," << j << ")";
      }
    }
    // The basis sums to one, so all entries together integrate 1 over [0, 1].
    EXPECT_NEAR(gram.sum(), 1.0, 1e-13);
  }
}

}  // namespace
}  // namespace asvp
