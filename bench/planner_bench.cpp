// Google Benchmark over the seeded corpus of bench/corpus.hpp: every stage of the planning
// cycle on its own, whole cycles per corpus group and QP backend, and the scaling sweeps in
// the number of agents and of time layers; and the simulator alone (the paper's 8-minute
// scenario without planning, issue 3's "well under 1 s").
//
//   build/.../bench/asvp_benchmarks [--benchmark_filter=Cycle] [--benchmark_format=json]
//
// Every benchmark walks its inputs round-robin, one input per iteration, and times each
// iteration itself: the counters mean_us / median_us / p99_us / max_us are the order
// statistics over those per-input times (Google Benchmark's own "Time" column is their mean
// including the timer overhead). Stage inputs are what the planner's first attempt of every
// behaviour sees (full-length corridors; tail-removal retries are in the whole cycles only).

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "asvp/qp.hpp"
#include "asvp/sim/simulator.hpp"
#include "asvp/trajectory_qp.hpp"
#include "asvp/verification.hpp"
#include "asvp/voxel_graph.hpp"
#include "asvp/voxels.hpp"
#include "corpus.hpp"

namespace {

using namespace asvp;
using Clock = std::chrono::steady_clock;

const std::vector<bench::CorpusItem>& corpus() {
  static const std::vector<bench::CorpusItem> c = bench::make_corpus();
  return c;
}

/// Per-iteration times of one benchmark and the counters from them.
class Sampler {
public:
  explicit Sampler(std::size_t reserve) { times_.reserve(reserve); }
  void add(Clock::time_point start) {
    times_.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  void report(benchmark::State& state) const {
    const bench::Stats s = bench::stats_of(times_);
    state.counters["mean_us"] = s.mean;
    state.counters["median_us"] = s.median;
    state.counters["p99_us"] = s.p99;
    state.counters["max_us"] = s.max;
  }

private:
  std::vector<double> times_;
};

/// The stage inputs of one corpus item.
struct QpJob {
  QpProblem s, d;                 ///< the full formulation (build_axis_qp, the reference)
  ReducedAxisQp s_reduced, d_reduced; ///< what the planner solves (reduce_axis_qp)
  int segments = 0;
};
struct VerifyJob {
  Trajectory trajectory;
  Corridor corridor;
  FrenetState initial;
  std::vector<SegmentLimits> s_limits, d_limits;
  const Scene* scene = nullptr;
};
struct StageInputs {
  std::vector<SceneBuild> scenes;          ///< per item
  std::vector<VoxelSet> voxels;            ///< per item
  std::vector<VoxelGraph> graphs;          ///< per item
  std::vector<std::pair<int, VoxelSequence>> sequences; ///< (item, sequence)
  std::vector<QpJob> qps;                  ///< per sequence
  std::vector<VerifyJob> verifications;    ///< per sequence whose QPs solved
};

// The planner's first attempt of a candidate, with the public stage functions
// (src/planner/planner.cpp, solve_candidate).
QpJob make_qp_job(const Corridor& corridor, const Scene& scene, const PlannerParams& params,
                  std::vector<SegmentLimits>* s_limits, std::vector<SegmentLimits>* d_limits) {
  const std::vector<double> knots = corridor_knots(corridor);
  const double s_origin = scene.ego.s;
  const AxisState s0{0.0, scene.ego.s_dot, scene.ego.s_ddot};
  const AxisState d0{scene.ego.d, scene.ego.d_dot, scene.ego.d_ddot};
  *s_limits = axis_limits(Axis::kS, knots, s0.velocity, s0.accel, params);
  *d_limits = axis_limits(Axis::kD, knots, d0.velocity, d0.accel, params);
  Corridor local = corridor;
  for (CorridorSegment& seg : local.segments) {
    seg.s = {seg.s.lo - s_origin, seg.s.hi - s_origin};
    seg.alpha_s -= s_origin;
    seg.hard_front_limit -= s_origin;
  }
  QpJob job;
  job.s = build_axis_qp(Axis::kS, local, s0, *s_limits, params);
  job.d = build_axis_qp(Axis::kD, corridor, d0, *d_limits, params);
  job.s_reduced = reduce_axis_qp(job.s, local);
  job.d_reduced = reduce_axis_qp(job.d, corridor);
  job.segments = static_cast<int>(corridor.segments.size());
  return job;
}

const StageInputs& stage_inputs() {
  static const StageInputs inputs = [] {
    StageInputs in;
    const PlannerParams params;
    const std::vector<double> knots = params.effective_knots();
    const auto& items = corpus();
    in.scenes.reserve(items.size());
    for (const auto& item : items) in.scenes.push_back(build_scene(item.input, params));
    auto solver = make_qp_solver(QpBackend::kActiveSet);
    for (std::size_t i = 0; i < items.size(); ++i) {
      const Scene& scene = in.scenes[i].scene;
      in.voxels.push_back(generate_voxels(scene, knots, params));
      in.graphs.push_back(build_voxel_graph(in.voxels.back(), scene, params));
    }
    for (std::size_t i = 0; i < items.size(); ++i) {
      const Scene& scene = in.scenes[i].scene;
      const auto seqs = search_sequences(in.voxels[i], in.graphs[i]);
      for (int b = 0; b < 3; ++b) {
        if (!seqs[b] || !scene.lanes[static_cast<int>(target_lane(seqs[b]->behavior))].exists) {
          continue;
        }
        in.sequences.emplace_back(static_cast<int>(i), *seqs[b]);
        const Corridor corridor = build_corridor(in.voxels[i], *seqs[b], scene, params);
        VerifyJob v;
        QpJob job = make_qp_job(corridor, scene, params, &v.s_limits, &v.d_limits);
        const QpSolution xs = solver->solve(job.s);
        const QpSolution xd = solver->solve(job.d);
        if (xs.status == QpStatus::kSolved && xd.status == QpStatus::kSolved) {
          const std::vector<double> t = corridor_knots(corridor);
          std::vector<double> s_points(xs.x.data(), xs.x.data() + xs.x.size());
          for (double& p : s_points) p += scene.ego.s;
          v.trajectory = Trajectory(PiecewiseBezier(t, s_points),
                                    PiecewiseBezier(t, std::vector<double>(xd.x.data(), xd.x.data() + xd.x.size())),
                                    in.scenes[i].reference);
          v.corridor = corridor;
          v.initial = scene.ego;
          v.scene = &scene;
          in.verifications.push_back(std::move(v));
        }
        in.qps.push_back(std::move(job));
      }
    }
    return in;
  }();
  return inputs;
}

// ------------------------------------------------------------------ stages

void BM_Stage_Input(benchmark::State& state) {
  const auto& items = corpus();
  const PlannerParams params;
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t = Clock::now();
    SceneBuild b = build_scene(items[k].input, params);
    benchmark::DoNotOptimize(b);
    sampler.add(t);
    k = (k + 1) % items.size();
  }
  sampler.report(state);
}
BENCHMARK(BM_Stage_Input);

void BM_Stage_Voxels(benchmark::State& state) {
  const auto& in = stage_inputs();
  const PlannerParams params;
  const std::vector<double> knots = params.effective_knots();
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t = Clock::now();
    VoxelSet v = generate_voxels(in.scenes[k].scene, knots, params);
    benchmark::DoNotOptimize(v);
    sampler.add(t);
    k = (k + 1) % in.scenes.size();
  }
  sampler.report(state);
}
BENCHMARK(BM_Stage_Voxels);

