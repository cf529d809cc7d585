#pragma once
/// @file fast_verification.hpp
/// Internal: the planner's verification. Same checks, same order, same report (decisions and
/// messages) as verify_trajectory() / first_collision_time() -- which stay the plain reference
/// implementations -- but
///  - every derivative control point and every sample comes from a CurveCache (the derivative
///    maps are built once per segment, not once per evaluation; bit-identical values);
///  - the curvature check evaluates the closed form of the Frenet -> Cartesian curvature
///    (no atan2 / cos / tan) and falls back to ReferenceLine::to_cartesian only where that
///    value is within 1e-9 (relative to its terms) of the limit, so every decision is the
///    reference's; the rest of the Cartesian state is not computed;
///  - the collision check skips an agent at a sample when the bounding circles of the two
///    footprints are apart by more than 1e-6 m (then the separating-axis test cannot report an
///    overlap) and computes the ego heading only for the agents left;
///  - storage is reused between calls, the report's message included (no allocation once the
///    workspace has grown).
/// tests/core/test_fast_path.cpp compares both on the benchmark-style corpus.

#include <vector>

#include "asvp/verification.hpp"
#include "bezier/curve_cache.hpp"

namespace asvp::detail {

struct VerificationWorkspace {
  CurveCache s;
  CurveCache d;
  std::vector<int> near;
  VerificationReport report;  // the last call's report (its message storage is reused)
};

/// verify_trajectory() with a workspace. The report lives in workspace.report (valid until the
/// next call): a failed check's message is built in its kept string.
[[nodiscard]] const VerificationReport& verify_trajectory_fast(
    const Trajectory& trajectory, const Corridor& corridor, const FrenetState& initial,
    const std::vector<SegmentLimits>& s_limits, const std::vector<SegmentLimits>& d_limits,
    const Scene& scene, const PlannerParams& params, VerificationWorkspace& workspace);

/// first_collision_time() on the curves already loaded into workspace.s / workspace.d.
[[nodiscard]] double first_collision_time_fast(const Trajectory& trajectory, const Scene& scene,
                                               double dt, int* agent,
                                               VerificationWorkspace& workspace);

}  // namespace asvp::detail
