// Fuzz target: the highD reader (asvp/data/highd.hpp). The input holds the three files
// separated by a line "----": tracks, recordingMeta, tracksMeta (missing parts are empty).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "asvp/data/highd.hpp"
#include "fuzz_recorded.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string_view parts[3];
  for (int k = 0; k < 3; ++k) {
    const std::size_t cut = k < 2 ? text.find("\n----\n") : std::string_view::npos;
    parts[k] = text.substr(0, cut);
    text = cut == std::string_view::npos ? std::string_view() : text.substr(cut + 6);
  }
  asvp::fuzz::check_recorded(asvp::data::parse_highd(parts[0], parts[1], parts[2], "fuzz"), "parse_highd");
  return 0;
}
