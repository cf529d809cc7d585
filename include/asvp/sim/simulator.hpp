#pragma once
/// @file simulator.hpp
/// A closed-loop highway simulator equivalent in behaviour to highway-env's "highway"
/// scenario: a straight multi-lane road, other vehicles driven by IDM + MOBIL with a P lateral
/// controller on a kinematic bicycle, spawning ahead of the ego, collision by rotated
/// rectangles. The ego is driven by an EgoController called once per planning period; the
/// simulator knows nothing of the planner.
///
///   asvp::sim::Simulator sim(config);            // spawns from config.seed
///   asvp::sim::run(sim, controller);             // until config.duration or a collision
///
/// Coordinates: the road runs along +x; lane 0 is the rightmost with its centre on y = 0, lane k
/// has its centre on y = k * lane_width (indices and y grow to the left).
/// A run is a pure function of the configuration (seed included) and of the controller.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "asvp/sim/kinematics.hpp"
#include "asvp/sim/traffic_models.hpp"

namespace asvp::sim {

/// What happens when the ego collides.
enum class CollisionPolicy : int {
  kStop = 0,     ///< The run ends at the first ego collision (highway-env ends the episode).
  kContinue = 1, ///< The collision is recorded and the run goes on (nobody is stopped by it).
};

/// Faults for robustness runs (docs/robustness.md): perception errors on what the ego sees and
/// two scripted hazards in the traffic. Everything is off by default. A run with faults is still
/// a pure function of the configuration: noise and drop-outs are drawn from (seed, planning
/// instant, vehicle id) by a counter-based hash, not from a running generator, so calling
/// snapshot() more or less often changes nothing.
struct FaultInjection {
  // --- perception (SimSnapshot::agents only; the ego's own state stays exact)
  double position_noise = 0.0; ///< Std dev of the perceived x of other vehicles [m].
  double lateral_noise = 0.0;  ///< Std dev of the perceived y [m].
  double speed_noise = 0.0;    ///< Std dev of the perceived speed (clamped at 0) [m/s].
  double heading_noise = 0.0;  ///< Std dev of the perceived heading [rad].
  /// Chance, per vehicle and planning instant, that a drop-out starts: the vehicle is missing
  /// from the snapshots of that instant and the next drop_cycles - 1 ones [-], in [0, 1].
  double drop_probability = 0.0;
  int drop_cycles = 3;         ///< Planning instants a drop-out lasts (>= 1).
  std::uint64_t seed = 0;      ///< Seed of the noise and drop-out draws.

  // --- scripted hazards
  /// When a cut-in vehicle appears (< 0: never) [s]. It is placed in the lane left of the ego
  /// (right when that does not exist or is occupied there; the ego lane on a one-lane road),
  /// cut_in_gap ahead of the ego's front bumper, and steers into the ego lane at once; MOBIL
  /// does not abort its lane change. A lane is occupied there when a vehicle in it (or heading
  /// into it) is less than 2 m ahead of the new vehicle, or less than 2 m plus dv^2 / (2
  /// idm.b_comfort) behind it (dv: how much faster that follower is). When both neighbour
  /// lanes are occupied, the cut-in waits for the first step at which one is free
  /// (FaultEvents::cut_in_at is then later than cut_in_time).
  double cut_in_time = -1.0;
  double cut_in_gap = 9.0;           ///< Ego front bumper to its rear bumper [m] (>= 0).
  double cut_in_speed_offset = -2.0; ///< Its speed minus the ego's (clamped at 0) [m/s].
  /// When the ego's leader (nearest vehicle ahead in the ego lane) starts braking (< 0: never)
  /// [s]. It brakes at brake_decel to a stop and stays there; not clipped by idm.accel_limit.
  double brake_time = -1.0;
  double brake_decel = 6.0;    ///< [m/s^2] (> 0).

