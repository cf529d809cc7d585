// Fuzz target: the CommonRoad reader (asvp/data/commonroad.hpp). parse_commonroad must never
// throw or crash and its errors carry a message; a parsed scene converts at the planning
// problem's step and at the first vehicle's first step (snapshot_at), and the planner on those
// snapshots satisfies its contract.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "asvp/data/commonroad.hpp"
#include "fuzz_util.hpp"

namespace {

void plan_snapshot(const asvp::data::Expected<asvp::data::Snapshot>& snap) {
  if (!snap) {
    if (snap.error().message.empty()) asvp::fuzz::violated("snapshot_at error without a message");
    return;
  }
  if (snap->input.agents.size() > 2000) return;
  asvp::fuzz::plan_and_check(snap->input, snap->params);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  const auto scene = asvp::data::parse_commonroad(xml, "fuzz.xml");
  if (!scene) {
    if (scene.error().message.empty()) asvp::fuzz::violated("parse_commonroad error without a message");
    return 0;
  }
  (void)scene->step_range();
  if (scene->problem) plan_snapshot(asvp::data::snapshot_at(*scene, scene->problem->step));
  if (!scene->vehicles.empty() && !scene->vehicles.front().states.empty()) {
    asvp::data::SnapshotOptions options;
    options.ego_vehicle = scene->vehicles.front().id;
    plan_snapshot(asvp::data::snapshot_at(*scene, scene->vehicles.front().states.front().step, options));
  }
  return 0;
}
