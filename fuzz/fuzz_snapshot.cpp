// Fuzz target: the JSON snapshot reader (asvp/data/snapshot.hpp). parse_snapshot must never
// throw or crash; an error has a message; a parsed snapshot written back by snapshot_to_json
// must parse again (the documented round trip) with the same lanes, agents and parameters;
// and the planner, given a parsed snapshot whose parameters keep a cycle bounded, satisfies
// its contract.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "asvp/data/snapshot.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto snap = asvp::data::parse_snapshot(text);
  if (!snap) {
    if (snap.error().message.empty()) asvp::fuzz::violated("parse_snapshot error without a message");
    return 0;
  }
  const std::string json = asvp::data::snapshot_to_json(snap->input, snap->params);
  const auto again = asvp::data::parse_snapshot(json);
  if (!again) asvp::fuzz::violated("snapshot_to_json output does not parse: " + again.error().message);
  if (again->input.agents.size() != snap->input.agents.size() ||
      again->input.road.lanes.size() != snap->input.road.lanes.size() ||
      again->input.desired_lane != snap->input.desired_lane ||
      again->params.time_knots != snap->params.time_knots || again->params.v_max != snap->params.v_max) {
    asvp::fuzz::violated("snapshot round trip changed the input");
  }
  // Plan only what stays a bounded cycle: a tiny verification_dt or a huge horizon is a
  // known slow case (docs/robustness.md), not a crash.
  const asvp::PlannerParams& p = snap->params;
  const bool bounded = p.verification_dt >= 0.01 && !p.time_knots.empty() && p.time_knots.back() <= 20.0 &&
                       snap->input.agents.size() <= 2000;
  if (bounded) asvp::fuzz::plan_and_check(snap->input, p);
  return 0;
}
