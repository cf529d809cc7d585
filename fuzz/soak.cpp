// asvp_soak: long closed-loop runs of the planner in the highway simulator, checking that the
// process stays healthy: resident memory sampled after every run (no growth after warm-up),
// a cycle-time watchdog (thread CPU time of every planning cycle, and a hang detector on wall
// time), and optional faults: perception noise and dropped agents (every run), and scripted
// scenes with a cut-in close ahead or a leader braking at the simulator's 6 m/s^2 limit.
//
//   asvp_soak --hours 10 --minutes 8 --densities 0.5,1,1.5
//   asvp_soak --hours 0.5 --faults noise,drop,cutin,brake
//
// Exit status 0 when every check passed (simulated time reached, no cycle above the CPU
// limit, no hang, RSS growth within the limit), 1 otherwise, 2 for bad arguments.
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "asvp/eval/closed_loop.hpp"
#include "asvp/sim/simulator.hpp"

namespace {

using asvp::eval::ClosedLoopConfig;
using asvp::eval::CycleRecord;

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// A field of /proc/self/status in kB (VmRSS, VmHWM), -1 when unavailable.
long proc_status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) return std::strtol(line.c_str() + prefix.size(), nullptr, 10);
  }
  return -1;
}

struct Options {
  double hours = 10.0;
  double minutes = 8.0;
  std::vector<double> densities{0.5, 1.0, 1.5};
  std::uint64_t first_seed = 1000;
  double max_cycle_ms = 20.0;    // thread CPU time per planning cycle
  double hang_ms = 5000.0;       // wall time of one cycle that counts as a hang (abort)
  double rss_growth_mb = 16.0;   // allowed growth of the RSS after the warm-up runs
  int warmup_runs = 3;
  bool noise = false, drop = false, cutin = false, brake = false;
  double noise_pos = 0.3, noise_speed = 0.3, noise_heading = 0.02;  // standard deviations
  double drop_probability = 0.1;
  std::string csv;  // per-run rows
};

/// The planner controller with perception faults, timing and a hang watchdog around it.
class SoakController final : public asvp::eval::CycleController {
public:
  SoakController(const ClosedLoopConfig& config, const Options& options, std::uint64_t seed,
                 std::atomic<std::int64_t>& cycle_start)
      : inner_(*config.planner_params(), config), options_(options), rng_(seed * 7919 + 17),
        cycle_start_(cycle_start) {}

  asvp::sim::EgoCommand plan(const asvp::sim::SimSnapshot& snapshot, CycleRecord& record,
                             bool detail) override {
    asvp::sim::SimSnapshot seen = snapshot;
    if (options_.drop) {
      std::bernoulli_distribution dropped(options_.drop_probability);
      std::vector<asvp::sim::PerceivedVehicle> kept;
      for (const auto& a : seen.agents) {
        if (!dropped(rng_)) kept.push_back(a);
      }
      dropped_ += seen.agents.size() - kept.size();
      seen.agents = std::move(kept);
    }
    if (options_.noise) {
      std::normal_distribution<double> pos(0.0, options_.noise_pos), speed(0.0, options_.noise_speed),
          heading(0.0, options_.noise_heading);
      for (auto& a : seen.agents) {
        a.state.x += pos(rng_);
        a.state.y += 0.25 * pos(rng_);
        a.state.speed = std::max(0.0, a.state.speed + speed(rng_));
        a.state.heading += heading(rng_);
      }
    }
    cycle_start_.store(steady_ns());
    const double cpu0 = thread_cpu_ms();
    const std::int64_t wall0 = steady_ns();
    asvp::sim::EgoCommand command = inner_.plan(seen, record, detail);
    const double cpu = thread_cpu_ms() - cpu0;
    const double wall = static_cast<double>(steady_ns() - wall0) * 1e-6;
    cycle_start_.store(0);
    ++cycles_;
    max_cpu_ms_ = std::max(max_cpu_ms_, cpu);
    max_wall_ms_ = std::max(max_wall_ms_, wall);
    if (cpu > options_.max_cycle_ms) {
      if (over_cpu_ == 0) {
        first_over_ = "t = " + std::to_string(snapshot.time) + " s: " + std::to_string(cpu) + " ms CPU, " +
                      record.status_name;
      }
      ++over_cpu_;
    }
    if (wall > options_.max_cycle_ms) ++over_wall_;
    return command;
  }

