"""Driving highway-env's ego vehicle with the asvp planner.

Written against highway-env's public objects only (versions 1.8 to 1.10, the gymnasium API);
highway-env itself is never imported here, so this module works on any object that exposes the
same attributes:

- the road: ``env.unwrapped.road`` with ``road.vehicles`` and ``road.network``;
- a vehicle: ``position`` (numpy array [x, y]), ``heading`` [rad], ``speed`` [m/s], ``LENGTH``,
  ``WIDTH`` [m], ``lane_index`` = (from, to, id); optionally ``action`` (the dict
  {"acceleration", "steering"} that highway-env's Vehicle keeps) and ``on_state_update()``;
- the network: ``get_lane(lane_index)`` and ``all_side_lanes(lane_index)`` (or, failing that,
  ``graph[from][to]``, the list of the segment's lanes);
- a lane: ``position(s, d)``, ``local_coordinates(position) -> (s, d)``, ``heading_at(s)``,
  ``width_at(s)``.

Conventions. highway-env draws its y axis downwards: travelling along +x, +y is to the *right*,
a positive heading turns right, lane id 0 is the leftmost lane of a straight highway and a lane's
lateral coordinate grows to the right. asvp's frame has y (and d) to the left and indexes lanes
from the right. The adapter mirrors the plane, (x, y) -> (x, -y), heading -> -heading,
curvature -> -curvature, and numbers the lanes of the ego's road segment from the right:
asvp lane k = highway-env lane id (n - 1 - k). Behaviour LEFT is therefore a change towards
highway-env's lane id - 1, as it looks on screen.

Typical use (ContinuousAction, 5 Hz policy)::

    planner = asvp.Planner(planner_params(env.unwrapped.vehicle))
    result = plan_from_road(planner, env.unwrapped.road, env.unwrapped.vehicle)
    obs, reward, terminated, truncated, info = env.step(to_action(result, env.unwrapped.vehicle))
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional, Sequence, Tuple

import numpy as np

from . import _asvp as _core

#: highway-env's ContinuousAction defaults.
DEFAULT_ACCELERATION_RANGE: Tuple[float, float] = (-5.0, 5.0)
DEFAULT_STEERING_RANGE: Tuple[float, float] = (-math.pi / 4.0, math.pi / 4.0)
#: Where the command is read from the plan (the paper: 0.2 s).
FEEDFORWARD_TIME = 0.2

__all__ = [
    "DEFAULT_ACCELERATION_RANGE",
    "DEFAULT_STEERING_RANGE",
    "FEEDFORWARD_TIME",
    "RoadMapping",
    "to_asvp_point",
    "from_asvp_point",
    "to_asvp_heading",
    "from_asvp_heading",
    "planner_params",
    "build_input",
    "plan_from_road",
    "command",
    "normalize_action",
    "to_action",
    "impose_plan",
    "PlannerDriver",
]


# ----------------------------------------------------------------------------- frames


def to_asvp_point(position: Sequence[float]) -> Tuple[float, float]:
    """highway-env (x, y) -> asvp (x, -y) [m]."""
    return float(position[0]), -float(position[1])


def from_asvp_point(x: float, y: float) -> np.ndarray:
    """asvp (x, y) -> highway-env position array [x, -y] [m]."""
    return np.array([float(x), -float(y)], dtype=float)


def _wrap(angle: float) -> float:
    return _core.wrap_angle(angle)


def to_asvp_heading(heading: float) -> float:
    """highway-env heading -> asvp heading (mirrored, wrapped to (-pi, pi]) [rad]."""
    return _wrap(-float(heading))


def from_asvp_heading(heading: float) -> float:
    """asvp heading -> highway-env heading [rad]."""
    return _wrap(-float(heading))


def _highway_bicycle_curvature(steering: float, length: float) -> Tuple[float, float]:
    """Path curvature of the centre of highway-env's kinematic bicycle (centre midway between
    axles LENGTH apart): beta = atan(tan(delta) / 2), curvature = sin(beta) / (LENGTH / 2),
    in highway-env's frame (positive = turning right on screen) [1/m]; returns (curvature, beta)."""
    beta = math.atan(0.5 * math.tan(steering))
    return 2.0 * math.sin(beta) / length, beta


# ----------------------------------------------------------------------------- road