void BM_Stage_GraphSearch(benchmark::State& state) {
  const auto& in = stage_inputs();
  const PlannerParams params;
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t = Clock::now();
    VoxelGraph g = build_voxel_graph(in.voxels[k], in.scenes[k].scene, params);
    auto seqs = search_sequences(in.voxels[k], g);
    benchmark::DoNotOptimize(seqs);
    sampler.add(t);
    k = (k + 1) % in.scenes.size();
  }
  sampler.report(state);
}
BENCHMARK(BM_Stage_GraphSearch);

// Corridor, limits and both axis QPs of one behaviour's full-length attempt.
void BM_Stage_QpBuild(benchmark::State& state) {
  const auto& in = stage_inputs();
  const PlannerParams params;
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  std::vector<SegmentLimits> sl, dl;
  for (auto _ : state) {
    const auto& [item, seq] = in.sequences[k];
    const Scene& scene = in.scenes[static_cast<std::size_t>(item)].scene;
    const auto t = Clock::now();
    const Corridor c = build_corridor(in.voxels[static_cast<std::size_t>(item)], seq, scene, params);
    QpJob job = make_qp_job(c, scene, params, &sl, &dl);
    benchmark::DoNotOptimize(job);
    sampler.add(t);
    k = (k + 1) % in.sequences.size();
  }
  sampler.report(state);
}
BENCHMARK(BM_Stage_QpBuild);

