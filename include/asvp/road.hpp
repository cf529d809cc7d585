#pragma once
/// @file road.hpp
/// The road model: lanes as centre-line polylines with widths and left / right neighbours.

#include <optional>
#include <string>
#include <vector>

#include "asvp/geometry.hpp"

namespace asvp {

/// One lane: a centre line driven in the direction of its points, and its width.
struct Lane {
  int id = 0;                 ///< User's identifier (kept in diagnostics; indices are used inside).
  std::vector<Vec2> centre;   ///< Centre-line polyline, at least two distinct points [m].
  std::vector<double> width;  ///< Lane width at each centre point, or one value for all [m].
  int left = -1;              ///< Index in Road::lanes of the left neighbour, -1 if none.
  int right = -1;             ///< Index in Road::lanes of the right neighbour, -1 if none.

  /// Width at centre-line point i (the single value when only one is given) [m].
  [[nodiscard]] double width_at(std::size_t i) const;
};

/// Largest |x| or |y| of a centre point Road::validate() accepts [m]: beyond, squared
/// distances lose the centimetre (a local map frame is expected, not ECEF coordinates).
inline constexpr double kMaxRoadCoordinate = 1e7;
/// Sharpest turn between consecutive centre-line segments Road::validate() accepts [rad].
inline constexpr double kMaxLaneTurn = 2.0943951023931953;  // 120 degrees

/// A set of lanes. Lane indices (positions in `lanes`) are what inputs and results refer to.
struct Road {
  std::vector<Lane> lanes; ///< All lanes; neighbours refer to indices in this vector.

  /// A straight road along +x: lane 0 is the rightmost with its centre on y = 0, lane k has its
  /// centre on y = k * lane_width; from x = x_begin to x = x_end.
  /// @pre lane_count >= 1, lane_width > 0, x_end > x_begin.
  [[nodiscard]] static Road straight(int lane_count, double lane_width, double x_begin = -500.0,
                                     double x_end = 5000.0);

  /// First problem found (lane index and what is wrong), or nullopt when usable: at least one
  /// lane; every lane with >= 2 finite points within kMaxRoadCoordinate of the origin, no
  /// zero-length segment, no turn of more than kMaxLaneTurn at a point (a lane folding back
  /// has no usable Frenet frame), no crossing of two of its own segments, positive finite
  /// widths, neighbour indices in range and mutual.
  /// Cost: O(n log n) per lane of n points for a lane that advances along x or y.
  [[nodiscard]] std::optional<std::string> validate() const;
};

}  // namespace asvp
