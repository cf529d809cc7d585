// Per-cycle trace of the scripted braking leader on one lane (tests/eval/test_scripted_hazards.cpp):
// ego at 16 m/s, the leader GAP m ahead (centre to centre) at 15.9 m/s, braking at 6 m/s^2 to
// a stop from t = 0.4 s. From t = 3 s on, each planning cycle prints the ego state, the bumper
// gap, the status, the feed-forward command, the plan at 0.2 s and at its end, and the ends of
// the first and last corridor segments (all relative to the ego's x), then the contact if any.
// A diagnostic tool, not part of the build:
//
//   B=build/rel   # a configured and built tree
//   g++ -std=c++20 -O2 -Iinclude -Isrc -Itests -isystem /usr/include/eigen3 -isystem /usr/include/coin \
//     scripts/trace_braking_leader.cpp -o /tmp/trace $B/src/eval/libasvp_eval.a $B/src/sim/libasvp_sim.a \
//     $B/src/data/libasvp_data.a $B/libasvp.a -lClpSolver -lClp -lCoinUtils -llapack -lblas -lpugixml -lz -lbz2
//   /tmp/trace GAP PERFECT MARGIN    # e.g. /tmp/trace 20 0 0: 20 m, feed-forward, standstill_margin 0
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include "asvp/eval/closed_loop.hpp"
#include "eval/sim_vehicles.hpp"
using namespace asvp; using namespace asvp::eval;
struct Wrap : CycleController {
  PlannerController inner; const sim::Simulator* sim = nullptr;
  Wrap(PlannerParams p, const ClosedLoopConfig& c) : inner(p, c) {}
  sim::EgoCommand plan(const sim::SimSnapshot& s, CycleRecord& r, bool) override {
    sim::EgoCommand cmd = inner.plan(s, r, true);
    const auto& e = s.ego.state; const auto& l = sim->vehicles()[1].state;
    double gap = (l.x - 2.5) - (e.x + 2.44);
    if (s.time > 3.0) {
      std::printf("t=%.1f x=%.4f v=%.4f a=%.3f gap=%.4f st=%s fb=%d br=%d cmd=%.4f", s.time, e.x, e.speed, e.accel, gap,
                  r.status_name.c_str(), r.fallback, r.braking_reserve, cmd.accel);
      if (!r.trajectory.empty()) {
        auto& p1 = r.trajectory.size()>1? r.trajectory[1]: r.trajectory[0]; auto& pe = r.trajectory.back();
        double bound_hi = r.corridor.empty()? NAN : r.corridor.back().s_hi + r.ref_x0;
        double b0 = r.corridor.empty()? NAN : r.corridor.front().s_hi + r.ref_x0;
        std::printf(" | p(0.2) x=%.4f v=%.4f | end t=%.1f x=%.4f v=%.4f | hi0-x=%.4f hiN-x=%.4f  lead-x=%.4f", p1[1]-e.x, p1[3], pe[0], pe[1]-e.x, pe[3], b0-e.x, bound_hi-e.x, l.x-e.x);
        if (r.derivatives.size()>1) std::printf(" a0=%.3f a.2=%.3f", r.derivatives[0][2], r.derivatives[1][2]);
      }
      std::printf("\n");
    }
    return cmd;
  }
};
int main(int argc, char** argv) {
  double gap0 = argc > 1 ? std::atof(argv[1]) : 20.0;
  int perfect = argc > 2 ? std::atoi(argv[2]) : 0;
  const double margin = argc > 3 ? std::atof(argv[3]) : PlannerParams{}.standstill_margin;
  ClosedLoopConfig config;
  if (perfect) config.tracking = Tracking::kPerfect;
  sim::SimConfig c = config.sim_config(0);
  c.lanes = 1; c.duration = 12.0; c.faults.brake_time = 0.4; c.faults.brake_decel = 6.0;
  PlannerParams params = *config.planner_params();
  params.standstill_margin = margin;
  sim::SimVehicle ego = test::vehicle(0, 0.0, 0, 16.0, c.ego_length, c.ego_width);
  ego.geometry = c.ego_geometry;
  sim::Simulator sim(c, {ego, test::vehicle(1, gap0, 0, 15.9, 5.0, 2.0)});
  Wrap w(params, config); w.sim = &sim;
  RunOutput out = run_closed_loop(config, sim, w);
  std::printf("collisions %zu", out.metrics.collisions.size());
  if (!out.metrics.collisions.empty()) std::printf(" t=%.2f v=%.3f", out.metrics.collisions[0].time, out.metrics.collisions[0].ego_speed);
  std::printf(" ego_len %.3f final gap %.4f\n", c.ego_length, sim.vehicles()[1].state.x - 2.5 - sim.ego().state.x - 0.5*c.ego_length);
}
