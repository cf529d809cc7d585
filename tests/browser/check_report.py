#!/usr/bin/env python3
"""Browser test of `asvp view` (standard library only).

For a known closed-loop episode log (made here by `asvp closed-loop --out DIR` with a fixed seed,
or given with --log) and for a plan result:
  1. `asvp view LOG -o report.html --cycle K` (twice: the bytes must be identical);
  2. chromium --headless --dump-dom report.html#selftest: the page plays a few frames and writes
     what it drew into <pre id="selftest-result">; the counts must equal those computed here
     from the log (voxels, corridor boxes and vehicles of cycle K, lane changes of the run), the
     replay must have advanced, and neither the page (its error hooks) nor chromium's console log
     (--enable-logging=stderr) may show an error;
  3. chromium --screenshot: a PNG of the page, kept in --work as a test artefact.
Exit 0 pass, 1 fail, 77 skipped (chromium not installed).
"""
import argparse
import html
import json
import os
import shutil
import subprocess
import sys
import tempfile

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--mute-audio", "--disable-extensions"]

failures = []


def check(cond, what):
    if cond:
        print("  ok   " + what)
    else:
        print("  FAIL " + what)
        failures.append(what)


def find_chromium():
    for c in [os.environ.get("ASVP_CHROMIUM"), shutil.which("chromium"), "/usr/bin/chromium",
              shutil.which("chromium-browser")]:
        if c and os.path.exists(c):
            return c
    return None


def chromium(browser, args, timeout=240):
    profile = tempfile.mkdtemp(prefix="asvp-chromium-")
    try:
        # No network: every host resolves nowhere, no proxy is asked; the page needs none.
        cmd = [browser] + FLAGS + ["--user-data-dir=" + profile, "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost",
                                   "--no-proxy-server"] + args
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout)
        return r.returncode, r.stdout.decode("utf-8", "replace"), r.stderr.decode("utf-8", "replace")
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def selftest(browser, page, extra_hash=""):
    url = "file://" + os.path.abspath(page) + "#selftest" + extra_hash
    code, out, err = chromium(browser, ["--virtual-time-budget=8000", "--enable-logging=stderr", "--v=0",
                                        "--dump-dom", url])
    marker = "SELFTEST "
    at = out.find(marker)
    if at < 0:
        print(err[-3000:])
        return None
    end = out.find("</pre>", at)
    result = json.loads(html.unescape(out[at + len(marker):end]))
    # What the page wrote to its console, as chromium logs it: '...:INFO:CONSOLE(12)] "text", source: ...'.
    # Errors (console.error, uncaught exceptions, failed loads) are ERROR or mention Uncaught.
    result["console_errors"] = [line for line in err.splitlines()
                                if "CONSOLE" in line and (":ERROR:" in line or "Uncaught" in line or "Failed to load" in line)]
    return result


def screenshot(browser, page, png, size="1400,1000", extra_hash=""):
    url = "file://" + os.path.abspath(page) + extra_hash
    if os.path.exists(png):
        os.remove(png)
    chromium(browser, ["--virtual-time-budget=3000", "--window-size=" + size, "--screenshot=" + png, url])
    ok = os.path.exists(png)
    if ok:
        with open(png, "rb") as f:
            ok = f.read(8) == b"\x89PNG\r\n\x1a\n"
    return ok and os.path.getsize(png) > 20000


