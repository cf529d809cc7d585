"""asvp.data from Python: snapshots, result JSON, parameters by name, examples, CommonRoad."""

import json
import pathlib

import numpy as np
import pytest

import asvp
from conftest import EXAMPLE_FILES, EXAMPLES_DIR, SAMPLE_COLUMNS, TESTS_DIR

XML = TESTS_DIR / "data" / "two_straight_lanes.xml"


def test_examples_are_the_repository_files():
    names = asvp.data.example_names()
    assert len(names) == len(EXAMPLE_FILES) > 0
    for name in names:
        file_name = asvp.data.example_file_name(name)
        assert (EXAMPLES_DIR / file_name).exists(), file_name
        built_in = json.loads(asvp.data.example_json(name))
        on_disk = json.loads((EXAMPLES_DIR / file_name).read_text())
        assert built_in == on_disk
    assert asvp.data.example_file_name("nope") == ""


def test_load_snapshot_accepts_paths_and_equals_parse():
    path = EXAMPLE_FILES[0]
    a = asvp.data.load_snapshot(path)                 # pathlib.Path
    b = asvp.data.load_snapshot(str(path))            # str
    c = asvp.data.parse_snapshot(path.read_text())
    doc = json.loads(path.read_text())
    for s in (a, b, c):
        assert s.straight and s.lane_count == doc["road"]["lanes"]
        assert s.lane_width == doc["road"]["lane_width"]
        assert len(s.input.agents) == len(doc.get("agents", []))
        assert s.input.ego.lane == doc["ego"]["lane"]
        assert s.params.ego_length == doc["ego"]["length"]
    assert a.name == doc["name"]


def test_snapshot_fields_follow_the_straight_form():
    doc = json.loads((EXAMPLES_DIR / "02_slow_leader_free_left.json").read_text())
    snap = asvp.data.load_snapshot(EXAMPLES_DIR / "02_slow_leader_free_left.json")
    road = snap.input.road
    # Lane k's centre on y = k * lane_width, from x = s_offset on.
    for k, lane in enumerate(road.lanes):
        assert lane.centre[0].tolist() == [snap.s_offset, k * doc["road"]["lane_width"]]
    for a, ad in zip(snap.input.agents, doc["agents"]):
        assert a.id == ad["id"]
        assert a.x == pytest.approx(ad["s"])  # s measured from x = 0 on the straight road
        assert a.y == pytest.approx(ad["lane"] * doc["road"]["lane_width"] + ad["d"])
        assert a.speed == ad["speed"]


def test_snapshot_json_round_trip():
    snap = asvp.data.example_snapshot("dense_traffic", asvp.PlannerParams(v_max=18.0))
    assert snap.params.v_max == 18.0
    text = asvp.data.snapshot_to_json(snap.input, snap.params)
    again = asvp.data.parse_snapshot(text)
    assert again.params.v_max == 18.0
    assert [asvp.to_dict(a) for a in again.input.agents] == [asvp.to_dict(a) for a in snap.input.agents]
    assert again.input.road.lanes[1].centre.tolist() == snap.input.road.lanes[1].centre.tolist()
    r1 = asvp.Planner(snap.params).plan(snap.input).trajectory.sample()
    r2 = asvp.Planner(again.params).plan(again.input).trajectory.sample()
    for c in SAMPLE_COLUMNS:
        assert np.array_equal(r1[c], r2[c])


def test_result_json_matches_the_result():
    snap = asvp.data.example_snapshot("slow_leader_free_left")
    result = asvp.Planner(snap.params).plan(snap.input)
    opts = asvp.data.ResultJsonOptions(s_offset=snap.s_offset, sample_dt=0.5, include_voxels=False, indent=-1)
    doc = json.loads(asvp.data.result_to_json(result, opts))
    assert doc["status"] == result.status.label and doc["status_code"] == int(result.status)
    assert "voxels" not in doc
    samples = result.trajectory.sample(0.5)
    assert [row["t"] for row in doc["samples"]] == samples["t"].tolist()
    assert [row["s"] for row in doc["samples"]] == (samples["s"] + snap.s_offset).tolist()
    assert [row["y"] for row in doc["samples"]] == samples["y"].tolist()