// One axis QP per iteration (s and d alternating); arg 0 = backend, arg 1 = segments (0 = all),
// arg 2 = formulation: 1 = the reduced problem the planner solves (solve_axis_qp, the
// solutions kept as in the planner), 0 = the full formulation (build_axis_qp: twice the
// variables and the continuity equalities; the reference the reduced one is tested against).
// The planner's first attempt of each candidate, without its lateral speed coupling.
void BM_Stage_QpSolve(benchmark::State& state) {
  const auto& in = stage_inputs();
  const auto backend = static_cast<QpBackend>(state.range(0));
  const int segments = static_cast<int>(state.range(1));
  const bool reduced = state.range(2) != 0;
  std::vector<const QpProblem*> problems;
  std::vector<const ReducedAxisQp*> reduced_problems;
  for (const QpJob& job : in.qps) {
    if (segments > 0 && job.segments != segments) continue;
    problems.push_back(&job.s);
    problems.push_back(&job.d);
    reduced_problems.push_back(&job.s_reduced);
    reduced_problems.push_back(&job.d_reduced);
  }
  if (problems.empty()) {
    state.SkipWithError("no QP of that size in the corpus");
    return;
  }
  auto solver = make_qp_solver(backend);
  state.SetLabel(std::string(solver->name()) +
                 (segments > 0 ? ", n = " + std::to_string(segments) : ", all n") +
                 (reduced ? ", reduced (planner)" : ", full formulation"));
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  long failed = 0;
  QpSolution y;
  QpSolution x;
  for (auto _ : state) {
    const auto t = Clock::now();
    const QpStatus status = reduced ? solve_axis_qp(*solver, *reduced_problems[k], y, x)
                                    : solver->solve_into(*problems[k], x);
    benchmark::DoNotOptimize(x);
    sampler.add(t);
    failed += status == QpStatus::kSolved ? 0 : 1;
    k = (k + 1) % problems.size();
  }
  sampler.report(state);
  state.counters["problems"] = static_cast<double>(problems.size());
  state.counters["failed"] = static_cast<double>(failed);
}
BENCHMARK(BM_Stage_QpSolve)
    ->Args({static_cast<int>(QpBackend::kActiveSet), 0, 1})
    ->Args({static_cast<int>(QpBackend::kClp), 0, 1})
    ->Args({static_cast<int>(QpBackend::kActiveSet), 7, 1})
    ->Args({static_cast<int>(QpBackend::kClp), 7, 1})
    ->Args({static_cast<int>(QpBackend::kActiveSet), 0, 0})
    ->Args({static_cast<int>(QpBackend::kActiveSet), 7, 0});

void BM_Stage_Verification(benchmark::State& state) {
  const auto& in = stage_inputs();
  const PlannerParams params;
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    const VerifyJob& v = in.verifications[k];
    const auto t = Clock::now();
    VerificationReport r = verify_trajectory(v.trajectory, v.corridor, v.initial, v.s_limits,
                                             v.d_limits, *v.scene, params);
    benchmark::DoNotOptimize(r);
    sampler.add(t);
    k = (k + 1) % in.verifications.size();
  }
  sampler.report(state);
}
BENCHMARK(BM_Stage_Verification);

// ------------------------------------------------------------------ whole cycles

