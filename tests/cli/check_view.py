#!/usr/bin/env python3
"""Command-line test of `asvp view` (standard library only).

A short closed-loop episode (`asvp closed-loop`, fixed seed) is turned into a report and figures:
  - exit status 0, the HTML exists and is self-contained: nothing is fetched (no http(s) URL
    other than the SVG / XHTML namespace names, which are identifiers, not fetches; no src= or
    href= to another file, no @import, no fetch / XMLHttpRequest / import());
  - the data block it embeds parses and has the log's frames and cycles, and the cycle shown
    (--cycle K) has every voxel and the three candidates the log records for it;
  - --figures DIR --png none writes the SVG figures of cycle K and of the run, and no PNG;
  - unusable input is exit status 2 with the reason on stderr (missing file, not a log, a cycle
    the log does not have, nothing to write).
Exit 0 pass, 1 fail.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

failures = []


def check(cond, what):
    print(("  ok   " if cond else "  FAIL ") + what)
    if not cond:
        failures.append(what)


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=300)
    return r.returncode, r.stdout.decode("utf-8", "replace"), r.stderr.decode("utf-8", "replace")


# Namespace names that appear in SVG / HTML markup without being loaded.
NAMESPACES = {"http://www.w3.org/2000/svg", "http://www.w3.org/1999/xlink", "http://www.w3.org/1999/xhtml"}


def fetches(text):
    """Everything in the page that could make the browser load something from elsewhere."""
    found = [u for u in re.findall(r"https?://[^\s\"'<>)]*", text) if u not in NAMESPACES]
    found += re.findall(r"\b(?:src|href)\s*=\s*[\"'](?!#)[^\"']+", text)
    found += re.findall(r"@import|\bfetch\s*\(|XMLHttpRequest|\bimport\s*\(", text)
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--asvp", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)

    out = os.path.join(a.work, "closed_loop")
    code, so, se = run([a.asvp, "closed-loop", "--out", out, "--seed", "3", "--runs", "1", "--threads", "1",
                        "--minutes", "0.25", "--vehicles", "12", "--quiet"])
    log = os.path.join(out, "episode_seed3.jsonl")
    check(code == 0 and os.path.exists(log), "asvp closed-loop wrote %s (exit %d) %s" % (log, code, se[-500:]))
    if failures:
        return 1
    steps, cycles = 0, []
    with open(log) as f:
        for line in f:
            j = json.loads(line)
            steps += j["type"] == "step"
            if j["type"] == "cycle":
                cycles.append(j)
    # The cycle shown: the first successful lane change, else the last.
    k = next((i for i, c in enumerate(cycles) if c["status"] == "success" and c["behavior"] != "keep"), len(cycles) - 1)
    print("cycle %d (%s)" % (k, cycles[k]["behavior"]))

    page = os.path.join(a.work, "report.html")
    figs = os.path.join(a.work, "figs")
    code, so, se = run([a.asvp, "view", log, "-o", page, "--figures", figs, "--png", "none", "--cycle", str(k)])
    check(code == 0, "asvp view exit status 0 (got %d) %s" % (code, se[-500:]))
    check(os.path.exists(page) and os.path.getsize(page) > 10000, "the report exists: " + page)
    check("wrote " + page in so, "it says what it wrote")
    if os.path.exists(page):
        with open(page, encoding="utf-8") as f:
            html = f.read()
        bad = fetches(html)
        check(bad == [], "self-contained: nothing fetched from elsewhere %s" % bad[:5])
        m = re.search(r'<script type="application/json" id="asvp-data">(.*?)</script>', html, re.S)
        check(m is not None, "the data block is there")
        if m:
            d = json.loads(m.group(1))
            check(d["frames"]["n"] == steps, "frames %d == steps in the log %d" % (d["frames"]["n"], steps))
            check(d["cycles"]["n"] == len(cycles), "cycles %d == cycles in the log %d" % (d["cycles"]["n"], len(cycles)))
            det = next((x for x in d["details"] if x["c"] == k), None)
            check(det is not None, "the detail of cycle %d is in the page" % k)
            if det is not None:
                voxels = sum(len(layer["voxels"]) for layer in cycles[k]["layers"])
                packed = det["vox"].split(",") if det["vox"] else []
                check(len(packed) == 11 * voxels, "cycle %d: %d voxels in the page == %d in the log" % (k, len(packed) // 11, voxels))
                check([c["b"] for c in det["cand"]] == [c["behavior"] for c in cycles[k]["candidates"]] == ["keep", "left", "right"],
                      "cycle %d: the three candidates" % k)
                check([c["f"] for c in det["cand"]] == [c["failure"] for c in cycles[k]["candidates"]],
                      "cycle %d: their failures as logged" % k)
    # planning_time.svg from the cycle CSV that asvp closed-loop wrote next to the log.
    expected = ["birdseye_cycle%d.svg" % k, "planning_time.svg", "profiles_cycle%d.svg" % k, "run_speed.svg",
                "st_dt_cycle%d.svg" % k]
    written = sorted(os.listdir(figs)) if os.path.isdir(figs) else []
    check(written == expected, "figures written with --figures: %s" % written)
    for name in written:
        with open(os.path.join(figs, name), encoding="utf-8") as f:
            svg = f.read()
        check(svg.startswith("<svg") and svg.rstrip().endswith("</svg>") and fetches(svg) == [],
              "%s is a self-contained SVG" % name)

    # Unusable input: exit 2 and the reason.
    missing = os.path.join(a.work, "no_such_episode.jsonl")
    code, so, se = run([a.asvp, "view", missing, "-o", os.path.join(a.work, "x.html")])
    check(code == 2 and "no_such_episode.jsonl" in se, "a missing log: exit 2 naming it (%d, %s)" % (code, se.strip()))
    notlog = os.path.join(a.work, "not_a_log.json")
    with open(notlog, "w") as f:
        f.write('{"hello": 1}\n')
    code, so, se = run([a.asvp, "view", notlog, "-o", os.path.join(a.work, "x.html")])
    check(code == 2 and "not_a_log.json" in se, "not a log: exit 2 naming it (%d, %s)" % (code, se.strip()))
    code, so, se = run([a.asvp, "view", log, "-o", os.path.join(a.work, "x.html"), "--cycle", str(len(cycles))])
    check(code == 2 and "--cycle" in se, "a cycle the log does not have: exit 2 (%d, %s)" % (code, se.strip()))
    code, so, se = run([a.asvp, "view", log])
    check(code == 2 and "nothing to write" in se, "nothing to write: exit 2 (%d, %s)" % (code, se.strip()))
    check(not os.path.exists(os.path.join(a.work, "x.html")), "no report written for unusable input")

    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
