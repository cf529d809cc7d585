// Heap allocations of the planning loop, counted by replacing the global operator new (this
// test is its own executable for that reason: tests/alloc/CMakeLists.txt).
//
// What is checked:
//  - the planner's fast stages (axis QP builder, axis limits, the active-set solve into a kept
//    QpSolution, curve cache, verification) do not allocate once their workspaces have grown
//    (strict: zero);
//  - a whole planning cycle into a kept PlanResult in steady state (second pass over a corpus)
//    allocates only inside the stages that return by value, for its attempts' trajectories and
//    in the solver's first solves of new structures;
//    the test prints the counts (docs/performance.md, "Allocations").

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "asvp/planner.hpp"
#include "asvp/trajectory_qp.hpp"
#include "bezier/curve_cache.hpp"
#include "planner/fast_verification.hpp"
#include "qp/axis_qp_builder.hpp"
#include "scenes.hpp"

namespace {

std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};

void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}

/// Allocations made while alive.
class Count {
public:
  Count() : start_(g_allocations.load()) { g_counting = true; }
  ~Count() { g_counting = false; }
  Count(const Count&) = delete;
  Count& operator=(const Count&) = delete;
  [[nodiscard]] long value() const { return g_allocations.load() - start_; }

private:
  long start_;
};

}  // namespace

// Eigen allocates with std::malloc, the standard library with operator new: both are counted
// at malloc / calloc / realloc, interposed on glibc's (the executable's definitions win).
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t align, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  note_allocation();
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}