@dataclass(frozen=True)
class RoadMapping:
    """How the lanes of the ego's road segment were numbered for the planner."""

    segment: Tuple[Any, Any]  #: (from, to) node names of highway-env's segment.
    lane_count: int           #: Lanes of the segment (= len(PlanningInput.road.lanes)).

    def to_asvp_lane(self, lane_id: int) -> int:
        """highway-env lane id -> asvp lane index (counted from the right)."""
        if not 0 <= lane_id < self.lane_count:
            raise ValueError(f"lane id {lane_id} is not a lane of segment {self.segment} "
                             f"({self.lane_count} lanes)")
        return self.lane_count - 1 - lane_id

    def to_highway_lane(self, lane: int) -> int:
        """asvp lane index -> highway-env lane id."""
        if not 0 <= lane < self.lane_count:
            raise ValueError(f"asvp lane {lane} is not a lane of segment {self.segment}")
        return self.lane_count - 1 - lane

    def lane_index(self, lane: int) -> Tuple[Any, Any, int]:
        """asvp lane index -> highway-env lane_index (from, to, id)."""
        return (self.segment[0], self.segment[1], self.to_highway_lane(lane))


def _segment_lanes(network, lane_index) -> list:
    """The lanes of the ego's segment, in highway-env id order."""
    if hasattr(network, "all_side_lanes"):
        return [network.get_lane(tuple(i)) for i in network.all_side_lanes(lane_index)]
    _from, _to, _ = lane_index
    return list(network.graph[_from][_to])


def planner_params(ego, base: Optional[_core.PlannerParams] = None) -> _core.PlannerParams:
    """`base` (default PlannerParams()) with the ego footprint and wheelbase of a highway-env
    vehicle: ego_length = LENGTH, ego_width = WIDTH, wheelbase = LENGTH (highway-env's bicycle
    has its axles LENGTH apart, its reference point midway)."""
    params = _core.PlannerParams() if base is None else base.__copy__()
    params.ego_length = float(ego.LENGTH)
    params.ego_width = float(ego.WIDTH)
    params.wheelbase = float(ego.LENGTH)
    return params


def _lane_centre(lane, s_begin: float, s_end: float, step: float):
    """Mirrored centre-line points and widths of a highway-env lane over [s_begin, s_end]. A lane
    whose heading does not change over the window (a straight lane) gives its two end points."""
    count = max(2, int(math.ceil((s_end - s_begin) / step)) + 1)
    ss = np.linspace(s_begin, s_end, count)
    headings = np.array([float(lane.heading_at(s)) for s in ss])
    if np.all(headings == headings[0]):
        ss = np.array([s_begin, s_end])
    points = np.array([to_asvp_point(lane.position(float(s), 0.0)) for s in ss], dtype=float)
    widths = [float(lane.width_at(float(s))) for s in ss]
    # A lane sampled before its start or past its end may repeat a point: drop duplicates.
    keep = [0]
    for i in range(1, len(points)):
        if np.any(points[i] != points[keep[-1]]):
            keep.append(i)
    return points[keep], [widths[i] for i in keep]


def build_input(road, ego, params: Optional[_core.PlannerParams] = None, *,
                desired_lane: Optional[int] = None, accel: Optional[float] = None,
                curvature: Optional[float] = None, behind: Optional[float] = None,
                ahead: Optional[float] = None, step: float = 2.0):
    """The planner input of one instant, and the lane numbering used.

    road, ego: highway-env's ``env.unwrapped.road`` and its ego vehicle
    (``env.unwrapped.vehicle``). params: the planner's parameters (for the look-around
    distances), default PlannerParams(). desired_lane: a highway-env lane id of the ego's
    segment, or None. accel [m/s^2] / curvature [1/m, highway-env frame]: the ego's current
    acceleration and path curvature; by default from ``ego.action`` when the vehicle has it
    (acceleration, and the curvature of highway-env's bicycle for its steering), else 0.
    behind / ahead [m]: the centre lines cover this much of the road behind / ahead of the ego
    (default: agent_range + 20 behind, max(agent_range, v_max * horizon) + 50 ahead). step [m]:
    sampling step of curved centre lines.

    Returns (asvp.PlanningInput, RoadMapping). Every other vehicle of ``road.vehicles`` within
    agent_range + 20 m of the ego becomes an Agent with id = its index in road.vehicles + 1 and
    lane -1 (the planner assigns lanes by overlap).
    """
    params = _core.PlannerParams() if params is None else params
    if not step > 0.0:
        raise ValueError("build_input: step must be > 0")
    network = road.network
    lane_index = tuple(ego.lane_index)
    lanes = _segment_lanes(network, lane_index)
    n = len(lanes)
    if n == 0:
        raise ValueError(f"build_input: segment {lane_index[:2]} has no lanes")
    mapping = RoadMapping(segment=(lane_index[0], lane_index[1]), lane_count=n)
    horizon = max(params.effective_knots()) if params.time_knots else 5.0
    behind = params.agent_range + 20.0 if behind is None else float(behind)
    ahead = max(params.agent_range, params.v_max * horizon) + 50.0 if ahead is None else float(ahead)

    position = np.asarray(ego.position, dtype=float)
    asvp_lanes = []
    for k in range(n):
        hw_lane = lanes[n - 1 - k]
        s0 = float(hw_lane.local_coordinates(position)[0])
        centre, widths = _lane_centre(hw_lane, s0 - behind, s0 + ahead, step)
        asvp_lanes.append(_core.Lane(id=n - 1 - k, centre=centre, width=widths,
                                     left=k + 1 if k + 1 < n else -1, right=k - 1 if k > 0 else -1))

    # The ego: the planner takes the motion of the centre, so its heading is the course
    # (heading + slip of highway-env's bicycle).
    length = float(ego.LENGTH)
    action = getattr(ego, "action", None)
    steering = float(action.get("steering", 0.0)) if isinstance(action, dict) else 0.0
    hw_curvature, beta = _highway_bicycle_curvature(steering, length)
    if curvature is not None:
        hw_curvature, beta = float(curvature), 0.0
    if accel is None:
        accel = float(action.get("acceleration", 0.0)) if isinstance(action, dict) else 0.0
    x, y = to_asvp_point(position)
    inp = _core.PlanningInput()
    inp.road = _core.Road(lanes=asvp_lanes)
    inp.ego = _core.EgoState(
        cartesian=_core.CartesianState(x=x, y=y, heading=to_asvp_heading(float(ego.heading) + beta),
                                       speed=float(ego.speed), accel=float(accel), curvature=-hw_curvature),
        lane=mapping.to_asvp_lane(int(lane_index[2])))

    agents = []
    reach = params.agent_range + 20.0
    for i, v in enumerate(road.vehicles):
        if v is ego:
            continue
        p = np.asarray(v.position, dtype=float)
        if float(np.hypot(*(p - position))) > reach:
            continue
        ax, ay = to_asvp_point(p)
        agents.append(_core.Agent(id=i + 1, x=ax, y=ay, heading=to_asvp_heading(float(v.heading)),
                                  speed=max(float(v.speed), 0.0), length=float(v.LENGTH),
                                  width=float(v.WIDTH), lane=-1))
    inp.agents = agents
    if desired_lane is not None:
        inp.desired_lane = mapping.to_asvp_lane(int(desired_lane))
    return inp, mapping


