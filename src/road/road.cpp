#include "asvp/road.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace asvp {

namespace {

double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

// Whether segments [p0, p1] and [q0, q1] share a point (collinear overlaps included).
bool segments_intersect(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  const auto orient = [](Vec2 a, Vec2 b, Vec2 c) {
    const double v = cross({b.x - a.x, b.y - a.y}, {c.x - a.x, c.y - a.y});
    return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
  };
  const auto on_segment = [](Vec2 a, Vec2 b, Vec2 c) {  // c collinear with [a, b]
    return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
           c.y <= std::max(a.y, b.y);
  };
  const int o1 = orient(p0, p1, q0), o2 = orient(p0, p1, q1);
  const int o3 = orient(q0, q1, p0), o4 = orient(q0, q1, p1);
  if (o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0) return true;
  if (o1 == 0 && on_segment(p0, p1, q0)) return true;
  if (o2 == 0 && on_segment(p0, p1, q1)) return true;
  if (o3 == 0 && on_segment(q0, q1, p0)) return true;
  if (o4 == 0 && on_segment(q0, q1, p1)) return true;
  return false;
}

// The first pair (i < j) of non-adjacent segments of the polyline that cross, if any. A sweep
// along the axis of the larger extent: segments are visited by their lower end on that axis,
// and only those whose ranges overlap are compared.
std::optional<std::pair<std::size_t, std::size_t>> first_self_intersection(const std::vector<Vec2>& c) {
  const std::size_t n = c.size() - 1;  // segments
  if (n < 3) return std::nullopt;
  const auto [min_x, max_x] = std::minmax_element(c.begin(), c.end(), [](Vec2 a, Vec2 b) { return a.x < b.x; });
  const auto [min_y, max_y] = std::minmax_element(c.begin(), c.end(), [](Vec2 a, Vec2 b) { return a.y < b.y; });
  const bool along_x = max_x->x - min_x->x >= max_y->y - min_y->y;
  const auto key = [&](Vec2 p) { return along_x ? p.x : p.y; };
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto lo = [&](std::size_t k) { return std::min(key(c[k]), key(c[k + 1])); };
  const auto hi = [&](std::size_t k) { return std::max(key(c[k]), key(c[k + 1])); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return lo(a) < lo(b) || (lo(a) == lo(b) && a < b);
  });
  std::optional<std::pair<std::size_t, std::size_t>> first;
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t i = order[a];
    for (std::size_t b = a + 1; b < n && lo(order[b]) <= hi(i); ++b) {
      const std::size_t j = order[b];
      const std::size_t u = std::min(i, j), v = std::max(i, j);
      if (v == u + 1) continue;  // neighbours share their joint
      if (segments_intersect(c[u], c[u + 1], c[v], c[v + 1])) {
        if (!first || std::pair{u, v} < *first) first = std::pair{u, v};
      }
    }
  }
  return first;
}

std::string point_text(Vec2 p) {
  std::ostringstream os;
  os.precision(6);
  os << "(" << p.x << ", " << p.y << ")";
  return os.str();
}

}  // namespace

double Lane::width_at(std::size_t i) const {
  if (width.empty()) return 0.0;
  if (width.size() == 1) return width.front();
  return width[std::min(i, width.size() - 1)];
}

Road Road::straight(int lane_count, double lane_width, double x_begin, double x_end) {
  Road road;
  for (int k = 0; k < lane_count; ++k) {
    Lane lane;
    lane.id = k;
    const double y = lane_width * k;
    lane.centre = {Vec2{x_begin, y}, Vec2{x_end, y}};
    lane.width = {lane_width};
    lane.right = k > 0 ? k - 1 : -1;
    lane.left = k + 1 < lane_count ? k + 1 : -1;
    road.lanes.push_back(std::move(lane));
  }
  return road;
}

std::optional<std::string> Road::validate() const {
  if (lanes.empty()) return std::string("road.lanes is empty");
  const int n = static_cast<int>(lanes.size());
  for (int i = 0; i < n; ++i) {
    const Lane& lane = lanes[i];
    const std::string name = "road.lanes[" + std::to_string(i) + "]";
    if (lane.centre.size() < 2) return name + ".centre has fewer than 2 points";
    for (std::size_t p = 0; p < lane.centre.size(); ++p) {
      if (!std::isfinite(lane.centre[p].x) || !std::isfinite(lane.centre[p].y)) {
        return name + ".centre[" + std::to_string(p) + "] is not finite";
      }
      if (std::abs(lane.centre[p].x) > kMaxRoadCoordinate || std::abs(lane.centre[p].y) > kMaxRoadCoordinate) {
        return name + ".centre[" + std::to_string(p) + "] = " + point_text(lane.centre[p]) +
               " is farther than 1e7 m from the origin (use a local frame)";
      }
      if (p > 0 && std::hypot(lane.centre[p].x - lane.centre[p - 1].x,
                              lane.centre[p].y - lane.centre[p - 1].y) < 1e-6) {
        return name + ".centre[" + std::to_string(p) + "] repeats the previous point (zero-length segment)";
      }
    }
    for (std::size_t p = 1; p + 1 < lane.centre.size(); ++p) {
      const Vec2 a{lane.centre[p].x - lane.centre[p - 1].x, lane.centre[p].y - lane.centre[p - 1].y};
      const Vec2 b{lane.centre[p + 1].x - lane.centre[p].x, lane.centre[p + 1].y - lane.centre[p].y};
      const double turn = std::abs(std::atan2(cross(a, b), a.x * b.x + a.y * b.y));
      if (turn > kMaxLaneTurn) {
        return name + ".centre[" + std::to_string(p) + "]: the lane turns by " +
               std::to_string(static_cast<int>(std::lround(turn * 180.0 / 3.14159265358979323846))) +
               " degrees (folds back; at most 120 accepted)";
      }
    }
    if (const auto crossing = first_self_intersection(lane.centre)) {
      return name + ".centre self-intersects: segment " + std::to_string(crossing->first) + " (from centre[" +
             std::to_string(crossing->first) + "]) crosses segment " + std::to_string(crossing->second) +
             " (from centre[" + std::to_string(crossing->second) + "])";
    }
    if (lane.width.empty()) return name + ".width is empty";
    if (lane.width.size() != 1 && lane.width.size() != lane.centre.size()) {
      return name + ".width has " + std::to_string(lane.width.size()) +
             " values; expected 1 or one per centre point (" + std::to_string(lane.centre.size()) + ")";
    }
    for (std::size_t w = 0; w < lane.width.size(); ++w) {
      if (!std::isfinite(lane.width[w]) || !(lane.width[w] > 0.0)) {
        return name + ".width[" + std::to_string(w) + "] = " + std::to_string(lane.width[w]) +
               ": must be a positive number";
      }
    }
    struct Link {
      const char* side;
      int other;
      bool left;
    };
    for (const Link link : {Link{"left", lane.left, true}, Link{"right", lane.right, false}}) {
      if (link.other == -1) continue;
      if (link.other < 0 || link.other >= n || link.other == i) {
        return name + "." + link.side + " = " + std::to_string(link.other) + ": no such lane";
      }
      const int mutual = link.left ? lanes[link.other].right : lanes[link.other].left;
      if (mutual != i) {
        return name + "." + link.side + " = " + std::to_string(link.other) + " but road.lanes[" +
               std::to_string(link.other) + "]." + (link.left ? "right" : "left") + " is not " +
               std::to_string(i);
      }
    }
  }
  return std::nullopt;
}

}  // namespace asvp
