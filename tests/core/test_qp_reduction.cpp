// The reduced axis QP (trajectory_qp.hpp: continuity_elimination_map, reduce_axis_qp,
// solve_axis_qp) against the full formulation of build_axis_qp(), which stays the reference.
//
// The elimination map is checked against C2 trajectories built independently from monomial
// pieces, and against build_axis_qp()'s equality rows (also with extreme duration ratios).
// The reduced QP is checked, with both backends, on random corridors and on the planner's
// corridors of a corpus of random highway snapshots: the solution mapped back satisfies every
// constraint of the full QP, has the full QP's optimal objective, and what the full QP
// finds infeasible stays infeasible.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "asvp/planner.hpp"
#include "asvp/qp.hpp"
#include "asvp/trajectory_qp.hpp"
#include "scenes.hpp"

namespace asvp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string scientific(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

// ------------------------------------------------------------------ an independent C2 curve

double choose(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

/// A quintic piece sum_i m[i] tau^i on [0, h]: its Bezier control points (actual positions).
std::array<double, 6> piece_points(const std::array<double, 6>& m, double h) {
  std::array<double, 6> b{};
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i <= k; ++i) {
      b[static_cast<std::size_t>(k)] += choose(k, i) / choose(5, i) * m[static_cast<std::size_t>(i)] * std::pow(h, i);
    }
  }
  return b;
}

double piece_derivative(const std::array<double, 6>& m, double tau, int order) {
  double sum = 0.0;
  for (int k = order; k < 6; ++k) {
    double f = 1.0;
    for (int i = 0; i < order; ++i) f *= k - i;
    sum += f * m[static_cast<std::size_t>(k)] * std::pow(tau, k - order);
  }
  return sum;
}

/// Control points of a random C2 piecewise quintic from the state q (each piece continues the
/// previous one's value, velocity and acceleration and draws its cubic..quintic terms).
std::vector<double> random_c2_points(const std::vector<double>& durations, const std::array<double, 3>& q,
                                     std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x;
  double p = q[0], v = q[1], a = q[2];
  for (const double h : durations) {
    const std::array<double, 6> m{p, v, a / 2.0, u(rng), u(rng), u(rng)};
    const auto b = piece_points(m, h);
    x.insert(x.end(), b.begin(), b.end());
    p = piece_derivative(m, h, 0);
    v = piece_derivative(m, h, 1);
    a = piece_derivative(m, h, 2);
  }
  return x;
}

/// Durations with ratios between neighbours drawn from [lo_ratio, hi_ratio].
std::vector<double> random_durations(int n, double lo_ratio, double hi_ratio, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> log_ratio(std::log(lo_ratio), std::log(hi_ratio));
  std::uniform_real_distribution<double> first(0.2, 1.0);
  std::vector<double> d{first(rng)};
  for (int i = 1; i < n; ++i) {
    // Ratios inside the range; the direction flipped where the duration would leave
    // [0.1, 5] s (beyond the planner's layers, and the objective's own round-off explodes).
    double next = d.back() * std::exp(log_ratio(rng));
    if (next < 0.1 || next > 5.0) next = d.back() * d.back() / next;
    d.push_back(next);
  }
  return d;
}

Corridor corridor_of(const std::vector<double>& durations) {
  Corridor c;
  double t = 0.0;
  for (const double h : durations) {
    CorridorSegment seg;
    seg.lt = t;
    seg.ut = t + h;
    seg.s = {-1e3, 1e3};
    seg.d = {-1e3, 1e3};
    seg.hard_front_limit = kInf;
    c.segments.push_back(seg);
    t += h;
  }
  return c;
}

// ------------------------------------------------------------------ the elimination map

TEST(ContinuityElimination, ReproducesIndependentC2Curves) {
  std::mt19937_64 rng(5);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 9;
    // The planner's ratios (0.5..4), then beyond them.
    const double lo = trial < 200 ? 0.5 : 0.1;
    const double hi = trial < 200 ? 4.0 : 10.0;
    const auto durations = random_durations(n, lo, hi, rng);
    std::uniform_real_distribution<double> u(-20.0, 20.0);
    const std::array<double, 3> q{u(rng), u(rng), u(rng) / 5.0};
    const std::vector<double> x = random_c2_points(durations, q, rng);
    const Eigen::MatrixXd map = continuity_elimination_map(durations);
    ASSERT_EQ(map.rows(), 6 * n);
    ASSERT_EQ(map.cols(), 3 + 3 * n);
    Eigen::VectorXd qy(3 + 3 * n);
    qy.head(3) << q[0], q[1], q[2];
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) qy(3 + 3 * i + k) = x[static_cast<std::size_t>(6 * i + 3 + k)];
    }
    const Eigen::VectorXd got = map * qy;
    double scale = 1.0;
    for (const double value : x) scale = std::max(scale, std::abs(value));
    for (int r = 0; r < 6 * n; ++r) {
      const double err = std::abs(got(r) - x[static_cast<std::size_t>(r)]) / scale;
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-11) << "trial " << trial << " row " << r;
    }
  }
  RecordProperty("worst_relative_error", scientific(worst));
}