// arg 0 = corpus group index (bench::group_names order), arg 1 = backend.
void BM_Cycle(benchmark::State& state) {
  const auto& items = corpus();
  const auto groups = bench::group_names(items);
  const auto g = static_cast<std::size_t>(state.range(0));
  if (g >= groups.size()) {
    state.SkipWithError("no such corpus group");
    return;
  }
  std::vector<const PlanningInput*> inputs;
  for (const auto& item : items) {
    if (item.group == groups[g]) inputs.push_back(&item.input);
  }
  PlannerParams params;
  params.qp_backend = static_cast<QpBackend>(state.range(1));
  Planner planner(params);
  for (const PlanningInput* in : inputs) (void)planner.plan(*in);  // warm-up
  state.SetLabel(groups[g] + ", " + make_qp_solver(params.qp_backend)->name());
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  double qps = 0.0;
  for (auto _ : state) {
    const auto t = Clock::now();
    PlanResult r = planner.plan(*inputs[k]);
    benchmark::DoNotOptimize(r);
    sampler.add(t);
    qps += r.qps_solved;
    k = (k + 1) % inputs.size();
  }
  sampler.report(state);
  state.counters["qps_per_cycle"] = qps / static_cast<double>(state.iterations());
  state.counters["inputs"] = static_cast<double>(inputs.size());
}
BENCHMARK(BM_Cycle)
    ->ArgsProduct({{0, 1, 2, 3},
                   {static_cast<int>(QpBackend::kActiveSet), static_cast<int>(QpBackend::kClp)}});

// ------------------------------------------------------------------ scaling sweeps

// Cycle time against the number of agents in range (16 seeded inputs per count).
void BM_SweepAgents(benchmark::State& state) {
  const int agents = static_cast<int>(state.range(0));
  std::vector<PlanningInput> inputs;
  for (std::uint64_t seed = 0; seed < 16; ++seed) inputs.push_back(bench::sweep_input(agents, seed));
  Planner planner;
  for (const auto& in : inputs) (void)planner.plan(in);
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t = Clock::now();
    PlanResult r = planner.plan(inputs[k]);
    benchmark::DoNotOptimize(r);
    sampler.add(t);
    k = (k + 1) % inputs.size();
  }
  sampler.report(state);
}
BENCHMARK(BM_SweepAgents)->DenseRange(0, 200, 25);

// Cycle time against the number of time layers (the closed-loop d = 1.0 inputs).
void BM_SweepLayers(benchmark::State& state) {
  const int layers = static_cast<int>(state.range(0));
  std::vector<const PlanningInput*> inputs;
  for (const auto& item : corpus()) {
    if (item.group == "closed-loop d=1.0") inputs.push_back(&item.input);
  }
  PlannerParams params;
  params.time_knots = bench::layer_knots(layers);
  Planner planner(params);
  for (const PlanningInput* in : inputs) (void)planner.plan(*in);
  Sampler sampler(1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto t = Clock::now();
    PlanResult r = planner.plan(*inputs[k]);
    benchmark::DoNotOptimize(r);
    sampler.add(t);
    k = (k + 1) % inputs.size();
  }
  sampler.report(state);
}
BENCHMARK(BM_SweepLayers)->DenseRange(4, 16, 2);

// ------------------------------------------------------------------ the simulator alone

/// Holds the ego's speed and lane: no planning, so the time is the simulator's own.
class CoastingEgo final : public sim::EgoController {
public:
  sim::EgoCommand control(const sim::SimSnapshot&) override { return sim::EgoCommand{}; }
};

// One whole run of the paper's scenario (50 vehicles, 480 s at 5 Hz, or at range(0) Hz) per
// iteration, seeds 0, 1, 2, ... in turn; the coasting ego may run into traffic, so collisions
// do not end the run.
void BM_SimulatePaperScenario(benchmark::State& state) {
  sim::SimConfig config;
  config.sim_hz = static_cast<double>(state.range(0));
  config.collision_policy = sim::CollisionPolicy::kContinue;
  CoastingEgo ego;
  Sampler sampler(1 << 12);
  std::uint64_t seed = 0;
  long steps = 0;
  for (auto _ : state) {
    const auto t = Clock::now();
    config.seed = seed++;
    sim::Simulator simulator(config);
    sim::run(simulator, ego);
    benchmark::DoNotOptimize(simulator.vehicles().data());
    sampler.add(t);
    steps += simulator.step_index();
  }
  sampler.report(state);
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SimulatePaperScenario)->Arg(5)->Arg(15)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
