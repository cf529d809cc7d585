// Plans one cycle through the installed headers and library; exit 0 only for a successful
// lane-keeping plan on a free road.
#include <asvp/planner.hpp>

#include <cstdio>

int main() {
  asvp::Planner planner(asvp::PlannerParams{});
  asvp::PlanningInput input;
  input.road = asvp::Road::straight(3, 3.5);
  input.ego.cartesian = {0.0, 3.5, 0.0, 15.0, 0.0, 0.0};
  const asvp::PlanResult r = planner.plan(input);
  std::printf("%s: %s\n", asvp::to_string(r.status), r.message.c_str());
  return r.status == asvp::Status::kSuccess && r.has_trajectory() ? 0 : 1;
}