def plan_from_road(planner: _core.Planner, road, ego, **kwargs) -> _core.PlanResult:
    """Plans one cycle for highway-env's ego on `road` (see build_input() for the keyword
    arguments). The result is in asvp's frame; to_action() and impose_plan() convert back.
    PlanResult.target_lane is an asvp lane index: RoadMapping.to_highway_lane() (from
    build_input) gives highway-env's id."""
    inp, _ = build_input(road, ego, planner.params, **kwargs)
    return planner.plan(inp)


# ----------------------------------------------------------------------------- actions


def _wheelbase(ego, wheelbase: Optional[float]) -> float:
    if wheelbase is not None:
        return float(wheelbase)
    if ego is not None and hasattr(ego, "LENGTH"):
        return float(ego.LENGTH)
    return 5.0


def command(result: _core.PlanResult, ego=None, *, time: float = FEEDFORWARD_TIME,
            wheelbase: Optional[float] = None, no_trajectory_accel: float = -2.0) -> Tuple[float, float]:
    """(acceleration [m/s^2], steering [rad]) in highway-env's frame, not normalised: the plan's
    acceleration and steering = atan(wheelbase * curvature) at `time` (the paper's
    feed-forward at 0.2 s), the steering's sign flipped into highway-env's frame (positive =
    right). wheelbase: default ego.LENGTH (highway-env's bicycle). Without a trajectory (the
    planner rejected its input): (no_trajectory_accel, 0); where the plan has no Cartesian
    state: (s_ddot, 0)."""
    if not result.has_trajectory():
        return float(no_trajectory_accel), 0.0
    traj = result.trajectory
    p = traj.at(min(float(time), traj.duration))
    if not p.cartesian_valid:
        return float(p.s_ddot), 0.0
    steering_left = math.atan(_wheelbase(ego, wheelbase) * p.curvature)
    return float(p.accel), -steering_left


def normalize_action(acceleration: float, steering: float, *,
                     acceleration_range: Sequence[float] = DEFAULT_ACCELERATION_RANGE,
                     steering_range: Sequence[float] = DEFAULT_STEERING_RANGE,
                     clip: bool = True) -> Tuple[float, float]:
    """Maps physical values to ContinuousAction's [-1, 1] (the inverse of highway-env's
    lmap(action, [-1, 1], range)), clipped to [-1, 1] unless clip is False."""
    def scale(value, lo_hi):
        lo, hi = float(lo_hi[0]), float(lo_hi[1])
        if not hi > lo:
            raise ValueError(f"range {tuple(lo_hi)} must be increasing")
        u = 2.0 * (value - lo) / (hi - lo) - 1.0
        return min(1.0, max(-1.0, u)) if clip else u
    return scale(acceleration, acceleration_range), scale(steering, steering_range)