TEST(ContinuityElimination, HasTheSparseStructureOfTheJoints) {
  const std::vector<double> durations{0.4, 1.6, 0.8, 0.4, 1.2};
  const Eigen::MatrixXd map = continuity_elimination_map(durations);
  const int n = static_cast<int>(durations.size());
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 6; ++k) {
      const int row = 6 * i + k;
      for (int c = 0; c < 3 + 3 * n; ++c) {
        const double v = map(row, c);
        if (k >= 3) {
          // The free points themselves: exact unit rows.
          EXPECT_EQ(v, c == 3 + 3 * i + (k - 3) ? 1.0 : 0.0) << row << " " << c;
        } else {
          // The first three points: from q (segment 1) or the previous segment's free points.
          const int first = i == 0 ? 0 : 3 + 3 * (i - 1);
          if (c < first || c >= first + 3) {
            EXPECT_EQ(v, 0.0) << row << " " << c;
          }
        }
      }
    }
  }
  // c_{i+1,0} = c_{i,5}: a unit entry, exactly.
  EXPECT_EQ(map(6, 3 + 2), 1.0);
  EXPECT_TRUE(continuity_elimination_map({}).size() == 0);
  EXPECT_TRUE(continuity_elimination_map({0.5, 0.0}).size() == 0);
  EXPECT_TRUE(continuity_elimination_map({0.5, std::nan("")}).size() == 0);
}

TEST(ContinuityElimination, SatisfiesTheFullQpsEqualitiesAtExtremeRatios) {
  // Alternating and chained extreme ratios; the residual of every equality row stays at the
  // round-off of its own terms.
  const std::vector<std::vector<double>> cases{
      {0.1, 0.4, 0.1, 0.4, 0.1, 0.4, 0.1},   // ratios 4, 0.25
      {0.05, 0.2, 0.8, 3.2},                  // ratio 4, chained
      {3.2, 0.8, 0.2, 0.05, 0.0125},          // ratio 0.25, chained
      {0.01, 1.0, 0.01},                      // ratio 100 (far outside the planner's range)
  };
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  const PlannerParams params;
  for (const auto& durations : cases) {
    const Corridor corridor = corridor_of(durations);
    const std::vector<SegmentLimits> limits(durations.size(),
                                            SegmentLimits{{-kInf, kInf}, {-kInf, kInf}, {-kInf, kInf}});
    for (int trial = 0; trial < 20; ++trial) {
      const AxisState q{u(rng), u(rng) / 3.0, u(rng) / 10.0};
      const QpProblem full = build_axis_qp(Axis::kS, corridor, q, limits, params);
      const Eigen::MatrixXd map = continuity_elimination_map(durations);
      Eigen::VectorXd qy(map.cols());
      qy.head(3) << q.position, q.velocity, q.accel;
      for (Eigen::Index k = 3; k < qy.size(); ++k) qy(k) = u(rng);
      const Eigen::VectorXd x = map * qy;
      for (Eigen::Index r = 0; r < full.eq_matrix.rows(); ++r) {
        double terms = std::abs(full.eq_rhs(r));
        for (Eigen::Index c = 0; c < x.size(); ++c) terms += std::abs(full.eq_matrix(r, c) * x(c));
        const double residual = std::abs(full.eq_matrix.row(r).dot(x) - full.eq_rhs(r));
        EXPECT_LE(residual, 1e-13 * terms + 1e-300) << "row " << r << " of " << durations.size();
      }
    }
  }
}

// ------------------------------------------------------------------ reduced vs full QP

struct Tally {
  int solved = 0;
  int infeasible = 0;
  int compared = 0;
  double worst_objective = 0.0;
  double worst_violation = 0.0;
};

