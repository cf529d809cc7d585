#include "asvp/sim/collision.hpp"

#include <array>
#include <cmath>

namespace asvp::sim {

OrientedBox footprint(const VehicleState& state, double length, double width) {
  return OrientedBox{state.x, state.y, state.heading, length, width};
}

namespace {

// Half extent of a box projected on the unit axis (ux, uy).
double half_projection(const OrientedBox& b, double ux, double uy) {
  const double c = std::cos(b.heading);
  const double s = std::sin(b.heading);
  return 0.5 * b.length * std::abs(c * ux + s * uy) + 0.5 * b.width * std::abs(-s * ux + c * uy);
}

}  // namespace

// Own separating-axis test rather than asvp::overlaps: that one builds the second axis of each
// box from cos/sin(heading + pi/2), whose 6e-17 residue makes boxes that only touch side by
// side count as overlapping (see tests/sim/test_collision.cpp). The axes here are (c, s) and
// (-s, c) of the heading itself, exact for axis-aligned boxes.
bool collide(const OrientedBox& a, const OrientedBox& b) {
  const double dx = b.cx - a.cx;
  const double dy = b.cy - a.cy;
  const double ra = 0.5 * std::hypot(a.length, a.width);
  const double rb = 0.5 * std::hypot(b.length, b.width);
  if (dx * dx + dy * dy >= (ra + rb) * (ra + rb)) {
    return false;
  }
  const std::array<double, 2> headings{a.heading, b.heading};
  for (const double h : headings) {
    const double c = std::cos(h);
    const double s = std::sin(h);
    const std::array<std::array<double, 2>, 2> axes{{{c, s}, {-s, c}}};
    for (const auto& axis : axes) {
      const double distance = std::abs(dx * axis[0] + dy * axis[1]);
      if (distance >= half_projection(a, axis[0], axis[1]) + half_projection(b, axis[0], axis[1])) {
        return false;  // separated (or touching) along this axis
      }
    }
  }
  return true;
}

}  // namespace asvp::sim
