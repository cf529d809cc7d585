// Fuzz target: the NGSIM I-80 car-following pair reader (asvp/data/i80_pairs.hpp) and the
// conversion of every pair into a recorded scene.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "asvp/data/i80_pairs.hpp"
#include "fuzz_recorded.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto pairs = asvp::data::parse_i80_pairs(text, "fuzz.csv");
  if (!pairs) {
    if (pairs.error().message.empty()) asvp::fuzz::violated("parse_i80_pairs error without a message");
    return 0;
  }
  for (std::size_t i = 0; i < pairs->size() && i < 4; ++i) {
    asvp::fuzz::check_recorded(asvp::data::pair_scene((*pairs)[i]), "pair_scene");
  }
  return 0;
}
