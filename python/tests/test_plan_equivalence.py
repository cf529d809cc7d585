"""A plan made from Python equals the plan of the C++ library for the same input, bit for bit.

The reference is computed outside Python: by asvp_py_reference (python/tools/reference.cpp,
which links only the C++ libraries and prints every sample with %.17g) and by the command-line
tool `asvp plan FILE --json` (round-trip precision JSON, s shifted by the snapshot's s_offset).
"""

import json
import math
import subprocess

import numpy as np
import pytest

import asvp
from conftest import EXAMPLE_FILES, SAMPLE_COLUMNS, run_reference


def same_bits(a, b):
    """True when two floats are the same double (NaN equal to NaN)."""
    return (math.isnan(a) and math.isnan(b)) or a == b


def assert_samples_equal(py_samples, rows):
    n = len(rows)
    assert len(py_samples["t"]) == n
    for j, column in enumerate(SAMPLE_COLUMNS):
        got = py_samples[column]
        assert got.dtype == np.float64
        for i in range(n):
            assert same_bits(float(got[i]), rows[i][j]), f"{column}[{i}]: python {got[i]!r} != C++ {rows[i][j]!r}"
    valid = py_samples["cartesian_valid"]
    assert valid.dtype == np.bool_
    assert [bool(v) for v in valid] == [r[15] == 1.0 for r in rows]


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_example_snapshot_matches_cpp(reference_tool, path):
    ref = run_reference(reference_tool, path)
    snap = asvp.data.load_snapshot(path)
    result = asvp.Planner(snap.params).plan(snap.input)
    assert int(result.status) == ref["status"]
    assert int(result.behavior) == ref["behavior"]
    assert result.fallback == ref["fallback"]
    assert result.target_lane == ref["target_lane"]
    assert same_bits(result.trajectory.duration, ref["duration"])
    assert ref["samples"], "the reference produced no samples"
    assert_samples_equal(result.trajectory.sample(0.1), ref["samples"])


def test_other_sampling_step_matches_cpp(reference_tool):
    path = EXAMPLE_FILES[1]
    ref = run_reference(reference_tool, path, dt=0.037)
    snap = asvp.data.load_snapshot(path)
    result = asvp.Planner(snap.params).plan(snap.input)
    assert_samples_equal(result.trajectory.sample(dt=0.037), ref["samples"])


def python_built_input():
    """An input assembled field by field from Python (a curved two-lane road, Cartesian ego)."""
    t = np.linspace(0.0, 400.0, 201)
    right = np.column_stack([t, 0.0005 * t ** 2])
    normal = np.column_stack([-0.001 * t, np.ones_like(t)]) / np.sqrt(1.0 + (0.001 * t) ** 2)[:, None]
    left = right + 3.6 * normal
    inp = asvp.PlanningInput()
    inp.road = asvp.Road(lanes=[
        asvp.Lane(id=10, centre=right, width=3.6, left=1),
        asvp.Lane(id=11, centre=left, width=[3.6] * len(t), right=0),
    ])
    inp.ego.cartesian = asvp.CartesianState(x=20.0, y=0.2, heading=0.02, speed=14.0, accel=0.3, curvature=0.001)
    inp.ego.lane = -1
    inp.agents = [
        asvp.Agent(id=3, x=45.0, y=1.0, heading=0.04, speed=9.0, length=4.6, width=1.9),
        asvp.Agent(id=4, x=10.0, y=3.7, heading=0.01, speed=15.0),
    ]
    params = asvp.PlannerParams(v_max=22.0, w_lat_vel=2.0, lane_change_penalty=0.1)
    return inp, params


def test_python_built_input_matches_cpp(reference_tool, tmp_path):
    inp, params = python_built_input()
    result = asvp.Planner(params).plan(inp)
    assert result.has_trajectory()
    # The same input through the snapshot writer, planned by C++ alone.
    path = tmp_path / "built.json"
    path.write_text(asvp.data.snapshot_to_json(inp, params))
    ref = run_reference(reference_tool, path)
    assert int(result.status) == ref["status"]
    assert int(result.behavior) == ref["behavior"]
    assert_samples_equal(result.trajectory.sample(0.1), ref["samples"])


def test_planner_is_repeatable_and_history_free():
    inp, params = python_built_input()
    planner = asvp.Planner(params)
    first = planner.plan(inp).trajectory.sample(0.1)
    other = asvp.data.example_snapshot("dense_traffic")
    planner.plan(other.input)  # something else in between
    again = planner.plan(inp).trajectory.sample(0.1)
    for column in SAMPLE_COLUMNS:
        assert np.array_equal(first[column], again[column])


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_matches_cli_json(cli_tool, path):
    out = subprocess.run([cli_tool, "plan", str(path), "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    snap = asvp.data.load_snapshot(path)
    result = asvp.Planner(snap.params).plan(snap.input)
    assert doc["status_code"] == int(result.status)
    assert doc["status"] == result.status.label
    assert doc["behavior"] == result.behavior.label
    assert doc["fallback"] == result.fallback
    assert doc["target_lane"] == result.target_lane
    samples = result.trajectory.sample(0.1)
    assert len(doc["samples"]) == len(samples["t"])
    for i, row in enumerate(doc["samples"]):
        for column in SAMPLE_COLUMNS:
            value = float(samples[column][i])
            if column == "s":
                value = value + snap.s_offset  # the CLI reports s as measured in the snapshot
            expected = row[column]
            if expected is None:  # JSON null: no Cartesian state there
                assert not samples["cartesian_valid"][i]
                continue
            assert same_bits(value, float(expected)), f"{path.name} {column}[{i}]: {value!r} != {expected!r}"
    # The candidates' outcome too.
    for c_json, cand in zip(doc["candidates"], result.candidates):
        assert c_json["behavior"] == cand.behavior.label
        assert c_json["failure"] == cand.failure.label
