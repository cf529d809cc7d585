// `asvp closed-loop`: the planner drives the ego of the highway simulator (the paper's
// 8-minute drive), over one or many seeds in parallel; writes summary.json, per-cycle CSV,
// episode logs and SVG plots into --out.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "asvp/eval/closed_loop.hpp"
#include "commands.hpp"

namespace asvp::cli {

namespace {

struct ClosedLoopOptions {
  double minutes = 8.0;
  std::uint64_t seed = 0;
  int runs = 1;
  int threads = 0;
  int lanes = 4;
  int vehicles = 50;
  double density = 0.5;
  double speed_limit = 20.0;
  double ego_speed = 15.0;
  std::string tracking = "feedforward";
  bool see_behind = true;
  bool hide_behind = false;
  double sim_hz = 5.0;
  double plan_hz = 5.0;
  std::string method = "asvp";
  std::string out = "closed_loop_out";
  bool no_episode_log = false;
  bool continue_after_collision = false;
  bool quiet = false;
};

// Redraws a progress bar on stderr until `stop`.
void progress_loop(const std::atomic<long>& steps, long total, const std::atomic<bool>& stop) {
  const auto start = std::chrono::steady_clock::now();
  while (!stop.load()) {
    const long done = steps.load();
    const double share = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    const int width = 40;
    const int filled = static_cast<int>(share * width);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r[%s] %5.1f%%  %.0f s", bar.c_str(), 100.0 * share, elapsed);
    std::fflush(stderr);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  std::fprintf(stderr, "\r%*s\r", 60, "");
  std::fflush(stderr);
}

int run_command(const ClosedLoopOptions& o) {
  eval::ClosedLoopConfig config;
  config.minutes = o.minutes;
  config.method = o.method;
  const auto tracking = eval::parse_tracking(o.tracking);
  if (!tracking) {
    std::fprintf(stderr, "asvp closed-loop: unknown --tracking '%s'\n", o.tracking.c_str());
    return kExitBadInput;
  }
  config.tracking = *tracking;
  config.episode_log = !o.no_episode_log;
  config.sim.lanes = o.lanes;
  config.sim.vehicles = o.vehicles;
  config.sim.density = o.density;
  config.sim.speed_limit = o.speed_limit;
  config.sim.ego_speed = o.ego_speed;
  config.sim.see_behind = o.see_behind && !o.hide_behind;
  config.sim.sim_hz = o.sim_hz;
  config.sim.plan_hz = o.plan_hz;
  config.sim.collision_policy =
      o.continue_after_collision ? sim::CollisionPolicy::kContinue : sim::CollisionPolicy::kStop;
  if (!config.planner_params()) {
    std::fprintf(stderr, "asvp closed-loop: unknown --method '%s'\n", o.method.c_str());
    return kExitBadInput;
  }
  if (o.runs < 1 || !(o.minutes >= 0.0)) {
    std::fprintf(stderr, "asvp closed-loop: --runs must be >= 1 and --minutes >= 0\n");
    return kExitBadInput;
  }
  if (const auto error = config.sim_config(o.seed).validate()) {
    std::fprintf(stderr, "asvp closed-loop: %s\n", error->c_str());
    return kExitBadInput;
  }
  try {
    std::filesystem::create_directories(o.out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "asvp closed-loop: cannot create %s: %s\n", o.out.c_str(), e.what());
    return kExitBadInput;
  }

  std::atomic<long> steps{0};
  std::atomic<bool> stop{false};
  const long total = static_cast<long>(o.runs) * config.sim_config(o.seed).total_steps();
  std::thread bar;
  if (!o.quiet && isatty(fileno(stderr))) {
    bar = std::thread(progress_loop, std::cref(steps), total, std::cref(stop));
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<eval::RunOutput> runs;
  try {
    runs = eval::run_many(config, o.seed, o.runs, o.threads, {}, o.out, &steps);
  } catch (const std::exception& e) {
    stop = true;
    if (bar.joinable()) bar.join();
    std::fprintf(stderr, "asvp closed-loop: %s\n", e.what());
    return kExitFailed;
  }
  stop = true;
  if (bar.joinable()) bar.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  eval::write_outputs(o.out, config, runs);

  int collisions = 0;
  if (!o.quiet) {
    std::printf("%-6s %7s %5s %8s %9s %9s %6s %10s %10s %10s %11s\n", "seed", "minutes", "coll",
                "failures", "fallbacks", "speed", "lanes", "median_ms", "p99_ms", "max_ms",
                "cpu_med_ms");
  }
  for (const auto& r : runs) {
    const auto& m = r.metrics;
    collisions += static_cast<int>(m.collisions.size());
    if (!o.quiet) {
      std::printf("%-6llu %7.2f %5zu %8d %9d %9.2f %6d %10.2f %10.2f %10.2f %11.2f\n",
                  static_cast<unsigned long long>(m.seed), m.simulated_s / 60.0, m.collisions.size(),
                  m.planning_failures, m.fallbacks, m.mean_speed, m.lane_changes,
                  m.cycle_time_us.median / 1000.0, m.cycle_time_us.p99 / 1000.0,
                  m.cycle_time_us.max / 1000.0, m.cycle_cpu_us.median / 1000.0);
      for (const auto& c : m.collisions) {
        std::printf("       collision at t = %.1f s with vehicle %d (ego x = %.1f, y = %.2f, v = %.2f)\n",
                    c.time, c.other, c.ego_x, c.ego_y, c.ego_speed);
      }
    }
  }
  if (!o.quiet) {
    std::printf("%d run(s) in %.1f s wall; see_behind = %s; results in %s/summary.json\n",
                o.runs, wall, config.sim.see_behind ? "true" : "false", o.out.c_str());
  }
  return collisions > 0 ? kExitFailed : kExitOk;
}

}  // namespace

Runner register_closed_loop(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "closed-loop",
      "Drive the ego with the planner in the highway simulator (the paper's 8-minute run); exit "
      "status 1 when any run collides");
  auto o = std::make_shared<ClosedLoopOptions>();
  sub->add_option("--minutes", o->minutes, "Simulated minutes per run")->capture_default_str();
  sub->add_option("--seed", o->seed, "First seed")->capture_default_str();
  sub->add_option("--runs", o->runs, "Runs (seeds seed .. seed + runs - 1)")->capture_default_str();
  sub->add_option("--threads", o->threads, "Worker threads (0 = all cores)")->capture_default_str();
  sub->add_option("--lanes", o->lanes, "Lanes")->capture_default_str();
  sub->add_option("--vehicles", o->vehicles, "Other vehicles")->capture_default_str();
  sub->add_option("--density", o->density, "Traffic density (highway-env's vehicles_density)")
      ->capture_default_str();
  sub->add_option("--speed-limit", o->speed_limit, "Road speed limit, also the ego's v_max [m/s]")
      ->capture_default_str();
  sub->add_option("--ego-speed", o->ego_speed, "Initial ego speed [m/s]")->capture_default_str();
  sub->add_option("--tracking", o->tracking, "How the plan drives the ego")
      ->check(CLI::IsMember({"feedforward", "perfect"}))
      ->capture_default_str();
  sub->add_option("--see-behind", o->see_behind,
                  "true (default): vehicles behind the ego are perceived; false: those more than "
                  "10 m behind are hidden (the paper's simulator)")
      ->capture_default_str();
  sub->add_flag("--hide-behind", o->hide_behind, "Same as --see-behind false");
  sub->add_option("--sim-hz", o->sim_hz, "Simulation rate [Hz]")->capture_default_str();
  sub->add_option("--plan-hz", o->plan_hz, "Planning rate [Hz] (sim-hz / plan-hz an integer)")
      ->capture_default_str();
  sub->add_option("--method", o->method,
                  "Planner method: a built-in name (see `asvp methods`) or a preset JSON file")
      ->capture_default_str();
  sub->add_option("--out", o->out, "Output directory")->capture_default_str();
  sub->add_flag("--no-episode-log", o->no_episode_log, "Do not write episode_seed<N>.jsonl");
  sub->add_flag("--continue-after-collision", o->continue_after_collision,
                "Record ego collisions and drive on (default: a collision ends the run)");
  sub->add_flag("--quiet", o->quiet, "No progress bar, no table");
  return [o] { return run_command(*o); };
}

// Registered under its hyphenated name (the ASVP_CLI_COMMAND macro takes an identifier).
[[maybe_unused]] static const bool asvp_cli_registered_closed_loop =
    register_command("closed-loop", 50, register_closed_loop);

}  // namespace asvp::cli
