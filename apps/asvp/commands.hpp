#pragma once
// Subcommand registry of the `asvp` tool. A subcommand lives in its own .cpp file and registers
// itself at static-initialisation time, so adding one needs no edit anywhere else:
//
//   namespace asvp::cli {
//   Runner register_bench(CLI::App& app) {
//     CLI::App* sub = app.add_subcommand("bench", "Time the planner");
//     auto opts = std::make_shared<BenchOptions>();
//     sub->add_option("--runs", opts->runs, "...");
//     return [opts] { return run_bench(*opts); };   // the exit status
//   }
//   ASVP_CLI_COMMAND(bench, 40, register_bench)
//   }  // namespace asvp::cli
//
// `order` sorts the subcommands in the help text (plan 10, demo 20, ...); ties by name.
// Exit status convention: 0 success, 1 a result without the expected outcome (e.g. no
// trajectory for a valid input), 2 unusable input or a command-line error (reason on stderr).

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace asvp::cli {

/// Runs a parsed subcommand and returns the process exit status.
using Runner = std::function<int()>;
/// Adds one subcommand (app.add_subcommand(...)) with its options; returns its runner.
using Setup = Runner (*)(CLI::App& app);

struct CommandRegistration {
  std::string name;  ///< The subcommand name (must match the add_subcommand name).
  int order = 100;   ///< Position in the help text.
  Setup setup = nullptr;
};

/// Adds a subcommand to the registry; returns true (for static initialisation).
bool register_command(std::string name, int order, Setup setup);
/// All registered subcommands, sorted by (order, name).
std::vector<CommandRegistration> registered_commands();

/// Exit statuses of the tool.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace asvp::cli

#define ASVP_CLI_COMMAND(name, order, setup) \
  [[maybe_unused]] static const bool asvp_cli_registered_##name = ::asvp::cli::register_command(#name, order, setup);
