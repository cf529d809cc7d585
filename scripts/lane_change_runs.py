#!/usr/bin/env python3
"""What the closed loop's lane-change counts are made of (docs/results.md, session 10).

Reads the per-cycle CSVs of `asvp closed-loop --out DIR` (cycles_seed*.csv) and splits each
run's chosen behaviours into lane-change runs: from a cycle that leaves `keep` to the next
`keep`. The runner counts such a start in `lane_change_starts` and, when the run ends in the
lane it started in, in `aborted_lane_changes`; `lane_changes` counts the times the ego centre
settles within 1 m of another lane's centre. A run that ends in another lane may have crossed
more than one lane: each cycle plans at most one lane change from the lane the ego is in, so a
run that goes on after the crossing chains the next one. This script counts the runs by the
number of lanes between their start and end lane, and lists the multi-lane ones.

Usage: scripts/lane_change_runs.py [--list N] CYCLES.csv [...]
"""
import argparse
import collections
import csv


def lane_change_runs(path):
    """(start time, end time, start lane, end lane, behaviours) per completed run."""
    runs = []
    prev = "keep"
    start = None
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            behaviour = row["behavior"]
            t = float(row["time"])
            lane = int(row["ego_lane"])
            if prev == "keep" and behaviour != "keep":
                start = (t, lane, [behaviour])
            elif start is not None and behaviour not in ("keep", start[2][-1]):
                start[2].append(behaviour)
            elif prev != "keep" and behaviour == "keep" and start is not None:
                runs.append((start[0], t, start[1], lane, start[2]))
                start = None
            prev = behaviour
    return runs, start is not None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--list", type=int, default=10, help="multi-lane runs to list (default 10)")
    ap.add_argument("csv", nargs="+")
    a = ap.parse_args()
    by_lanes = collections.Counter()
    flips = 0
    open_at_end = 0
    multi = []
    for path in a.csv:
        runs, still_open = lane_change_runs(path)
        open_at_end += still_open
        for t0, t1, lane0, lane1, behaviours in runs:
            crossed = abs(lane1 - lane0)
            by_lanes[crossed] += 1
            flips += len(behaviours) > 1
            if crossed > 1:
                multi.append((path, t0, t1, lane0, lane1))
    total = sum(by_lanes.values())
    print("lane-change runs (a start to the next keep): %d, plus %d still open at the end" % (total, open_at_end))
    for crossed in sorted(by_lanes):
        label = "aborted (ended in the start lane)" if crossed == 0 else "crossed %d lane%s" % (crossed, "s" * (crossed > 1))
        print("  %-36s %5d" % (label, by_lanes[crossed]))
    print("  runs that switched left <-> right     %5d" % flips)
    print("lane crossings in completed runs: %d" % sum(k * v for k, v in by_lanes.items()))
    for path, t0, t1, lane0, lane1 in multi[: a.list]:
        print("  %s: %.1f-%.1f s, lane %d -> %d" % (path, t0, t1, lane0, lane1))


if __name__ == "__main__":
    main()
