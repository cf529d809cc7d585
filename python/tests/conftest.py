"""Shared fixtures of the Python tests.

Run by CTest (python/CMakeLists.txt) with PYTHONPATH=<build>/python and these variables:
ASVP_SOURCE_DIR (the repository), ASVP_PY_REFERENCE (the C++ reference planner printing samples
with %.17g), ASVP_CLI (the asvp command-line tool), ASVP_PYTHON (the interpreter).
"""

import os
import pathlib
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("ASVP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES_DIR = SOURCE_DIR / "examples"
EXAMPLE_FILES = sorted(EXAMPLES_DIR.glob("*.json"))
TESTS_DIR = pathlib.Path(__file__).resolve().parent
PYTHON = os.environ.get("ASVP_PYTHON", sys.executable)

SAMPLE_COLUMNS = ("t", "s", "d", "s_dot", "d_dot", "s_ddot", "d_ddot", "s_jerk", "d_jerk", "x", "y",
                  "heading", "speed", "accel", "curvature")


def _tool(variable):
    path = os.environ.get(variable)
    if not path or not os.path.exists(path):
        pytest.skip(f"{variable} is not set to a built tool (run the tests through CTest)")
    return path


@pytest.fixture(scope="session")
def reference_tool():
    return _tool("ASVP_PY_REFERENCE")


@pytest.fixture(scope="session")
def cli_tool():
    return _tool("ASVP_CLI")


def run_reference(tool, snapshot_path, dt=0.1):
    """Plans `snapshot_path` with the C++ reference tool; returns a dict with status, behavior,
    fallback, target_lane, duration and samples (a list of 16-tuples of floats)."""
    out = subprocess.run([tool, str(snapshot_path), repr(dt)], check=True, capture_output=True, text=True).stdout
    lines = out.splitlines()
    head = {}
    for line in lines[:6]:
        key, value = line.split()
        head[key] = value
    n = int(head["samples"])
    rows = [tuple(float(v) for v in line.split()) for line in lines[6:6 + n]]
    assert len(rows) == n
    return {
        "status": int(head["status"]),
        "behavior": int(head["behavior"]),
        "fallback": head["fallback"] == "1",
        "target_lane": int(head["target_lane"]),
        "duration": float(head["duration"]),
        "samples": rows,
    }