  long cycles_ = 0;
  long over_cpu_ = 0;
  long over_wall_ = 0;
  double max_cpu_ms_ = 0.0;
  double max_wall_ms_ = 0.0;
  std::size_t dropped_ = 0;
  std::string first_over_;

private:
  asvp::eval::PlannerController inner_;
  const Options& options_;
  std::mt19937_64 rng_;
  std::atomic<std::int64_t>& cycle_start_;
};

bool parse_list(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !(v > 0.0)) return false;
    out.push_back(v);
  }
  return !out.empty();
}

int usage() {
  std::fprintf(stderr,
               "usage: asvp_soak [--hours H] [--minutes M] [--densities d1,d2,...] [--first-seed N]\n"
               "                 [--max-cycle-ms X] [--hang-ms X] [--rss-growth-mb X] [--warmup-runs N]\n"
               "                 [--faults noise,drop,cutin,brake] [--noise-pos S] [--noise-speed S]\n"
               "                 [--drop-probability P] [--csv FILE]\n");
  return 2;
}

/// A scripted scene from the seed's spawn plus one extra vehicle near the ego: `cutin` puts a
/// vehicle in the lane left of the ego (right when the ego is in the leftmost lane) 9 m ahead,
/// 2 m/s slower, steering into the ego lane from the first step; otherwise a leader 30 m ahead
/// in the ego lane at the ego's speed whose IDM target speed is 0.01 m/s, so it brakes at the
/// simulator's acceleration clip (IdmParams::accel_limit, 6 m/s^2) to a stop.
asvp::sim::Simulator scripted(const ClosedLoopConfig& config, std::uint64_t seed, bool cutin) {
  const asvp::sim::SimConfig sc = config.sim_config(seed);
  std::vector<asvp::sim::SimVehicle> vehicles = asvp::sim::spawn_vehicles(sc);
  const asvp::sim::SimVehicle ego = vehicles.front();
  asvp::sim::SimVehicle extra = vehicles.size() > 1 ? vehicles[1] : ego;
  extra.id = 1000000;
  extra.crashed = false;
  int lane = ego.lane;
  if (cutin) lane = ego.lane + 1 < sc.lanes ? ego.lane + 1 : ego.lane - 1;
  if (lane < 0) lane = ego.lane;  // one-lane road: a plain close leader
  const double ahead = cutin ? 9.0 : 30.0;
  extra.state = ego.state;
  extra.state.x = ego.state.x + ahead;
  extra.state.y = sc.lane_centre(lane);
  extra.state.speed = cutin ? std::max(0.0, ego.state.speed - 2.0) : ego.state.speed;
  extra.length = sc.vehicle_length;
  extra.width = sc.vehicle_width;
  extra.lane = lane;
  extra.target_lane = cutin ? ego.lane : lane;
  extra.target_speed = cutin ? extra.state.speed : 0.01;
  // Clear the space the extra vehicle takes (and the ego's lane up to it).
  std::vector<asvp::sim::SimVehicle> kept{ego};
  for (std::size_t i = 1; i < vehicles.size(); ++i) {
    const auto& v = vehicles[i];
    const bool near_extra = std::abs(v.state.x - extra.state.x) < 25.0 && (v.lane == lane || v.lane == ego.lane);
    const bool near_ego = std::abs(v.state.x - ego.state.x) < 25.0 && v.lane == ego.lane;
    if (!near_extra && !near_ego) kept.push_back(v);
  }
  kept.push_back(extra);
  return asvp::sim::Simulator(sc, kept);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<std::string> faults;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "asvp_soak: %s needs a value\n", a.c_str());
        std::exit(usage());
      }
      return argv[++i];
    };
    auto number = [&]() {
      const std::string v = value();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !std::isfinite(x) || x < 0.0) {
        std::fprintf(stderr, "asvp_soak: %s: bad value %s\n", a.c_str(), v.c_str());
        std::exit(usage());
      }
      return x;
    };
    if (a == "--hours") o.hours = number();
    else if (a == "--minutes") o.minutes = number();
    else if (a == "--densities") { if (!parse_list(value(), o.densities)) return usage(); }
    else if (a == "--first-seed") o.first_seed = static_cast<std::uint64_t>(number());
    else if (a == "--max-cycle-ms") o.max_cycle_ms = number();
    else if (a == "--hang-ms") o.hang_ms = number();
    else if (a == "--rss-growth-mb") o.rss_growth_mb = number();
    else if (a == "--warmup-runs") o.warmup_runs = static_cast<int>(number());
    else if (a == "--noise-pos") o.noise_pos = number();
    else if (a == "--noise-speed") o.noise_speed = number();
    else if (a == "--drop-probability") o.drop_probability = number();
    else if (a == "--csv") o.csv = value();
    else if (a == "--faults") {
      std::stringstream ss(value());
      std::string f;
      while (std::getline(ss, f, ',')) {
        if (f == "noise") o.noise = true;
        else if (f == "drop") o.drop = true;
        else if (f == "cutin") o.cutin = true;
        else if (f == "brake") o.brake = true;
        else { std::fprintf(stderr, "asvp_soak: unknown fault %s\n", f.c_str()); return usage(); }
      }
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      std::fprintf(stderr, "asvp_soak: unknown argument %s\n", a.c_str());
      return usage();
    }
  }
  if (!(o.minutes > 0.0) || !(o.hours > 0.0)) return usage();

  // The hang detector: a cycle running longer than hang_ms of wall time aborts the soak.
  std::atomic<std::int64_t> cycle_start{0};
  std::atomic<bool> stop{false};
  std::string current_run;
  std::thread watchdog([&] {
    while (!stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const std::int64_t start = cycle_start.load();
      if (start != 0 && static_cast<double>(steady_ns() - start) * 1e-6 > o.hang_ms) {
        std::fprintf(stderr, "asvp_soak: HANG: a planning cycle exceeded %.0f ms wall (%s)\n", o.hang_ms,
                     current_run.c_str());
        std::fflush(stderr);
        std::abort();
      }
    }
  });

  std::FILE* csv = o.csv.empty() ? nullptr : std::fopen(o.csv.c_str(), "w");
  if (csv) {
    std::fprintf(csv, "run,kind,seed,density,simulated_s,cycles,collisions,planning_failures,fallbacks,"
                      "max_cpu_ms,max_wall_ms,cycles_over_cpu,cycles_over_wall,rss_kb,statuses\n");
  }
  std::printf("%4s %-6s %6s %7s %9s %7s %5s %6s %6s %8s %8s %6s %8s\n", "run", "kind", "seed", "density",
              "sim_s", "cycles", "coll", "fail", "fallb", "cpu_ms", "wall_ms", ">cpu", "rss_MB");

  const double target_s = o.hours * 3600.0;
  double simulated = 0.0;
  long cycles = 0, over_cpu = 0, over_wall = 0, collisions = 0, failures = 0, fallbacks = 0;
  double max_cpu = 0.0, max_wall = 0.0;
  std::map<std::string, long> statuses;
  std::vector<long> rss;
  std::string first_over;
  int run = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  while (simulated < target_s) {
    ClosedLoopConfig config;
    config.minutes = o.minutes;
    config.episode_log = false;
    config.sim.density = o.densities[static_cast<std::size_t>(run) % o.densities.size()];
    const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(run);
    // With scripted faults every third run is a cut-in or a braking leader (one minute each).
    std::string kind = "random";
    if ((o.cutin || o.brake) && run % 3 == 2) {
      kind = o.cutin && (!o.brake || (run / 3) % 2 == 0) ? "cutin" : "brake";
    }
    current_run = "run " + std::to_string(run) + ", " + kind + ", seed " + std::to_string(seed);
    SoakController controller(config, o, seed, cycle_start);
    asvp::eval::RunOutput out;
    if (kind == "random") {
      out = asvp::eval::run_closed_loop(config, seed, controller);
    } else {
      ClosedLoopConfig short_config = config;
      short_config.minutes = std::min(1.0, o.minutes);
      asvp::sim::Simulator sim = scripted(short_config, seed, kind == "cutin");
      out = asvp::eval::run_closed_loop(short_config, sim, controller);
    }
    const auto& m = out.metrics;
    const long rss_kb = proc_status_kb("VmRSS");
    rss.push_back(rss_kb);
    simulated += m.simulated_s;
    cycles += controller.cycles_;
    over_cpu += controller.over_cpu_;
    over_wall += controller.over_wall_;
    if (first_over.empty() && !controller.first_over_.empty()) first_over = current_run + ", " + controller.first_over_;
    max_cpu = std::max(max_cpu, controller.max_cpu_ms_);
    max_wall = std::max(max_wall, controller.max_wall_ms_);
    collisions += static_cast<long>(m.collisions.size());
    failures += m.planning_failures;
    fallbacks += m.fallbacks;
    std::string status_list;
    for (const auto& [name, n] : m.statuses) {
      statuses[name] += n;
      status_list += (status_list.empty() ? "" : ";") + name + "=" + std::to_string(n);
    }
    std::printf("%4d %-6s %6llu %7.2f %9.1f %7ld %5zu %6d %6d %8.2f %8.2f %6ld %8.1f\n", run, kind.c_str(),
                static_cast<unsigned long long>(seed), config.sim.density, m.simulated_s, controller.cycles_,
                m.collisions.size(), m.planning_failures, m.fallbacks, controller.max_cpu_ms_,
                controller.max_wall_ms_, controller.over_cpu_, static_cast<double>(rss_kb) / 1024.0);
    std::fflush(stdout);
    if (csv) {
      std::fprintf(csv, "%d,%s,%llu,%g,%.3f,%ld,%zu,%d,%d,%.3f,%.3f,%ld,%ld,%ld,%s\n", run, kind.c_str(),
                   static_cast<unsigned long long>(seed), config.sim.density, m.simulated_s, controller.cycles_,
                   m.collisions.size(), m.planning_failures, m.fallbacks, controller.max_cpu_ms_,
                   controller.max_wall_ms_, controller.over_cpu_, controller.over_wall_, rss_kb,
                   status_list.c_str());
      std::fflush(csv);
    }
    ++run;
  }
  stop.store(true);
  watchdog.join();
  if (csv) std::fclose(csv);

  // RSS: the largest sample of the warm-up window against the largest of the last third.
  const std::size_t warm = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, o.warmup_runs)), rss.size());
  const long base = *std::max_element(rss.begin(), rss.begin() + static_cast<long>(warm));
  const std::size_t tail_from = std::max(warm, rss.size() - rss.size() / 3);
  const long late = tail_from < rss.size() ? *std::max_element(rss.begin() + static_cast<long>(tail_from), rss.end())
                                           : base;
  const double growth_mb = static_cast<double>(late - base) / 1024.0;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  std::printf("\nsoak: %d runs, %.2f simulated hours, %ld planning cycles, %.0f s wall\n", run, simulated / 3600.0,
              cycles, wall_s);
  std::printf("soak: ego collisions %ld, planning failures %ld, fallbacks %ld\n", collisions, failures, fallbacks);
  std::printf("soak: statuses:");
  for (const auto& [name, n] : statuses) std::printf(" %s=%ld", name.c_str(), n);
  std::printf("\nsoak: cycle time max %.2f ms CPU, %.2f ms wall; cycles above %.0f ms: %ld CPU, %ld wall\n",
              max_cpu, max_wall, o.max_cycle_ms, over_cpu, over_wall);
  if (!first_over.empty()) std::printf("soak: first cycle above the CPU limit: %s\n", first_over.c_str());
  std::printf("soak: RSS after warm-up %.1f MB, late max %.1f MB, growth %.1f MB (limit %.1f), peak VmHWM %.1f MB\n",
              static_cast<double>(base) / 1024.0, static_cast<double>(late) / 1024.0, growth_mb, o.rss_growth_mb,
              static_cast<double>(proc_status_kb("VmHWM")) / 1024.0);
  const bool time_ok = simulated >= target_s;
  const bool cpu_ok = over_cpu == 0;
  const bool rss_ok = growth_mb <= o.rss_growth_mb;
  std::printf("soak: simulated time %s, watchdog %s, memory %s\n", time_ok ? "PASS" : "FAIL", cpu_ok ? "PASS" : "FAIL",
              rss_ok ? "PASS" : "FAIL");
  return time_ok && cpu_ok && rss_ok ? 0 : 1;
}
