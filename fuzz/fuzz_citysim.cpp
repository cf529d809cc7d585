// Fuzz target: the CitySim reader (asvp/data/citysim.hpp).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "asvp/data/citysim.hpp"
#include "fuzz_recorded.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  asvp::fuzz::check_recorded(asvp::data::parse_citysim(text, "fuzz.csv"), "parse_citysim");
  return 0;
}
