#pragma once
/// @file collision.hpp
/// Collision of vehicles as rotated rectangles.

#include "asvp/geometry.hpp"
#include "asvp/sim/kinematics.hpp"

namespace asvp::sim {

/// The footprint of a vehicle: a rectangle centred on the state, along its body heading.
[[nodiscard]] OrientedBox footprint(const VehicleState& state, double length, double width);

/// True when the two rectangles share interior points (separating-axis test over the four
/// edge normals; touching edges or corners do not count). A bounding-circle test rejects
/// distant pairs first.
[[nodiscard]] bool collide(const OrientedBox& a, const OrientedBox& b);

}  // namespace asvp::sim
