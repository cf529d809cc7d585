"""Planner errors reach Python as values (a PlanResult with a status), reader errors as
asvp.data.DataError, misuse of the API as TypeError / ValueError with clear messages."""

import pytest

import asvp


def valid_input():
    inp = asvp.PlanningInput(road=asvp.Road.straight(3, 3.5))
    inp.ego.cartesian = asvp.CartesianState(x=0.0, y=3.5, speed=15.0)
    inp.agents = [asvp.Agent(id=1, x=40.0, y=3.5, speed=10.0)]
    return inp


def test_valid_input_succeeds():
    r = asvp.Planner().plan(valid_input())
    assert r.status == asvp.Status.SUCCESS and r.ok() and r.has_trajectory()


def test_invalid_params_is_a_status():
    r = asvp.Planner(asvp.PlannerParams(v_max=float("nan"))).plan(valid_input())
    assert r.status == asvp.Status.INVALID_PARAMS
    assert int(r.status) == 10
    assert not r.ok() and not r.has_trajectory()
    assert "v_max" in r.message
    assert r.trajectory.empty and len(r.trajectory.sample()["t"]) == 0


def test_invalid_road_is_a_status():
    inp = valid_input()
    inp.road = asvp.Road()
    r = asvp.Planner().plan(inp)
    assert r.status == asvp.Status.INVALID_ROAD and not r.has_trajectory()
    # A lane whose neighbour index points nowhere.
    inp.road = asvp.Road(lanes=[asvp.Lane(centre=[(0.0, 0.0), (100.0, 0.0)], width=3.5, left=5)])
    inp.ego.cartesian.y = 0.0
    r = asvp.Planner().plan(inp)
    assert r.status == asvp.Status.INVALID_ROAD
    assert "lanes[0]" in r.message


def test_invalid_ego_is_a_status():
    inp = valid_input()
    inp.ego.lane = 7
    r = asvp.Planner().plan(inp)
    assert r.status == asvp.Status.INVALID_EGO
    assert "ego.lane" in r.message
    inp.ego.lane = -1
    inp.ego.cartesian.speed = float("inf")
    assert asvp.Planner().plan(inp).status == asvp.Status.INVALID_EGO


def test_invalid_agent_returns_the_emergency_trajectory():
    inp = valid_input()
    inp.agents = [asvp.Agent(id=1, x=40.0, y=3.5, speed=10.0), asvp.Agent(id=1, x=80.0, y=3.5, speed=10.0)]
    r = asvp.Planner().plan(inp)
    assert r.status == asvp.Status.INVALID_AGENT
    assert r.fallback and r.has_trajectory()
    assert "agents[1]" in r.message


def test_invalid_desired_lane_is_a_status():
    inp = valid_input()
    inp.desired_lane = 9
    r = asvp.Planner().plan(inp)
    assert r.status == asvp.Status.INVALID_DESIRED_LANE
    assert r.fallback and r.has_trajectory()


def test_data_errors_raise_data_error():
    assert issubclass(asvp.data.DataError, ValueError)
    with pytest.raises(asvp.data.DataError, match="line"):
        asvp.data.parse_snapshot("{ not json")
    with pytest.raises(asvp.data.DataError, match="ego.speed"):
        asvp.data.parse_snapshot('{"road": {"lanes": 2, "lane_width": 3.5}, '
                                 '"ego": {"lane": 0, "s": 0, "d": 0, "speed": "fast"}}')
    with pytest.raises(asvp.data.DataError, match="no_such_file"):
        asvp.data.load_snapshot("/nonexistent/no_such_file.json")
    with pytest.raises(asvp.data.DataError, match="free_road"):
        asvp.data.example_json("unknown_scene")  # the message names the known scenes
    with pytest.raises(asvp.data.DataError, match="v_maxx"):
        asvp.data.set_param(asvp.PlannerParams(), "v_maxx", "3")
    with pytest.raises(asvp.data.DataError):
        asvp.data.parse_commonroad("<commonRoad", "inline.xml")


class Idle(asvp.sim.EgoController):
    def control(self, snapshot):
        return asvp.sim.EgoCommand()


def test_type_errors_of_functions():
    with pytest.raises(TypeError):
        asvp.data.parse_snapshot(42)
    with pytest.raises(TypeError, match="Simulator"):
        asvp.sim.run("not a simulator", Idle())
    with pytest.raises(TypeError, match="CycleController"):
        asvp.eval.run_closed_loop(asvp.eval.ClosedLoopConfig(minutes=0.01), 0, controller=42)


def test_value_errors_of_the_simulator_and_runner():
    with pytest.raises(ValueError, match="lanes"):
        asvp.sim.Simulator(asvp.sim.SimConfig(lanes=0))
    with pytest.raises(ValueError, match="method"):
        asvp.eval.run_closed_loop(asvp.eval.ClosedLoopConfig(method="no_such_method", minutes=0.01), 0)
    with pytest.raises(ValueError):
        asvp.sim.Simulator(asvp.sim.SimConfig(), [])


def test_python_controller_errors_reach_python():
    config = asvp.eval.ClosedLoopConfig(minutes=0.02)
    config.sim.vehicles = 3

    class Raises(asvp.eval.CycleController):
        def plan(self, snapshot, record, detail):
            raise KeyError("from the controller")

    class WrongReturn(asvp.eval.CycleController):
        def plan(self, snapshot, record, detail):
            return 42

    class WrongControl(asvp.sim.EgoController):
        def control(self, snapshot):
            return None

    with pytest.raises(KeyError, match="from the controller"):
        asvp.eval.run_closed_loop(config, 0, Raises())
    with pytest.raises(TypeError, match="must return an asvp.sim.EgoCommand, got int 42"):
        asvp.eval.run_closed_loop(config, 0, WrongReturn())
    with pytest.raises(TypeError, match="EgoController.control"):
        asvp.sim.run(asvp.sim.Simulator(asvp.sim.SimConfig(vehicles=0, duration=1.0)), WrongControl())
