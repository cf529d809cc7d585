/// @file reference_driver.cpp
/// IdmMobilController: the ego driven by highway-env's IDM + MOBIL, as a reference for how fast
/// the simulated traffic lets a rule-based driver go.

#include <algorithm>
#include <cmath>
#include <optional>

#include "asvp/eval/closed_loop.hpp"
#include "asvp/result.hpp"
#include "asvp/sim/traffic_models.hpp"

namespace asvp::eval {

const char* to_string(Driver driver) {
  switch (driver) {
    case Driver::kPlanner: return "planner";
    case Driver::kIdmMobil: return "idm-mobil";
  }
  return "unknown";
}

std::optional<Driver> parse_driver(std::string_view name) {
  if (name == "planner") return Driver::kPlanner;
  if (name == "idm-mobil") return Driver::kIdmMobil;
  return std::nullopt;
}

namespace {

// |sin(course)| above which another vehicle counts as changing lanes (0.02 = 1.1 deg; a lane
// change of the simulator's P controller runs at 0.1-0.5 rad).
constexpr double kChangingLaneSine = 0.02;

double longitudinal_speed(const sim::VehicleState& s) { return s.speed * std::cos(sim::course(s)); }

// A vehicle as the reference driver's IDM sees it: the ego with its own target speed, others
// with their current speed as the desired one (their desire is not observable).
struct Seen {
  double x = 0.0;
  sim::IdmVehicle idm;
};

// Nearest vehicles ahead of and behind `x` whose centre lies in a lane (the simulator's rule:
// within half a lane width plus lane_margin of its centre).
struct Around {
  std::optional<Seen> front, rear;
};

}  // namespace

IdmMobilController::IdmMobilController(const sim::SimConfig& sim) : sim_(sim) {}

sim::EgoCommand IdmMobilController::plan(const sim::SimSnapshot& snapshot, CycleRecord& record,
                                         bool /*detail*/) {
  const sim::VehicleState& e = snapshot.ego.state;
  const double delta = 0.5 * (sim_.idm.delta_min + sim_.idm.delta_max);
  const Seen ego{e.x, sim::IdmVehicle{longitudinal_speed(e), snapshot.speed_limit, delta}};
  const auto seen = [&](const sim::PerceivedVehicle& a) {
    const double v = std::max(longitudinal_speed(a.state), 0.0);
    return Seen{a.state.x, sim::IdmVehicle{v, std::max(v, 1e-3), delta}};
  };
  const auto around = [&](double x, int lane) {
    Around out;
    const double centre = lane * snapshot.lane_width;
    const double half = 0.5 * snapshot.lane_width + sim_.lane_margin;
    for (const sim::PerceivedVehicle& a : snapshot.agents) {
      if (std::abs(a.state.y - centre) > half) continue;
      const double dx = a.state.x - x;
      if (dx >= 0.0) {
        if (!out.front || a.state.x < out.front->x) out.front = seen(a);
      } else if (!out.rear || a.state.x > out.rear->x) {
        out.rear = seen(a);
      }
    }
    return out;
  };
  // IDM acceleration of `self` behind `leader` (none: free road).
  const auto behind = [&](const Seen& self, const std::optional<Seen>& leader) {
    std::optional<sim::IdmLeader> lead;
    if (leader) lead = sim::IdmLeader{leader->x - self.x, leader->idm.speed};
    return sim::idm_acceleration(self.idm, lead, sim_.idm);
  };

  const int lane = snapshot.ego.lane;
  if (target_lane_ < 0) target_lane_ = lane;
  if (target_lane_ != lane) {
    // The simulator's abort rule, with the other vehicle's target lane read from its motion
    // (not observable): a vehicle ahead in a lane next to the target lane, whose course points
    // into it, closer than the desired gap, ends the change.
    for (const sim::PerceivedVehicle& a : snapshot.agents) {
      const double dx = a.state.x - e.x;
      const double lateral = std::sin(sim::course(a.state));
      if (dx <= 0.0 || a.lane == target_lane_ || std::abs(lateral) < kChangingLaneSine) continue;
      if (a.lane + (lateral > 0.0 ? 1 : -1) != target_lane_) continue;
      if (dx < sim::idm_desired_gap(ego.idm, std::max(longitudinal_speed(a.state), 0.0), sim_.idm)) {
        target_lane_ = lane;
        break;
      }
    }
  }
  if (target_lane_ == lane && snapshot.step >= next_decision_step_) {
    // One MOBIL decision per decision period, as the simulator's vehicles (right first: ties
    // go right).
    next_decision_step_ = snapshot.step + sim_.decision_steps();
    if (e.speed >= sim_.lane_change_min_speed) {
      const Around current = around(e.x, lane);
      std::optional<double> best_gain;
      for (const int candidate : {lane - 1, lane + 1}) {
        if (candidate < 0 || candidate >= snapshot.lanes) continue;
        const Around target = around(e.x, candidate);
        sim::MobilInputs in;
        in.self_now = behind(ego, current.front);
        in.self_after = behind(ego, target.front);
        if (target.rear) {
          in.new_follower_now = behind(*target.rear, target.front);
          in.new_follower_after = behind(*target.rear, ego);
        }
        if (current.rear) {
          in.old_follower_now = behind(*current.rear, ego);
          in.old_follower_after = behind(*current.rear, current.front);
        }
        const std::optional<double> gain = sim::mobil_gain(in, sim_.mobil);
        if (gain && (!best_gain || *gain > *best_gain)) {
          best_gain = gain;
          target_lane_ = candidate;
        }
      }
    }
  }

  double accel = behind(ego, around(e.x, lane).front);
  if (target_lane_ != lane) accel = std::min(accel, behind(ego, around(e.x, target_lane_).front));
  accel = std::clamp(accel, -sim_.idm.accel_limit, sim_.idm.accel_limit);
  if (e.speed <= 0.0) accel = std::max(accel, 0.0);

  sim::EgoCommand command;
  command.accel = accel;
  command.steering = sim::lane_steering(e, target_lane_ * snapshot.lane_width, sim_.ego_geometry, sim_.lateral);
  command.target_lane = target_lane_;

  record.status = static_cast<int>(Status::kSuccess);
  record.status_name = to_string(Status::kSuccess);
  record.fallback = false;
  record.braking_reserve = false;
  record.behavior = target_lane_ > lane ? "left" : target_lane_ < lane ? "right" : "keep";
  record.target_lane = target_lane_;
  record.ego_lane = lane;
  record.total_us = 0.0;
  record.qps = 0;
  record.message.clear();
  return command;
}

}  // namespace asvp::eval
