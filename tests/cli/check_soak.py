#!/usr/bin/env python3
"""Check of `asvp soak`'s verdicts on short soaks (two runs of 30 s simulated, well under a second).

What a user of the soak relies on, without asserting any timing: with a limit no cycle can
reach the watchdog passes and the exit status is 0; with a limit every cycle exceeds (0.1 us of
thread CPU) the watchdog fails and the exit status is 1, whether the cycles are counted as
measured (--retimes 0) or re-timed on the second planner (every re-timing exceeds it too);
the per-run CSV has the re-timed count next to the measured one, never above it; unusable
arguments exit 2. Standard library only.
"""
import argparse
import csv
import os
import subprocess
import sys

SHORT = ["--hours", str(60.0 / 3600.0), "--minutes", "0.5", "--densities", "0.5,1.5", "--first-seed", "7"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(asvp, extra, expect):
    p = subprocess.run([asvp, "soak", *SHORT, *extra], capture_output=True, text=True, timeout=120)
    if p.returncode != expect:
        fail("asvp soak %s: exit status %d, expected %d\nstdout:\n%s\nstderr:\n%s"
             % (" ".join(extra), p.returncode, expect, p.stdout, p.stderr))
    return p.stdout


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--asvp", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)

    ok_csv = os.path.join(a.work, "pass.csv")
    out = run(a.asvp, ["--max-cycle-ms", "1e6", "--csv", ok_csv], 0)
    if "watchdog PASS" not in out:
        fail("no 'watchdog PASS' with a limit of 1e6 ms:\n" + out)
    r = rows(ok_csv)
    if len(r) != 2:
        fail("%d CSV rows for two runs" % len(r))
    for row in r:
        if int(row["cycles_over_cpu"]) != 0 or int(row["cycles_over_cpu_retimed"]) != 0:
            fail("cycles above a 1e6 ms limit: " + str(row))

    for retimes in ("0", "2"):
        path = os.path.join(a.work, "fail-%s.csv" % retimes)
        out = run(a.asvp, ["--max-cycle-ms", "1e-4", "--retimes", retimes, "--csv", path], 1)
        if "watchdog FAIL" not in out:
            fail("no 'watchdog FAIL' with a limit of 0.1 us (--retimes %s):\n%s" % (retimes, out))
        for row in rows(path):
            cycles, over = int(row["cycles"]), int(row["cycles_over_cpu"])
            retimed = int(row["cycles_over_cpu_retimed"])
            if over != cycles:
                fail("%d of %d cycles above 0.1 us: %s" % (over, cycles, row))
            if retimed != over:
                fail("re-timed count %d != %d (every re-timing exceeds 0.1 us too)" % (retimed, over))
        if retimes == "2" and "still above it re-timed" not in out:
            fail("no re-timing summary:\n" + out)

    run(a.asvp, ["--retimes", "-1"], 2)
    run(a.asvp, ["--densities", "0"], 2)
    print("ok")


if __name__ == "__main__":
    main()
