"""asvp.highway_env on stand-ins for highway-env's objects.

highway-env is not installed here. The stand-ins below expose exactly the attributes the adapter
relies on, with highway-env's documented conventions: y points to the right of travel on a
straight road, lane id 0 is the leftmost, a lane's lateral coordinate grows to the right
(direction_lateral = [-dir_y, dir_x]), a positive steering angle turns towards +y, and the
kinematic bicycle is beta = atan(tan(delta) / 2), heading rate = speed sin(beta) / (LENGTH / 2).
"""

import math

import numpy as np
import pytest

import asvp
from asvp import highway_env as hw

LANE_WIDTH = 4.0


# ----------------------------------------------------------------------------- stand-ins

class StraightLane:
    def __init__(self, start, end, width=LANE_WIDTH):
        self.start = np.array(start, dtype=float)
        self.end = np.array(end, dtype=float)
        delta = self.end - self.start
        self.length = float(np.linalg.norm(delta))
        self.direction = delta / self.length
        self.direction_lateral = np.array([-self.direction[1], self.direction[0]])
        self.heading = math.atan2(delta[1], delta[0])
        self.width = width

    def position(self, longitudinal, lateral):
        return self.start + longitudinal * self.direction + lateral * self.direction_lateral

    def heading_at(self, longitudinal):
        return self.heading

    def width_at(self, longitudinal):
        return self.width

    def local_coordinates(self, position):
        delta = np.asarray(position, dtype=float) - self.start
        return float(delta @ self.direction), float(delta @ self.direction_lateral)


class CircularLane:
    """A lane on a circle; direction +1 turns towards +y (right, on screen)."""

    def __init__(self, center, radius, start_phase, direction=1, width=LANE_WIDTH):
        self.center = np.array(center, dtype=float)
        self.radius = radius
        self.start_phase = start_phase
        self.direction = direction
        self.width = width
        self.length = 2.0 * math.pi * radius

    def position(self, longitudinal, lateral):
        phi = self.direction * longitudinal / self.radius + self.start_phase
        r = self.radius - lateral * self.direction
        return self.center + r * np.array([math.cos(phi), math.sin(phi)])

    def heading_at(self, longitudinal):
        phi = self.direction * longitudinal / self.radius + self.start_phase
        return phi + math.pi / 2 * self.direction

    def width_at(self, longitudinal):
        return self.width

    def local_coordinates(self, position):
        delta = np.asarray(position, dtype=float) - self.center
        phi = math.atan2(delta[1], delta[0])
        phi = self.start_phase + math.atan2(math.sin(phi - self.start_phase), math.cos(phi - self.start_phase))
        r = float(np.linalg.norm(delta))
        return self.direction * (phi - self.start_phase) * self.radius, self.direction * (self.radius - r)


class RoadNetwork:
    def __init__(self, lanes, nodes=("0", "1")):
        self.graph = {nodes[0]: {nodes[1]: list(lanes)}}
        self.nodes = nodes

    def get_lane(self, index):
        _from, _to, _id = index
        return self.graph[_from][_to][_id]

    def all_side_lanes(self, index):
        return [(index[0], index[1], i) for i in range(len(self.graph[index[0]][index[1]]))]

    def get_closest_lane_index(self, position, heading=None):
        lanes = self.graph[self.nodes[0]][self.nodes[1]]
        distances = [abs(l.local_coordinates(position)[1]) for l in lanes]
        return (self.nodes[0], self.nodes[1], int(np.argmin(distances)))


class Road:
    def __init__(self, network):
        self.network = network
        self.vehicles = []


class Vehicle:
    LENGTH = 5.0
    WIDTH = 2.0

    def __init__(self, road, position, heading=0.0, speed=0.0):
        self.road = road
        self.position = np.array(position, dtype=float)
        self.heading = heading
        self.speed = speed
        self.action = {"steering": 0.0, "acceleration": 0.0}
        self.updates = 0
        self.lane_index = road.network.get_closest_lane_index(self.position, heading)

    def on_state_update(self):
        self.updates += 1
        self.lane_index = self.road.network.get_closest_lane_index(self.position, self.heading)

    def step(self, dt):
        """highway-env's kinematic bicycle."""
        delta = self.action["steering"]
        beta = math.atan(0.5 * math.tan(delta))
        self.position = self.position + self.speed * dt * np.array(
            [math.cos(self.heading + beta), math.sin(self.heading + beta)])
        self.heading += self.speed * math.sin(beta) / (self.LENGTH / 2) * dt
        self.speed += self.action["acceleration"] * dt
        self.on_state_update()


def straight_highway(lanes=4):
    network = RoadNetwork([StraightLane([0.0, i * LANE_WIDTH], [10000.0, i * LANE_WIDTH]) for i in range(lanes)])
    return Road(network)