  /// True when any fault is switched on.
  [[nodiscard]] bool active() const;
  /// First unusable field and why, or nullopt.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// What the scripted hazards of FaultInjection did in a run.
struct FaultEvents {
  int cut_in_id = -1;        ///< Id of the cut-in vehicle, -1 = not (yet) placed.
  double cut_in_at = 0.0;    ///< When it was placed [s].
  int cut_in_lane = -1;      ///< Lane it was placed in.
  int braking_id = -1;       ///< Id of the braking leader, -1 = none (yet, or no leader).
  double braking_at = 0.0;   ///< When it started braking [s].
  bool brake_missed = false; ///< brake_time passed without a leader in the ego lane.
};

/// Everything that defines a simulated run. Defaults: highway-env's highway scenario as the
/// paper used it (4 lanes of 4 m, 50 vehicles, density 0.5, limit 20 m/s, ego at 15 m/s,
/// 5 Hz simulation and planning, 480 s).
struct SimConfig {
  // --- road
  int lanes = 4;             ///< Number of lanes (>= 1).
  double lane_width = 4.0;   ///< [m]
  double speed_limit = 20.0; ///< Road speed limit [m/s]; other vehicles start at 0.7..0.8 of it.

  // --- traffic
  int vehicles = 50;            ///< Other vehicles (>= 0).
  double density = 0.5;         ///< highway-env's vehicles_density (> 0); spacing scales by 1/density.
  double vehicle_length = 5.0;  ///< Other vehicles' footprint length [m] (also their wheelbase).
  double vehicle_width = 2.0;   ///< [m]
  double speed_factor_min = 0.7; ///< Initial speed ~ U(min, max) x speed_limit [-].
  double speed_factor_max = 0.8; ///< [-]
  /// Other vehicles' maximum speed, highway-env's Vehicle.MAX_SPEED (default 40, its value)
  /// [m/s] (> 0). Above it a vehicle's acceleration is capped at 1/s x (max - speed), as
  /// highway-env clips actions; spawn speeds and IDM target speeds are not changed. The paper's
  /// closed-loop run states 15 ("that of other agents is set to 15 m/s").
  double traffic_max_speed = 40.0;
  IdmParams idm;                ///< Longitudinal model of the other vehicles.
  MobilParams mobil;            ///< Lane-change model of the other vehicles.
  LateralControlParams lateral; ///< Steering controller of the other vehicles (and ego limit).
  /// A vehicle counts as in a lane (for leaders and followers) when its centre is within
  /// half a lane width plus this of the lane centre [m] (so a vehicle changing lanes is in both).
  double lane_margin = 1.0;
  /// Lane changes are only considered at speeds of at least this [m/s].
  double lane_change_min_speed = 1.0;

  // --- ego
  double ego_speed = 15.0;   ///< Initial ego speed [m/s].
  double ego_spacing = 2.0;  ///< highway-env's ego_spacing: spacing factor of the ego's spawn [-].
  int ego_lane = -1;         ///< Initial ego lane, -1 = drawn uniformly.
  double ego_length = 5.0;   ///< Ego footprint [m].
  double ego_width = 2.0;    ///< [m]
  BicycleGeometry ego_geometry{5.0, 2.5}; ///< Ego wheelbase and centre position between the axles.
  /// The ego's desired speed when other vehicles evaluate it with the IDM (MOBIL) [m/s];
  /// <= 0 = the speed limit.
  double ego_idm_target_speed = 0.0;

  // --- time
  double sim_hz = 5.0;     ///< Simulation steps per second (> 0).
  double plan_hz = 5.0;    ///< Controller calls per second; sim_hz / plan_hz must be an integer.
  double duration = 480.0; ///< Simulated time [s].

  // --- perception (what SimSnapshot::agents holds)
  double perception_range = 100.0; ///< Vehicles with |x - x_ego| above this are not seen [m].
  /// True (default): vehicles behind the ego are seen like those ahead. False: vehicles more
  /// than `hidden_behind` behind the ego centre are not seen (the paper's simulator).
  bool see_behind = true;
  double hidden_behind = 10.0; ///< [m]

  CollisionPolicy collision_policy = CollisionPolicy::kStop; ///< See CollisionPolicy.
  std::uint64_t seed = 0;      ///< Seed of spawning and of the per-vehicle behaviour draws.
  FaultInjection faults;       ///< Perception faults and scripted hazards (off by default).

