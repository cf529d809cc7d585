#pragma once
/// @file traffic_models.hpp
/// The driver models of the other vehicles, with highway-env's values: IDM for the
/// acceleration, MOBIL for lane-change decisions, a heading / lateral P controller for steering.

#include <optional>

#include "asvp/sim/kinematics.hpp"

namespace asvp::sim {

/// Intelligent Driver Model constants (highway-env's values).
struct IdmParams {
  double a_max = 3.0;      ///< Comfortable (maximum free) acceleration a [m/s^2].
  double b_comfort = 5.0;  ///< Comfortable deceleration b [m/s^2].
  double s0 = 10.0;        ///< Jam distance, centre to centre (5 m + vehicle length) [m].
  double time_gap = 1.5;   ///< Desired time headway T [s].
  double delta_min = 3.5;  ///< The per-vehicle exponent delta is drawn from U(delta_min, delta_max).
  double delta_max = 4.5;  ///< [-]
  double accel_limit = 6.0; ///< Commanded accelerations are clipped to +-accel_limit [m/s^2].
};

/// What the IDM needs to know about a vehicle.
struct IdmVehicle {
  double speed = 0.0;        ///< Speed along the lane [m/s].
  double target_speed = 0.0; ///< Desired speed v0 [m/s] (> 0).
  double delta = 4.0;        ///< Acceleration exponent [-].
};

/// The leader as the IDM sees it.
struct IdmLeader {
  double distance = 0.0; ///< Centre-to-centre distance along the lane (>= 0) [m].
  double speed = 0.0;    ///< Leader's speed along the lane [m/s].
};

/// Desired gap s* = s0 + max(0, v T + v (v - v_leader) / (2 sqrt(a b))), centre to centre [m].
/// (The dynamic part is clamped at 0 as in the IDM of Treiber et al.; a much faster leader
/// therefore never makes s* smaller than s0.)
[[nodiscard]] double idm_desired_gap(const IdmVehicle& self, double leader_speed,
                                     const IdmParams& params);

/// IDM acceleration a (1 - (v / v0)^delta - (s* / s)^2), the interaction term only with a
/// leader; not clipped (MOBIL compares unclipped values). A distance below 1e-3 m counts as
/// 1e-3 m.
[[nodiscard]] double idm_acceleration(const IdmVehicle& self, const std::optional<IdmLeader>& leader,
                                      const IdmParams& params);

/// MOBIL constants (highway-env's values).
struct MobilParams {
  double politeness = 0.0;          ///< p [-].
  double min_gain = 0.2;            ///< Minimum acceleration gain to change [m/s^2].
  double max_imposed_braking = 2.0; ///< The new follower may not have to brake harder [m/s^2].
  double decision_period = 1.0;     ///< One decision per this many seconds [s].
};

/// The accelerations one MOBIL decision compares (all from idm_acceleration, unclipped).
/// A missing vehicle contributes 0 to both of its terms.
struct MobilInputs {
  double self_now = 0.0;             ///< The vehicle behind its current leader.
  double self_after = 0.0;           ///< The vehicle behind its leader in the target lane.
  double new_follower_now = 0.0;     ///< Target-lane follower behind its current leader.
  double new_follower_after = 0.0;   ///< Target-lane follower behind the vehicle.
  double old_follower_now = 0.0;     ///< Current-lane follower behind the vehicle.
  double old_follower_after = 0.0;   ///< Current-lane follower behind the vehicle's leader.
};

/// The MOBIL incentive when the safety criterion holds (new_follower_after >=
/// -max_imposed_braking) and the incentive self_after - self_now + p (new follower change + old
/// follower change) reaches min_gain; nullopt otherwise (no lane change).
[[nodiscard]] std::optional<double> mobil_gain(const MobilInputs& in, const MobilParams& params);

/// Lateral control constants (highway-env's values).
struct LateralControlParams {
  double tau_heading = 0.2;   ///< Heading time constant [s].
  double tau_lateral = 0.6;   ///< Lateral-position time constant [s].
  double max_heading_offset = 0.7853981633974483; ///< Heading reference clipped to +-pi/4 [rad].
  double max_steering = 1.0471975511965976;       ///< Steering limit pi/3 [rad].
};

/// Steering that brings the vehicle onto a straight lane along +x whose centre is at lane_y:
/// lateral speed command -(y - lane_y) / tau_lateral, heading reference asin(that / speed)
/// (clipped to +-max_heading_offset), heading rate (reference - heading) / tau_heading, inverted
/// through the bicycle (slip = asin(l_r * rate / speed)), clipped to +-max_steering. Speeds
/// below 0.01 m/s count as 0.01 m/s. With l_r = 0 the rate is inverted as atan(L rate / v).
[[nodiscard]] double lane_steering(const VehicleState& state, double lane_y,
                                   const BicycleGeometry& geometry,
                                   const LateralControlParams& params);

}  // namespace asvp::sim
