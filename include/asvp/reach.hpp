#pragma once
/// @file reach.hpp
/// Kinematic reach of the ego on the s and d axes.

#include "asvp/interval.hpp"

namespace asvp {

/// Distance covered in time t from speed v0 when braking at `decel` (> 0) until standstill [m].
/// @pre t >= 0, decel > 0. A negative v0 is treated as 0.
[[nodiscard]] double braking_distance(double v0, double decel, double t);

/// Distance covered in time t from speed v0 when accelerating at `accel` (> 0) up to v_max and
/// cruising from there [m]. A v0 above v_max cruises at v0 (no forced braking).
[[nodiscard]] double accelerating_distance(double v0, double accel, double v_max, double t);

/// The reach on s of a time layer [lt, ut]: [s0 + braking distance during lt,
/// s0 + accelerating distance during ut] (method-notes 2).
[[nodiscard]] Interval longitudinal_reach(double s0, double v0, double lt, double ut,
                                          double a_max, double v_max);

/// Lateral positions reachable at time t from (d0, d0_dot) with |d_dot| <= v_max and
/// |d_ddot| <= a_max (bang-bang with a speed cap). An initial |d0_dot| above v_max is kept.
[[nodiscard]] Interval lateral_reach(double d0, double d0_dot, double t, double a_max, double v_max);

}  // namespace asvp
