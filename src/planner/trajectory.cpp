/// @file trajectory.cpp
/// The planned trajectory: Frenet evaluation of s(t), d(t) and conversion to Cartesian.

#include "asvp/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace asvp {
namespace {

/// Most samples sample() returns; a smaller dt is stretched to reach duration in this many.
constexpr double kMaxSamples = 1e7;

}  // namespace

Trajectory::Trajectory(PiecewiseBezier s, PiecewiseBezier d,
                       std::shared_ptr<const ReferenceLine> reference)
    : s_(std::move(s)), d_(std::move(d)), reference_(std::move(reference)) {}

void Trajectory::assign(std::span<const double> knots, std::span<const double> s_points,
                        std::span<const double> d_points,
                        const std::shared_ptr<const ReferenceLine>& reference) {
  s_.assign(knots, s_points);
  d_.assign(knots, d_points);
  reference_ = reference;
}

void Trajectory::clear() {
  s_.clear();
  d_.clear();
  reference_.reset();
}

FrenetState Trajectory::frenet_at(double t) const {
  FrenetState f;
  f.s = s_.evaluate(t, 0);
  f.s_dot = s_.evaluate(t, 1);
  f.s_ddot = s_.evaluate(t, 2);
  f.d = d_.evaluate(t, 0);
  f.d_dot = d_.evaluate(t, 1);
  f.d_ddot = d_.evaluate(t, 2);
  return f;
}

TrajectoryPoint Trajectory::at(double t) const {
  TrajectoryPoint p;
  p.t = t;
  const FrenetState f = frenet_at(t);
  p.s = f.s;
  p.s_dot = f.s_dot;
  p.s_ddot = f.s_ddot;
  p.d = f.d;
  p.d_dot = f.d_dot;
  p.d_ddot = f.d_ddot;
  p.s_jerk = s_.evaluate(t, 3);
  p.d_jerk = d_.evaluate(t, 3);
  std::optional<CartesianState> c;
  if (reference_ != nullptr) {
    c = reference_->to_cartesian(f);
  }
  if (c.has_value()) {
    p.x = c->x;
    p.y = c->y;
    p.heading = c->heading;
    p.speed = c->speed;
    p.accel = c->accel;
    p.curvature = c->curvature;
    p.cartesian_valid = true;
  } else {
    p.cartesian_valid = false;
  }
  return p;
}

std::vector<TrajectoryPoint> Trajectory::sample(double dt) const {
  std::vector<TrajectoryPoint> points;
  if (empty()) {
    return points;
  }
  const double end = duration();
  if (!(end > 0.0)) {
    points.push_back(at(0.0));
    return points;
  }
  if (!std::isfinite(dt) || !(dt > 0.0)) {
    // Outside the precondition: the two end points only.
    points.push_back(at(0.0));
    points.push_back(at(end));
    return points;
  }
  double step = dt;
  if (end / step > kMaxSamples) {
    step = end / kMaxSamples;
  }
  // Interior samples closer to the end than this are dropped in favour of the end itself.
  const double tolerance = 1e-9 * std::max(1.0, end);
  const auto count = static_cast<std::size_t>(std::floor(end / step)) + 2;
  points.reserve(count);
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * step;
    if (t >= end - tolerance) {
      break;
    }
    points.push_back(at(t));
  }
  points.push_back(at(end));
  return points;
}

}  // namespace asvp
