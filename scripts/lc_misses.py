#!/usr/bin/env python3
"""Why lane-change cases of `asvp open-loop` do not end in the target lane.

Reads the output folder of `asvp open-loop` (cases.csv and the case files written with
`--log-voxels all`, the default) and prints, per lane-change case that is not a success, the
outcome and per planning cycle before the ego reached the target lane why the desired
behaviour (the lane change towards the target) was not planned, then the counts over all cases.

Per cycle, in this order:
  in_target               the ego is already in the target lane
  target_not_neighbour    the target lane is not the left or right neighbour of the ego lane
                          (the planner has no behaviour towards it)
  planned                 the desired candidate succeeded (and was chosen)
  qp_failed, verification (agent id) the candidate's own failure
  no_sequence:<check>     no voxel sequence: the graph check that rejected every lane-change edge,
                          reconstructed from the logged voxels (C voxels reachable from the root
                          over C -> C edges with positive s overlap; every edge C(i-1) -> X(i) into
                          the target lane X; the furthest check any edge passes decides):
      no_target_voxel     the target lane has no free voxel in any layer >= 1
      s_overlap           no target voxel overlaps a reachable C voxel of the previous layer in s
      four_way            every overlapping edge fails the 4-way switch condition
      cost_cutoff         every edge passing the 4-way check costs more than the cut-off
      lateral_reach       some edge passes s overlap, 4-way and the cut-off, so the lateral reach
                          check (not reconstructible from the log) rejected it
The logged voxel bounds are rounded to 1 mm; checks use them as they are.

For the human of the same case: the first time its recorded lane is the target lane for good,
and the spacing it took there (rear bumper of the next vehicle ahead to front bumper of the
next vehicle behind in the target lane, along the human's heading, from the agents in the case
file, i.e. those given to the planner at some cycle).

Usage: scripts/lc_misses.py OUT_DIR [--method asvp] [--cutoff 0.6] [--a-max 2.0] [--cycles]
Python 3 standard library only.
"""

import argparse
import collections
import csv
import json
import math
import os
import sys

LANE_BIT = {"R": 1, "C": 2, "L": 4}


def load_case(out_dir, method, case_id):
    # The file name as asvp writes it: every character but [A-Za-z0-9._-] becomes '_'.
    stem = "".join(c if (c.isascii() and c.isalnum()) or c in "-_." else "_" for c in method + "_" + case_id)
    name = stem + ".json"
    with open(os.path.join(out_dir, "cases", name)) as f:
        return json.load(f)


def edge_cost(child, parent, a_max):
    tau = child["lt"]
    scale = a_max * tau * tau
    if not scale > 0.0:
        return 0.0
    overlap = min(child["s_hi"], parent["s_hi"]) - max(child["s_lo"], parent["s_lo"])
    return min(1.0, max(0.0, 1.0 - overlap / scale))


def layers_of(cycle):
    out = []
    for layer in cycle.get("layers", []):
        vox = []
        for v in layer["voxels"]:
            index, lane, s_lo, s_hi, d_lo, d_hi = v[:6]
            vox.append({"index": index, "lane": lane, "s_lo": s_lo, "s_hi": s_hi,
                        "lt": layer["lt"], "ut": layer["ut"]})
        out.append(vox)
    return out


def overlap(a, b):
    return min(a["s_hi"], b["s_hi"]) - max(a["s_lo"], b["s_lo"])