def to_action(result: _core.PlanResult, ego=None, *, time: float = FEEDFORWARD_TIME,
              wheelbase: Optional[float] = None,
              acceleration_range: Sequence[float] = DEFAULT_ACCELERATION_RANGE,
              steering_range: Sequence[float] = DEFAULT_STEERING_RANGE,
              longitudinal: bool = True, lateral: bool = True, clip: bool = True,
              no_trajectory_accel: float = -2.0) -> np.ndarray:
    """The ContinuousAction for `result`: [acceleration, steering] normalised to [-1, 1] by the
    configured ranges (highway-env's defaults: (-5, 5) m/s^2 and (-pi/4, pi/4) rad), from
    command(). With longitudinal or lateral False (ContinuousAction's options) only the other
    entry is returned."""
    if not (longitudinal or lateral):
        raise ValueError("to_action: at least one of longitudinal / lateral")
    accel, steering = command(result, ego, time=time, wheelbase=wheelbase,
                              no_trajectory_accel=no_trajectory_accel)
    a, s = normalize_action(accel, steering, acceleration_range=acceleration_range,
                            steering_range=steering_range, clip=clip)
    out = ([a] if longitudinal else []) + ([s] if lateral else [])
    return np.array(out, dtype=np.float32)


def impose_plan(result: _core.PlanResult, ego, time: float, *, wheelbase: Optional[float] = None) -> bool:
    """Perfect tracking: puts the ego on the planned state at `time` [s] after the planning
    instant (position, heading, speed; its ``action`` dict, if any, gets the plan's acceleration
    and steering), then calls ``ego.on_state_update()`` when it exists (highway-env then updates
    lane_index and lane). Call it right after env.step() with time = 1 / policy_frequency.
    Returns False (and changes nothing) without a trajectory or Cartesian state."""
    if not result.has_trajectory():
        return False
    traj = result.trajectory
    p = traj.at(min(float(time), traj.duration))
    if not p.cartesian_valid:
        return False
    ego.position = from_asvp_point(p.x, p.y)
    ego.heading = from_asvp_heading(p.heading)
    ego.speed = max(float(p.speed), 0.0)
    action = getattr(ego, "action", None)
    if isinstance(action, dict):
        action["acceleration"] = float(p.accel)
        action["steering"] = -math.atan(_wheelbase(ego, wheelbase) * p.curvature)
    update = getattr(ego, "on_state_update", None)
    if callable(update):
        update()
    return True


class PlannerDriver:
    """Drives a highway-env environment with ContinuousAction: ``action = driver.act(env)``
    before each ``env.step(action)``; with perfect_tracking, also ``driver.after_step(env)``
    after it. The action ranges come from env.unwrapped.config["action"] when set there."""

    def __init__(self, env, params: Optional[_core.PlannerParams] = None, *, perfect_tracking: bool = False,
                 time: float = FEEDFORWARD_TIME):
        unwrapped = getattr(env, "unwrapped", env)
        self.params = planner_params(unwrapped.vehicle, params)
        self.planner = _core.Planner(self.params)
        self.perfect_tracking = perfect_tracking
        self.time = time
        self.result: Optional[_core.PlanResult] = None
        self.mapping: Optional[RoadMapping] = None
        config = getattr(unwrapped, "config", {}) or {}
        action = config.get("action", {}) if isinstance(config, dict) else {}
        self.acceleration_range = tuple(action.get("acceleration_range") or DEFAULT_ACCELERATION_RANGE)
        self.steering_range = tuple(action.get("steering_range") or DEFAULT_STEERING_RANGE)
        self.longitudinal = bool(action.get("longitudinal", True))
        self.lateral = bool(action.get("lateral", True))
        self.period = 1.0 / float(config.get("policy_frequency", 5)) if isinstance(config, dict) else 0.2

    def act(self, env) -> np.ndarray:
        """Plans for the current state and returns the normalised action."""
        unwrapped = getattr(env, "unwrapped", env)
        ego = unwrapped.vehicle
        inp, self.mapping = build_input(unwrapped.road, ego, self.params)
        self.result = self.planner.plan(inp)
        return to_action(self.result, ego, time=self.time, acceleration_range=self.acceleration_range,
                         steering_range=self.steering_range, longitudinal=self.longitudinal,
                         lateral=self.lateral, no_trajectory_accel=-self.params.a_s_max)

    def after_step(self, env) -> bool:
        """With perfect tracking: puts the ego on the plan one policy period later."""
        if not self.perfect_tracking or self.result is None:
            return False
        return impose_plan(self.result, getattr(env, "unwrapped", env).vehicle, self.period)
