// asvp_py_reference SNAPSHOT.json [DT]: plans a JSON snapshot with the C++ library and prints the
// result for the Python tests to compare against, bit for bit:
//
//   status <code>
//   behavior <code>
//   fallback <0|1>
//   target_lane <index>
//   duration <%.17g>
//   samples <n>
//   t s d s_dot d_dot s_ddot d_ddot s_jerk d_jerk x y heading speed accel curvature cartesian_valid
//   ... n lines of 16 numbers (%.17g; cartesian_valid 0 / 1)
//
// s is arc length on the ego lane's reference line (no snapshot s_offset). Exit 2 when the
// snapshot cannot be read.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "asvp/data/snapshot.hpp"
#include "asvp/planner.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: asvp_py_reference SNAPSHOT.json [DT]\n");
    return 2;
  }
  const double dt = argc == 3 ? std::strtod(argv[2], nullptr) : 0.1;
  const auto snap = asvp::data::load_snapshot(argv[1]);
  if (!snap) {
    std::fprintf(stderr, "asvp_py_reference: %s\n", snap.error().message.c_str());
    return 2;
  }
  asvp::Planner planner(snap->params);
  const asvp::PlanResult r = planner.plan(snap->input);
  std::printf("status %d\n", static_cast<int>(r.status));
  std::printf("behavior %d\n", static_cast<int>(r.behavior));
  std::printf("fallback %d\n", r.fallback ? 1 : 0);
  std::printf("target_lane %d\n", r.target_lane);
  std::printf("duration %.17g\n", r.trajectory.duration());
  const auto samples = r.trajectory.sample(dt);
  std::printf("samples %zu\n", samples.size());
  for (const asvp::TrajectoryPoint& p : samples) {
    std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d\n",
                p.t, p.s, p.d, p.s_dot, p.d_dot, p.s_ddot, p.d_ddot, p.s_jerk, p.d_jerk, p.x, p.y, p.heading,
                p.speed, p.accel, p.curvature, p.cartesian_valid ? 1 : 0);
  }
  return 0;
}
