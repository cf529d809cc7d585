#pragma once
/// @file kinematics.hpp
/// The kinematic bicycle every simulated vehicle moves by, with its reference point at the
/// footprint centre, integrated exactly for inputs held constant over a step.

namespace asvp::sim {

/// Pose and motion of a vehicle's reference point (the footprint centre).
struct VehicleState {
  double x = 0.0;        ///< [m]
  double y = 0.0;        ///< [m], positive to the left of the driving direction +x.
  double heading = 0.0;  ///< Body heading, counter-clockwise from +x [rad].
  double speed = 0.0;    ///< Speed of the centre along its course (>= 0) [m/s].
  double accel = 0.0;    ///< Acceleration applied during the last step [m/s^2].
  double steering = 0.0; ///< Front-wheel angle applied during the last step [rad].
  double slip = 0.0;     ///< Slip angle beta: course = heading + slip [rad].
  double curvature = 0.0; ///< Curvature of the centre's path during the last step [1/m].
};

/// Bicycle geometry: wheelbase and where the centre sits between the axles.
struct BicycleGeometry {
  double wheelbase = 5.0;      ///< Axle distance L [m].
  double rear_to_centre = 2.5; ///< l_r: rear axle to reference point, 0 <= l_r <= L [m].
};

/// Slip angle of the centre for a steering angle: tan(beta) = l_r / L * tan(delta) [rad].
[[nodiscard]] double slip_angle(double steering, const BicycleGeometry& geometry);

/// Curvature of the centre's path for a steering angle: tan(delta) cos(beta) / L [1/m]
/// (= sin(beta) / l_r when l_r > 0).
[[nodiscard]] double path_curvature(double steering, const BicycleGeometry& geometry);

/// Course angle (direction of the centre's velocity): heading + slip [rad].
[[nodiscard]] inline double course(const VehicleState& s) { return s.heading + s.slip; }

/// Advances `state` by dt with acceleration and steering held constant. The centre moves on
/// the circle of path_curvature(steering) (a straight line at zero steering) by the distance
/// the speed profile covers; braking stops at zero speed (no reversing). Exact for constant
/// inputs, so one step of 1 s equals ten steps of 0.1 s.
/// @pre dt >= 0.
[[nodiscard]] VehicleState bicycle_step(const VehicleState& state, double accel, double steering,
                                        double dt, const BicycleGeometry& geometry);

}  // namespace asvp::sim