  /// Simulation steps per planning period (sim_hz / plan_hz, rounded).
  [[nodiscard]] int steps_per_plan() const;
  /// Total simulation steps (duration * sim_hz, rounded).
  [[nodiscard]] long total_steps() const;
  /// Simulation steps per MOBIL decision period (>= 1).
  [[nodiscard]] int decision_steps() const;
  /// Centre y of lane k [m].
  [[nodiscard]] double lane_centre(int lane) const { return lane * lane_width; }
  /// Index of the lane whose centre is nearest to y (clamped to the road).
  [[nodiscard]] int nearest_lane(double y) const;
  /// First unusable field and why, or nullopt.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// One simulated vehicle (index 0 of Simulator::vehicles() is the ego).
struct SimVehicle {
  int id = 0;                  ///< 0 = the ego, others 1, 2, ... in spawn order.
  VehicleState state;          ///< Current state.
  double length = 5.0;         ///< [m]
  double width = 2.0;          ///< [m]
  BicycleGeometry geometry;    ///< Bicycle geometry.
  int lane = 0;                ///< Lane whose centre is nearest to the centre.
  int target_lane = 0;         ///< Lane it steers to (the ego: as its controller reports).
  double target_speed = 0.0;   ///< IDM desired speed (= initial speed for others) [m/s].
  double delta = 4.0;          ///< IDM exponent [-].
  int decision_phase = 0;      ///< MOBIL decides at steps with (step + phase) % period == 0.
  bool crashed = false;        ///< Other vehicles that collided brake to a stop, steering 0.
  /// > 0: brakes at this to a stop, ignoring the IDM (FaultInjection::brake_time) [m/s^2].
  double forced_decel = 0.0;
  /// True: keeps target_lane, no MOBIL decision or abort (FaultInjection's cut-in vehicle).
  bool keep_target_lane = false;
};

/// The initial vehicles as highway-env places them, ego first (id 0). Draws from
/// Rng(config.seed), in this order: ego lane (when config.ego_lane < 0), ego spacing factor,
/// then per other vehicle: lane, speed factor, spacing factor, delta, decision phase.
///  - offset(v, spacing) = spacing * (12 + v) * exp(-5/40 * lanes);
///  - the ego at x = 3 offset + offset * U(0.9, 1.1), offset with (ego_speed, ego_spacing);
///  - each other vehicle in a uniformly drawn lane at x = (largest x so far, any lane) +
///    offset(v, 1 / density) * U(0.9, 1.1), speed v ~ U(0.7, 0.8) x speed_limit, IDM target
///    speed = v, delta ~ U(3.5, 4.5); all on their lane centre, heading 0.
/// @pre config.validate() is nullopt.
[[nodiscard]] std::vector<SimVehicle> spawn_vehicles(const SimConfig& config);

/// A vehicle as the ego perceives it.
struct PerceivedVehicle {
  int id = 0;           ///< SimVehicle::id.
  VehicleState state;   ///< Exact state (noisy only with SimConfig::faults).
  double length = 5.0;  ///< [m]
  double width = 2.0;   ///< [m]
  int lane = 0;         ///< Nearest lane.
};

/// What an EgoController gets at a planning instant.
struct SimSnapshot {
  long step = 0;             ///< Simulation step index.
  double time = 0.0;         ///< step / sim_hz [s].
  int lanes = 4;             ///< Road: lane count.
  double lane_width = 4.0;   ///< [m]
  double speed_limit = 20.0; ///< [m/s]
  double plan_period = 0.2;  ///< Time until the next controller call [s].
  double sim_dt = 0.2;       ///< Simulation step [s].
  PerceivedVehicle ego;      ///< The ego.
  std::vector<PerceivedVehicle> agents; ///< Perceived others, in id order.
  // The field of view `agents` was taken from (SimConfig's perception settings), so that a
  // tracker can tell a vehicle that left it from one that was missed (dropped) inside it.
  double perception_range = 100.0; ///< Vehicles with |x - x_ego| above this are not seen [m].
  bool see_behind = true;          ///< False: vehicles more than hidden_behind behind are not seen.
  double hidden_behind = 10.0;     ///< [m]
};

/// What the ego does during the planning period that starts now.
struct EgoCommand {
  double accel = 0.0;    ///< Acceleration held over the period [m/s^2].
  double steering = 0.0; ///< Front-wheel angle held over the period (clipped to the limit) [rad].
  /// Perfect tracking: the ego's states after each of the period's simulation steps (entry j =
  /// after step j+1). While entries remain, the ego is placed on them instead of integrating
  /// (accel, steering).
  std::vector<VehicleState> placed;
  /// The lane the ego is heading to, for other vehicles' lane-change abort rule; -1 = its lane.
  int target_lane = -1;
};

/// The interface a planner is plugged in through.
class EgoController {
public:
  virtual ~EgoController() = default;
  /// Called at every planning instant (step 0, steps_per_plan, ...).
  [[nodiscard]] virtual EgoCommand control(const SimSnapshot& snapshot) = 0;
};

/// A new contact between two vehicles.
struct CollisionEvent {
  long step = 0;     ///< Step after which the footprints first overlapped (0 = at the start).
  double time = 0.0; ///< [s]
  int a = 0;         ///< Vehicle id (the smaller; 0 = ego).
  int b = 0;         ///< Vehicle id.
};

/// The simulator.
class Simulator {
public:
  /// Validates the configuration (std::invalid_argument with the field) and spawns.
  explicit Simulator(SimConfig config);
  /// A scripted scene instead of spawning: `vehicles` (the ego first, ids unique) as given;
  /// config.vehicles and config.seed are not used. std::invalid_argument when empty.
  Simulator(SimConfig config, std::vector<SimVehicle> vehicles);

