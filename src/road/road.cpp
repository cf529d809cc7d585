#include "asvp/road.hpp"

#include <cmath>
#include <string>

namespace asvp {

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
      if (p > 0 && std::hypot(lane.centre[p].x - lane.centre[p - 1].x,
                              lane.centre[p].y - lane.centre[p - 1].y) < 1e-6) {
        return name + ".centre[" + std::to_string(p) + "] repeats the previous point (zero-length segment)";
      }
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