def add(road, x, lane_id, speed, heading=0.0):
    v = Vehicle(road, [x, lane_id * LANE_WIDTH], heading, speed)
    road.vehicles.append(v)
    return v


def lmap(u, lo_hi):
    """highway-env's utils.lmap from [-1, 1] to a range."""
    lo, hi = lo_hi
    return lo + (u + 1.0) / 2.0 * (hi - lo)


# ----------------------------------------------------------------------------- tests

def test_frame_helpers():
    assert hw.to_asvp_point([3.0, 8.0]) == (3.0, -8.0)
    assert hw.from_asvp_point(3.0, -8.0).tolist() == [3.0, 8.0]
    assert hw.to_asvp_heading(0.3) == pytest.approx(-0.3)
    assert hw.from_asvp_heading(hw.to_asvp_heading(2.0)) == pytest.approx(2.0)
    assert hw.to_asvp_heading(math.pi) == pytest.approx(math.pi)  # wrapped to (-pi, pi]


def test_straight_highway_lanes_are_numbered_from_the_right():
    road = straight_highway(4)
    ego = add(road, 100.0, 2, 20.0)
    left = add(road, 100.0, 1, 18.0)    # smaller y: left of the ego on screen
    right = add(road, 90.0, 3, 18.0)    # larger y: right
    ahead = add(road, 130.0, 2, 15.0)
    far = add(road, 900.0, 2, 15.0)     # out of range
    inp, mapping = hw.build_input(road, ego)
    assert mapping.segment == ("0", "1") and mapping.lane_count == 4
    lanes = inp.road.lanes
    assert len(lanes) == 4
    for k, lane in enumerate(lanes):
        hw_id = 3 - k
        assert lane.id == hw_id and mapping.to_highway_lane(k) == hw_id and mapping.to_asvp_lane(hw_id) == k
        assert lane.centre.shape == (2, 2)  # a straight lane: its two end points
        assert np.all(lane.centre[:, 1] == -hw_id * LANE_WIDTH)
        assert lane.centre[0, 0] < 100.0 - 100.0 and lane.centre[1, 0] > 100.0 + 100.0
        assert lane.width.tolist() == [LANE_WIDTH, LANE_WIDTH]
        assert lane.left == (k + 1 if k < 3 else -1) and lane.right == (k - 1 if k > 0 else -1)
    assert mapping.lane_index(2) == ("0", "1", 1)
    e = inp.ego
    assert e.lane == 1
    assert (e.cartesian.x, e.cartesian.y, e.cartesian.speed) == (100.0, -8.0, 20.0)
    ids = {a.id: a for a in inp.agents}
    assert set(ids) == {2, 3, 4}  # index in road.vehicles + 1, the far one left out
    assert ids[2].y == -4.0 and ids[3].y == -12.0 and ids[4].x == 130.0
    assert all(a.lane == -1 and a.length == 5.0 and a.width == 2.0 for a in inp.agents)
    # The planner sees the left vehicle in its L lane and the right one in R.
    result = asvp.Planner(hw.planner_params(ego)).plan(inp)
    assert result.status == asvp.Status.SUCCESS
    scene = result.scene
    assert scene.lanes[int(asvp.LaneTag.LEFT)].lane_index == 2
    assert scene.lanes[int(asvp.LaneTag.RIGHT)].lane_index == 0
    by_id = {a.id: a for a in scene.agents}
    assert by_id[2].in_lane[int(asvp.LaneTag.LEFT)] and not by_id[2].in_lane[int(asvp.LaneTag.RIGHT)]
    assert by_id[3].in_lane[int(asvp.LaneTag.RIGHT)]
    assert by_id[4].in_lane[int(asvp.LaneTag.CURRENT)]
    del left, right, ahead, far


def test_desired_lane_and_state_from_the_action():
    road = straight_highway(3)
    ego = add(road, 50.0, 1, 15.0, heading=0.02)
    ego.action = {"acceleration": 1.5, "steering": 0.1}
    inp, mapping = hw.build_input(road, ego, desired_lane=0)
    assert inp.desired_lane == 2  # highway-env's leftmost lane is asvp's last
    beta = math.atan(0.5 * math.tan(0.1))
    c = inp.ego.cartesian
    assert c.accel == 1.5
    assert c.heading == pytest.approx(-(0.02 + beta))
    assert c.curvature == pytest.approx(-2.0 * math.sin(beta) / 5.0)
    inp2, _ = hw.build_input(road, ego, accel=0.0, curvature=0.0)
    assert inp2.ego.cartesian.accel == 0.0 and inp2.ego.cartesian.curvature == 0.0
    with pytest.raises(ValueError, match="lane id 5"):
        hw.build_input(road, ego, desired_lane=5)


