#!/usr/bin/python3
"""Runs `asvp plan FILE --json` and checks the result JSON (standard library only).

Checks: exit status 0, the required keys, samples covering [0, duration] every <= 0.1 s, every
sample inside the default kinematic limits unless the result is a fallback, and for straight-road
snapshots that the first sample sits at the snapshot's ego s and d.

  check_plan_json.py --asvp BIN --input FILE [--text] [--repeat] [-- extra plan args]
  check_plan_json.py --asvp BIN --data-dir DIR --scene NAME ...   (exit 77 = skipped when DIR is missing)
  check_plan_json.py --asvp BIN --input FILE --expect-exit 2      (only the exit status and stderr)
"""

import argparse
import json
import math
import os
import subprocess
import sys

SKIP = 77
TOL = 1e-6
# Default PlannerParams limits (include/asvp/params.hpp): |s_ddot|, |s_jerk|, s_dot range,
# |d_dot|, |d_ddot|, |d_jerk|.
LIMITS = {"s_ddot": 2.0, "s_jerk": 2.0, "d_dot": 2.0, "d_ddot": 2.0, "d_jerk": 2.0}
# With "braking_reserve": true the plan may brake (s_ddot down to -emergency_decel) at up to
# emergency_jerk; acceleration stays within the comfort limit.
EMERGENCY_DECEL, EMERGENCY_JERK = 6.0, 10.0
V_MIN, V_MAX = 0.0, 20.0

TOP_KEYS = ["status", "status_code", "behavior", "fallback", "message", "target_lane", "timing_us",
            "samples", "candidates", "voxels", "corridor"]
TIMING_KEYS = ["input", "voxels", "graph", "qp_build", "qp_solve", "verification", "total"]
SAMPLE_KEYS = ["t", "s", "d", "s_dot", "d_dot", "s_ddot", "d_ddot", "s_jerk", "d_jerk", "x", "y",
               "heading", "speed", "accel", "curvature"]
CANDIDATE_KEYS = ["behavior", "failure", "reason", "cost", "layers_used", "tail_removals", "sequence"]
VOXEL_KEYS = ["lane", "s", "d", "front_agent", "rear_agent"]
BEHAVIORS = ["keep", "left", "right"]

errors = []


