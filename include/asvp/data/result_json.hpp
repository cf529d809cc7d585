#pragma once
/// @file result_json.hpp
/// asvp::PlanResult -> JSON (schema in docs/formats.md). Keys come in a fixed order and numbers
/// are printed with round-trip precision, so the same result gives the same text.

#include <string>

#include "asvp/result.hpp"

namespace asvp::data {

/// How the coordinates of a result are reported.
struct ResultJsonOptions {
  /// Added to every s (samples, voxels, corridor, reach) so that s is measured as in the input:
  /// Snapshot::s_offset for a JSON snapshot, 0 for arc length on the ego lane's centre line [m].
  double s_offset = 0.0;
  double sample_dt = 0.1;   ///< Step of "samples" [s] (Trajectory::sample(sample_dt)); must be > 0.
  bool include_voxels = true;   ///< Write the "voxels" array.
  bool include_corridor = true; ///< Write the chosen candidate's "corridor".
  int indent = 2;           ///< Indentation of the text; -1 = one line.
};

/// The whole result as JSON text. Never throws (a failure gives {"error": "..."}).
/// Top-level keys, in order: status, status_code, behavior, fallback, message, target_lane,
/// duration, qps_solved, timing_us, samples, candidates, scene, voxels, corridor.
[[nodiscard]] std::string result_to_json(const PlanResult& result, const ResultJsonOptions& options = {});

}  // namespace asvp::data