  [[nodiscard]] const SimConfig& config() const { return config_; }
  [[nodiscard]] long step_index() const { return step_; }       ///< Steps done.
  [[nodiscard]] double time() const;                             ///< step_index / sim_hz [s].
  [[nodiscard]] double dt() const { return 1.0 / config_.sim_hz; } ///< [s]
  [[nodiscard]] const std::vector<SimVehicle>& vehicles() const { return vehicles_; }
  [[nodiscard]] const SimVehicle& ego() const { return vehicles_.front(); }

  /// True when the controller is due (every steps_per_plan steps, from step 0).
  [[nodiscard]] bool planning_instant() const;
  /// True when the duration is reached, or the ego collided under CollisionPolicy::kStop.
  [[nodiscard]] bool done() const;

  /// What the ego perceives now.
  [[nodiscard]] SimSnapshot snapshot() const;
  /// Sets the ego command for the planning period starting now.
  void command(EgoCommand command);
  /// Advances one step: other vehicles decide (from the state at the start of the step), all
  /// vehicles move, lanes update, collisions are detected.
  void step();

  /// Every collision so far (ego and others), in order.
  [[nodiscard]] const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  /// Collisions involving the ego so far.
  [[nodiscard]] int ego_collisions() const { return ego_collisions_; }
  /// What SimConfig::faults' scripted hazards did so far.
  [[nodiscard]] const FaultEvents& fault_events() const { return fault_events_; }

private:
  struct Neighbours {
    int front = -1; ///< Index into vehicles_.
    int rear = -1;
  };
  [[nodiscard]] Neighbours neighbours(int self, int lane) const;
  [[nodiscard]] IdmVehicle idm_view(int index) const;
  [[nodiscard]] double idm_behind(int follower, int leader) const;
  void decide_lane(int index, const std::vector<int>& previous_targets);
  [[nodiscard]] double npc_acceleration(int index) const;
  void detect_collisions();
  void apply_scripted_faults();  // places the cut-in vehicle, starts the leader braking
  [[nodiscard]] bool perceived(const SimVehicle& v, PerceivedVehicle& out) const;  // faults applied

  SimConfig config_;
  std::vector<SimVehicle> vehicles_;
  EgoCommand command_;
  int command_step_ = 0;  // steps of the current command already done
  long step_ = 0;
  std::vector<CollisionEvent> collisions_;
  std::vector<std::pair<int, int>> contacts_;  // pairs (indices) overlapping after the last step
  int ego_collisions_ = 0;
  FaultEvents fault_events_;
  bool cut_in_done_ = false;
  bool brake_done_ = false;
};

/// Drives `sim` until done(): at every planning instant the controller is asked, then the
/// simulator steps; `after_step` (if set) is called after every step.
void run(Simulator& sim, EgoController& controller,
         const std::function<void(const Simulator&)>& after_step = {});

}  // namespace asvp::sim
