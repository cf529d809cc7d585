#pragma once
// The fault-injection options shared by `asvp soak` and `asvp closed-loop` (docs/robustness.md,
// "Fault injection"): one set of names and defaults, so that a soak run can be replayed alone
// with `asvp closed-loop` and its per-cycle CSV and episode log inspected.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "asvp/sim/simulator.hpp"

namespace asvp::cli {

/// Which faults are on and their sizes (the soak's defaults).
struct FaultOptions {
  std::vector<std::string> faults;  ///< noise, drop, cutin, brake
  double noise_pos = 0.3;       ///< [m] longitudinal; lateral is a quarter of it
  double noise_speed = 0.3;     ///< [m/s]
  double noise_heading = 0.02;  ///< [rad]
  double drop_probability = 0.03;
  int drop_cycles = 3;
  double event_time = 20.0;     ///< When the scripted cut-in / braking happens [s]

  bool noise = false, drop = false, cutin = false, brake = false;  ///< Parsed from `faults`.

  /// Parses `faults` into the flags; the message of the first unknown name, or nullopt.
  [[nodiscard]] std::optional<std::string> parse();
  /// Noise and drop-outs as switched on, seeded with `seed`; no scripted event.
  void apply_perception(sim::FaultInjection& f, std::uint64_t seed) const;
};

/// --faults, --noise-pos, --noise-speed, --noise-heading, --drop-probability, --drop-cycles and
/// --event-time on `sub`.
void add_fault_options(CLI::App* sub, FaultOptions& o);

}  // namespace asvp::cli
