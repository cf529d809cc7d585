#pragma once
/// @file types.hpp
/// What a planning cycle takes: the ego state, the surrounding agents, the road.

#include <optional>
#include <vector>

#include "asvp/frenet.hpp"
#include "asvp/road.hpp"

namespace asvp {

/// The ego vehicle at the planning instant. Either the Cartesian state is used, or, when
/// `frenet` is set, that Frenet state on the reference line of lane `lane` (then the Cartesian
/// fields are ignored).
/// @warning Values beyond physical sense are rejected as Status::kInvalidEgo with the field
///          named: |x|, |y|, |s| > 1e7 m, |speed|, |s_dot|, |d_dot| > 150 m/s, |accel|,
///          |s_ddot|, |d_ddot| > 100 m/s^2, |curvature| > 1000 1/m, |d| > 1000 m, |heading| > 1e6 rad.
struct EgoState {
  CartesianState cartesian;            ///< Pose, speed, acceleration, curvature of the centre.
  std::optional<FrenetState> frenet;   ///< Alternative: state in the frame of lane `lane`.
  /// Index in Road::lanes of the lane the ego drives in; -1 = the lane whose centre line is
  /// nearest to the ego. The ego lane's centre line is the planner's reference line.
  int lane = -1;
  // The ego footprint is a vehicle constant: PlannerParams::ego_length / ego_width.
};

/// Another road user. Its reference point is the footprint's centre.
/// @warning Rejected as Status::kInvalidAgent (the emergency trajectory is returned) when
///          |x|, |y| > 1e7 m, speed > 150 m/s, length or width > 100 m, |heading| > 1e6 rad.
struct Agent {
  int id = 0;            ///< Caller's identifier, echoed in diagnostics; ids must be unique.
  double x = 0.0;        ///< [m]
  double y = 0.0;        ///< [m]
  double heading = 0.0;  ///< [rad]
  double speed = 0.0;    ///< Speed along its heading [m/s] (must be >= 0).
  /// Acceleration along its heading as perceived [m/s^2]; 0 = not known. Only braking harder
  /// than PlannerParams::braking_prediction_min_decel changes the prediction.
  double accel = 0.0;
  double length = 5.0;   ///< Footprint length [m].
  double width = 2.0;    ///< Footprint width [m].
  /// Lane index in Road::lanes if known, -1 to let the planner assign lanes by overlap.
  int lane = -1;
};

/// The whole input of one planning cycle.
struct PlanningInput {
  Road road;                       ///< The lanes around the ego.
  EgoState ego;                    ///< The ego vehicle.
  std::vector<Agent> agents;       ///< Everyone else; predicted at constant speed along its lane
                                   ///< (hard braking: PlannerParams::braking_prediction).
  /// Lane index the caller wants the ego in (a route or a target lane); nullopt = no preference.
  std::optional<int> desired_lane;
};

}  // namespace asvp
