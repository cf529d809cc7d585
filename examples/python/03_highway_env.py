#!/usr/bin/python3
"""Drive highway-env's ego vehicle with the asvp planner (ContinuousAction, 5 Hz).

    PYTHONPATH=build/default/python python3 examples/python/03_highway_env.py --seconds 40
    ... 03_highway_env.py --perfect-tracking --render

Needs gymnasium and highway-env 1.8 to 1.10 (`pip install "highway-env>=1.8,<1.11"`); without
them it says so and exits with status 2. Each policy step plans on env.unwrapped.road and sends
the plan's acceleration and steering = atan(LENGTH * curvature) at t = 0.2 s, normalised to the
action ranges (asvp.highway_env.PlannerDriver). --perfect-tracking also puts the ego on the
plan after every step.
"""

import argparse
import sys

import asvp
from asvp import highway_env as adapter

# The paper's scenario in highway-env's "highway" environment.
CONFIG = {
    "action": {"type": "ContinuousAction"},
    "lanes_count": 4,
    "vehicles_count": 50,
    "vehicles_density": 0.5,
    "policy_frequency": 5,
    "simulation_frequency": 15,
    "duration": 40,
    "offroad_terminal": False,
}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=40.0, help="episode length [s]")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--v-max", type=float, default=25.0, help="planner speed limit [m/s]")
    parser.add_argument("--perfect-tracking", action="store_true")
    parser.add_argument("--render", action="store_true", help="show the window (needs pygame)")
    args = parser.parse_args(argv)

    try:
        import gymnasium as gym
        import highway_env  # noqa: F401  (registers the environments)
    except ImportError as error:
        print(f"03_highway_env: this example needs gymnasium and highway-env 1.8-1.10, which are not "
              f"installed ({error.name} is missing). Install them with\n"
              f"    pip install \"highway-env>=1.8,<1.11\"\n"
              f"The adapter itself (asvp.highway_env) needs neither; see docs/python.md.", file=sys.stderr)
        return 2

    env = gym.make("highway-v0", render_mode="human" if args.render else None)
    config = dict(CONFIG, duration=int(args.seconds))
    env.unwrapped.configure(config)
    env.reset(seed=args.seed)
    driver = adapter.PlannerDriver(env, asvp.PlannerParams(v_max=args.v_max),
                                   perfect_tracking=args.perfect_tracking)

    steps = int(args.seconds * config["policy_frequency"])
    x0 = float(env.unwrapped.vehicle.position[0])
    failures = 0
    for k in range(steps):
        action = driver.act(env)
        if driver.result.status != asvp.Status.SUCCESS:
            failures += 1
        _, _, terminated, truncated, _ = env.step(action)
        driver.after_step(env)
        ego = env.unwrapped.vehicle
        if k % config["policy_frequency"] == 0:
            lane = ego.lane_index[2]
            print(f"t = {k / config['policy_frequency']:5.1f} s  lane {lane}  speed {ego.speed:5.2f} m/s  "
                  f"{driver.result.behavior.label:5s} {driver.result.status.label}")
        if terminated or truncated:
            break
    ego = env.unwrapped.vehicle
    print(f"distance {float(ego.position[0]) - x0:.0f} m, crashed: {bool(ego.crashed)}, "
          f"cycles not successful: {failures}")
    env.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
