#pragma once
/// @file episode_scene.hpp
/// What the closed-loop episode log and the open-loop case files both carry per planning
/// cycle: every candidate, the scene's agents and every voxel (records and their JSON text).
/// One copy of each, so that the two logs cannot drift apart and the viewer reads both with
/// the same code (src/eval/report_load.cpp; the layout is in docs/viewer.md).
#include <string>
#include <vector>

#include "asvp/eval/closed_loop.hpp"
#include "asvp/planner.hpp"

namespace asvp::eval::detail {

/// The row layouts of put_scene(), as JSON arrays of field names (the closed-loop header and
/// the open-loop case file name them so that a reader does not hard-code the order).
inline constexpr const char* kVoxelFields =
    R"(["index","lane","s_lo","s_hi","d_lo","d_hi","front_agent","rear_agent"])";
inline constexpr const char* kAgentFields = R"(["id","s","d","speed","length","width","lanes"])";

/// Copies every candidate, every voxel and the scene's agents of `result` (filled also
/// without a trajectory, so that a failed cycle shows why).
void record_scene(const PlanResult& result, std::vector<LogCandidate>& candidates, std::vector<LogLayer>& layers,
                  std::vector<LogAgent>& agents);

/// Fixed-point number ("null" when not finite, never "-0.000").
void put(std::string& out, double v, int decimals = 3);
/// A JSON string literal.
void put_string(std::string& out, const std::string& s);

/// Appends `,"candidates":[...],"agents":[...]` and, when `layers` is set, `,"layers":[...]`
/// (to be placed inside a JSON object after its first key). Rows in the order of
/// kVoxelFields / kAgentFields.
void put_scene(std::string& out, const std::vector<LogCandidate>& candidates, const std::vector<LogAgent>& agents,
               const std::vector<LogLayer>* layers);

}  // namespace asvp::eval::detail
