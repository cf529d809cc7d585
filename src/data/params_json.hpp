#pragma once
// PlannerParams <-> JSON objects, shared by the snapshot reader and writer.

#include <string>

#include "asvp/params.hpp"
#include "json_reader.hpp"

namespace asvp::data::detail {

/// Applies every member of `obj` (a "params" object) to `params`; unknown keys, wrong types and
/// unknown enum names are errors naming "<path>.<key>". `params` is unchanged on error.
bool apply_params_json(PlannerParams& params, const Json& obj, const std::string& path, ErrorSink& sink);

/// Every field (or only those differing from the defaults) as a JSON object, enums by name.
Json params_to_json(const PlannerParams& params, bool only_changed);

}  // namespace asvp::data::detail
