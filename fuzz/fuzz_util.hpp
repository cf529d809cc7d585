#pragma once
// Shared helpers of the fuzz targets: a byte decoder, the bounded random planning input the
// planner target decodes from bytes, and the checks of the planner's documented contract that
// every target applies to a PlanResult. A broken check prints what failed and aborts, so
// libFuzzer (and the regression replay) report it as a crash.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "asvp/planner.hpp"

namespace asvp::fuzz {

/// Prints the failed contract and aborts (a crash for libFuzzer and for the replay).
[[noreturn]] inline void violated(const std::string& what) {
  std::fprintf(stderr, "fuzz contract violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Reads values from the fuzzer's bytes; past the end every read returns zero bits.
class ByteReader {
public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  [[nodiscard]] bool empty() const { return pos_ >= size_; }
  [[nodiscard]] std::size_t remaining() const { return pos_ < size_ ? size_ - pos_ : 0; }

  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() {
    const auto hi = static_cast<std::uint16_t>(u8());
    return static_cast<std::uint16_t>((hi << 8) | u8());
  }
  /// A value in [0, n) (n >= 1).
  int pick(int n) { return n <= 1 ? 0 : static_cast<int>(u16() % static_cast<unsigned>(n)); }
  /// An integer in [lo, hi].
  int integer(int lo, int hi) { return lo + pick(hi - lo + 1); }
  bool flag(int percent) { return u8() % 100 < percent; }
  /// Uniform in [lo, hi] with 16-bit resolution.
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(u16()) / 65535.0); }

  /// Mostly uniform in [lo, hi]; about one draw in 32 is a hostile special value (NaN,
  /// infinities, zero, negative, huge, tiny).
  double number(double lo, double hi) {
    const std::uint8_t sel = u8();
    if (sel < 248) return uniform(lo, hi);
    switch (sel) {
      case 248: return std::numeric_limits<double>::quiet_NaN();
      case 249: return std::numeric_limits<double>::infinity();
      case 250: return -std::numeric_limits<double>::infinity();
      case 251: return 0.0;
      case 252: return -hi;
      case 253: return 1e300;
      case 254: return -1e300;
      default: return 1e-300;
    }
  }

  /// The rest of the bytes as text.
  std::string_view rest() {
    const std::size_t start = pos_ < size_ ? pos_ : size_;
    pos_ = size_;
    return {reinterpret_cast<const char*>(data_) + start, size_ - start};
  }

private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Parameters: the defaults with some fields replaced. Values stay in plausible ranges, with
/// an occasional hostile special (which validate() must reject) from ByteReader::number.
/// verification_dt stays >= 0.01 s: smaller values make a cycle arbitrarily slow (see
/// docs/robustness.md), which would only measure the sampling loop.
inline PlannerParams decode_params(ByteReader& r) {
  PlannerParams p;
  if (!r.flag(60)) return p;
  struct Field {
    double PlannerParams::*member;
    double lo, hi;
  };
  static const Field fields[] = {
      {&PlannerParams::v_min, 0.0, 5.0},          {&PlannerParams::v_max, 5.0, 40.0},
      {&PlannerParams::a_s_max, 0.5, 8.0},        {&PlannerParams::j_s_max, 0.5, 10.0},
      {&PlannerParams::v_d_max, 0.3, 4.0},        {&PlannerParams::a_d_max, 0.3, 4.0},
      {&PlannerParams::j_d_max, 0.3, 6.0},        {&PlannerParams::curvature_max, 0.01, 0.5},
      {&PlannerParams::response_time, 0.0, 3.0},  {&PlannerParams::w_front, 0.0, 1.0},
      {&PlannerParams::w_rear, 0.0, 1.0},         {&PlannerParams::safety_buffer, 0.0, 5.0},
      {&PlannerParams::w_jerk, 0.0, 10.0},        {&PlannerParams::w_end_pos, 0.0, 50.0},
      {&PlannerParams::w_end_vel, 0.0, 50.0},     {&PlannerParams::w_lat_vel, 0.0, 10.0},
      {&PlannerParams::w_lon_acc, 0.0, 10.0},     {&PlannerParams::hessian_regularizer, 1e-9, 1e-3},
      {&PlannerParams::lane_change_cost_cutoff, 0.0, 2.0},
      {&PlannerParams::lane_change_penalty, 0.0, 2.0},
      {&PlannerParams::missing_layer_cost, 0.0, 2.0},
      {&PlannerParams::agent_range, 10.0, 300.0}, {&PlannerParams::ego_length, 1.0, 20.0},
      {&PlannerParams::ego_width, 0.5, 4.0},      {&PlannerParams::wheelbase, 1.0, 8.0},
      {&PlannerParams::lane_overlap_min, 0.0, 1.5},
      {&PlannerParams::verification_dt, 0.01, 0.5},
      {&PlannerParams::progress_cost_margin, 0.0, 2.0},
  };
  const int changes = r.integer(1, 6);
  for (int k = 0; k < changes; ++k) {
    const Field& f = fields[r.pick(static_cast<int>(std::size(fields)))];
    p.*f.member = r.number(f.lo, f.hi);
  }
  switch (r.pick(6)) {
    case 0: {  // n increasing layers over a horizon of 1..8 s
      const int n = r.integer(1, 12);
      std::vector<double> knots{0.0};
      for (int i = 0; i < n; ++i) knots.push_back(knots.back() + r.uniform(0.1, 1.5));
      p.time_knots = knots;
      break;
    }
    case 1: p.time_knots = {0.0, r.number(0.5, 8.0)}; break;          // one layer, maybe hostile
    case 2: p.time_knots = {0.0, 1.0, r.number(0.0, 2.0), 3.0}; break; // maybe not increasing
    case 3: p.uniform_layers = true; break;
    default: break;
  }
  if (r.flag(10)) p.min_layers = r.integer(-1, 9);
  if (r.flag(10)) p.tail_removal = false;
  if (r.flag(10)) p.lateral_reachability = false;
  if (r.flag(10)) p.objective = static_cast<ObjectiveMode>(r.integer(0, 3));
  if (r.flag(10)) p.lateral_target = static_cast<LateralTarget>(r.integer(0, 2));
  if (r.flag(10)) p.front_agent = static_cast<FrontAgentMode>(r.integer(0, 2));
  if (r.flag(5)) p.qp_backend = QpBackend::kClp;
  return p;
}

/// Fields added after the seed corpus was made (the braking reserve, the emergency stop, the
/// agents' lateral and braking prediction, the curvature check's speed, the overhangs, the
/// verification tolerance, the agents' accelerations), read from the bytes after the agents
/// so that every input of fuzz/corpus decodes as it did before. Nothing is read when the bytes
/// are used up (a used-up reader returns zero bits, which would read as "change everything").
inline void decode_late_fields(ByteReader& r, PlannerParams& p, std::vector<Agent>& agents) {
  if (r.empty()) return;
  const std::uint8_t mask = r.u8();
  if ((mask & 1U) != 0) p.braking_reserve = !p.braking_reserve;
  if ((mask & 2U) != 0) {
    p.emergency_decel = r.number(0.1, 12.0);
    p.emergency_jerk = r.number(0.1, 20.0);
  }
  if ((mask & 4U) != 0) {
    p.lateral_prediction_time = r.number(0.0, 8.0);
    p.lateral_prediction_min_speed = r.number(0.0, 3.0);
  }
  if ((mask & 8U) != 0) p.curvature_check_min_speed = r.number(0.0, 10.0);
  if ((mask & 16U) != 0) {
    p.front_overhang = r.number(0.0, 4.0);
    p.rear_overhang = r.number(0.0, 4.0);
  }
  if ((mask & 32U) != 0) p.verification_tolerance = r.number(1e-9, 1e-2);
  if ((mask & 64U) != 0) {
    p.braking_prediction = !p.braking_prediction;
    p.braking_prediction_min_decel = r.number(0.0, 8.0);
  }
  if ((mask & 128U) != 0) {
    for (Agent& a : agents) {
      if (r.empty()) break;
      a.accel = r.number(-12.0, 4.0);
    }
  }
  // Fields added after the mask above was full: a second mask from the bytes that remain
  // after the first one's fields (a stored input that ended there decodes as before).
  if (r.empty()) return;
  const std::uint8_t more = r.u8();
  if ((more & 1U) != 0) p.standstill_gap = r.number(0.0, 4.0);
  if ((more & 2U) != 0) {
    p.standstill_margin = r.number(0.0, 4.0);
    p.standstill_speed = r.number(0.0, 5.0);
  }
  if ((more & 4U) != 0) p.pass_side_agents = !p.pass_side_agents;
  if ((more & 8U) != 0) p.side_agent_clearance = r.number(0.0, 2.0);
  if ((more & 16U) != 0) p.lateral_speed_ratio = r.number(0.0, 2.0);
  if ((more & 32U) != 0) p.tie_break_by_progress = !p.tie_break_by_progress;
  if ((more & 64U) != 0) p.low_speed_lateral_bounds = !p.low_speed_lateral_bounds;
  if ((more & 128U) != 0) p.reserve_fine_layers = !p.reserve_fine_layers;
}

/// Lanes offset to the left of a base polyline by k * width (k = 0..lanes-1), neighbours linked.
inline Road offset_road(const std::vector<Vec2>& base, int lanes, double width) {
  Road road;
  for (int k = 0; k < lanes; ++k) {
    Lane lane;
    lane.id = k;
    for (std::size_t i = 0; i < base.size(); ++i) {
      const Vec2 a = base[i == 0 ? 0 : i - 1];
      const Vec2 b = base[i + 1 < base.size() ? i + 1 : i];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      const double nx = len > 0.0 ? -(b.y - a.y) / len : 0.0;
      const double ny = len > 0.0 ? (b.x - a.x) / len : 1.0;
      lane.centre.push_back({base[i].x + k * width * nx, base[i].y + k * width * ny});
    }
    lane.width = {width};
    lane.right = k > 0 ? k - 1 : -1;
    lane.left = k + 1 < lanes ? k + 1 : -1;
    road.lanes.push_back(std::move(lane));
  }
  return road;
}

/// The road: straight, curved (a polyline of random headings), arbitrary raw polylines, or a
/// straight road with one corruption (missing points, repeated point, NaN, bad widths, bad links).
inline Road decode_road(ByteReader& r) {
  const int mode = r.pick(4);
  const int lanes = r.integer(1, 5);
  const double width = r.uniform(2.5, 5.0);
  if (mode == 1) {
    std::vector<Vec2> base{{-200.0, 0.0}};
    double heading = r.uniform(-0.3, 0.3);
    const int segments = r.integer(1, 40);
    for (int i = 0; i < segments; ++i) {
      heading += r.uniform(-0.25, 0.25);
      const double len = r.flag(3) ? 0.0 : r.uniform(1.0, 60.0);
      base.push_back({base.back().x + len * std::cos(heading), base.back().y + len * std::sin(heading)});
    }
    return offset_road(base, lanes, width);
  }
  if (mode == 2) {
    Road road;
    for (int k = 0; k < lanes; ++k) {
      Lane lane;
      lane.id = k;
      const int points = r.integer(0, 8);
      for (int i = 0; i < points; ++i) lane.centre.push_back({r.number(-300.0, 600.0), r.number(-30.0, 30.0)});
      const int widths = r.flag(80) ? 1 : r.integer(0, 9);
      for (int i = 0; i < widths; ++i) lane.width.push_back(r.number(0.5, 6.0));
      lane.left = r.integer(-2, lanes);
      lane.right = r.integer(-2, lanes);
      road.lanes.push_back(std::move(lane));
    }
    return road;
  }
  Road road = Road::straight(lanes, width, r.uniform(-1000.0, -100.0), r.uniform(200.0, 3000.0));
  if (mode == 3) {
    Lane& lane = road.lanes[static_cast<std::size_t>(r.pick(lanes))];
    switch (r.pick(6)) {
      case 0: lane.centre.resize(static_cast<std::size_t>(r.pick(2))); break;
      case 1: lane.centre.insert(lane.centre.begin() + 1, lane.centre.front()); break;
      case 2: lane.centre.back().y = r.number(-5.0, 5.0); lane.centre.back().x = r.number(-5.0, 5.0); break;
      case 3: lane.width = {r.number(-1.0, 4.0)}; break;
      case 4: lane.width.assign(static_cast<std::size_t>(r.integer(0, 4)), width); break;
      default: lane.left = r.integer(-3, lanes + 1); break;
    }
  }
  return road;
}

/// The whole decoded input: road, ego near a lane (Cartesian or Frenet), agents around it.
struct DecodedInput {
  PlanningInput input;
  PlannerParams params;
};

inline DecodedInput decode_planning_input(ByteReader& r) {
  DecodedInput out;
  out.params = decode_params(r);
  PlanningInput& in = out.input;
  in.road = decode_road(r);
  const int lane_count = static_cast<int>(in.road.lanes.size());
  const bool road_ok = !in.road.validate().has_value();

  // The ego: a Frenet state on a lane, converted to Cartesian unless kept as Frenet.
  const int lane = r.pick(lane_count);
  FrenetState f;
  f.s = r.number(0.0, 400.0);
  f.s_dot = r.number(-3.0, 40.0);
  f.s_ddot = r.number(-8.0, 8.0);
  f.d = r.number(-4.0, 4.0);
  f.d_dot = r.number(-4.0, 4.0);
  f.d_ddot = r.number(-4.0, 4.0);
  std::shared_ptr<const ReferenceLine> ref;
  if (road_ok) ref = std::make_shared<const ReferenceLine>(in.road.lanes[static_cast<std::size_t>(lane)].centre);
  const int ego_mode = r.pick(4);
  if (ego_mode == 0 || !ref) {
    in.ego.frenet = f;
    in.ego.lane = r.flag(90) ? lane : r.integer(-2, lane_count);
  } else {
    const auto c = ref->to_cartesian(f);
    in.ego.cartesian = c ? *c : CartesianState{f.s, f.d, 0.0, f.s_dot, f.s_ddot, 0.0};
    if (ego_mode == 2) in.ego.cartesian.heading += r.number(-0.8, 0.8);
    if (ego_mode == 3) in.ego.cartesian.curvature = r.number(-0.5, 0.5);
    in.ego.lane = r.flag(50) ? -1 : r.integer(-2, lane_count);
  }

  // Agents around the ego.
  const int count = r.flag(3) ? r.integer(0, 2000) : r.integer(0, 40);
  const int id_range = r.flag(10) ? 4 : 1 << 20;
  const double base_s = f.s;
  for (int i = 0; i < count && !r.empty(); ++i) {
    Agent a;
    a.id = r.pick(id_range);
    FrenetState af;
    af.s = base_s + r.number(-150.0, 150.0);
    af.d = r.number(-8.0, 8.0);
    const int agent_lane = r.pick(lane_count);
    std::optional<CartesianState> c;
    if (road_ok) {
      c = ReferenceLine(in.road.lanes[static_cast<std::size_t>(agent_lane)].centre).to_cartesian(af);
    }
    a.x = c ? c->x : af.s;
    a.y = c ? c->y : af.d;
    a.heading = (c ? c->heading : 0.0) + (r.flag(5) ? 3.14159 : r.number(-0.4, 0.4));
    a.speed = r.number(-1.0, 40.0);
    a.length = r.number(0.5, 20.0);
    a.width = r.number(0.5, 4.0);
    a.lane = r.flag(70) ? -1 : r.integer(-2, lane_count);
    in.agents.push_back(a);
  }
  if (r.flag(30)) in.desired_lane = r.integer(-2, lane_count + 1);
  decode_late_fields(r, out.params, in.agents);
  return out;
}

/// True when the status is documented to come without a trajectory.
inline bool no_trajectory_status(Status s) {
  return s == Status::kInvalidParams || s == Status::kInvalidEgo || s == Status::kInvalidRoad ||
         s == Status::kEgoOffReference;
}

/// The planner's contract (result.hpp, planner.hpp) on one result.
inline void check_result(const PlanResult& r) {
  bool known = false;
  for (Status s : all_statuses()) known = known || s == r.status;
  if (!known) violated("unknown status code " + std::to_string(static_cast<int>(r.status)));
  if (r.status == Status::kInternalError) violated("kInternalError: " + r.message);
  if (r.status != Status::kSuccess && r.message.empty()) {
    violated(std::string("status ") + to_string(r.status) + " without a message");
  }
  if (no_trajectory_status(r.status) == r.has_trajectory()) {
    violated(std::string("status ") + to_string(r.status) +
             (r.has_trajectory() ? " with" : " without") + " a trajectory: " + r.message);
  }
  if (r.status == Status::kSuccess && r.fallback) violated("kSuccess flagged as fallback");
  if (r.status != Status::kSuccess && r.has_trajectory() && !r.fallback) {
    violated(std::string("status ") + to_string(r.status) + " with a trajectory not flagged as fallback");
  }
  if (!r.has_trajectory()) return;
  const Trajectory& t = r.trajectory;
  if (!std::isfinite(t.duration()) || !(t.duration() > 0.0)) {
    violated("trajectory duration " + std::to_string(t.duration()) + " (" + to_string(r.status) + ")");
  }
  for (int k = 0; k <= 20; ++k) {
    const double time = t.duration() * k / 20.0;
    const FrenetState f = t.frenet_at(time);
    const double v[6] = {f.s, f.s_dot, f.s_ddot, f.d, f.d_dot, f.d_ddot};
    for (double x : v) {
      if (!std::isfinite(x)) {
        violated("non-finite trajectory value at t = " + std::to_string(time) + " (" +
                 to_string(r.status) + ": " + r.message + ")");
      }
    }
  }
  if (r.status == Status::kSuccess) {
    const FrenetState f0 = t.frenet_at(0.0);
    const double tol = 1e-5 * std::max(1.0, std::abs(r.scene.ego.s_dot));
    if (!(std::abs(f0.s_dot - r.scene.ego.s_dot) <= tol) || !(std::abs(f0.d - r.scene.ego.d) <= 1e-5 * std::max(1.0, std::abs(r.scene.ego.d)))) {
      violated("successful trajectory does not start at the ego state");
    }
  }
}

/// Plans twice with the same planner: both results satisfy the contract and are identical
/// (planner.hpp: the same input gives the same result, bit for bit).
inline void plan_and_check(const PlanningInput& input, const PlannerParams& params) {
  Planner planner(params);
  const PlanResult a = planner.plan(input);
  check_result(a);
  const PlanResult b = planner.plan(input);
  if (a.status != b.status || a.message != b.message || a.has_trajectory() != b.has_trajectory()) {
    violated("second plan() of the same input differs: " + a.message + " / " + b.message);
  }
  if (a.has_trajectory()) {
    if (a.trajectory.s().control_points() != b.trajectory.s().control_points() ||
        a.trajectory.d().control_points() != b.trajectory.d().control_points()) {
      violated("second plan() of the same input gives another trajectory");
    }
  }
}

}  // namespace asvp::fuzz
