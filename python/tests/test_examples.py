"""The Python examples run (as a user runs them: a separate /usr/bin/python3 process)."""

import importlib.util
import os
import subprocess

import pytest

from conftest import PYTHON, SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run(script, *args, cwd=None):
    return subprocess.run([PYTHON, str(EXAMPLES / script), *args], capture_output=True, text=True,
                          env=dict(os.environ), cwd=cwd, timeout=600)


def test_01_plan_snapshot_default():
    out = run("01_plan_snapshot.py")
    assert out.returncode == 0, out.stderr
    assert "status:      success (0)" in out.stdout
    assert "behaviour:   left" in out.stdout  # the default scene asks for an overtake on the left
    assert "trajectory (" in out.stdout


def test_01_plan_snapshot_file_and_params():
    out = run("01_plan_snapshot.py", str(SOURCE_DIR / "examples" / "03_slow_leader_blocked.json"),
              "--param", "v_max=25", "--dt", "1.0")
    assert out.returncode == 0, out.stderr
    rows = [line for line in out.stdout.splitlines() if line.strip() and line.strip()[0].isdigit()]
    assert len(rows) >= 6  # t = 0, 1, ..., 5


def test_01_plan_snapshot_bad_input():
    out = run("01_plan_snapshot.py", "no_such_scene")
    assert out.returncode == 2
    assert "no_such_scene" in out.stderr


def test_02_closed_loop(tmp_path):
    out = run("02_closed_loop.py", "--minutes", "0.1", "--vehicles", "20", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    assert "planning cycles:    30" in out.stdout
    if importlib.util.find_spec("matplotlib") is None:
        assert "matplotlib is not installed" in out.stdout
    else:
        assert (tmp_path / "speed_profile.png").exists()


def test_02_closed_loop_python_controller(tmp_path):
    out = run("02_closed_loop.py", "--minutes", "0.05", "--vehicles", "10", "--python-controller",
              "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    assert "planning cycles:    15" in out.stdout


def test_03_highway_env_without_highway_env():
    if importlib.util.find_spec("highway_env") is not None:
        pytest.skip("highway-env is installed: the example would run an episode")
    out = run("03_highway_env.py")
    assert out.returncode == 2
    assert "highway-env" in out.stderr and "not installed" in out.stderr