/// 1 + the magnitudes of the objective's terms at x: 0.5 |x|'|H||x| + |g|'|x|.
double objective_terms(const QpProblem& p, const Eigen::VectorXd& x) {
  const Eigen::VectorXd ax = x.cwiseAbs();
  return 1.0 + 0.5 * ax.dot(p.hessian.cwiseAbs() * ax) + p.gradient.cwiseAbs().dot(ax);
}

/// One problem with one backend: the reduced solve, mapped back, against the full solve.
void compare(const QpProblem& full, const Corridor& corridor, QpSolver& solver, Tally& tally,
             const std::string& what) {
  const QpSolution want = solver.solve(full);
  const ReducedAxisQp reduced = reduce_axis_qp(full, corridor);
  ASSERT_TRUE(reduced.valid) << what;
  ASSERT_EQ(reduced.problem.eq_matrix.rows(), 0) << what;
  ASSERT_EQ(reduced.problem.variables(), full.variables() / 2) << what;
  QpSolution y, got;
  (void)solve_axis_qp(solver, reduced, y, got);
  ++tally.compared;
  if (want.status == QpStatus::kSolved) {
    ++tally.solved;
    ASSERT_EQ(got.status, QpStatus::kSolved) << what << ": reduced " << to_string(got.status);
    ASSERT_EQ(got.x.size(), full.variables()) << what;
    const double violation = full.max_violation(got.x);
    EXPECT_LE(violation, 1e-6) << what;
    const double f_full = full.objective(want.x);
    const double f_reduced = full.objective(got.x);
    // Round-off of the objective itself: its terms are far larger than its value on short
    // segments (jerk rows scale with dT^-3), so differences are measured against both.
    const double tolerance = 1e-6 * std::max(1.0, std::abs(f_full)) + 1e-12 * objective_terms(full, want.x);
    const double relative = (f_reduced - f_full) / std::max(1.0, std::abs(f_full));
    // Not worse than the full solve; not better either for the active-set backend, whose full
    // solves are exact up to round-off (CLP's stop at its optimality tolerance, and the
    // smaller reduced problem sometimes gets closer: allowed, the point is feasible).
    EXPECT_LE(f_reduced - f_full, tolerance) << what << ": full " << f_full << " reduced " << f_reduced;
    if (std::string(solver.name()) == "active-set") {
      EXPECT_GE(f_reduced - f_full, -tolerance) << what << ": full " << f_full << " reduced " << f_reduced;
    } else {
      EXPECT_GE(f_reduced - f_full, -100.0 * tolerance) << what << ": full " << f_full << " reduced " << f_reduced;
    }
    // The reported objective is the full problem's (reduced objective + the constant).
    EXPECT_LE(std::abs(got.objective - f_reduced),
              1e-6 * std::max(1.0, std::abs(f_reduced)) + 1e-12 * objective_terms(full, got.x))
        << what << " reported " << got.objective << " recomputed " << f_reduced;
    tally.worst_objective = std::max(tally.worst_objective, std::abs(relative));
    tally.worst_violation = std::max(tally.worst_violation, violation);
  } else if (want.status == QpStatus::kInfeasible) {
    ++tally.infeasible;
    EXPECT_NE(got.status, QpStatus::kSolved) << what << ": the full QP is infeasible";
  }
}

