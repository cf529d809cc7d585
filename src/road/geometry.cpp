#include "asvp/geometry.hpp"

#include <cmath>
#include <numbers>

namespace asvp {

std::array<Vec2, 4> corners(const OrientedBox& box) {
  const double c = std::cos(box.heading);
  const double s = std::sin(box.heading);
  const double hl = 0.5 * box.length;
  const double hw = 0.5 * box.width;
  auto at = [&](double along, double across) {
    return Vec2{box.cx + along * c - across * s, box.cy + along * s + across * c};
  };
  return {at(hl, hw), at(-hl, hw), at(-hl, -hw), at(hl, -hw)};
}

namespace {

// Half extent of `box` projected on the unit axis (ax, ay).
double half_projection(const OrientedBox& box, double ax, double ay) {
  const double c = std::cos(box.heading);
  const double s = std::sin(box.heading);
  return 0.5 * box.length * std::abs(c * ax + s * ay) + 0.5 * box.width * std::abs(-s * ax + c * ay);
}

}  // namespace

bool overlaps(const OrientedBox& a, const OrientedBox& b) {
  const double dx = b.cx - a.cx;
  const double dy = b.cy - a.cy;
  const double axes[4] = {a.heading, a.heading + std::numbers::pi / 2, b.heading,
                          b.heading + std::numbers::pi / 2};
  for (double angle : axes) {
    const double ax = std::cos(angle);
    const double ay = std::sin(angle);
    const double distance = std::abs(dx * ax + dy * ay);
    if (distance >= half_projection(a, ax, ay) + half_projection(b, ax, ay)) return false;
  }
  return true;
}

double wrap_angle(double angle) {
  if (!std::isfinite(angle)) return angle;
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle, two_pi);
  if (a <= -std::numbers::pi) a += two_pi;
  if (a > std::numbers::pi) a -= two_pi;
  return a;
}

}  // namespace asvp
