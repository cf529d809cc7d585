#pragma once
/// @file snapshot.hpp
/// JSON snapshots of one planning instant <-> asvp::PlanningInput (+ PlannerParams).
/// The schema is documented in docs/formats.md. The short form:
///
///   {"road": {"lanes": 3, "lane_width": 3.5},
///    "ego": {"lane": 1, "s": 0, "d": 0, "speed": 15, "accel": 0, "length": 4.88, "width": 1.9},
///    "agents": [{"id": 7, "lane": 1, "s": 30, "d": 0, "speed": 10, "length": 5, "width": 2}],
///    "desired_lane": 2}
///
/// describes a straight road (lane 0 rightmost, indices growing to the left, lane k's centre on
/// y = k * lane_width, x along s); s and d locate a vehicle's centre, d relative to its lane's
/// centre, positive to the left. A general form gives lanes as polylines and vehicles in
/// Cartesian coordinates. Unknown keys are errors everywhere (typos do not pass silently).

#include <string>
#include <string_view>

#include "asvp/data/expected.hpp"
#include "asvp/params.hpp"
#include "asvp/types.hpp"

namespace asvp::data {

/// A parsed snapshot: what to hand to asvp::Planner.
struct Snapshot {
  PlanningInput input;   ///< Road, ego, agents, desired lane.
  PlannerParams params;  ///< The base parameters, overridden by "params" and ego length / width.
  /// s of the snapshot = arc length on the ego lane's reference line + s_offset [m]. For the
  /// straight form this is the x where the road begins (Road::straight's x_begin); 0 for the
  /// general form (s is the arc length along the ego lane's centre line from its first point).
  double s_offset = 0.0;
  bool straight = false;    ///< True for the {"lanes": n, "lane_width": w} road form.
  int lane_count = 0;       ///< Number of lanes.
  double lane_width = 0.0;  ///< Straight form only [m].
  std::string name;         ///< Optional "name" of the document ("" when absent).
  std::string description;  ///< Optional "description" ("" when absent).
};

/// The x range of the straight road built for a snapshot: from min(-500, smallest s - 500) to
/// max(5000, largest s + 1000), over the ego's and every agent's s [m].
struct StraightExtent {
  double x_begin = -500.0;
  double x_end = 5000.0;
};

/// Parses snapshot JSON text. `base` supplies the parameters that "params" and the ego's
/// length / width override. Never throws; the error names the field ("agents[1].speed: ...")
/// or, for malformed JSON, the line and column.
[[nodiscard]] Expected<Snapshot> parse_snapshot(std::string_view json_text, const PlannerParams& base = {});

/// Reads and parses a snapshot file; errors also name the file.
[[nodiscard]] Expected<Snapshot> load_snapshot(const std::string& path, const PlannerParams& base = {});

/// Writes an input in the general form (polyline lanes, Cartesian ego and agents; an ego given
/// as a Frenet state is written as "frenet"). The ego footprint comes from params.ego_length /
/// ego_width; "params" holds the fields that differ from the defaults. parse_snapshot() of the
/// text gives back the same input and parameters.
[[nodiscard]] std::string snapshot_to_json(const PlanningInput& input, const PlannerParams& params = {},
                                           int indent = 2);

/// Reads a whole file into a string; the error names the file.
[[nodiscard]] Expected<std::string> read_text_file(const std::string& path);

}  // namespace asvp::data
