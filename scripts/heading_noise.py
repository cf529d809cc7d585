#!/usr/bin/env python3
"""Spurious lateral speed in recorded headings (docs/results.md, lateral_prediction_min_speed).

For every recorded state of every vehicle in the CommonRoad files given, the lateral speed its
orientation implies against its course: v * |sin(orientation - course)|, the course being the
direction of the recorded displacement over +-1 s (states slower than 1 m/s over that span are
skipped). It includes real lateral motion changing within 2 s, so its quantiles are an upper
bound of the heading noise a planner sees as lateral speed.

Usage: scripts/heading_noise.py FILE_OR_DIR [...]   (e.g. ../shared/data/commonroad-us101)
"""
import glob
import math
import os
import sys
import xml.etree.ElementTree as ET


def states(path):
    root = ET.parse(path).getroot()
    dt = 0.1
    for ob in root.iter("dynamicObstacle"):
        out = []
        for s in ob.iter("state"):
            out.append((float(s.find("position/point/x").text), float(s.find("position/point/y").text),
                        float(s.find("orientation/exact").text), float(s.find("velocity/exact").text)))
        yield dt, out


def main(args):
    files = []
    for a in args:
        files += sorted(glob.glob(os.path.join(a, "*.xml"))) if os.path.isdir(a) else [a]
    if not files:
        print(__doc__)
        return 2
    values = []
    for f in files:
        for dt, st in states(f):
            k = int(round(1.0 / dt))
            for i in range(k, len(st) - k):
                (x0, y0), (x1, y1) = st[i - k][:2], st[i + k][:2]
                if math.hypot(x1 - x0, y1 - y0) < 2.0 * k * dt * 1.0:
                    continue
                course = math.atan2(y1 - y0, x1 - x0)
                off = (st[i][2] - course + math.pi) % (2.0 * math.pi) - math.pi
                values.append(abs(st[i][3] * math.sin(off)))
    values.sort()
    n = len(values)
    print(f"files {len(files)}, states {n}")
    for q in (0.5, 0.9, 0.95, 0.98, 0.99):
        print(f"quantile {q:.2f}: {values[int(q * (n - 1))]:.3f} m/s")
    for limit in (0.5, 0.8, 1.0):
        print(f"share above {limit} m/s: {sum(v > limit for v in values) / n:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
