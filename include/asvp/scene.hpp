#pragma once
/// @file scene.hpp
/// The planning problem in the Frenet frame of the ego lane: what every stage after the
/// conversion works on. Built by the planner from a PlanningInput (see planner.hpp); tests and
/// tools may also build one directly.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "asvp/frenet.hpp"
#include "asvp/interval.hpp"

namespace asvp {

/// The three lanes the method looks at, relative to the ego lane.
enum class LaneTag : int {
  kRight = 0,   ///< R: the right neighbour of the ego lane.
  kCurrent = 1, ///< C: the ego lane.
  kLeft = 2,    ///< L: the left neighbour of the ego lane.
};

/// Short name "R", "C" or "L".
[[nodiscard]] const char* to_string(LaneTag lane);

/// One of the three lanes, as lateral bands in the ego lane's Frenet frame.
struct LaneBand {
  bool exists = false;  ///< False when the road has no such neighbour.
  int lane_index = -1;  ///< Index in Road::lanes, -1 when it does not exist.
  double centre = 0.0;  ///< d of the lane centre [m].
  Interval d;           ///< Lateral extent of the lane (its two boundaries) [m].
};

/// An agent in the Frenet frame, predicted at constant speed along the reference line and,
/// when it moves sideways, at constant lateral speed for `lateral_time` (then at constant d).
struct FrenetAgent {
  int id = 0;           ///< Caller's id.
  int input_index = 0;  ///< Index in PlanningInput::agents.
  double s = 0.0;       ///< Centre arc length at t = 0 [m].
  double d = 0.0;       ///< Centre lateral offset at t = 0 [m].
  double speed = 0.0;   ///< Speed along s at t = 0 [m/s].
  /// Acceleration along s in prediction [m/s^2]: 0 = constant speed (the paper), < 0 = braking
  /// at this until standstill, then standing (PlannerParams::braking_prediction).
  double accel = 0.0;
  double d_speed = 0.0;      ///< Predicted lateral speed [m/s]; 0 = keeps d.
  double lateral_time = 0.0; ///< How long the lateral motion lasts [s].
  double length = 5.0;  ///< [m]
  double width = 2.0;   ///< [m]
  /// Heading relative to the reference line at t = 0, kept in prediction [rad]. A vehicle at an
  /// angle (a crash, a lane change) reaches farther along s and d than length / 2, width / 2.
  double heading = 0.0;
  std::array<bool, 3> in_lane{false, false, false}; ///< Occupies R / C / L (indexed by LaneTag).
  /// Time from which the agent occupies R / C / L when in_lane is set [s]: 0 for a lane it is
  /// in at t = 0, the predicted entry time for a lane it moves into.
  std::array<double, 3> lane_from{0.0, 0.0, 0.0};
  /// +1 (-1): a vehicle of the left (right) neighbour lane that reaches into the ego lane and
  /// narrows its C voxels instead of occupying it (PlannerParams::pass_side_agents); 0 otherwise.
  int beside = 0;

  /// Centre position at time t >= 0 [m]: constant velocity, or braking at accel to a stop.
  [[nodiscard]] double s_at(double t) const {
    if (accel < 0.0 && speed > 0.0) {
      const double u = std::min(t, -speed / accel);  // braking time used by t
      return s + speed * u + 0.5 * accel * u * u;
    }
    return s + speed * t;
  }
  /// Speed along s at time t >= 0 [m/s].
  [[nodiscard]] double speed_at(double t) const {
    return accel < 0.0 && speed > 0.0 ? std::max(0.0, speed + accel * t) : speed;
  }
  /// Half the extent of the footprint along s [m].
  [[nodiscard]] double half_extent_s() const {
    return 0.5 * (length * std::abs(std::cos(heading)) + width * std::abs(std::sin(heading)));
  }
  /// Half the extent of the footprint along d [m].
  [[nodiscard]] double half_extent_d() const {
    return 0.5 * (length * std::abs(std::sin(heading)) + width * std::abs(std::cos(heading)));
  }
  /// Centre lateral offset at time t >= 0 [m].
  [[nodiscard]] double d_at(double t) const {
    return d_speed == 0.0 ? d : d + d_speed * std::clamp(t, 0.0, lateral_time);
  }
};

/// Everything the voxel stages need, in one value.
struct Scene {
  FrenetState ego;                 ///< Ego centre state on the ego lane's reference line.
  double ego_length = 4.88;        ///< [m]
  double ego_width = 1.90;         ///< [m]
  /// Ego heading relative to the reference line at t = 0 [rad]: the orientation of its
  /// footprint where the plan is too slow for its velocity to give one (verification).
  double ego_heading = 0.0;
  std::array<LaneBand, 3> lanes;   ///< R, C, L (indexed by LaneTag).
  std::vector<FrenetAgent> agents; ///< Agents in range, in input order.
};

}  // namespace asvp