namespace {

void* allocate(std::size_t size) {
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* allocate_aligned(std::size_t size, std::align_val_t align) {
  note_allocation();
  if (void* p = __libc_memalign(static_cast<std::size_t>(align), size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

}  // namespace

// The replaceable global allocation functions, on the counted malloc.
void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return std::malloc(size == 0 ? 1 : size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return std::malloc(size == 0 ? 1 : size); }
void* operator new(std::size_t size, std::align_val_t align) { return allocate_aligned(size, align); }
void* operator new[](std::size_t size, std::align_val_t align) { return allocate_aligned(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace asvp {
namespace {

// Closed-loop-like traffic: 4 lanes, 10-40 agents within +-95 m, ego between 8 and 20 m/s.
std::vector<PlanningInput> corpus() {
  std::vector<PlanningInput> inputs;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> s_dist(-95.0, 95.0), v_dist(10.0, 18.0), ego_v(8.0, 20.0);
  std::uniform_int_distribution<int> lane_dist(0, 3), count(10, 40);
  for (int i = 0; i < 80; ++i) {
    PlanningInput in = test::straight_input(4, lane_dist(rng), ego_v(rng));
    const int n = count(rng);
    for (int k = 0; k < n; ++k) {
      const int lane = lane_dist(rng);
      const double s = s_dist(rng);
      if (std::abs(s) < 7.0 && std::abs(test::kLaneWidth * lane - in.ego.cartesian.y) < 2.5) continue;
      test::add_agent(in, 1 + k, lane, s, v_dist(rng));
    }
    inputs.push_back(std::move(in));
  }
  return inputs;
}

TEST(Allocation, FastStagesDoNotAllocateOnceWarm) {
  const PlannerParams params;
  Planner planner(params);
  const auto inputs = corpus();
  detail::AxisQpBuilder builder;
  detail::VerificationWorkspace ws;
  std::vector<SegmentLimits> s_limits, d_limits;
  auto solver = make_qp_solver(params.qp_backend);
  QpSolution solution;
  int checked = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (const PlanningInput& in : inputs) {
      const PlanResult r = planner.plan(in);
      // Braking-reserve plans are planned with other limits than `params`' (not re-verified here).
      if (!r.ok() || r.braking_reserve) continue;
      const Candidate& cand = r.candidates[static_cast<int>(r.behavior)];
      const std::vector<double> knots = corridor_knots(cand.corridor);
      const Scene& scene = r.scene;
      const AxisState d0{scene.ego.d, scene.ego.d_dot, scene.ego.d_ddot};
      // Grow the workspaces (first pass), then count (second pass).
      long allocations = 0;
      for (int round = 0; round < 2; ++round) {
        Count count;
        detail::axis_limits_into(Axis::kS, knots, scene.ego.s_dot, scene.ego.s_ddot, params, s_limits);
        detail::axis_limits_into(Axis::kD, knots, d0.velocity, d0.accel, params, d_limits);
        const QpProblem& q = builder.build(Axis::kD, cand.corridor, d0, d_limits, params);
        EXPECT_EQ(solver->solve_into(q, solution), QpStatus::kSolved);
        const VerificationReport report = detail::verify_trajectory_fast(
            r.trajectory, cand.corridor, scene.ego, s_limits, d_limits, scene, params, ws);
        EXPECT_EQ(q.variables(), 6 * static_cast<int>(cand.corridor.segments.size()));
        EXPECT_TRUE(report.ok) << report.reason;
        allocations = count.value();
      }
      if (pass == 1) {
        EXPECT_EQ(allocations, 0) << "a warm fast stage allocated";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

// A whole cycle into a kept PlanResult (Planner::plan(input, out)), second pass over the
// corpus. What it may still allocate: inside the stages that return their results by value
// (generate_voxels, build_voxel_graph, search_sequences, build_corridor -- counted here by
// calling them on the same scene), the four vectors of each attempt's trajectory (two knot
// vectors and two control-point vectors: PiecewiseBezier takes them by value), the solver's
// first solves of a structure it does not keep, and the messages of failed attempts.
// Everything else (scene, reference lines, result, strings of the success path, solver and
// verification workspaces) reuses its storage.
TEST(Allocation, SteadyStateCycleAllocatesOnlyInTheStagesThatReturnByValue) {
  // The braking-reserve pass (only in cycles whose comfort plan is cut short or fails; in this
  // corpus of unrelated dense snapshots about half of them) still builds its voxels by value,
  // and is off here (docs/performance.md, "Allocations").
  PlannerParams params;
  params.braking_reserve = false;
  Planner planner(params);
  const auto inputs = corpus();
  PlanResult out;
  for (const PlanningInput& in : inputs) planner.plan(in, out);  // warm-up pass

  long in_plan = 0, in_stages = 0, qps = 0, successes = 0;
  const std::vector<double> knots = params.effective_knots();
  for (const PlanningInput& in : inputs) {
    {
      Count count;
      planner.plan(in, out);
      in_plan += count.value();
    }
    qps += out.qps_solved;
    successes += out.ok() ? 1 : 0;
    const SceneBuild built = build_scene(in, params);
    ASSERT_EQ(built.status, Status::kSuccess);
    Count count;
    const VoxelSet voxels = generate_voxels(built.scene, knots, params);
    const VoxelGraph graph = build_voxel_graph(voxels, built.scene, params);
    const auto sequences = search_sequences(voxels, graph);
    for (int b = 0; b < 3; ++b) {
      if (sequences[b] && built.scene.lanes[static_cast<int>(target_lane(static_cast<Behavior>(b)))].exists) {
        (void)build_corridor(voxels, *sequences[b], built.scene, params);
      }
    }
    in_stages += count.value();
  }
  const double cycles = static_cast<double>(inputs.size());
  auto per_cycle = [cycles](long v) { return static_cast<double>(v) / cycles; };
  std::printf("steady state, per cycle: %.1f allocations in plan(input, out), %.1f of them inside "
              "the stages returning by value, %.1f other; %.1f QP solves\n",
              per_cycle(in_plan), per_cycle(in_stages), per_cycle(in_plan - in_stages),
              per_cycle(qps));
  EXPECT_GT(successes, 60);
  // The rest (45 per cycle on this corpus, docs/performance.md "Allocations"): the four vectors
  // of each attempt's trajectory, the solver's first solves of a structure it has not kept
  // (this corpus of unrelated snapshots has more bound patterns than the solver keeps), the
  // messages of failed attempts. Bounded so that a new per-agent or per-sample allocation in
  // the loop (10 to 40 agents here) shows up.
  EXPECT_LE(per_cycle(in_plan - in_stages), 50.0);
}

}  // namespace
}  // namespace asvp