def no_sequence_check(cycle, tag, cutoff, a_max):
    """The furthest graph check any lane-change edge into lane `tag` passes (see the header)."""
    layers = layers_of(cycle)
    if not layers:
        return "no_voxels_logged"
    s0 = cycle["ego"]["s"]
    reach = [set() for _ in layers]
    for v in layers[0]:
        if v["lane"] == "C" and v["s_lo"] - 1e-3 <= s0 <= v["s_hi"] + 1e-3:
            reach[0].add(v["index"])
            break
    for i in range(1, len(layers)):
        for c in layers[i]:
            if c["lane"] != "C":
                continue
            for p in layers[i - 1]:
                if p["lane"] == "C" and p["index"] in reach[i - 1] and overlap(c, p) > 0.0:
                    reach[i].add(c["index"])
                    break
    stage = 0  # 0 no target voxel, 1 voxels, 2 s overlap, 3 4-way, 4 cost
    for i in range(1, len(layers)):
        for x in layers[i]:
            if x["lane"] != tag:
                continue
            stage = max(stage, 1)
            for p in layers[i - 1]:
                if p["lane"] != "C" or p["index"] not in reach[i - 1]:
                    continue
                if not overlap(x, p) > 0.0:
                    continue
                stage = max(stage, 2)
                four = False
                lo = max(x["s_lo"], p["s_lo"])
                hi = min(x["s_hi"], p["s_hi"])
                for t in layers[i - 1]:
                    if t["lane"] != tag:
                        continue
                    lo3, hi3 = max(lo, t["s_lo"]), min(hi, t["s_hi"])
                    if not hi3 - lo3 > 0.0:
                        continue
                    for c in layers[i]:
                        if c["lane"] == "C" and min(hi3, c["s_hi"]) - max(lo3, c["s_lo"]) > 0.0:
                            four = True
                if not four:
                    continue
                stage = max(stage, 3)
                if edge_cost(x, p, a_max) > cutoff:
                    continue
                stage = max(stage, 4)
    return ["no_target_voxel", "s_overlap", "four_way", "cost_cutoff", "lateral_reach"][stage]


def cycle_cause(cycle, target, cutoff, a_max):
    if cycle["ego_lane"] == target:
        return "in_target"
    lanes = cycle["lanes"]  # R, C, L rows: exists, lane_index, centre, d_lo, d_hi
    want = None
    if lanes[2][0] and lanes[2][1] == target:
        want, tag = 1, "L"
    elif lanes[0][0] and lanes[0][1] == target:
        want, tag = 2, "R"
    if want is None:
        return "target_not_neighbour"
    cand = cycle["candidates"][want]
    failure = cand["failure"]
    if failure == "none":
        return "planned"
    if failure == "no_sequence":
        return "no_sequence:" + no_sequence_check(cycle, tag, cutoff, a_max)
    if failure == "verification_failed":
        words = cand["reason"].split()
        agent = words[words.index("id") + 1] if "id" in words else "?"
        return "verification:agent " + agent
    return failure + (":" + cand["reason"] if cand["reason"] else "")


