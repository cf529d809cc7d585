#pragma once
/// @file trajectory.hpp
/// The planned trajectory: two piecewise quintic Bezier functions s(t), d(t) on the ego lane's
/// reference line, evaluable in Frenet and Cartesian coordinates at any t.

#include <memory>
#include <span>
#include <vector>

#include "asvp/bezier.hpp"
#include "asvp/frenet.hpp"

namespace asvp {

/// One sample of a trajectory.
struct TrajectoryPoint {
  double t = 0.0;         ///< Time since the planning instant [s].
  double s = 0.0;         ///< [m]
  double d = 0.0;         ///< From the ego lane centre line, positive left [m].
  double s_dot = 0.0;     ///< [m/s]
  double d_dot = 0.0;     ///< [m/s]
  double s_ddot = 0.0;    ///< [m/s^2]
  double d_ddot = 0.0;    ///< [m/s^2]
  double s_jerk = 0.0;    ///< [m/s^3]
  double d_jerk = 0.0;    ///< [m/s^3]
  double x = 0.0;         ///< [m]
  double y = 0.0;         ///< [m]
  double heading = 0.0;   ///< [rad]
  double speed = 0.0;     ///< [m/s]
  double accel = 0.0;     ///< Tangential acceleration [m/s^2].
  double curvature = 0.0; ///< [1/m]
  bool cartesian_valid = true; ///< False where the Frenet -> Cartesian conversion failed.
};

/// s(t) and d(t) plus the reference line they live on.
class Trajectory {
public:
  Trajectory() = default;
  /// @pre s and d share their knots; reference is not null.
  Trajectory(PiecewiseBezier s, PiecewiseBezier d, std::shared_ptr<const ReferenceLine> reference);

  /// The trajectory Trajectory(PiecewiseBezier(knots, s_points), PiecewiseBezier(knots,
  /// d_points), reference) would be, in this trajectory's storage (PiecewiseBezier::assign):
  /// no allocation once it has held as many segments. Knots in [s], s and d control points [m].
  /// @pre as the constructor; the spans do not alias this trajectory's own curves.
  void assign(std::span<const double> knots, std::span<const double> s_points,
              std::span<const double> d_points, const std::shared_ptr<const ReferenceLine>& reference);
  /// The empty trajectory (as default-constructed: no reference line), keeping the curves'
  /// storage.
  void clear();

  [[nodiscard]] bool empty() const { return s_.segment_count() == 0; }
  [[nodiscard]] double duration() const { return s_.end_time(); } ///< [s]
  [[nodiscard]] const PiecewiseBezier& s() const { return s_; }
  [[nodiscard]] const PiecewiseBezier& d() const { return d_; }
  [[nodiscard]] const std::shared_ptr<const ReferenceLine>& reference() const { return reference_; }

  /// Frenet state at t.
  [[nodiscard]] FrenetState frenet_at(double t) const;
  /// Full sample at t (Frenet, derivatives, Cartesian).
  [[nodiscard]] TrajectoryPoint at(double t) const;
  /// Samples at 0, dt, 2 dt, ... and at duration() (the last one always included).
  /// @pre dt > 0.
  [[nodiscard]] std::vector<TrajectoryPoint> sample(double dt) const;

private:
  PiecewiseBezier s_;
  PiecewiseBezier d_;
  std::shared_ptr<const ReferenceLine> reference_;
};

}  // namespace asvp
