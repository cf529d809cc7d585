#pragma once
/// @file examples.hpp
/// The built-in example scenes (the same documents as examples/*.json of the repository):
/// "free_road", "slow_leader_free_left", "slow_leader_blocked", "dense_traffic". Every scene:
/// three lanes of 3.5 m, the ego in lane 1 at 15 m/s.

#include <string>
#include <string_view>
#include <vector>

#include "asvp/data/expected.hpp"
#include "asvp/data/snapshot.hpp"

namespace asvp::data {

/// The scene names, in the order of the example files (01_..., 02_..., ...).
[[nodiscard]] const std::vector<std::string>& example_names();

/// The snapshot JSON text of a scene; an error naming the known scenes for an unknown name.
[[nodiscard]] Expected<std::string> example_json(std::string_view name);

/// The parsed scene (parse_snapshot(example_json(name), base)).
[[nodiscard]] Expected<Snapshot> example_snapshot(std::string_view name, const PlannerParams& base = {});

/// The file name of the scene in examples/ (e.g. "01_free_road.json"); "" for an unknown name.
[[nodiscard]] std::string example_file_name(std::string_view name);

}  // namespace asvp::data
