#!/usr/bin/python3
"""Plan one snapshot with the asvp planner and print what it decided.

    PYTHONPATH=build/default/python /usr/bin/python3 examples/python/01_plan_snapshot.py
    ... 01_plan_snapshot.py examples/03_slow_leader_blocked.json --param v_max=25 --dt 0.2
    ... 01_plan_snapshot.py dense_traffic            (a built-in example by name)

Exit status: 0 with a trajectory (fallbacks included), 1 without one, 2 for unreadable input.
"""

import argparse
import pathlib
import sys

import asvp


def load(spec, base):
    """A JSON snapshot file, or the name of a built-in example scene."""
    path = pathlib.Path(spec)
    if path.suffix == ".json" or path.exists():
        return asvp.data.load_snapshot(path, base)
    return asvp.data.example_snapshot(spec, base)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("snapshot", nargs="?", default="slow_leader_free_left",
                        help="snapshot file or built-in example name (%s)" % ", ".join(asvp.data.example_names()))
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="override a PlannerParams field (repeatable)")
    parser.add_argument("--dt", type=float, default=0.5, help="step of the printed samples [s]")
    args = parser.parse_args(argv)

    try:
        base = asvp.PlannerParams()
        for assignment in args.param:
            asvp.data.set_param_assignment(base, assignment)
        snap = load(args.snapshot, base)
    except asvp.data.DataError as error:
        print(f"01_plan_snapshot: {error}", file=sys.stderr)
        return 2

    planner = asvp.Planner(snap.params)
    result = planner.plan(snap.input)

    print(f"scene:       {snap.name or args.snapshot} ({len(snap.input.road.lanes)} lanes, "
          f"{len(snap.input.agents)} agents)")
    print(f"status:      {result.status.label} ({int(result.status)})  {result.message}")
    print(f"behaviour:   {result.behavior.label}{'  (fallback)' if result.fallback else ''}")
    print(f"target lane: {result.target_lane}")
    print(f"planning:    {result.timing.total_us / 1000.0:.2f} ms, {result.qps_solved} QP solves, "
          f"{len(result.voxels)} voxels")
    print("candidates:")
    for c in result.candidates:
        cost = f"cost {c.selection_cost:.3f}" if c.failure == asvp.CandidateFailure.NONE else c.reason
        print(f"  {c.behavior.label:5s}  {c.failure.label:19s}  layers {c.layers_used}  {cost}")
    if not result.has_trajectory():
        return 1

    samples = result.trajectory.sample(dt=args.dt)
    print(f"trajectory ({result.trajectory.duration:.1f} s; s as in the snapshot):")
    print("     t        s        d    speed    accel        x        y")
    for i in range(len(samples["t"])):
        print(f"{samples['t'][i]:6.2f} {samples['s'][i] + snap.s_offset:8.2f} {samples['d'][i]:8.3f} "
              f"{samples['speed'][i]:8.3f} {samples['accel'][i]:8.3f} {samples['x'][i]:8.2f} {samples['y'][i]:8.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