/// Random corridors on random durations (planner ratios), both axes, random initial states;
/// a share of them made infeasible (the initial position outside the first box, boxes that do
/// not meet at a joint, a speed the limits cannot reach in time).
TEST(ReducedAxisQp, RandomCorridorsMatchTheFullQpWithBothBackends) {
  for (const QpBackend backend : {QpBackend::kActiveSet, QpBackend::kClp}) {
    auto solver = make_qp_solver(backend);
    Tally tally;
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 240; ++trial) {
      const int n = 1 + trial % 8;
      const auto durations = random_durations(n, 0.5, 4.0, rng);
      Corridor corridor = corridor_of(durations);
      const double v0 = 12.0 + 6.0 * u(rng);
      for (std::size_t i = 0; i < corridor.segments.size(); ++i) {
        CorridorSegment& seg = corridor.segments[i];
        seg.s = {v0 * seg.lt - 10.0 + 3.0 * u(rng), v0 * seg.ut + 15.0 + 3.0 * u(rng)};
        seg.d = {-1.7 + 0.3 * u(rng), 5.2 + 0.3 * u(rng)};
        seg.alpha_s = (v0 + 2.0 * u(rng)) * seg.ut;
        seg.beta_s = v0 + 2.0 * u(rng);
        seg.alpha_d = 3.5 * (1.0 + u(rng));
        seg.beta_d = 0.2 * u(rng);
        seg.hard_front_limit = trial % 5 == 0 ? v0 * seg.ut + 10.0 : kInf;
      }
      AxisState s0{0.0, v0, 2.0 * u(rng)};
      AxisState d0{1.0 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
      const int kind = trial % 6;
      if (kind == 3) s0.position = corridor.segments.front().s.lo - 1.0;  // outside the first box
      if (kind == 4 && n > 1) {  // boxes that do not meet at the first joint
        corridor.segments[1].d = {corridor.segments[0].d.hi + 0.5, corridor.segments[0].d.hi + 2.0};
      }
      if (kind == 5) s0.velocity = 60.0;  // far above v_max: the s box cannot be kept
      PlannerParams params;
      if (trial % 4 == 1) params.objective = ObjectiveMode::kJerkOnly;
      if (trial % 4 == 2) params.front_agent = FrontAgentMode::kHardDistance;
      const auto knots = corridor_knots(corridor);
      const auto s_limits = axis_limits(Axis::kS, knots, s0.velocity, s0.accel, params);
      const auto d_limits = axis_limits(Axis::kD, knots, d0.velocity, d0.accel, params);
      const std::string what = std::string(solver->name()) + " trial " + std::to_string(trial);
      compare(build_axis_qp(Axis::kS, corridor, s0, s_limits, params), corridor, *solver, tally, what + " s");
      compare(build_axis_qp(Axis::kD, corridor, d0, d_limits, params), corridor, *solver, tally, what + " d");
      if (HasFatalFailure()) return;
    }
    EXPECT_GT(tally.solved, 250) << solver->name();
    EXPECT_GT(tally.infeasible, 40) << solver->name();
    RecordProperty(std::string(solver->name()) + "_solved_infeasible_compared",
                   std::to_string(tally.solved) + " " + std::to_string(tally.infeasible) + " " +
                       std::to_string(tally.compared));
    RecordProperty(std::string(solver->name()) + "_worst_relative_objective",
                   scientific(tally.worst_objective));
  }
}

/// The planner's corridors (every length of tail removal) of random highway snapshots under
/// the paper's method and the hard front limit.
TEST(ReducedAxisQp, PlannerCorridorsMatchTheFullQpWithBothBackends) {
  std::vector<PlannerParams> variants(2);
  variants[1].front_agent = FrontAgentMode::kHardDistance;
  variants[1].uniform_layers = true;
  for (const QpBackend backend : {QpBackend::kActiveSet, QpBackend::kClp}) {
    auto solver = make_qp_solver(backend);
    Tally tally;
    std::mt19937_64 rng(2024);
    const int inputs = backend == QpBackend::kClp ? 25 : 60;  // CLP is ~100x slower
    for (int i = 0; i < inputs; ++i) {
      const PlanningInput input = test::random_snapshot(rng);
      for (const PlannerParams& params : variants) {
        const SceneBuild built = build_scene(input, params);
        if (built.status != Status::kSuccess) continue;
        const Scene& scene = built.scene;
        const VoxelSet voxels = generate_voxels(scene, params.effective_knots(), params);
        const auto sequences = search_sequences(voxels, build_voxel_graph(voxels, scene, params));
        for (const auto& seq : sequences) {
          if (!seq) continue;
          const Corridor full_corridor = build_corridor(voxels, *seq, scene, params);
          for (std::size_t len = full_corridor.segments.size(); len >= 1; --len) {
            Corridor corridor = full_corridor;
            corridor.segments.resize(len);
            Corridor local = corridor;
            for (CorridorSegment& seg : local.segments) {
              seg.s = {seg.s.lo - scene.ego.s, seg.s.hi - scene.ego.s};
              seg.alpha_s -= scene.ego.s;
              seg.hard_front_limit -= scene.ego.s;
            }
            const AxisState s0{0.0, scene.ego.s_dot, scene.ego.s_ddot};
            const AxisState d0{scene.ego.d, scene.ego.d_dot, scene.ego.d_ddot};
            const auto knots = corridor_knots(corridor);
            const auto s_limits = axis_limits(Axis::kS, knots, s0.velocity, s0.accel, params);
            const auto d_limits = axis_limits(Axis::kD, knots, d0.velocity, d0.accel, params);
            const std::string what = std::string(solver->name()) + " input " + std::to_string(i) +
                                     " length " + std::to_string(len);
            compare(build_axis_qp(Axis::kS, local, s0, s_limits, params), local, *solver, tally, what + " s");
            compare(build_axis_qp(Axis::kD, corridor, d0, d_limits, params), corridor, *solver, tally, what + " d");
            if (HasFatalFailure()) return;
          }
        }
      }
    }
    EXPECT_GT(tally.solved, backend == QpBackend::kClp ? 200 : 500) << solver->name();
    RecordProperty(std::string(solver->name()) + "_solved_infeasible_compared",
                   std::to_string(tally.solved) + " " + std::to_string(tally.infeasible) + " " +
                       std::to_string(tally.compared));
    RecordProperty(std::string(solver->name()) + "_worst_relative_objective",
                   scientific(tally.worst_objective));
  }
}

