// Fuzz target: the NGSIM reader (asvp/data/ngsim.hpp), raw and DataHub layouts.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "asvp/data/ngsim.hpp"
#include "fuzz_recorded.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  asvp::fuzz::check_recorded(asvp::data::parse_ngsim(text, "fuzz.txt"), "parse_ngsim");
  return 0;
}
