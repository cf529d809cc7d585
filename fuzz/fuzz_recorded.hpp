#pragma once
// Shared checks of the recorded-traffic fuzz targets (NGSIM, highD, CitySim): a parsed scene's
// vehicles keep their states sorted by step, and the first vehicle's first state converts to a
// snapshot that the planner handles within its contract.
#include <string>

#include "asvp/data/commonroad.hpp"
#include "fuzz_util.hpp"

namespace asvp::fuzz {

inline void check_recorded(const data::Expected<data::RecordedScene>& scene, const char* reader) {
  if (!scene) {
    if (scene.error().message.empty()) violated(std::string(reader) + " error without a message");
    return;
  }
  for (const auto& v : scene->vehicles) {
    for (std::size_t i = 1; i < v.states.size(); ++i) {
      if (!(v.states[i - 1].step < v.states[i].step)) {
        violated(std::string(reader) + ": vehicle " + std::to_string(v.id) + " states not sorted by step");
      }
    }
  }
  (void)scene->step_range();
  if (scene->vehicles.empty() || scene->vehicles.front().states.empty()) return;
  data::SnapshotOptions options;
  options.ego_vehicle = scene->vehicles.front().id;
  const auto snap = data::snapshot_at(*scene, scene->vehicles.front().states.front().step, options);
  if (!snap) {
    if (snap.error().message.empty()) violated(std::string(reader) + ": snapshot_at error without a message");
    return;
  }
  if (snap->input.agents.size() > 2000) return;
  plan_and_check(snap->input, snap->params);
}

}  // namespace asvp::fuzz