TEST(ReducedAxisQp, HasNoEqualitiesAndTheExpectedRows) {
  const std::vector<double> durations{0.5, 0.5, 1.0, 1.0, 1.0, 1.0, 2.0};
  const Corridor corridor = corridor_of(durations);
  const PlannerParams params;
  const auto limits = axis_limits(Axis::kS, corridor_knots(corridor), 10.0, 0.0, params);
  const QpProblem full = build_axis_qp(Axis::kS, corridor, {0.0, 10.0, 0.0}, limits, params);
  const ReducedAxisQp reduced = reduce_axis_qp(full, corridor);
  EXPECT_EQ(reduced.problem.variables(), 21);
  EXPECT_EQ(reduced.problem.eq_matrix.rows(), 0);
  EXPECT_EQ(reduced.problem.in_matrix.rows(), 126 - 6 - 18);
  EXPECT_EQ(reduced.fixed_rows.size(), 6U);
  EXPECT_EQ(reduced.fixed_violation, 0.0);
  EXPECT_TRUE(reduced.problem.check().empty()) << reduced.problem.check();
  // Exactly symmetric and positive definite.
  EXPECT_TRUE(reduced.problem.hessian == reduced.problem.hessian.transpose());
  const Eigen::LLT<Eigen::MatrixXd> llt(reduced.problem.hessian);
  EXPECT_EQ(llt.info(), Eigen::Success);
  // Outside the preconditions the full problem is passed on (and rejected by the solver).
  const ReducedAxisQp bad = reduce_axis_qp(build_axis_qp(Axis::kS, Corridor{}, {}, {}, params), Corridor{});
  EXPECT_FALSE(bad.valid);
  auto solver = make_qp_solver(QpBackend::kActiveSet);
  QpSolution y, x;
  EXPECT_EQ(solve_axis_qp(*solver, bad, y, x), QpStatus::kInvalidProblem);
  // A NaN bound: invalid, not infeasible (as for the full problem).
  QpProblem nan_bound = full;
  nan_bound.in_lower(0) = std::nan("");
  EXPECT_EQ(solve_axis_qp(*solver, reduce_axis_qp(nan_bound, corridor), y, x), QpStatus::kInvalidProblem);
  EXPECT_EQ(solver->solve(nan_bound).status, QpStatus::kInvalidProblem);
}

TEST(ReducedAxisQp, RepeatedSolvesGiveTheSameBits) {
  const std::vector<double> durations{0.5, 0.5, 1.0, 1.0, 1.0, 1.0, 2.0};
  Corridor corridor = corridor_of(durations);
  for (CorridorSegment& seg : corridor.segments) {
    seg.s = {-5.0, 12.0 * seg.ut + 5.0};
    seg.alpha_s = 11.0 * seg.ut;
    seg.beta_s = 13.0;
  }
  const PlannerParams params;
  const auto limits = axis_limits(Axis::kS, corridor_knots(corridor), 10.0, 0.5, params);
  const ReducedAxisQp reduced =
      reduce_axis_qp(build_axis_qp(Axis::kS, corridor, {0.0, 10.0, 0.5}, limits, params), corridor);
  auto solver = make_qp_solver(QpBackend::kActiveSet);
  QpSolution y1, x1, y2, x2;
  ASSERT_EQ(solve_axis_qp(*solver, reduced, y1, x1), QpStatus::kSolved);
  auto fresh = make_qp_solver(QpBackend::kActiveSet);
  ASSERT_EQ(solve_axis_qp(*fresh, reduced, y2, x2), QpStatus::kSolved);
  ASSERT_EQ(x1.x.size(), x2.x.size());
  for (Eigen::Index k = 0; k < x1.x.size(); ++k) EXPECT_EQ(x1.x(k), x2.x(k)) << k;
  EXPECT_EQ(x1.objective, x2.objective);
}

}  // namespace
}  // namespace asvp
