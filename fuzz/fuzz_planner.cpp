// Fuzz target: the planner on decoded inputs. The bytes become a bounded random PlanningInput
// and PlannerParams (fuzz_util.hpp: straight, curved, raw or corrupted roads; Cartesian or
// Frenet ego, in and beyond the limits; up to 2000 agents; hostile specials now and then);
// every result must satisfy the planner's contract, and planning twice must agree bit for bit.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  asvp::fuzz::ByteReader reader(data, size);
  const asvp::fuzz::DecodedInput decoded = asvp::fuzz::decode_planning_input(reader);
  asvp::fuzz::plan_and_check(decoded.input, decoded.params);
  return 0;
}
