#include "asvp/sim/traffic_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace asvp::sim {

double idm_desired_gap(const IdmVehicle& self, double leader_speed, const IdmParams& params) {
  const double v = std::max(self.speed, 0.0);
  const double dynamic = v * params.time_gap +
                         v * (v - leader_speed) / (2.0 * std::sqrt(params.a_max * params.b_comfort));
  return params.s0 + std::max(0.0, dynamic);
}

double idm_acceleration(const IdmVehicle& self, const std::optional<IdmLeader>& leader,
                        const IdmParams& params) {
  const double v = std::max(self.speed, 0.0);
  const double v0 = std::max(std::abs(self.target_speed), 1e-3);
  double accel = params.a_max * (1.0 - std::pow(v / v0, self.delta));
  if (leader) {
    const double distance = std::max(leader->distance, 1e-3);
    const double ratio = idm_desired_gap(self, leader->speed, params) / distance;
    accel -= params.a_max * ratio * ratio;
  }
  return accel;
}

std::optional<double> mobil_gain(const MobilInputs& in, const MobilParams& params) {
  if (in.new_follower_after < -params.max_imposed_braking) {
    return std::nullopt;  // unsafe for the new follower
  }
  const double gain = in.self_after - in.self_now +
                      params.politeness * (in.new_follower_after - in.new_follower_now +
                                           in.old_follower_after - in.old_follower_now);
  if (gain < params.min_gain) {
    return std::nullopt;
  }
  return gain;
}

double lane_steering(const VehicleState& state, double lane_y, const BicycleGeometry& geometry,
                     const LateralControlParams& params) {
  const double v = std::max(state.speed, 0.01);
  const double lateral_speed = -(state.y - lane_y) / params.tau_lateral;
  const double heading_offset =
      std::clamp(std::asin(std::clamp(lateral_speed / v, -1.0, 1.0)), -params.max_heading_offset,
                 params.max_heading_offset);
  // Heading error wrapped to (-pi, pi]; the lane runs along +x (heading 0).
  double error = std::remainder(heading_offset - state.heading, 2.0 * std::numbers::pi);
  const double rate = error / params.tau_heading;
  double steering = 0.0;
  if (geometry.rear_to_centre > 0.0) {
    const double beta = std::asin(std::clamp(geometry.rear_to_centre * rate / v, -1.0, 1.0));
    steering = std::atan(geometry.wheelbase / geometry.rear_to_centre * std::tan(beta));
  } else {
    steering = std::atan(geometry.wheelbase * rate / v);
  }
  return std::clamp(steering, -params.max_steering, params.max_steering);
}

}  // namespace asvp::sim
