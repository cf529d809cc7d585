#pragma once
/// @file planner.hpp
/// The planning cycle: input conversion, voxels, graph, one sequence per behaviour, corridor,
/// two QPs, verification with tail-voxel removal, behaviour selection, fallback.
///
///   asvp::Planner planner(params);
///   asvp::PlanResult r = planner.plan(input);

#include <memory>

#include "asvp/params.hpp"
#include "asvp/result.hpp"
#include "asvp/types.hpp"

namespace asvp {

/// Plans one trajectory per call. A planner keeps only workspaces between calls: the same input
/// gives the same result, bit for bit, whatever was planned before. Not thread-safe; use one
/// planner per thread.
class Planner {
public:
  /// Invalid parameters are reported by every plan() call (Status::kInvalidParams).
  explicit Planner(PlannerParams params = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Plans from `input`. Never throws; every outcome is a Status in the result.
  [[nodiscard]] PlanResult plan(const PlanningInput& input);
  /// The same plan into `out` (every field is overwritten: the result equals plan(input), bit
  /// for bit, whatever `out` held), reusing the storage of out's vectors and strings at every
  /// level (voxels per layer, edge lists, sequences, corridors, trajectories, messages); the
  /// planner keeps the stages' workspaces. With one PlanResult kept across cycles, a cycle
  /// allocates outside the QP code (src/qp) only where it needs more storage than every
  /// earlier cycle (more agents, voxels in a layer, edges of a voxel, a new road): none once
  /// the traffic's sizes have been seen (docs/performance.md, "Allocations").
  void plan(const PlanningInput& input, PlanResult& out);

  [[nodiscard]] const PlannerParams& params() const { return params_; }

private:
  struct Workspace;
  PlannerParams params_;
  std::unique_ptr<Workspace> workspace_;
};

/// Builds the Frenet scene of an input: validates it, picks the ego lane and its reference
/// line, converts ego and agents, assigns agents to lanes, drops agents out of range.
/// On failure returns the status and message (field named) and leaves `scene` partly filled.
struct SceneBuild {
  Status status = Status::kSuccess; ///< kSuccess or the input error.
  std::string message;              ///< What is wrong.
  Scene scene;                      ///< The Frenet problem.
  std::shared_ptr<const ReferenceLine> reference; ///< The ego lane's reference line.
  int ego_lane = -1;                ///< Index of the ego lane in Road::lanes.
  bool ego_valid = false;           ///< The ego state converted (an emergency trajectory exists).
};
[[nodiscard]] SceneBuild build_scene(const PlanningInput& input, const PlannerParams& params);

}  // namespace asvp
