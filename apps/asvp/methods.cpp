// asvp methods: lists the planner variants (built-in and from files) with what they change.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "asvp/data/methods.hpp"
#include "commands.hpp"

namespace asvp::cli {

namespace {

struct MethodsOptions {
  std::vector<std::string> files;
};

int run_methods(const MethodsOptions& o) {
  std::vector<data::Method> methods = data::builtin_methods();
  for (const std::string& f : o.files) {
    auto m = data::find_method(f);
    if (!m) {
      std::fprintf(stderr, "asvp methods: %s\n", m.error().message.c_str());
      return kExitBadInput;
    }
    methods.push_back(std::move(*m));
  }
  for (const data::Method& m : methods) {
    std::printf("%-12s %s\n", m.name.c_str(), m.description.c_str());
    std::printf("%-12s source: %s\n", "", m.source.c_str());
    const auto diff = data::differences_from_default(m.params);
    if (diff.empty()) std::printf("%-12s (the default parameters)\n", "");
    for (const std::string& d : diff) std::printf("%-12s %s\n", "", d.c_str());
  }
  return kExitOk;
}

Runner register_methods(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "methods", "List the planner variants usable with --method and how they differ from the default");
  auto opts = std::make_shared<MethodsOptions>();
  sub->add_option("files", opts->files, "Method definition files (.json) to list as well");
  return [opts] { return run_methods(*opts); };
}

}  // namespace

ASVP_CLI_COMMAND(methods, 60, register_methods)

}  // namespace asvp::cli
