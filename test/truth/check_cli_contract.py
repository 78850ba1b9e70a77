#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The imcbf program against its own rules and its documentation.

  check_cli_contract.py paper IMCBF OUTDIR [--margins]
      `imcbf paper` exits by the one rule of `imcbf --help`: 1 if a run violated, else 3 if a
      gated target is MISSED, else 0; with --margins every run's plant has the latency that the
      filter compensates and the monitor sees no latency mismatch.
  check_cli_contract.py docs-options IMCBF GUIDE.md [README.md ...]
      every `imcbf <command> ... --option` written in the documents is an option of that command
      (`imcbf <command> --help`), and every command named exists.
  check_cli_contract.py no-leftovers IMCBF OUTDIR
      `sim --plot` and `compare pendulum --plot` write the PNG and nothing else into its folder.
  check_cli_contract.py replay-mismatch IMCBF REPRODUCER.json OUTDIR
      a reproducer of a run inside the fence whose recorded min h is off by 1 mm replays inside
      the fence but does not reproduce: exit 3 (a missed target), not 1 (a safety failure).
Exit 0 when every check holds, 1 with one line per failed check otherwise.
"""
import json
import os
import re
import subprocess
import sys

EXIT_SAFETY, EXIT_TARGET = 1, 3


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    return p.returncode, p.stdout, p.stderr


def check_paper(imcbf, out_dir, margins):
    fails = []
    cmd = [imcbf, "paper", "--out", out_dir] + (["--margins"] if margins else [])
    rc, out, err = run(cmd)
    rows = [line.split() for line in out.splitlines() if line.endswith((" ok", " MISSED", " not gated"))]
    if not rows:
        return [f"{' '.join(cmd)}: no table rows in its output (exit {rc}; stderr: {err.strip()[-300:]})"]
    missed = [r for r in rows if r[-1] == "MISSED"]
    violated = [r for r in rows if "violations" in r and float(r[r.index("violations") + 3]) != 0.0]
    summary = json.load(open(os.path.join(out_dir, "summary.json")))
    crossed = [j["scenario"] for j in summary if j["violations"] != 0 or j["min_distance_m"] <= 0.0]
    want = EXIT_SAFETY if (violated or crossed) else (EXIT_TARGET if missed else 0)
    if rc != want:
        fails.append(f"{' '.join(cmd)}: exit {rc}, but {len(missed)} MISSED and {len(crossed)} runs crossing "
                     f"ask for exit {want}")
    if margins:
        for j in summary:
            lat, comp = j["plant"]["latency_s"], j["robust"]["latency_compensation_s"]
            if abs(lat - comp) > 1e-9 or comp <= 0.0:
                fails.append(f"{j['scenario']}: the plant's latency {lat} s is not the compensated {comp} s")
            if j["robust"]["monitor_latency_flags"] != 0:
                fails.append(f"{j['scenario']}: the monitor flagged latency {j['robust']['monitor_latency_flags']} times")
    return fails


# `imcbf <command> ...` in backquotes or on a line of a code block (up to the closing backquote
# or the end of the line); the options are the --words of that span. A word after `imcbf that is
# no command is reported (prose such as "imcbf is a library" is not in backquotes).
COMMANDS = ("sim", "accuracy", "paper", "compare", "scenarios", "campaign", "falsify")
COMMAND = re.compile(r"\bimcbf (" + "|".join(COMMANDS) + r")\b([^`\n]*)")
UNKNOWN = re.compile(r"`(?:mpirun -np \d+ )?imcbf ([a-z][a-z0-9-]*)\b")


def help_options(imcbf, command, cache):
    if command not in cache:
        rc, out, err = run([imcbf, command, "--help"])
        cache[command] = set(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", out)) if rc == 0 else None
    return cache[command]


def check_docs(imcbf, docs):
    fails, cache = [], {}
    for doc in docs:
        text = open(doc, encoding="utf-8").read()
        for m in UNKNOWN.finditer(text):
            if m.group(1) not in COMMANDS:
                line = text.count("\n", 0, m.start()) + 1
                fails.append(f"{doc}:{line}: `imcbf {m.group(1)}` is not a command of imcbf")
        for m in COMMAND.finditer(text):
            command, rest = m.group(1), m.group(2)
            line = text.count("\n", 0, m.start()) + 1
            known = help_options(imcbf, command, cache)
            if known is None:
                fails.append(f"{doc}:{line}: `imcbf {command}` is not a command of imcbf")
                continue
            for opt in re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", rest):
                if opt not in known:
                    fails.append(f"{doc}:{line}: `imcbf {command} ... {opt}`: {opt} is not an option of imcbf {command}")
    return fails


def check_no_leftovers(imcbf, out_dir):
    fails = []
    for name, cmd in (("sim", [imcbf, "sim", "paper-freefall", "--no-braking-optimum"]),
                      ("compare", [imcbf, "compare", "pendulum"])):
        folder = os.path.join(out_dir, name)
        os.makedirs(folder, exist_ok=True)
        for f in os.listdir(folder):
            os.remove(os.path.join(folder, f))
        rc, out, err = run(cmd + ["--plot", os.path.join(folder, "x.png")])
        left = sorted(os.listdir(folder))
        if rc != 0:
            fails.append(f"{name} --plot: exit {rc} ({err.strip()[-300:]})")
        elif left != ["x.png"]:
            fails.append(f"{name} --plot x.png: the folder holds {left}, not only x.png")
    return fails


def check_replay_mismatch(imcbf, reproducer, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    j = json.load(open(reproducer))
    j["min_robustness_m"] = j["min_robustness_m"] + 1e-3
    path = os.path.join(out_dir, "off-by-1mm.json")
    with open(path, "w") as f:
        json.dump(j, f, indent=2)
    rc, out, err = run([imcbf, "sim", "--replay", path])
    try:
        r = json.loads(out)
    except ValueError:
        return [f"sim --replay {path}: stdout is not JSON (exit {rc}; {err.strip()[-200:]})"]
    fails = []
    if r.get("reproduced") is not False or r.get("violations") != 0:
        fails.append(f"sim --replay {path}: reproduced {r.get('reproduced')}, violations {r.get('violations')}")
    if rc != EXIT_TARGET:
        fails.append(f"sim --replay {path}: exit {rc}, a run inside the fence that does not reproduce asks for {EXIT_TARGET}")
    return fails


def main(argv):
    if len(argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    mode, imcbf = argv[1], argv[2]
    if mode == "paper":
        fails = check_paper(imcbf, argv[3], "--margins" in argv[4:])
    elif mode == "docs-options":
        fails = check_docs(imcbf, argv[3:])
    elif mode == "no-leftovers":
        fails = check_no_leftovers(imcbf, argv[3])
    elif mode == "replay-mismatch" and len(argv) == 5:
        fails = check_replay_mismatch(imcbf, argv[3], argv[4])
    else:
        print(f"unknown mode '{mode}'", file=sys.stderr)
        return 2
    for f in fails:
        print(f)
    print(f"{mode}: {'FAILED' if fails else 'ok'}")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
