// Fuzz target: parameters by name (asvp/data/params_io.hpp). Each input line is an assignment
// "name=value" for set_param_assignment; a rejected assignment leaves the parameters unchanged
// and names the problem; the resulting parameters either validate or name the bad field.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "asvp/data/params_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  asvp::PlannerParams params;
  int lines = 0;
  while (!text.empty() && lines++ < 64) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    const asvp::PlannerParams before = params;
    const auto r = asvp::data::set_param_assignment(params, line);
    if (!r) {
      if (r.error().message.empty()) asvp::fuzz::violated("set_param error without a message");
      if (params.time_knots != before.time_knots || params.v_max != before.v_max ||
          params.verification_dt != before.verification_dt) {
        asvp::fuzz::violated("a rejected assignment changed the parameters: " + std::string(line));
      }
      continue;
    }
    const std::size_t eq = line.find('=');
    const auto value = asvp::data::get_param(params, line.substr(0, eq));
    if (!value) asvp::fuzz::violated("get_param fails for a field set_param accepted: " + std::string(line));
  }
  if (const auto err = params.validate()) {
    if (err->field.empty() || err->message.find(err->field) == std::string::npos) {
      asvp::fuzz::violated("validate() error does not name its field: " + err->message);
    }
  }
  return 0;
}