def closed_loop_log(asvp, work):
    """A short closed-loop episode, the same bytes every time (fixed seed, one thread)."""
    out = os.path.join(work, "closed_loop")
    cmd = [asvp, "closed-loop", "--out", out, "--seed", "3", "--runs", "1", "--threads", "1",
           "--minutes", "0.5", "--vehicles", "25", "--quiet"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    log = os.path.join(out, "episode_seed3.jsonl")
    if r.returncode != 0 or not os.path.exists(log):
        print(" ".join(cmd))
        print(r.stdout.decode()[-2000:] + r.stderr.decode()[-2000:])
        return None
    return log


def view(asvp, log, out, cycle=None):
    cmd = [asvp, "view", log, "-o", out, "--quiet", "--no-cycles"]
    if cycle is not None:
        cmd += ["--cycle", str(cycle)]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if r.returncode != 0:
        print(r.stderr.decode())
    return r.returncode == 0


def read_log(path):
    header, steps, cycles = None, [], []
    with open(path) as f:
        for line in f:
            if not line.strip():
                continue
            j = json.loads(line)
            if j["type"] == "header":
                header = j
            elif j["type"] == "step":
                steps.append(j)
            elif j["type"] == "cycle":
                cycles.append(j)
    return header, steps, cycles


def settled_lane_changes(header, steps):
    """The closed-loop runner's definition: the ego settles within 1 m of another lane's centre."""
    w, lanes = header["lane_width"], header["lanes"]
    ego_id = header["vehicles"][0]["id"]
    ys = [next(v[2] for v in s["v"] if v[0] == ego_id) for s in steps]

    def nearest(y):
        return min(max(int(y / w + 0.5) if y >= 0 else -int(-y / w + 0.5), 0), lanes - 1)

    settled, n = nearest(ys[0]), 0
    for y in ys[1:]:
        lane = nearest(y)
        if lane != settled and abs(y - lane * w) < 1.0:
            n += 1
            settled = lane
    return n


REFUSED = {"no_sequence", "qp_failed", "verification_failed"}


def refused(candidates):
    """A lane change tried and given up on (the viewer's "next refused lane change")."""
    return any(c["behavior"] != "keep" and c["failure"] in REFUSED for c in candidates)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--asvp", required=True)
    ap.add_argument("--log", help="closed-loop episode log (default: made with asvp closed-loop)")
    ap.add_argument("--plan-input", required=True, help="snapshot for asvp plan --json")
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    browser = find_chromium()
    if not browser:
        print("SKIP: chromium is not installed (Debian: apt-get install chromium); the browser test needs it")
        return 77
    os.makedirs(a.work, exist_ok=True)

    # ---------------------------------------------------------------- closed-loop log
    if not a.log:
        a.log = closed_loop_log(a.asvp, a.work)
        check(a.log is not None, "asvp closed-loop wrote an episode log")
        if a.log is None:
            return 1
    print("closed-loop episode log: " + a.log)
    header, steps, cycles = read_log(a.log)
    # Of the cycles that change lanes (the corridor has boxes in two lanes) the one with the most
    # voxels (the first of them), else of all cycles; chosen here, passed with --cycle.
    crossing = [i for i, c in enumerate(cycles)
                if c["status"] == "success" and len(set(b["lane"] for b in c["corridor"])) > 1]
    k = max(crossing or range(len(cycles)),
            key=lambda i: (sum(len(layer["voxels"]) for layer in cycles[i].get("layers", [])), len(cycles[i]["voxels"]), -i))
    cyc = cycles[k]
    step = next(s for s in steps if s["step"] == cyc["step"])
    page = os.path.join(a.work, "report_closed_loop.html")
    check(view(a.asvp, a.log, page, k), "asvp view wrote the report")
    again = os.path.join(a.work, "report_closed_loop_again.html")
    check(view(a.asvp, a.log, again, k), "asvp view wrote it again")
    with open(page, "rb") as f1, open(again, "rb") as f2:
        check(f1.read() == f2.read(), "the same log gives byte-identical HTML")
    r = selftest(browser, page)
    check(r is not None, "the page ran its self-test")
    if r is not None:
        print("  self-test: " + json.dumps(r))
        check(r["errors"] == [], "no errors caught by the page: %s" % r["errors"])
        check(r["console_errors"] == [], "no errors in chromium's console log: %s" % r["console_errors"])
        check(r["frame_after"] > r["frame_before"], "the replay advanced when played (%d -> %d)" % (r["frame_before"], r["frame_after"]))
        check(r["paused"] and r["step_back_ok"] and r["step_fwd_ok"] and r["slider_ok"],
              "pause, one step back / forward and the slider move the replay as asked")
        check(r["frames"] == len(steps), "frames %d == steps in the log %d" % (r["frames"], len(steps)))
        check(r["cycles"] == len(cycles), "cycles %d == cycles in the log %d" % (r["cycles"], len(cycles)))
        check(r["cycle"] == k, "the selected cycle is %d" % k)
        # Every voxel of the cycle's scene (the log's "layers"), the chosen sequence ("voxels")
        # outlined on top of them and drawn in the d-t view.
        all_voxels = sum(len(layer["voxels"]) for layer in cyc["layers"])
        check(all_voxels > len(cyc["voxels"]) > 0, "cycle %d logs %d voxels, %d of them in the chosen sequence" % (k, all_voxels, len(cyc["voxels"])))
        check(r["voxels"] == all_voxels, "voxels drawn %d == voxels of cycle %d in the log %d" % (r["voxels"], k, all_voxels))
        check(r["sequence_outlined"] == len(cyc["voxels"]), "sequence voxels outlined %d == %d" % (r["sequence_outlined"], len(cyc["voxels"])))
        check(r["corridor"] == len(cyc["corridor"]), "corridor boxes drawn %d == %d" % (r["corridor"], len(cyc["corridor"])))
        check(r["dt_boxes"] == len(cyc["voxels"]), "d-t boxes drawn %d == %d" % (r["dt_boxes"], len(cyc["voxels"])))
        check(r["candidates"] == len(cyc["candidates"]) == 3, "candidates listed %d == candidates in the log %d == 3" % (r["candidates"], len(cyc["candidates"])))
        # One footprint per (agent, lane it occupies) of the planner's scene (lane bits 1 R, 2 C, 4 L).
        occ = sum(bin(ag[6] & 7).count("1") for ag in cyc["agents"])
        check(r["agent_occupancies"] == occ, "agent footprints drawn %d == lane memberships in the log %d" % (r["agent_occupancies"], occ))
        check(r["vehicles"] == len(step["v"]), "vehicles drawn %d == vehicles at step %d %d" % (r["vehicles"], cyc["step"], len(step["v"])))
        check(r["ego"] == 1, "one ego drawn")
        check(r["trajectory"] == (1 if cyc["trajectory"] else 0), "the planned trajectory is drawn")
        check(r["profiles"] == 6 and r["limits"] == 12, "six profiles with their limits")
        check(r["run_curves"] == 2, "ego longitudinal and lateral speed over the run")
        ref = [i for i, c in enumerate(cycles) if refused(c["candidates"])]
        check(r["refused_lane_changes"] == len(ref), "cycles with a refused lane change %d == %d in the log" % (r["refused_lane_changes"], len(ref)))
        check(r["next_refused"] == (ref[0] if ref else -1), "'next refused lane change' from the start goes to cycle %s" % (ref[:1] or "none"))
        lc = settled_lane_changes(header, steps)
        check(r["lane_change_marks"] == 2 * lc, "lane changes marked %d == 2 x %d settled in the log" % (r["lane_change_marks"], lc))
        check(r["ok"], "the page's own verdict")
    png = os.path.join(a.work, "report_closed_loop.png")
    check(screenshot(browser, page, png, extra_hash="#cycle=%d" % k), "screenshot " + png)

    # ---------------------------------------------------------------- one planning cycle
    print("plan result of " + a.plan_input)
    plan_json = os.path.join(a.work, "plan_result.json")
    with open(plan_json, "wb") as f:
        r = subprocess.run([a.asvp, "plan", a.plan_input, "--json"], stdout=f)
    check(r.returncode == 0, "asvp plan --json")
    with open(plan_json) as f:
        plan = json.load(f)
    voxels = sum(len(layer["voxels"]) for layer in plan["voxels"])
    chosen = next(c for c in plan["candidates"] if c["behavior"] == plan["behavior"])
    page = os.path.join(a.work, "report_plan.html")
    check(view(a.asvp, plan_json, page), "asvp view wrote the plan report")
    r = selftest(browser, page)
    check(r is not None, "the plan page ran its self-test")
    if r is not None:
        print("  self-test: " + json.dumps(r))
        check(r["errors"] == [], "no errors caught by the page: %s" % r["errors"])
        check(r["console_errors"] == [], "no errors in chromium's console log: %s" % r["console_errors"])
        check(r["frame_after"] > r["frame_before"], "the prediction replay advanced")
        check(r["voxels"] == voxels, "voxels drawn %d == voxels in the result %d" % (r["voxels"], voxels))
        check(r["sequence_outlined"] == len(chosen["sequence"]["voxels"]), "the chosen sequence outlined")
        check(r["corridor"] == len(plan["corridor"]["segments"]), "corridor boxes drawn")
        check(r["vehicles"] == len(plan["scene"]["agents"]) + 1, "vehicles drawn %d == agents + ego %d" % (r["vehicles"], len(plan["scene"]["agents"]) + 1))
        check(r["candidates"] == 3, "three candidates listed")
        check(r["refused_lane_changes"] == (1 if refused(plan["candidates"]) else 0), "a refused lane change counted when there is one")
        # One footprint per (agent, lane it occupies); those the C voxels leave out are drawn too.
        occ = sum(len(ag["in_lane"]) for ag in plan["scene"]["agents"])
        check(r["agent_occupancies"] == occ, "agent occupancies drawn %d == lane memberships %d" % (r["agent_occupancies"], occ))
        check(r["ok"], "the page's own verdict")
    png = os.path.join(a.work, "report_plan.png")
    check(screenshot(browser, page, png), "screenshot " + png)

    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
