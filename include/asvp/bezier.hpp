#pragma once
/// @file bezier.hpp
/// Piecewise quintic Bezier curves in time and the control-point-to-derivative map from which
/// every velocity / acceleration / jerk constraint row is built.

#include <Eigen/Core>
#include <span>
#include <vector>

namespace asvp {

/// Degree of every segment.
inline constexpr int kBezierDegree = 5;
/// Control points per segment.
inline constexpr int kBezierControlPoints = kBezierDegree + 1;

/// The (6 - r) x 6 matrix that maps the 6 position control points of a segment of duration
/// `duration` to the control points of its r-th time derivative (r = 0..5). Row k of order 1 is
/// 5 (c_{k+1} - c_k) / dT, of order 2 is 20 (c_k - 2 c_{k+1} + c_{k+2}) / dT^2, of order 3 is
/// 60 (c_{k+3} - 3 c_{k+2} + 3 c_{k+1} - c_k) / dT^3.
/// @pre 0 <= order <= 5, duration > 0.
[[nodiscard]] Eigen::MatrixXd derivative_map(int order, double duration);

/// Gram matrix of the Bernstein basis of degree m on [0, 1]: G_ij = int_0^1 b_i^m b_j^m dx.
[[nodiscard]] Eigen::MatrixXd bernstein_gram(int degree);

/// Value at x in [0, 1] of the Bezier polynomial with the given control points (de Casteljau).
[[nodiscard]] double bezier_value(const double* control_points, int count, double x);

/// A piecewise quintic Bezier function of time on [knots.front(), knots.back()].
/// Control points are actual positions (the paper's p scaled by dT: xi = dT * B(x)).
class PiecewiseBezier {
public:
  PiecewiseBezier() = default;
  /// @pre knots strictly increasing, control_points.size() == 6 * (knots.size() - 1).
  PiecewiseBezier(std::vector<double> knots, std::vector<double> control_points);

  /// The curve PiecewiseBezier(knots, control_points) would be (the empty curve outside the
  /// precondition), copied into this curve's storage: no allocation once it has held as many
  /// knots and control points. Times in [s], control points in the curve's unit.
  /// @pre neither span aliases this curve's own knots() / control_points().
  void assign(std::span<const double> knots, std::span<const double> control_points);
  /// The empty curve, keeping the storage for a later assign().
  void clear();

  /// Number of segments; 0 for the empty curve (default-constructed, or constructed from
  /// arguments outside the precondition).
  [[nodiscard]] int segment_count() const {
    return knots_.size() < 2 ? 0 : static_cast<int>(knots_.size()) - 1;
  }
  [[nodiscard]] double start_time() const { return knots_.empty() ? 0.0 : knots_.front(); } ///< [s]
  [[nodiscard]] double end_time() const { return knots_.empty() ? 0.0 : knots_.back(); }    ///< [s]
  [[nodiscard]] const std::vector<double>& knots() const { return knots_; }
  [[nodiscard]] const std::vector<double>& control_points() const { return ctrl_; }
  /// Segment containing t (the last one for t >= end_time(), the first for t < start_time());
  /// -1 for the empty curve.
  [[nodiscard]] int segment_at(double t) const;
  /// The order-th time derivative at t (order 0..5; 0 for order > 5, NaN for order < 0, 0 on
  /// the empty curve). Outside the domain the end segments' polynomials are extrapolated.
  [[nodiscard]] double evaluate(double t, int order = 0) const;
  /// The control points of the order-th derivative of segment i (6 - order values).
  [[nodiscard]] Eigen::VectorXd derivative_control_points(int segment, int order) const;

private:
  std::vector<double> knots_;
  std::vector<double> ctrl_;
};

}  // namespace asvp
