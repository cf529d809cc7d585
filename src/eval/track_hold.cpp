#include "track_hold.hpp"

#include <algorithm>
#include <cmath>

#include "asvp/geometry.hpp"

namespace asvp::eval::detail {

namespace {

bool in_field_of_view(const sim::SimSnapshot& snapshot, double x) {
  const double dx = x - snapshot.ego.state.x;
  if (!(std::abs(dx) <= snapshot.perception_range)) return false;
  return snapshot.see_behind || dx >= -snapshot.hidden_behind;
}

}  // namespace

void TrackHold::update(const sim::SimSnapshot& snapshot, const EgoFootprint& ego,
                       std::vector<sim::PerceivedVehicle>& out) {
  out.assign(snapshot.agents.begin(), snapshot.agents.end());
  held_ = 0;
  if (hold_cycles_ <= 0) {
    tracks_.clear();
    return;
  }
  // The seen agents become the tracks (the first of repeated ids wins: the planner rejects
  // the repeat anyway, and the tracker must not crash on it).
  next_.clear();
  for (const sim::PerceivedVehicle& a : snapshot.agents) next_.push_back(Track{a, snapshot.time, 0});
  std::stable_sort(next_.begin(), next_.end(), [](const Track& a, const Track& b) { return a.last.id < b.last.id; });
  next_.erase(std::unique(next_.begin(), next_.end(),
                          [](const Track& a, const Track& b) { return a.last.id == b.last.id; }),
              next_.end());
  const std::size_t seen = next_.size();

  const sim::VehicleState& e = snapshot.ego.state;
  const OrientedBox ego_box{e.x, e.y, e.heading, ego.length, ego.width};
  for (const Track& t : tracks_) {
    const auto it = std::lower_bound(next_.begin(), next_.begin() + static_cast<long>(seen), t.last.id,
                                     [](const Track& a, int id) { return a.last.id < id; });
    if (it != next_.begin() + static_cast<long>(seen) && it->last.id == t.last.id) continue;  // seen again
    const int missing = t.missing + 1;
    if (missing > hold_cycles_) continue;
    // Constant velocity along the lane from the last seen state.
    const double dt = snapshot.time - t.seen_at;
    sim::PerceivedVehicle p = t.last;
    const double v_lon = std::max(0.0, t.last.state.speed * std::cos(t.last.state.heading));
    p.state.x = t.last.state.x + v_lon * dt;
    p.state.heading = 0.0;
    p.state.speed = v_lon;
    p.state.accel = 0.0;
    p.state.steering = 0.0;
    p.state.slip = 0.0;
    p.state.curvature = 0.0;
    if (!std::isfinite(p.state.x) || !in_field_of_view(snapshot, p.state.x)) continue;
    if (ego.length > 0.0 && ego.width > 0.0 &&
        overlaps(ego_box, OrientedBox{p.state.x, p.state.y, p.state.heading, p.length, p.width})) {
      continue;
    }
    next_.push_back(Track{t.last, t.seen_at, missing});
    out.push_back(p);
    ++held_;
  }
  // Held tracks come from tracks_ in id order and none of them is among the seen: merge.
  std::inplace_merge(next_.begin(), next_.begin() + static_cast<long>(seen), next_.end(),
                     [](const Track& a, const Track& b) { return a.last.id < b.last.id; });
  std::swap(tracks_, next_);
}

}  // namespace asvp::eval::detail
