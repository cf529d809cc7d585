/// @file bezier.cpp
/// Quintic Bezier segments in time: the control-point-to-derivative map, the Bernstein Gram
/// matrix, de Casteljau evaluation and the piecewise curve.

#include "asvp/bezier.hpp"

#include "bezier/curve_cache.hpp"
#include "bezier/fixed_derivative_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace asvp {
namespace {

using FixedMap = detail::FixedDerivativeMap;

/// C(r, j) for r, j <= 5: the derivative map's coefficients, looked up instead of recomputed
/// on every evaluation (exact integers, so the same doubles as binomial() below).
constexpr std::array<std::array<double, kBezierControlPoints>, kBezierControlPoints> kBinomial{{
    {1, 0, 0, 0, 0, 0},
    {1, 1, 0, 0, 0, 0},
    {1, 2, 1, 0, 0, 0},
    {1, 3, 3, 1, 0, 0},
    {1, 4, 6, 4, 1, 0},
    {1, 5, 10, 10, 5, 1},
}};

double binomial(int n, int k) {
  if (k < 0 || k > n) {
    return 0.0;
  }
  k = std::min(k, n - k);
  double result = 1.0;
  for (int i = 1; i <= k; ++i) {
    result = result * static_cast<double>(n - k + i) / static_cast<double>(i);
  }
  return result;
}

}  // namespace

/// The derivative map of derivative_map() in a fixed-size matrix (rows 0 .. 5 - order used).
/// Row k of order r: m! / (m - r)! / dT^r * sum_j (-1)^(r - j) C(r, j) c_{k + j}, the r-th
/// forward difference of the control points scaled by the degree factors and the duration.
FixedMap detail::fixed_derivative_map(int order, double duration) {
  FixedMap map = FixedMap::Zero();
  double factor = 1.0;
  for (int i = 0; i < order; ++i) {
    factor *= static_cast<double>(kBezierDegree - i) / duration;
  }
  const int rows = kBezierControlPoints - order;
  const auto& coefficients = kBinomial[static_cast<std::size_t>(order)];
  for (int j = 0; j <= order; ++j) {
    const double sign = ((order - j) % 2 == 0) ? 1.0 : -1.0;
    const double entry = factor * sign * coefficients[static_cast<std::size_t>(j)];
    for (int k = 0; k < rows; ++k) {
      map(k, k + j) = entry;
    }
  }
  return map;
}

Eigen::MatrixXd derivative_map(int order, double duration) {
  if (order < 0 || order > kBezierDegree) {
    return Eigen::MatrixXd::Zero(0, kBezierControlPoints);
  }
  const FixedMap map = detail::fixed_derivative_map(order, duration);
  return map.topRows(kBezierControlPoints - order);
}

Eigen::MatrixXd bernstein_gram(int degree) {
  if (degree < 0) {
    return Eigen::MatrixXd::Zero(0, 0);
  }
  const int size = degree + 1;
  Eigen::MatrixXd gram(size, size);
  const double norm = static_cast<double>(2 * degree + 1);
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j < size; ++j) {
      gram(i, j) = binomial(degree, i) * binomial(degree, j) /
                   (binomial(2 * degree, i + j) * norm);
    }
  }
  return gram;
}

namespace {

/// De Casteljau in place on `work` (count values).
double de_casteljau(double* work, int count, double x) {
  const double y = 1.0 - x;
  for (int level = count - 1; level > 0; --level) {
    for (int k = 0; k < level; ++k) {
      work[k] = y * work[k] + x * work[k + 1];
    }
  }
  return work[0];
}

}  // namespace

double bezier_value(const double* control_points, int count, double x) {
  if (control_points == nullptr || count <= 0) {
    return 0.0;
  }
  constexpr int kStack = 16;
  if (count > kStack) {
    std::vector<double> heap(control_points, control_points + count);
    return de_casteljau(heap.data(), count, x);
  }
  // Only the first `count` entries are written and read: no initialisation needed.
  std::array<double, kStack> stack;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  std::copy(control_points, control_points + count, stack.data());
  return de_casteljau(stack.data(), count, x);
}

namespace {

/// The constructor's precondition; outside it a curve is empty rather than undefined.
bool valid_curve(std::span<const double> knots, std::span<const double> control_points) {
  bool valid = knots.size() >= 2 &&
               control_points.size() ==
                   static_cast<std::size_t>(kBezierControlPoints) * (knots.size() - 1);
  for (std::size_t i = 0; valid && i < knots.size(); ++i) {
    valid = std::isfinite(knots[i]) && (i == 0 || knots[i] > knots[i - 1]);
  }
  return valid;
}

}  // namespace

PiecewiseBezier::PiecewiseBezier(std::vector<double> knots, std::vector<double> control_points) {
  if (valid_curve(knots, control_points)) {
    knots_ = std::move(knots);
    ctrl_ = std::move(control_points);
  }
}

