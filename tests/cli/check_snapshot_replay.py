#!/usr/bin/env python3
"""Check of `asvp closed-loop --snapshot-at`: a written snapshot replays its cycle.

For a short closed-loop run in dense traffic, the planner input of several planning instants
is written with --snapshot-at; `asvp plan --json` on each file must give the cycle the run
logged: the same status, behaviour and target lane (cycles CSV) and the same trajectory
(episode log, 3 decimals). A snapshot that lost anything of the input (agents held over, the
clipped acceleration, the ego lane) plans differently. Also: one file per requested time, the
nearest planning instant, and exit status 2 for a negative time or the reference driver.
Standard library only.
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys

SEED = 33
TIMES = [0.0, 2.2, 2.6, 3.13, 4.0, 17.42, 29.93]  # nearest instants: 0, 2.2, 2.6, 3.2, 4, 17.4, 30
INSTANTS = ["0.000", "2.200", "2.600", "3.200", "4.000", "17.400", "30.000"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, expect):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if p.returncode != expect:
        fail("%s: exit status %d, expected %d\nstdout:\n%s\nstderr:\n%s"
             % (" ".join(cmd), p.returncode, expect, p.stdout, p.stderr))
    return p.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--asvp", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    out = os.path.join(a.work, "run")
    run([a.asvp, "closed-loop", "--seed", str(SEED), "--minutes", "0.55", "--density", "1.5",
         "--quiet", "--out", out, "--snapshot-at", ",".join(str(t) for t in TIMES)], 0)

    written = sorted(f for f in os.listdir(out) if f.startswith("snapshot_"))
    expected = sorted("snapshot_seed%d_t%s.json" % (SEED, t) for t in INSTANTS)
    if written != expected:
        fail("snapshot files %s, expected %s" % (written, expected))

    with open(os.path.join(out, "cycles_seed%d.csv" % SEED), newline="") as f:
        cycles = {r["time"]: r for r in csv.DictReader(f)}
    logged = {}
    with open(os.path.join(out, "episode_seed%d.jsonl" % SEED)) as f:
        for line in f:
            j = json.loads(line)
            if j.get("type") == "cycle":
                logged["%.3f" % j["t"]] = j

    lane_changes = 0
    for t in INSTANTS:
        path = os.path.join(out, "snapshot_seed%d_t%s.json" % (SEED, t))
        result = json.loads(run([a.asvp, "plan", "--json", path], 0))
        row = cycles[t]
        if result["status"] != row["status"] or result["behavior"] != row["behavior"]:
            fail("t = %s: replay %s / %s, the run %s / %s"
                 % (t, result["status"], result["behavior"], row["status"], row["behavior"]))
        if result["target_lane"] != int(row["target_lane"]):
            fail("t = %s: replay target lane %d, the run %s" % (t, result["target_lane"], row["target_lane"]))
        lane_changes += result["behavior"] != "keep"
        # The logged trajectory: [t, x, y, speed, s, d] every 0.2 s, 3 decimals.
        samples = {round(p["t"], 6): p for p in result["samples"]}
        traj = logged[t]["trajectory"]
        if len(traj) < 2:
            fail("t = %s: the episode logged no trajectory" % t)
        for tt, x, y, v, _, _ in traj:
            p = samples.get(round(tt, 6))
            if p is None:
                fail("t = %s: replay has no sample at %.1f s" % (t, tt))
            for name, got, want in (("x", p["x"], x), ("y", p["y"], y), ("speed", p["speed"], v)):
                if abs(got - want) > 1.5e-3:
                    fail("t = %s, sample %.1f s: replay %s = %.6f, the run %.3f" % (t, tt, name, got, want))

    run([a.asvp, "closed-loop", "--minutes", "0.1", "--quiet", "--out", os.path.join(a.work, "neg"),
         "--snapshot-at", "-1"], 2)
    run([a.asvp, "closed-loop", "--minutes", "0.1", "--quiet", "--out", os.path.join(a.work, "ref"),
         "--driver", "idm-mobil", "--snapshot-at", "1"], 2)
    print("OK: %d snapshots replay their cycles (%d with a lane change)" % (len(INSTANTS), lane_changes))


if __name__ == "__main__":
    main()
