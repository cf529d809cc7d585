#!/usr/bin/python3
"""Run the planner in closed loop on the built-in highway simulator and show the speed profile.

    PYTHONPATH=build/default/python /usr/bin/python3 examples/python/02_closed_loop.py --minutes 1
    ... 02_closed_loop.py --seed 3 --tracking perfect --out /tmp/asvp-run

The scenario is the paper's (highway-env's "highway": 4 lanes, 50 vehicles, density 0.5,
20 m/s limit, 5 Hz). With matplotlib installed the speed profile is plotted into
OUT/speed_profile.png (default OUT: the current directory); without it a table is printed.
--python-controller drives the ego from a controller written in Python (an
asvp.eval.CycleController subclass) instead of the C++ PlannerController.
"""

import argparse
import math
import pathlib
import sys

import asvp


class PythonController(asvp.eval.CycleController):
    """The planner driven from Python: plan, then feed forward the plan at 0.2 s."""

    def __init__(self, params, minutes):
        super().__init__()
        self.params = params
        self.planner = asvp.Planner(params)
        self.minutes = minutes
        self.road = None

    def plan(self, snapshot, record, detail):
        if self.road is None:  # one straight road for the whole run
            x = snapshot.ego.state.x
            self.road = asvp.Road.straight(snapshot.lanes, snapshot.lane_width, x - 1000.0,
                                           x + 2.0 * snapshot.speed_limit * self.minutes * 60.0 + 2000.0)
        e = snapshot.ego.state
        inp = asvp.PlanningInput(road=self.road)
        inp.ego.cartesian = asvp.CartesianState(x=e.x, y=e.y, heading=asvp.sim.course(e), speed=e.speed,
                                                accel=e.accel, curvature=e.curvature)
        inp.agents = [asvp.Agent(id=a.id, x=a.state.x, y=a.state.y, heading=a.state.heading,
                                 speed=max(a.state.speed, 0.0), length=a.length, width=a.width)
                      for a in snapshot.agents]
        result = self.planner.plan(inp)
        record.status, record.status_name = int(result.status), result.status.label
        record.fallback, record.behavior = result.fallback, result.behavior.label
        record.target_lane, record.total_us = result.target_lane, result.timing.total_us
        if not result.has_trajectory():
            return asvp.sim.EgoCommand(accel=-self.params.a_s_max)
        p = result.trajectory.at(min(0.2, result.trajectory.duration))
        return asvp.sim.EgoCommand(accel=p.accel, steering=math.atan(self.params.wheelbase * p.curvature),
                                   target_lane=result.target_lane)


def plot(run, params, out_dir):
    """The speed profile as a PNG; False when matplotlib is not installed."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(9, 5))
    ax1.plot(run.time, run.v_lon, lw=1)
    ax1.axhline(params.v_max, color="r", ls="--", lw=0.8)
    ax1.fill_between(run.time, 0, params.v_max, where=run.following, color="0.9", label="following")
    ax1.set_ylabel("longitudinal speed [m/s]")
    ax1.legend(loc="lower right")
    ax2.plot(run.time, run.v_lat, lw=1)
    ax2.axhline(params.v_d_max, color="r", ls="--", lw=0.8)
    ax2.axhline(-params.v_d_max, color="r", ls="--", lw=0.8)
    ax2.set_ylabel("lateral speed [m/s]")
    ax2.set_xlabel("time [s]")
    out = out_dir / "speed_profile.png"
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot:               {out}")
    return True


def print_profile(run, every=10.0):
    print(f"speed profile (every {every:g} s; matplotlib is not installed, so no plot):")
    print("      t    v_lon    v_lat  following")
    next_t = 0.0
    for t, vl, vd, f in zip(run.time, run.v_lon, run.v_lat, run.following):
        if t + 1e-9 >= next_t:
            print(f"{t:7.1f} {vl:8.2f} {vd:8.3f}  {'yes' if f else 'no'}")
            next_t += every


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=1.0, help="simulated time [min]")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--vehicles", type=int, default=50)
    parser.add_argument("--tracking", choices=["feedforward", "perfect"], default="feedforward")
    parser.add_argument("--python-controller", action="store_true", help="drive from a Python CycleController")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."), help="directory of the plot")
    args = parser.parse_args(argv)

    config = asvp.eval.ClosedLoopConfig(minutes=args.minutes, tracking=asvp.eval.parse_tracking(args.tracking))
    config.sim.vehicles = args.vehicles
    config.episode_log = False
    params = config.planner_params()
    controller = PythonController(params, args.minutes) if args.python_controller else None
    run = asvp.eval.run_closed_loop(config, args.seed, controller)

    m = run.metrics
    print(f"simulated:          {m.simulated_s:.1f} s ({'completed' if m.completed else 'stopped'})")
    print(f"collisions:         {len(m.collisions)}")
    print(f"planning cycles:    {m.cycles} ({m.planning_failures} not successful, {m.fallbacks} fallbacks)")
    print(f"statuses:           {dict(m.statuses)}")
    print(f"mean speed:         {m.mean_speed:.2f} m/s over {m.distance:.0f} m")
    print(f"lane changes:       {m.lane_changes}")
    print(f"following:          {m.following_s:.1f} s")
    print(f"cycle time:         median {m.cycle_time_us.median / 1000:.2f} ms, max {m.cycle_time_us.max / 1000:.2f} ms")
    if not plot(run, params, args.out):
        print_profile(run)
    return 0


if __name__ == "__main__":
    sys.exit(main())