void PiecewiseBezier::assign(std::span<const double> knots, std::span<const double> control_points) {
  if (!valid_curve(knots, control_points)) {
    clear();
    return;
  }
  knots_.assign(knots.begin(), knots.end());
  ctrl_.assign(control_points.begin(), control_points.end());
}

void PiecewiseBezier::clear() {
  knots_.clear();
  ctrl_.clear();
}

int PiecewiseBezier::segment_at(double t) const {
  const int segments = segment_count();
  if (segments <= 0) {
    return -1;
  }
  // First knot strictly greater than t; the segment starts at the knot before it.
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  const auto index = static_cast<int>(it - knots_.begin()) - 1;
  return std::clamp(index, 0, segments - 1);
}

double PiecewiseBezier::evaluate(double t, int order) const {
  if (order < 0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (order > kBezierDegree) {
    return 0.0;
  }
  const int segment = segment_at(t);
  if (segment < 0) {
    return 0.0;
  }
  const auto i = static_cast<std::size_t>(segment);
  const double lt = knots_[i];
  const double duration = knots_[i + 1] - lt;
  const Eigen::Map<const Eigen::Matrix<double, kBezierControlPoints, 1>> points(
      ctrl_.data() + kBezierControlPoints * i);
  const Eigen::Matrix<double, kBezierControlPoints, 1> derived =
      detail::fixed_derivative_map(order, duration) * points;
  return bezier_value(derived.data(), kBezierControlPoints - order, (t - lt) / duration);
}

Eigen::VectorXd PiecewiseBezier::derivative_control_points(int segment, int order) const {
  if (segment < 0 || segment >= segment_count() || order < 0 || order > kBezierDegree) {
    return Eigen::VectorXd(0);
  }
  const auto i = static_cast<std::size_t>(segment);
  const double duration = knots_[i + 1] - knots_[i];
  const Eigen::Map<const Eigen::Matrix<double, kBezierControlPoints, 1>> points(
      ctrl_.data() + kBezierControlPoints * i);
  return derivative_map(order, duration) * points;
}

// ---------------------------------------------------------------------------------------------

namespace detail {

void CurveCache::assign(const PiecewiseBezier& curve) {
  segments_ = curve.segment_count();
  knots_.assign(curve.knots().begin(), curve.knots().end());
  derived_.resize(static_cast<std::size_t>(segments_));
  exact_.resize(static_cast<std::size_t>(segments_));
  const std::vector<double>& ctrl = curve.control_points();
  for (int i = 0; i < segments_; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const double duration = knots_[si + 1] - knots_[si];
    const Eigen::Map<const Eigen::Matrix<double, kBezierControlPoints, 1>> points(
        ctrl.data() + kBezierControlPoints * si);
    for (int order = 0; order < kOrders; ++order) {
      const auto so = static_cast<std::size_t>(order);
      const FixedMap fixed = detail::fixed_derivative_map(order, duration);
      // PiecewiseBezier::evaluate's product.
      const Eigen::Matrix<double, kBezierControlPoints, 1> derived = fixed * points;
      std::copy(derived.data(), derived.data() + kBezierControlPoints, derived_[si][so].begin());
      // PiecewiseBezier::derivative_control_points's product (dynamic rows, as derivative_map).
      const int rows = kBezierControlPoints - order;
      Eigen::MatrixXd& map = maps_[so];
      map.resize(rows, kBezierControlPoints);
      map = fixed.topRows(rows);
      Eigen::VectorXd& out = work_[so];
      out.resize(rows);
      out.noalias() = map * points;
      std::copy(out.data(), out.data() + rows, exact_[si][so].begin());
    }
  }
}

double CurveCache::evaluate(double t, int order) const {
  double value = 0.0;
  evaluate_orders(t, order, order + 1, &value);
  return value;
}

void CurveCache::evaluate_orders(double t, int first, int last, double* out) const {
  if (segments_ <= 0) {
    std::fill(out, out + (last - first), 0.0);
    return;
  }
  // PiecewiseBezier::segment_at and evaluate, on the stored derivative control points; the
  // segment and its local time are found once for all orders.
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  const int segment = std::clamp(static_cast<int>(it - knots_.begin()) - 1, 0, segments_ - 1);
  const auto i = static_cast<std::size_t>(segment);
  const double lt = knots_[i];
  const double duration = knots_[i + 1] - lt;
  const double x = (t - lt) / duration;
  for (int order = first; order < last; ++order) {
    Points work = derived_[i][static_cast<std::size_t>(order)];
    out[order - first] = de_casteljau(work.data(), kBezierControlPoints - order, x);
  }
}

}  // namespace detail

}  // namespace asvp
