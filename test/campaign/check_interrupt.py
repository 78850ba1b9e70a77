#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Long campaigns and falsifications: the progress line has an ETA and ends once, an estimated run
time above an hour is warned about, and SIGINT/SIGTERM give a partial summary, a JSON file marked
partial and exit code 130.

Usage: check_interrupt.py IMCBF WORK_DIR
"""
import json
import os
import signal
import subprocess
import sys
import time

TIMEOUT_S = 120.0


def fail(msg):
    print(f"FAIL {msg}")
    return False


def interrupted(imcbf, work, what, args, sig, count_key, requested):
    js = os.path.join(work, f"{what}.json")
    err_path = os.path.join(work, f"{what}.err")
    with open(err_path, "w") as err:
        p = subprocess.Popen([imcbf, what] + args + ["--progress", "--json", js], stdout=subprocess.PIPE, stderr=err, text=True)
        t0 = time.monotonic()
        while "warning: estimated run time" not in open(err_path).read():
            if p.poll() is not None or time.monotonic() - t0 > TIMEOUT_S:
                p.kill()
                return fail(f"{what}: no long-run warning within {TIMEOUT_S} s")
            time.sleep(0.2)
        p.send_signal(sig)
        out, _ = p.communicate(timeout=TIMEOUT_S)
    err_text = open(err_path).read()
    name = signal.Signals(sig).name
    print(f"{what}: exit {p.returncode}; stdout: {out.strip()}")
    ok = True
    if p.returncode != 130:
        ok = fail(f"{what}: exit code {p.returncode} after {name}, expected 130")
    if f"interrupted by {name}" not in out:
        ok = fail(f"{what}: no partial summary on stdout")
    if "ETA " not in err_text:
        ok = fail(f"{what}: no ETA in the progress line")
    try:
        with open(js) as f:
            j = json.load(f)
    except (OSError, ValueError) as e:
        return fail(f"{what}: no JSON after {name} ({e})")
    if j.get("partial") is not True or j.get("interrupted_by") != name:
        ok = fail(f"{what}: JSON not marked partial by {name}: {j.get('partial')}, {j.get('interrupted_by')}")
    done = j.get(count_key, 0)
    if not 0 < done < requested:
        ok = fail(f"{what}: {count_key} = {done}, expected in (0, {requested})")
    return ok


def main(argv):
    imcbf, work = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    os.makedirs(work, exist_ok=True)
    ok = interrupted(imcbf, work, "campaign", ["--runs", "1000000000", "--duration", "0.5"], signal.SIGINT, "runs", 10**9)
    ok &= interrupted(imcbf, work, "falsify", ["--evaluations", "100000000"], signal.SIGTERM, "evaluations", 10**8)
    # a short campaign: the bar reaches 100 % once, no warning, exit 0, not partial
    js = os.path.join(work, "short.json")
    r = subprocess.run([imcbf, "campaign", "--runs", "200", "--duration", "0.2", "--progress", "--json", js],
                       capture_output=True, text=True, timeout=TIMEOUT_S)
    hundred = r.stderr.count("100%")
    print(f"short campaign: exit {r.returncode}, '100%' printed {hundred} time(s)")
    if r.returncode != 0 or hundred != 1 or "warning" in r.stderr:
        ok = fail("short campaign: expected exit 0, one 100% line and no warning")
    with open(js) as f:
        if json.load(f).get("partial") is not False:
            ok = fail("short campaign: JSON not marked complete (partial false)")
    if ok:
        print("interrupt: partial summaries, exit 130, ETA, warning")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
