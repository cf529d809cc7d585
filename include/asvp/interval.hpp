#pragma once
/// @file interval.hpp
/// A closed interval of the real line, the building block of free ranges and voxel bounds.

#include <algorithm>

namespace asvp {

/// [lo, hi]; empty when hi < lo.
struct Interval {
  double lo = 0.0; ///< Lower end [unit of the axis].
  double hi = 0.0; ///< Upper end [unit of the axis].

  [[nodiscard]] constexpr double length() const { return hi > lo ? hi - lo : 0.0; }
  [[nodiscard]] constexpr bool empty() const { return !(hi >= lo); }
  [[nodiscard]] constexpr bool contains(double x) const { return x >= lo && x <= hi; }
  /// Intersection (possibly empty).
  [[nodiscard]] constexpr Interval intersect(const Interval& o) const {
    return {std::max(lo, o.lo), std::min(hi, o.hi)};
  }
  /// Smallest interval containing both.
  [[nodiscard]] constexpr Interval hull(const Interval& o) const {
    return {std::min(lo, o.lo), std::max(hi, o.hi)};
  }
  /// Length of the intersection, 0 when disjoint.
  [[nodiscard]] constexpr double overlap(const Interval& o) const { return intersect(o).length(); }
  friend constexpr bool operator==(const Interval&, const Interval&) = default;
};

}  // namespace asvp