def fail(msg):
    errors.append(msg)


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def check_result(r, input_path):
    for k in TOP_KEYS:
        if k not in r:
            fail("missing top-level key %r" % k)
    if errors:
        return
    if not isinstance(r["status"], str) or not r["status"]:
        fail("status is not a name: %r" % r["status"])
    if not isinstance(r["status_code"], int):
        fail("status_code is not an integer: %r" % r["status_code"])
    if (r["status"] == "success") != (r["status_code"] == 0):
        fail("status %r does not match status_code %r" % (r["status"], r["status_code"]))
    if r["behavior"] not in BEHAVIORS:
        fail("behavior %r is not one of %s" % (r["behavior"], BEHAVIORS))
    if not isinstance(r["fallback"], bool):
        fail("fallback is not a boolean")
    for k in TIMING_KEYS:
        if not is_num(r["timing_us"].get(k)) or r["timing_us"][k] < 0:
            fail("timing_us.%s missing or negative: %r" % (k, r["timing_us"].get(k)))

    cands = r["candidates"]
    if [c.get("behavior") for c in cands] != BEHAVIORS:
        fail("candidates are not keep, left, right: %r" % [c.get("behavior") for c in cands])
    for c in cands:
        for k in CANDIDATE_KEYS:
            if k not in c:
                fail("candidate %s lacks %r" % (c.get("behavior"), k))
    if not r["fallback"]:
        chosen = cands[BEHAVIORS.index(r["behavior"])] if r["behavior"] in BEHAVIORS else {}
        if chosen.get("failure") != "none":
            fail("no fallback, but the chosen candidate failed: %r" % chosen.get("failure"))
        if not isinstance(r["corridor"], dict) or not r["corridor"].get("segments"):
            fail("no fallback, but no corridor of the chosen candidate")

    for layer in r["voxels"]:
        for k in ("lt", "ut", "voxels"):
            if k not in layer:
                fail("voxel layer lacks %r" % k)
        for v in layer.get("voxels", []):
            for k in VOXEL_KEYS:
                if k not in v:
                    fail("voxel lacks %r" % k)

    samples = r["samples"]
    duration = r.get("duration")
    if not samples:
        fail("no samples")
        return
    if not is_num(duration) or duration <= 0:
        fail("duration is not positive: %r" % duration)
        return
    for i, p in enumerate(samples):
        for k in SAMPLE_KEYS:
            if not is_num(p.get(k)):
                fail("sample %d: %s is not a finite number: %r" % (i, k, p.get(k)))
    if errors:
        return
    if abs(samples[0]["t"]) > 1e-9:
        fail("first sample at t = %r, not 0" % samples[0]["t"])
    if abs(samples[-1]["t"] - duration) > 1e-6:
        fail("last sample at t = %r, duration %r" % (samples[-1]["t"], duration))
    for a, b in zip(samples, samples[1:]):
        step = b["t"] - a["t"]
        if not (0 < step <= 0.1 + 1e-9):
            fail("sample step %r between t = %r and %r" % (step, a["t"], b["t"]))
            break
    if not isinstance(r.get("braking_reserve"), bool):
        fail("braking_reserve is missing or not a boolean")
    if not r["fallback"]:
        reserve = r.get("braking_reserve") is True
        for p in samples:
            for k, lim in LIMITS.items():
                if reserve and k == "s_ddot":
                    if p[k] > lim + TOL or p[k] < -EMERGENCY_DECEL - TOL:
                        fail("t = %.2f: s_ddot = %.6f outside [%g, %g]" % (p["t"], p[k], -EMERGENCY_DECEL, lim))
                    continue
                if reserve and k == "s_jerk":
                    lim = EMERGENCY_JERK
                if abs(p[k]) > lim + TOL:
                    fail("t = %.2f: |%s| = %.6f > %g" % (p["t"], k, abs(p[k]), lim))
            if p["s_dot"] < V_MIN - TOL or p["s_dot"] > V_MAX + TOL:
                fail("t = %.2f: s_dot = %.6f outside [%g, %g]" % (p["t"], p["s_dot"], V_MIN, V_MAX))

    # A straight-road snapshot: the trajectory starts at the ego's s and d (output convention:
    # s as in the snapshot, d from the ego lane's centre).
    if input_path.endswith(".json"):
        with open(input_path) as f:
            snap = json.load(f)
        road = snap.get("road", {})
        ego = snap.get("ego", {})
        if isinstance(road.get("lanes"), int) and "s" in ego:
            if abs(samples[0]["s"] - ego["s"]) > 1e-6:
                fail("first sample s = %r, snapshot ego s = %r" % (samples[0]["s"], ego["s"]))
            if abs(samples[0]["d"] - ego.get("d", 0.0)) > 1e-6:
                fail("first sample d = %r, snapshot ego d = %r" % (samples[0]["d"], ego.get("d", 0.0)))
            lane_y = ego["lane"] * road["lane_width"] + ego.get("d", 0.0)
            if abs(samples[0]["x"] - ego["s"]) > 1e-6 or abs(samples[0]["y"] - lane_y) > 1e-6:
                fail("first sample (x, y) = (%r, %r), expected (%r, %r)"
                     % (samples[0]["x"], samples[0]["y"], ego["s"], lane_y))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--asvp", required=True)
    ap.add_argument("--input")
    ap.add_argument("--data-dir")
    ap.add_argument("--scene")
    ap.add_argument("--text", action="store_true", help="also run the text mode and check its exit status")
    ap.add_argument("--repeat", action="store_true",
                    help="run twice and require the same JSON apart from timing_us (determinism)")
    ap.add_argument("--expect-exit", type=int, help="only check the exit status (and a message on stderr)")
    ap.add_argument("extra", nargs="*", help="further arguments of `asvp plan` (after --)")
    a = ap.parse_args()

    if a.data_dir is not None:
        if not os.path.isdir(a.data_dir):
            print("SKIP: data directory %s not found" % a.data_dir)
            return SKIP
        path = os.path.join(a.data_dir, a.scene)
        if not os.path.isfile(path):
            print("SKIP: scene %s not found" % path)
            return SKIP
    else:
        path = a.input

    if a.expect_exit is not None:
        p = subprocess.run([a.asvp, "plan", path] + a.extra, capture_output=True, text=True, timeout=300)
        if p.returncode != a.expect_exit:
            fail("exit status %d, expected %d (stderr: %s)" % (p.returncode, a.expect_exit, p.stderr.strip()))
        if a.expect_exit != 0 and not p.stderr.strip():
            fail("no message on stderr")
        if a.expect_exit == 2 and p.stdout.strip():
            fail("unusable input, but something on stdout: %s" % p.stdout[:200])
        print("stderr: " + p.stderr.strip())
    else:
        p = subprocess.run([a.asvp, "plan", path, "--json"] + a.extra, capture_output=True, text=True,
                           timeout=300)
        if p.returncode != 0:
            fail("exit status %d (stderr: %s)" % (p.returncode, p.stderr.strip()))
        else:
            try:
                r = json.loads(p.stdout)
            except ValueError as e:
                fail("output is not JSON: %s" % e)
                r = None
            if r is not None:
                check_result(r, path)
                if a.repeat:
                    q = subprocess.run([a.asvp, "plan", path, "--json"] + a.extra, capture_output=True,
                                       text=True, timeout=300)
                    r2 = json.loads(q.stdout) if q.returncode == 0 else None
                    if r2 is None:
                        fail("second run: exit status %d" % q.returncode)
                    else:
                        r.pop("timing_us", None)
                        r2.pop("timing_us", None)
                        if r != r2:
                            fail("two runs on the same input differ (beyond timing_us)")
                print("%s: %s (%s), %s, fallback %s, %d samples over %.2f s"
                      % (os.path.basename(path), r.get("status"), r.get("status_code"), r.get("behavior"),
                         r.get("fallback"), len(r.get("samples", [])), r.get("duration") or 0))
        if a.text:
            t = subprocess.run([a.asvp, "plan", path] + a.extra, capture_output=True, text=True, timeout=300)
            if t.returncode != 0:
                fail("text mode: exit status %d" % t.returncode)
            for word in ("status:", "behavior:", "fallback:", "candidates:", "trajectory"):
                if word not in t.stdout:
                    fail("text mode: %r missing from the output" % word)

    for e in errors:
        print("FAIL: " + e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
