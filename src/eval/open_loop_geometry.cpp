// Lane frames and interpolation of recorded vehicles for the open-loop replay.

#include <algorithm>
#include <cmath>
#include <limits>

#include "open_loop_geometry.hpp"

namespace asvp::eval::detail {

RoadFrames::RoadFrames(const Road& road) : road_(&road) {
  refs_.reserve(road.lanes.size());
  for (const Lane& lane : road.lanes) {
    refs_.emplace_back(lane.centre.size() >= 2 ? ReferenceLine(lane.centre) : ReferenceLine());
  }
}

double RoadFrames::width(int lane_index, double s) const {
  const Lane& l = lane(lane_index);
  if (l.width.size() <= 1) return l.width.empty() ? 0.0 : l.width.front();
  const auto& arc = ref(lane_index).arc_lengths();
  if (arc.empty()) return l.width.front();
  auto it = std::lower_bound(arc.begin(), arc.end(), s);
  std::size_t i = static_cast<std::size_t>(it - arc.begin());
  if (i >= arc.size()) i = arc.size() - 1;
  if (i > 0 && std::fabs(arc[i - 1] - s) < std::fabs(arc[i] - s)) --i;
  return l.width_at(i);
}

int RoadFrames::lane_of(Vec2 p) const {
  int inside = -1;
  double inside_d = 0.0;
  int nearest = -1;
  double nearest_d = 0.0;
  for (std::size_t k = 0; k < refs_.size(); ++k) {
    if (refs_[k].empty()) continue;
    const auto fp = refs_[k].project(p);
    if (!fp) continue;
    const int lane_index = static_cast<int>(k);
    const double len = refs_[k].length();
    const double beyond = std::max({0.0, -fp->s, fp->s - len});
    const double dist = std::fabs(fp->d) + beyond;
    if (nearest < 0 || dist < nearest_d) {
      nearest = lane_index;
      nearest_d = dist;
    }
    if (beyond > 0.0) continue;
    if (std::fabs(fp->d) <= 0.5 * width(lane_index, fp->s) && (inside < 0 || std::fabs(fp->d) < inside_d)) {
      inside = lane_index;
      inside_d = std::fabs(fp->d);
    }
  }
  return inside >= 0 ? inside : nearest;
}

bool RoadFrames::box_in_lane(int lane_index, const OrientedBox& box) const {
  const ReferenceLine& r = ref(lane_index);
  if (r.empty()) return false;
  const auto fp = r.project({box.cx, box.cy});
  if (!fp) return false;
  if (fp->s < -0.5 * box.length || fp->s > r.length() + 0.5 * box.length) return false;
  const double dh = box.heading - r.at(fp->s).heading;
  const double half_lat = 0.5 * box.length * std::fabs(std::sin(dh)) + 0.5 * box.width * std::fabs(std::cos(dh));
  return std::fabs(fp->d) - half_lat < 0.5 * width(lane_index, fp->s);
}

std::size_t lower_state(const data::RecordedVehicle& v, int step) {
  auto it = std::lower_bound(v.states.begin(), v.states.end(), step,
                             [](const data::RecordedState& s, int k) { return s.step < k; });
  return static_cast<std::size_t>(it - v.states.begin());
}

bool recorded_throughout(const data::RecordedVehicle& v, int first, int last) {
  const std::size_t i = lower_state(v, first);
  const std::size_t j = lower_state(v, last);
  if (i >= v.states.size() || j >= v.states.size()) return false;
  if (v.states[i].step != first || v.states[j].step != last) return false;
  return static_cast<long>(j - i) == static_cast<long>(last) - static_cast<long>(first);
}

std::optional<RecordedPose> pose_at(const data::RecordedVehicle& v, double step) {
  if (v.states.empty() || !std::isfinite(step)) return std::nullopt;
  const double fl = std::floor(step);
  if (fl < static_cast<double>(std::numeric_limits<int>::min()) ||
      fl > static_cast<double>(std::numeric_limits<int>::max() - 1))
    return std::nullopt;
  const int k = static_cast<int>(fl);
  const double u = step - fl;
  const std::size_t i = lower_state(v, k);
  if (i >= v.states.size() || v.states[i].step != k) return std::nullopt;
  const data::RecordedState& a = v.states[i];
  RecordedPose p;
  if (u <= 1e-9 || i + 1 >= v.states.size() || v.states[i + 1].step != k + 1) {
    if (u > 1e-9 && u < 1.0 - 1e-9) return std::nullopt;
    if (u >= 1.0 - 1e-9) return pose_at(v, static_cast<double>(k + 1));
    p.x = a.x;
    p.y = a.y;
    p.heading = a.orientation;
    p.speed = a.velocity;
    p.has_accel = a.acceleration.has_value();
    p.accel = a.acceleration.value_or(0.0);
    return p;
  }
  const data::RecordedState& b = v.states[i + 1];
  p.x = a.x + u * (b.x - a.x);
  p.y = a.y + u * (b.y - a.y);
  p.heading = a.orientation + u * wrap_angle(b.orientation - a.orientation);
  p.speed = a.velocity + u * (b.velocity - a.velocity);
  p.has_accel = a.acceleration.has_value() && b.acceleration.has_value();
  if (p.has_accel) p.accel = *a.acceleration + u * (*b.acceleration - *a.acceleration);
  return p;
}

}  // namespace asvp::eval::detail
