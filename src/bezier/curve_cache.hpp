#pragma once
/// @file curve_cache.hpp
/// Internal: the derivative control points of every segment of a PiecewiseBezier, computed once
/// so that repeated evaluation (verification samples a trajectory every 0.05 s, 8 values per
/// sample) does not rebuild the derivative map on every call.
///
/// Bit-identical to the public API by construction: evaluate(t, r) computes the same
/// fixed-size product and the same de Casteljau steps as PiecewiseBezier::evaluate(t, r), and
/// control_points(i, r) the same dynamic-size product as
/// PiecewiseBezier::derivative_control_points(i, r) (tests/core/test_fast_path.cpp checks both).

#include <Eigen/Core>
#include <array>
#include <vector>

#include "asvp/bezier.hpp"

namespace asvp::detail {

class CurveCache {
public:
  /// Highest derivative order kept (jerk).
  static constexpr int kOrders = 4;

  /// Takes the curve's knots and derivative control points (orders 0..3). Reuses storage.
  void assign(const PiecewiseBezier& curve);

  [[nodiscard]] int segment_count() const { return segments_; }
  /// Same value, bit for bit, as curve.evaluate(t, order) for 0 <= order < kOrders.
  [[nodiscard]] double evaluate(double t, int order) const;
  /// evaluate(t, r) for r = first .. last - 1 into out[0 .. last - first - 1].
  void evaluate_orders(double t, int first, int last, double* out) const;
  /// Same values as curve.derivative_control_points(segment, order) (6 - order of them).
  [[nodiscard]] const double* control_points(int segment, int order) const {
    return exact_[static_cast<std::size_t>(segment)][static_cast<std::size_t>(order)].data();
  }

private:
  using Points = std::array<double, kBezierControlPoints>;
  int segments_ = 0;
  std::vector<double> knots_;
  std::vector<std::array<Points, kOrders>> derived_;  // as PiecewiseBezier::evaluate computes them
  std::vector<std::array<Points, kOrders>> exact_;    // as derivative_control_points computes them
  Eigen::MatrixXd maps_[kOrders];  // derivative_map(order, duration) of the current segment
  Eigen::VectorXd work_[kOrders];
};

}  // namespace asvp::detail