def human_crossing(case):
    """First track time from which the human's lane is the target lane to the end, and the
    spacing it took in the target lane then (m), with its speed (m/s)."""
    cols = case["track_columns"]
    ti, li = cols.index("t"), cols.index("lane")
    track = case["human_track"]
    target = case["target_lane"]
    k = len(track)
    while k > 0 and track[k - 1][li] == target:
        k -= 1
    if k >= len(track):
        return None
    row = track[k]
    t = row[ti]
    x, y, heading, speed = row[1], row[2], row[3], row[4]
    ux, uy = math.cos(heading), math.sin(heading)
    # The side of the lane change: where the human was a second before, relative to now.
    before = track[max(0, k - 20)]
    side = -((before[1] - x) * -uy + (before[2] - y) * ux)  # > 0: moving to the left
    side = 1.0 if side >= 0.0 else -1.0
    ahead, behind = None, None
    half = 0.5 * 4.9  # typical car length: the human's own is not in the case file
    for agent in case["agents"]:
        states = agent["states"]
        best = min(states, key=lambda s: abs(s[0] - t)) if states else None
        if best is None or abs(best[0] - t) > 0.11:
            continue
        dx, dy = best[1] - x, best[2] - y
        lon = dx * ux + dy * uy
        lat = (-dx * uy + dy * ux) * side
        if not (0.3 <= lat <= 4.0):
            continue
        gap = abs(lon) - 0.5 * agent["length"] - half
        if lon > 0 and (ahead is None or gap < ahead):
            ahead = gap
        if lon <= 0 and (behind is None or gap < behind):
            behind = gap
    return {"t": t, "speed": speed, "ahead": ahead, "behind": behind}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--method", default="asvp")
    ap.add_argument("--cutoff", type=float, default=0.6, help="lane_change_cost_cutoff of the run")
    ap.add_argument("--a-max", type=float, default=2.0, help="a_s_max of the run")
    ap.add_argument("--cycles", action="store_true", help="print every cycle's cause")
    args = ap.parse_args()

    with open(os.path.join(args.out_dir, "cases.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["maneuver"] == "LC" and r["method"] == args.method]
    if not rows:
        sys.exit("no LC cases of method %s in %s" % (args.method, args.out_dir))
    per_case = collections.Counter()
    cycles_total = collections.Counter()
    outcomes = collections.Counter()
    for r in rows:
        outcome = "success" if r["success"] == "1" else ("failure" if r["failure"] == "1" else "missed")
        outcomes[outcome] += 1
        if outcome == "success":
            continue
        case = load_case(args.out_dir, args.method, r["case"])
        causes = [cycle_cause(c, case["target_lane"], args.cutoff, args.a_max) for c in case["cycles"]]
        count = collections.Counter(causes)
        # Where the planned lane changes cross: the switch layer of the desired candidate (the
        # last layer still in the ego lane) in the cycles it was planned.
        switches = collections.Counter()
        for c, cause in zip(case["cycles"], causes):
            if cause == "planned":
                want = 1 if c["lanes"][2][0] and c["lanes"][2][1] == case["target_lane"] else 2
                seq = c["candidates"][want]["sequence"]
                switches[seq["switch_layer"] if seq else None] += 1
        cycles_total.update(count)
        before = [c for c in causes if c != "in_target"]
        # The case's cause: the most frequent one among the cycles outside the target lane
        # (ties: the first in the order above, by name).
        main_cause = "reached target, failed" if not before else \
            sorted(collections.Counter(before).items(), key=lambda kv: (-kv[1], kv[0]))[0][0]
        if main_cause.startswith("verification:"):
            main_cause = "verification"
        per_case[(outcome, main_cause)] += 1
        human = human_crossing(case)
        hs = "human: no crossing found" if human is None else \
            "human crosses at %.1f s of %.1f at %.1f m/s, target-lane spacing ahead %s / behind %s m" % (
                human["t"], float(r["window"]), human["speed"],
                "-" if human["ahead"] is None else "%.1f" % human["ahead"],
                "-" if human["behind"] is None else "%.1f" % human["behind"])
        print("%-8s %-30s lane %s -> %s, end %s, fallback cycles %s: %s" % (
            outcome, r["case"], r["start_lane"], r["target_lane"], r["end_lane"], r["fallback_cycles"], main_cause))
        print("         cycles: %s" % ", ".join("%s %d" % kv for kv in sorted(count.items(), key=lambda kv: -kv[1])))
        if switches:
            print("         switch layer of the planned lane changes: %s" % ", ".join(
                "%s: %d" % kv for kv in sorted(switches.items(), key=lambda kv: str(kv[0]))))
        print("         " + hs)
        if args.cycles:
            for c, cause in zip(case["cycles"], causes):
                print("           t %5.1f %-8s %-40s %s" % (c["t"], c["behavior"], cause, c["message"]))
    print()
    print("outcomes of %d LC cases: %s" % (len(rows), ", ".join("%s %d" % kv for kv in sorted(outcomes.items()))))
    print("cases not successful, by outcome and main cause (most frequent cause of the cycles outside the target lane):")
    for (outcome, cause), n in sorted(per_case.items(), key=lambda kv: (kv[0][0], -kv[1], kv[0][1])):
        print("  %-8s %-36s %d" % (outcome, cause, n))
    print("cycles of those cases, by cause:")
    for cause, n in sorted(cycles_total.items(), key=lambda kv: -kv[1]):
        print("  %-44s %d" % (cause, n))


if __name__ == "__main__":
    main()