def overtake_scene():
    """Slow leader in the ego's lane, the right lane blocked beside the ego, the left lane free."""
    road = straight_highway(3)
    ego = add(road, 100.0, 1, 15.0)
    add(road, 130.0, 1, 8.0)
    add(road, 102.0, 2, 8.0)
    return road, ego


def test_left_lane_change_steers_towards_smaller_y():
    road, ego = overtake_scene()
    planner = asvp.Planner(hw.planner_params(ego))
    inp, mapping = hw.build_input(road, ego)
    result = planner.plan(inp)
    assert result.status == asvp.Status.SUCCESS
    assert result.behavior == asvp.Behavior.LEFT
    assert mapping.to_highway_lane(result.target_lane) == 0  # highway-env's left lane
    p = result.trajectory.at(0.2)
    assert p.curvature > 0.0  # asvp: turning left
    accel, steering = hw.command(result, ego)
    assert accel == p.accel
    assert steering == -math.atan(5.0 * p.curvature)  # highway-env: negative = left
    action = hw.to_action(result, ego)
    assert action.shape == (2,) and action.dtype == np.float32
    assert action[1] < 0.0
    assert action[0] == pytest.approx(np.float32(accel / 5.0))
    assert action[1] == pytest.approx(np.float32(steering / (math.pi / 4)))
    assert hw.to_action(result, ego, lateral=False).tolist() == [action[0]]
    assert hw.to_action(result, ego, longitudinal=False).tolist() == [action[1]]


def drive(road, ego, planner, seconds, **plan_kwargs):
    """Plan, act and integrate highway-env's bicycle (15 Hz simulation, 5 Hz policy; the other
    vehicles at constant velocity); fails on a collision. Returns the ego's lateral offsets
    from its lane after each policy step."""
    dt, steps_per_action = 1.0 / 15.0, 3
    offsets = []
    for _ in range(int(round(seconds * 5))):
        result = hw.plan_from_road(planner, road, ego, **plan_kwargs)
        assert result.has_trajectory()
        u = hw.to_action(result, ego)
        ego.action = {"acceleration": lmap(float(u[0]), hw.DEFAULT_ACCELERATION_RANGE),
                      "steering": lmap(float(u[1]), hw.DEFAULT_STEERING_RANGE)}
        for _ in range(steps_per_action):
            for v in road.vehicles:
                if v is not ego:
                    v.position = v.position + v.speed * dt * np.array([math.cos(v.heading), math.sin(v.heading)])
            ego.step(dt)
            for v in road.vehicles:
                if v is not ego:
                    gap = np.abs(v.position - ego.position)
                    assert not (gap[0] < 5.0 and gap[1] < 2.0), "collision"
        lane = road.network.get_lane(ego.lane_index)
        offsets.append(lane.local_coordinates(ego.position)[1])
    return offsets


def test_closed_loop_starts_the_left_change_towards_smaller_y():
    road, ego = overtake_scene()
    planner = asvp.Planner(hw.planner_params(ego))
    drive(road, ego, planner, 1.6)
    assert ego.position[1] < LANE_WIDTH - 0.1  # moving towards lane 0 (y = 0)
    assert ego.heading < 0.0


@pytest.mark.parametrize("direction", [1, -1], ids=["turning_right", "turning_left"])
def test_closed_loop_follows_a_curved_lane(direction):
    """Lane keeping on a 300 m radius curve for 8 s: a sign error in the mirrored heading,
    curvature or steering would take the ego off its lane within a second or two."""
    radius = 300.0
    center = [0.0, direction * radius]
    lanes = [CircularLane(center, radius + direction * LANE_WIDTH * (1 - i), -direction * math.pi / 2,
                          direction=direction) for i in range(3)]
    road = Road(RoadNetwork(lanes))
    ego = Vehicle(road, lanes[1].position(10.0, 0.0), lanes[1].heading_at(10.0), 15.0)
    road.vehicles.append(ego)
    assert ego.lane_index == ("0", "1", 1)
    planner = asvp.Planner(hw.planner_params(ego, asvp.PlannerParams(v_max=15.0)))
    offsets = drive(road, ego, planner, 8.0)
    assert ego.lane_index == ("0", "1", 1)
    assert max(abs(d) for d in offsets) < 0.3
    assert abs(offsets[-1]) < 0.1
    s, _ = lanes[1].local_coordinates(ego.position)
    assert s > 10.0 + 100.0  # it drove along the lane


