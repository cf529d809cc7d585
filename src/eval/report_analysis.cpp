/// @file report_analysis.cpp
/// What the report derives from a log: trajectory derivatives, the run series, the default cycle.
#include <algorithm>
#include <cmath>
#include <limits>

#include "asvp/eval/report.hpp"

namespace asvp::eval::report {

namespace {

// Central differences of y over t (one-sided at the ends); t strictly increasing.
std::vector<double> differentiate(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> out(n, 0.0);
  if (n < 2) return out;
  out[0] = (y[1] - y[0]) / (t[1] - t[0]);
  out[n - 1] = (y[n - 1] - y[n - 2]) / (t[n - 1] - t[n - 2]);
  for (std::size_t i = 1; i + 1 < n; ++i) out[i] = (y[i + 1] - y[i - 1]) / (t[i + 1] - t[i - 1]);
  return out;
}

}  // namespace

void finite_difference_derivatives(std::vector<Sample>& samples) {
  std::vector<Sample> kept;
  kept.reserve(samples.size());
  for (const Sample& s : samples)
    if (kept.empty() || s.t > kept.back().t + 1e-3) kept.push_back(s);
  samples = std::move(kept);
  const std::size_t n = samples.size();
  std::vector<double> t(n), s(n), d(n), v(n);
  bool speed_known = n > 0;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = samples[i].t;
    s[i] = samples[i].s;
    d[i] = samples[i].d;
    v[i] = samples[i].speed;
    speed_known = speed_known && v[i] > 0.0;
  }
  const std::vector<double> d_dot = differentiate(t, d);
  std::vector<double> s_dot(n);
  if (speed_known) {
    for (std::size_t i = 0; i < n; ++i) s_dot[i] = std::sqrt(std::max(v[i] * v[i] - d_dot[i] * d_dot[i], 0.0));
  } else {
    s_dot = differentiate(t, s);
  }
  const std::vector<double> s_ddot = differentiate(t, s_dot);
  const std::vector<double> d_ddot = differentiate(t, d_dot);
  const std::vector<double> s_jerk = differentiate(t, s_ddot);
  const std::vector<double> d_jerk = differentiate(t, d_ddot);
  for (std::size_t i = 0; i < n; ++i) {
    samples[i].s_dot = s_dot[i];
    samples[i].d_dot = d_dot[i];
    samples[i].s_ddot = s_ddot[i];
    samples[i].d_ddot = d_ddot[i];
    samples[i].s_jerk = s_jerk[i];
    samples[i].d_jerk = d_jerk[i];
  }
}

RunSeries compute_run_series(const Episode& e) {
  RunSeries r;
  if (e.kind == "plan") return r;
  // The ego's track.
  std::vector<double> t, x, y;
  std::vector<std::size_t> frame_index;
  for (std::size_t k = 0; k < e.frames.size(); ++k) {
    for (const Pose& p : e.frames[k].poses)
      if (p.vehicle == e.ego) {
        t.push_back(e.frames[k].t);
        x.push_back(p.x);
        y.push_back(p.y);
        frame_index.push_back(k);
        break;
      }
  }
  r.t = t;
  // Speeds along the road axes; without lanes (open loop) the speed along the heading.
  if (e.road.kind == "straight" && t.size() >= 2) {
    r.v_lon = differentiate(t, x);
    r.v_lat = differentiate(t, y);
  } else {
    for (std::size_t k = 0; k < frame_index.size(); ++k) {
      for (const Pose& p : e.frames[frame_index[k]].poses)
        if (p.vehicle == e.ego) {
          r.v_lon.push_back(p.speed);
          r.v_lat.push_back(0.0);
        }
    }
    if (t.size() >= 2) {
      // Lateral speed relative to the heading: the component of the position change across it.
      std::vector<double> vx = differentiate(t, x), vy = differentiate(t, y);
      for (std::size_t k = 0; k < frame_index.size(); ++k) {
        double h = 0.0;
        for (const Pose& p : e.frames[frame_index[k]].poses)
          if (p.vehicle == e.ego) h = p.heading;
        r.v_lat[k] = -vx[k] * std::sin(h) + vy[k] * std::cos(h);
      }
    }
  }

  if (e.road.kind == "straight") {
    // Following: a front vehicle overlapping laterally with a time gap below follow_headway.
    const VehicleInfo& ego = e.vehicles[static_cast<std::size_t>(e.ego)];
    double begin = -1.0;
    double last = 0.0;
    for (std::size_t k = 0; k < frame_index.size(); ++k) {
      const Frame& f = e.frames[frame_index[k]];
      double best = std::numeric_limits<double>::infinity();
      double gap = 0.0;
      for (const Pose& p : f.poses) {
        if (p.vehicle == e.ego) continue;
        const VehicleInfo& v = e.vehicles[static_cast<std::size_t>(p.vehicle)];
        const double dx = p.x - x[k];
        if (dx <= 0.0 || std::abs(p.y - y[k]) >= 0.5 * (ego.width + v.width)) continue;
        if (dx < best) {
          best = dx;
          gap = dx - 0.5 * (ego.length + v.length);
        }
      }
      const bool following = std::isfinite(best) && gap / std::max(r.v_lon[k], 1.0) < e.follow_headway;
      if (following && begin < 0.0) begin = t[k];
      if (!following && begin >= 0.0) {
        r.following.push_back({begin, last});
        begin = -1.0;
      }
      last = t[k];
    }
    if (begin >= 0.0) r.following.push_back({begin, last});

    // Settled lane changes.
    const double w = e.road.lane_width;
    const auto nearest = [&](double yy) {
      return std::clamp(static_cast<int>(std::lround(yy / w)), 0, std::max(e.road.lanes - 1, 0));
    };
    if (!y.empty()) {
      int settled = nearest(y[0]);
      for (std::size_t k = 1; k < y.size(); ++k) {
        const int lane = nearest(y[k]);
        if (lane != settled && std::abs(y[k] - lane * w) < e.settle_band) {
          r.lane_changes.push_back(LaneChange{t[k], settled, lane});
          settled = lane;
        }
      }
    }
  } else if (!e.cycles.empty()) {
    int lane = e.cycles.front().ego_lane;
    for (const CycleView& c : e.cycles) {
      if (c.ego_lane >= 0 && lane >= 0 && c.ego_lane != lane) r.lane_changes.push_back(LaneChange{c.t, lane, c.ego_lane});
      if (c.ego_lane >= 0) lane = c.ego_lane;
    }
  }
  std::string prev = "keep";
  for (const CycleView& c : e.cycles) {
    if (prev == "keep" && c.behavior != "keep") r.lane_change_starts.push_back(c.t);
    prev = c.behavior;
  }
  return r;
}

int default_cycle(const Episode& e) {
  int best = -1;
  std::size_t most = 0;
  int first_detail = -1;
  for (std::size_t k = 0; k < e.cycles.size(); ++k) {
    const CycleView& c = e.cycles[k];
    if (!c.has_detail) continue;
    if (first_detail < 0) first_detail = static_cast<int>(k);
    if (c.status != "success") continue;
    if (c.behavior != "keep") {
      bool crosses = false;
      for (const Box& b : c.corridor) crosses = crosses || b.lane != 'C';
      if (crosses) return static_cast<int>(k);
    }
    const std::size_t n = c.has_all_voxels ? c.voxels.size() : c.sequence.size() + c.corridor.size();
    if (best < 0 || n > most) {
      best = static_cast<int>(k);
      most = n;
    }
  }
  return best >= 0 ? best : first_detail;
}

}  // namespace asvp::eval::report
