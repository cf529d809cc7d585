// A planner defect found by fuzzing, fixed by 0cdb9db (docs/robustness.md, "Fuzzing").
//
// PlannerParams::validate() accepted any strictly positive deceleration and jerk limit, however
// small. The emergency stop (the fallback returned with every non-success status) lasts
// speed / deceleration plus acceleration / jerk: with a limit of 1e-300 it lasted ~1e300 s and
// its samples overflowed to inf. The planner fuzz target found it on 2026-12-13 (j_d_max =
// 1e-300, an ego with lateral acceleration 0.91 m/s^2, a repeated agent id; the invalid_agent
// fallback lasted 2.2e300 s and was not finite at t = 1.1e299 s). The reproducer is now part of
// the planner corpus (fuzz/corpus/planner/regression-tiny-limits-a4ee88ec, replayed by
// fuzz_regression.planner). Limits below 0.01 are now rejected by name.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "asvp/emergency.hpp"
#include "asvp/params.hpp"
#include "asvp/frenet.hpp"
#include "asvp/geometry.hpp"
#include "asvp/trajectory.hpp"

namespace asvp {
namespace {

TEST(FuzzRegressionEmergency, TinyPositiveLimitsAreRejectedOrGiveAFiniteStop) {
  struct Case {
    const char* name;
    double PlannerParams::*field;
  };
  const Case cases[] = {{"emergency_decel", &PlannerParams::emergency_decel},
                        {"emergency_jerk", &PlannerParams::emergency_jerk},
                        {"a_d_max", &PlannerParams::a_d_max},
                        {"j_d_max", &PlannerParams::j_d_max}};
  auto reference = std::make_shared<const ReferenceLine>(std::vector<Vec2>{{0.0, 0.0}, {1000.0, 0.0}});
  // 15 m/s along the lane and 1 m/s sideways, both axes accelerating: both have to be stopped,
  // and an initial acceleration is taken back at the jerk limit.
  const FrenetState ego{100.0, 15.0, -1.0, 0.0, 1.0, 0.5};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    PlannerParams p;
    p.*c.field = 1e-300;
    if (const auto err = p.validate()) {
      EXPECT_EQ(err->field, c.name);  // rejected by name: the fix this test accepts
      continue;
    }
    const Trajectory stop = emergency_trajectory(ego, reference, 5.0, p);
    ASSERT_TRUE(std::isfinite(stop.duration())) << "duration " << stop.duration();
    for (int k = 0; k <= 20; ++k) {
      const double t = stop.duration() * k / 20.0;
      const FrenetState f = stop.frenet_at(t);
      EXPECT_TRUE(std::isfinite(f.s) && std::isfinite(f.s_dot) && std::isfinite(f.s_ddot) &&
                  std::isfinite(f.d) && std::isfinite(f.d_dot) && std::isfinite(f.d_ddot))
          << "t = " << t << " of " << stop.duration() << " s: s = " << f.s << ", d = " << f.d;
    }
  }
}

}  // namespace
}  // namespace asvp