def test_action_normalisation():
    assert hw.normalize_action(0.0, 0.0) == (0.0, 0.0)
    assert hw.normalize_action(5.0, math.pi / 4) == (1.0, 1.0)
    assert hw.normalize_action(-5.0, -math.pi / 4) == (-1.0, -1.0)
    assert hw.normalize_action(12.0, -3.0) == (1.0, -1.0)
    assert hw.normalize_action(12.0, 0.0, clip=False)[0] == pytest.approx(2.4)
    assert hw.normalize_action(2.0, 0.1, acceleration_range=(-2, 6), steering_range=(-0.2, 0.2)) == \
        pytest.approx((0.0, 0.5), abs=1e-12)
    with pytest.raises(ValueError):
        hw.normalize_action(0.0, 0.0, acceleration_range=(1.0, -1.0))


def test_without_trajectory_the_action_brakes_straight():
    road, ego = overtake_scene()
    bad = asvp.Planner(asvp.PlannerParams(v_max=-1.0))
    result = hw.plan_from_road(bad, road, ego)
    assert result.status == asvp.Status.INVALID_PARAMS and not result.has_trajectory()
    assert hw.command(result, ego) == (-2.0, 0.0)
    assert hw.to_action(result, ego).tolist() == [pytest.approx(-0.4), 0.0]
    assert not hw.impose_plan(result, ego, 0.2)


def test_impose_plan_places_the_ego():
    road, ego = overtake_scene()
    result = hw.plan_from_road(asvp.Planner(hw.planner_params(ego)), road, ego)
    p = result.trajectory.at(0.2)
    assert hw.impose_plan(result, ego, 0.2)
    assert ego.position.tolist() == [p.x, -p.y]
    assert ego.heading == pytest.approx(-p.heading)
    assert ego.speed == p.speed
    assert ego.updates == 1 and ego.lane_index == ("0", "1", 1)
    assert ego.action["steering"] == pytest.approx(-math.atan(5.0 * p.curvature))
    # Placed again at the plan's end: past the middle towards lane 0.
    assert hw.impose_plan(result, ego, 100.0)
    assert ego.lane_index == ("0", "1", 0)


def test_curved_road_is_sampled_along_the_lanes():
    # Three lanes on concentric circles, turning towards +y (right on screen).
    # Lane i has radius 504 - 4 i: lane 0 (the leftmost) is the outer one.
    lanes = [CircularLane([0.0, 500.0], 500.0 + 4.0 - 4.0 * i, -math.pi / 2, direction=1) for i in range(3)]
    road = Road(RoadNetwork(lanes))
    s_ego = 50.0
    # Already cornering along the lane: 2 sin(beta) / LENGTH = 1 / 500, the course (heading +
    # beta) along the lane's tangent.
    beta = math.asin(5.0 / 2.0 / 500.0)
    ego = Vehicle(road, lanes[1].position(s_ego, 0.0), lanes[1].heading_at(s_ego) - beta, 14.0)
    ego.action["steering"] = math.atan(2.0 * math.tan(beta))
    road.vehicles.append(ego)
    assert ego.lane_index == ("0", "1", 1)
    inp, mapping = hw.build_input(road, ego, step=2.0)
    for k, lane in enumerate(inp.road.lanes):
        hw_lane = lanes[2 - k]
        assert len(lane.centre) > 100  # a dense polyline
        for x, y in lane.centre[::25]:
            s, d = hw_lane.local_coordinates([x, -y])
            assert abs(d) < 1e-9
    result = asvp.Planner(hw.planner_params(ego)).plan(inp)
    assert result.status == asvp.Status.SUCCESS and result.behavior == asvp.Behavior.KEEP
    start = result.trajectory.at(0.0)
    assert start.x == pytest.approx(ego.position[0], abs=1e-6)
    assert -start.y == pytest.approx(ego.position[1], abs=1e-6)
    # Following the lane that bends towards +y means steering right (positive in highway-env).
    accel, steering = hw.command(result, ego)
    assert steering == pytest.approx(math.atan(5.0 / 500.0), rel=0.05)


class FakeEnv:
    def __init__(self, road, ego, config):
        self.road, self.vehicle, self.config = road, ego, config

    @property
    def unwrapped(self):
        return self


def test_planner_driver_reads_the_env_config():
    road, ego = overtake_scene()
    env = FakeEnv(road, ego, {"action": {"type": "ContinuousAction", "acceleration_range": (-3.0, 3.0),
                                         "steering_range": (-0.5, 0.5)}, "policy_frequency": 5})
    driver = hw.PlannerDriver(env, perfect_tracking=True)
    assert driver.params.ego_length == 5.0 and driver.params.wheelbase == 5.0
    action = driver.act(env)
    accel, steering = hw.command(driver.result, ego)
    assert action.tolist() == pytest.approx([accel / 3.0, steering / 0.5], rel=1e-6)
    p = driver.result.trajectory.at(0.2)
    assert driver.after_step(env)
    assert ego.position.tolist() == [p.x, -p.y]