def test_params_by_name():
    fields = asvp.data.param_fields()
    assert [f.name for f in fields] == list(asvp.PlannerParams._fields)
    kinds = {f.name: f.kind for f in fields}
    assert kinds["v_max"] == asvp.data.ParamKind.NUMBER
    assert kinds["min_layers"] == asvp.data.ParamKind.INTEGER
    assert kinds["time_knots"] == asvp.data.ParamKind.NUMBER_LIST
    assert "clp" in next(f for f in fields if f.name == "qp_backend").choices
    p = asvp.PlannerParams()
    asvp.data.set_param(p, "v_max", "25")
    asvp.data.set_param(p, "qp_backend", "clp")
    asvp.data.set_param_assignment(p, "time_knots=0,1,2.5")
    assert p.v_max == 25.0 and p.qp_backend == asvp.QpBackend.CLP and p.time_knots == (0.0, 1.0, 2.5)
    assert asvp.data.get_param(p, "qp_backend") == '"clp"'
    assert float(asvp.data.get_param(p, "v_max")) == 25.0


def test_commonroad_reader():
    scene = asvp.data.load_commonroad(XML)
    assert scene.benchmark_id == "PYTEST_two-straight-lanes-1"
    assert scene.dt == pytest.approx(0.1)
    assert sorted(l.id for l in scene.lanelets) == [1, 2]
    # One lane per lanelet; the centre lines lie midway between the bounds.
    assert len(scene.road.lanes) == 2
    right = scene.lane_of_lanelet(1)
    left = scene.lane_of_lanelet(2)
    assert {right, left} == {0, 1}
    assert np.allclose(scene.road.lanes[right].centre[:, 1], 1.75)
    assert np.allclose(scene.road.lanes[left].centre[:, 1], 5.25)
    assert np.allclose(scene.road.lanes[right].width, 3.5)
    assert scene.road.lanes[right].left == left and scene.road.lanes[left].right == right
    (vehicle,) = scene.vehicles
    assert vehicle.id == 5 and vehicle.type == "car" and vehicle.length == 4.5 and vehicle.width == 1.8
    assert [s.step for s in vehicle.states] == [0, 1, 2]
    assert vehicle.state_at(1).x == pytest.approx(50.8)
    assert vehicle.state_at(7) is None
    assert scene.step_range() == (0, 2)
    problem = scene.problem
    assert problem.id == 9 and problem.x == 20.0 and problem.velocity == 12.0
    assert problem.goal_lanelets == (2,)

    snap = asvp.data.snapshot_at(scene, 0)
    assert snap.input.desired_lane == left
    assert snap.input.ego.cartesian.x == 20.0 and snap.input.ego.cartesian.speed == 12.0
    (agent,) = snap.input.agents
    assert agent.id == 5 and agent.x == 50.0 and agent.length == 4.5
    result = asvp.Planner(snap.params).plan(snap.input)
    assert result.status == asvp.Status.SUCCESS
    assert result.target_lane == left  # the goal asks for the left lane and it is free

    # The same text parsed from memory, smoothing off.
    opts = asvp.data.CommonRoadOptions(smoothing=asvp.data.LaneSmoothing(enabled=False))
    raw = asvp.data.parse_commonroad(XML.read_text(), "inline", opts)
    assert raw.road.lanes[right].centre.tolist() == [[0.0, 1.75], [300.0, 1.75]]
    with pytest.raises(asvp.data.DataError, match="step"):
        asvp.data.snapshot_at(scene, 1)  # not the planning problem's step
    with pytest.raises(asvp.data.DataError):
        asvp.data.snapshot_at(scene, 0, asvp.data.SnapshotOptions(ego_vehicle=77))
