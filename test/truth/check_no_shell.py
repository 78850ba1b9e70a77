#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Hostile names and paths reach the imcbf program's child processes and folders as data, never
as shell text. Each string below holds commands that would create a PWNED* file in the working
folder (or in the hostile folder) if any part of the program passed it through a shell.

Usage: check_no_shell.py IMCBF WORK_DIR [--paper]
Exit 0 when nothing ran and every output was written (or, without matplotlib, the plot step
failed with exit code 2 and a message); 1 otherwise.
"""
import glob
import json
import os
import shutil
import subprocess
import sys

HOSTILE = ("x'; touch PWNED_q; echo ' \"; touch PWNED_dq; echo \" $(touch PWNED_subst) `touch PWNED_tick` "
           "; touch PWNED_semi\ntouch PWNED_nl & touch PWNED_amp | touch PWNED_pipe")


def main(argv):
    imcbf, work = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    paper = "--paper" in argv[3:]
    shutil.rmtree(work, ignore_errors=True)
    hostile_dir = os.path.join(work, "dir '$(touch PWNED_dir)'; touch PWNED_dir2\nline two")
    os.makedirs(hostile_dir)
    scenario = os.path.join(hostile_dir, "scenario.json")
    with open(scenario, "w") as f:
        json.dump({"name": HOSTILE, "base": "paper-freefall", "duration_s": 0.5}, f)
    have_mpl = subprocess.run(["/usr/bin/python3", "-c", "import matplotlib"], capture_output=True).returncode == 0
    want = 0 if have_mpl else 2
    png = os.path.join(hostile_dir, "plot 'x'; touch PWNED_png; $(touch PWNED_png2).png")
    cmp_png = os.path.join(hostile_dir, "cmp '; touch PWNED_cmp.png")
    paper_dir = os.path.join(hostile_dir, "paper '; touch PWNED_paper; $(touch PWNED_paper2)")
    runs = [("sim", [imcbf, "sim", scenario, "--no-braking-optimum", "--plot", png], png),
            ("compare", [imcbf, "compare", "pendulum", "--plot", cmp_png], cmp_png)]
    if paper:
        runs.append(("paper", [imcbf, "paper", "--out", paper_dir], os.path.join(paper_dir, "paper-freefall.png")))
    ok = True
    for what, cmd, expect in runs:
        r = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        print(f"{what}: exit {r.returncode}; stderr: {r.stderr.strip()}")
        # paper exits 3 when a quality target of the paper's table is missed: not what this test checks
        allowed = (want, 3) if what == "paper" and want == 0 else (want,)
        if r.returncode not in allowed:
            print(f"FAIL {what}: exit code {r.returncode}, expected {want}")
            ok = False
        if want == 0 and not os.path.isfile(expect):
            print(f"FAIL {what}: {expect!r} was not written")
            ok = False
        if want == 2 and "plotting failed" not in r.stderr:
            print(f"FAIL {what}: no message for the failed plot")
            ok = False
    pwned = glob.glob(os.path.join(glob.escape(work), "**", "PWNED*"), recursive=True)
    if pwned:
        print(f"FAIL a shell ran text from a name or path: {pwned}")
        ok = False
    if ok:
        print("no shell: nothing ran" + ("" if have_mpl else " (matplotlib missing: plots not drawn)"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
