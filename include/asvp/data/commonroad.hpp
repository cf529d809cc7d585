#pragma once
/// @file commonroad.hpp
/// Reader for CommonRoad 2020a scenario XML (lanelets, dynamic obstacles, the planning problem)
/// and the conversion of one time step into an asvp::PlanningInput. See docs/formats.md.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "asvp/data/expected.hpp"
#include "asvp/data/snapshot.hpp"
#include "asvp/geometry.hpp"
#include "asvp/params.hpp"
#include "asvp/road.hpp"
#include "asvp/types.hpp"

namespace asvp::data {

/// One `<lanelet>` as written in the file.
struct Lanelet {
  int id = 0;
  std::vector<Vec2> left;   ///< leftBound points [m].
  std::vector<Vec2> right;  ///< rightBound points [m].
  std::vector<int> predecessors; ///< predecessor refs, in file order.
  std::vector<int> successors;   ///< successor refs, in file order.
  std::optional<int> adjacent_left;  ///< adjacentLeft ref (any driving direction).
  std::optional<int> adjacent_right; ///< adjacentRight ref (any driving direction).
  bool adjacent_left_same = false;   ///< adjacentLeft has drivingDir="same".
  bool adjacent_right_same = false;  ///< adjacentRight has drivingDir="same".
};

/// One recorded state of a vehicle.
struct RecordedState {
  int step = 0;           ///< Time step (time / timeStepSize).
  double x = 0.0;         ///< Centre [m].
  double y = 0.0;         ///< Centre [m].
  double orientation = 0.0; ///< Heading [rad].
  double velocity = 0.0;  ///< Speed [m/s].
  std::optional<double> acceleration; ///< [m/s^2] when the file has it.
};

/// A `<dynamicObstacle>` with its whole recorded trajectory.
struct RecordedVehicle {
  int id = 0;
  std::string type;       ///< e.g. "car", "truck".
  double length = 0.0;    ///< shape rectangle length [m].
  double width = 0.0;     ///< shape rectangle width [m].
  std::vector<RecordedState> states; ///< initialState and trajectory states, sorted by step.

  /// The state at `step`, or nullptr when the vehicle is not recorded then.
  [[nodiscard]] const RecordedState* state_at(int step) const;
};

/// The initial state of the `<planningProblem>` (the ego).
struct PlanningProblemState {
  int id = 0;             ///< planningProblem id.
  int step = 0;           ///< Time step of the initial state.
  double x = 0.0;         ///< [m]
  double y = 0.0;         ///< [m]
  double orientation = 0.0; ///< [rad]
  double velocity = 0.0;  ///< [m/s]
  std::optional<double> acceleration; ///< [m/s^2] when present.
  std::optional<double> yaw_rate;     ///< [rad/s] when present.
  std::vector<int> goal_lanelets;     ///< Lanelet refs of the first goal state's position, if any.
  std::optional<Vec2> goal_centre;    ///< Centre of the first goal position rectangle / circle, if any.
};

/// A whole scene: the road built from the lanelets, every vehicle, the planning problem.
struct RecordedScene {
  double dt = 0.1;                 ///< timeStepSize [s].
  Road road;                       ///< Lanes built from chained lanelets (see docs/formats.md),
                                   ///< smoothed per CommonRoadOptions::smoothing.
  std::vector<RecordedVehicle> vehicles; ///< In file order.
  std::optional<PlanningProblemState> problem; ///< The first planning problem, if any.
  std::string benchmark_id;        ///< commonRoad benchmarkID.
  std::string version;             ///< commonRoad commonRoadVersion.
  std::vector<Lanelet> lanelets;   ///< Every lanelet, in file order.
  /// lane_lanelets[k] = ids of the lanelets that make up Road::lanes[k], in driving order.
  std::vector<std::vector<int>> lane_lanelets;

  /// Smallest and largest step at which any vehicle is recorded ({0, -1} without vehicles).
  [[nodiscard]] std::pair<int, int> step_range() const;
  /// Index in road.lanes of the lane holding lanelet `lanelet_id`, -1 if none.
  [[nodiscard]] int lane_of_lanelet(int lanelet_id) const;
};

/// Post-processing of the lane centre lines built from the lanelets. The recorded US-101 maps
/// (partly from OpenStreetMap) have 0.03-0.5 m long segments with heading jumps of about
/// 0.04 rad every ~15 m; on the raw midpoint polyline this sawtooth becomes reference-line
/// curvature spikes that the planner sees as lateral acceleration. Smoothing resamples each lane
/// centre line (and width) every `step` metres of arc length and replaces every interior point
/// by the mean of the points within +-`half_window` metres (the window shrinks symmetrically
/// at the ends, so the end points stay where they are).
struct LaneSmoothing {
  bool enabled = true;       ///< false = the raw midpoints of the bounds.
  double step = 1.0;         ///< Resampling step [m] (> 0).
  double half_window = 10.0; ///< Half width of the moving average [m] (>= 0).
};

/// Options of the CommonRoad reader.
struct CommonRoadOptions {
  LaneSmoothing smoothing; ///< Applied to every lane after chaining.
};

/// Resamples and smooths every lane of a road as described at LaneSmoothing (a no-op when
/// disabled); neighbours and ids are kept.
[[nodiscard]] Road smooth_road(const Road& road, const LaneSmoothing& smoothing);

/// Parses CommonRoad XML text. `origin` names the source in error messages (e.g. the path).
/// Errors name the element / attribute (and the lanelet or obstacle id), plus the byte offset
/// for malformed XML.
[[nodiscard]] Expected<RecordedScene> parse_commonroad(std::string_view xml, const std::string& origin = "xml",
                                                       const CommonRoadOptions& options = {});

/// Reads a CommonRoad XML file.
[[nodiscard]] Expected<RecordedScene> load_commonroad(const std::string& path, const CommonRoadOptions& options = {});

/// Which vehicle becomes the ego in snapshot_at().
struct SnapshotOptions {
  /// Use this vehicle's recorded state as the ego (it is removed from the agents); nullopt =
  /// the planning problem's initial state.
  std::optional<int> ego_vehicle;
  /// Set the desired lane from the planning problem's goal (its lanelets, or the lane holding
  /// the goal centre); ignored with ego_vehicle.
  bool desired_lane_from_goal = true;
};

/// The planning input at `step`: the ego (planning problem, or options.ego_vehicle), every other
/// vehicle recorded at that step as an agent (Cartesian centre, orientation, speed, shape; lane
/// -1 so the planner assigns lanes), the road, and the desired lane. The ego lane is -1 (the
/// lane whose centre line is nearest). The returned Snapshot's params are `base` with the ego
/// footprint of the chosen vehicle (the planning problem has no shape: base's stays);
/// s_offset is 0 (s = arc length along the ego lane's centre line).
/// Errors: no planning problem, step not the problem's step, unknown vehicle, vehicle not
/// recorded at the step.
[[nodiscard]] Expected<Snapshot> snapshot_at(const RecordedScene& scene, int step,
                                             const SnapshotOptions& options = {},
                                             const PlannerParams& base = {});

}  // namespace asvp::data
