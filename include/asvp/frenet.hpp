#pragma once
/// @file frenet.hpp
/// A reference line (arc-length parameterised polyline) and Cartesian <-> Frenet conversion.

#include <optional>
#include <string>
#include <vector>

#include "asvp/geometry.hpp"

namespace asvp {

/// A Cartesian kinematic state of a vehicle's reference point (its geometric centre).
struct CartesianState {
  double x = 0.0;         ///< [m]
  double y = 0.0;         ///< [m]
  double heading = 0.0;   ///< [rad]
  double speed = 0.0;     ///< Signed speed along the heading [m/s].
  double accel = 0.0;     ///< Tangential acceleration [m/s^2].
  double curvature = 0.0; ///< Path curvature, positive to the left [1/m].
};

/// A state in the Frenet frame of a reference line.
struct FrenetState {
  double s = 0.0;      ///< Arc length along the reference line [m].
  double s_dot = 0.0;  ///< [m/s]
  double s_ddot = 0.0; ///< [m/s^2]
  double d = 0.0;      ///< Signed lateral offset, positive to the left [m].
  double d_dot = 0.0;  ///< [m/s]
  double d_ddot = 0.0; ///< [m/s^2]
};

/// A position in the Frenet frame.
struct FrenetPoint {
  double s = 0.0; ///< Arc length [m].
  double d = 0.0; ///< Signed lateral offset, positive to the left [m].
};

/// The point of a reference line at arc length s.
struct ReferencePoint {
  double x = 0.0;       ///< [m]
  double y = 0.0;       ///< [m]
  double heading = 0.0; ///< Tangent direction [rad].
  double kappa = 0.0;   ///< Curvature [1/m].
  double dkappa = 0.0;  ///< d kappa / d s [1/m^2].
};

/// A polyline reference line with cumulative arc length. Heading and curvature are interpolated
/// linearly between vertices, so curved lanes given as dense polylines convert smoothly.
/// Outside [0, length()] the line is extended along its end tangents.
class ReferenceLine {
public:
  ReferenceLine() = default;
  /// @pre points has >= 2 points, no two consecutive ones equal (see Road::validate()).
  explicit ReferenceLine(std::vector<Vec2> points);

  [[nodiscard]] double length() const { return arc_.empty() ? 0.0 : arc_.back(); } ///< [m]
  [[nodiscard]] bool empty() const { return points_.size() < 2; }
  [[nodiscard]] const std::vector<Vec2>& points() const { return points_; }
  [[nodiscard]] const std::vector<double>& arc_lengths() const { return arc_; }

  /// The reference point at arc length s [m].
  [[nodiscard]] ReferencePoint at(double s) const;
  /// Arc length and signed lateral offset (positive left) of the nearest point of the line;
  /// nullopt for an empty line or non-finite input. Ties go to the earliest segment.
  [[nodiscard]] std::optional<FrenetPoint> project(Vec2 p) const;

  /// Cartesian -> Frenet. nullopt when the point projects nowhere, or lies on the far side of
  /// the reference line's centre of curvature (1 - kappa d <= 0), or is moving backwards
  /// relative to the line by more than 90 degrees.
  [[nodiscard]] std::optional<FrenetState> to_frenet(const CartesianState& c) const;
  /// Frenet -> Cartesian. nullopt when 1 - kappa d <= 0.
  [[nodiscard]] std::optional<CartesianState> to_cartesian(const FrenetState& f) const;

private:
  std::vector<Vec2> points_;
  std::vector<double> arc_;      // cumulative arc length at each vertex
  std::vector<double> heading_;  // tangent heading at each vertex (unwrapped, averaged)
  std::vector<double> kappa_;    // curvature at each vertex
};

}  // namespace asvp
