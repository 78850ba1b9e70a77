#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The instruction budget (BENCHMARKS.md, "Instruction budget"): every configuration and board of
the ceiling file (tools/bench/budget.json) must have a median of instructions per filter step at or
below its ceiling, over the file's number of states of the benchmark set, on the QEMU benchmark
image (firmware/qemu-m7/bench_main.c, -icount shift=0: the counts are exact). Exits 1 naming the
configuration, the board, the median and the ceiling of every entry over its ceiling, or if a
configuration or board is missing, the icount calibration is not exact, the sample count is not
the file's, or an entry marked everything_on has a feature off (the image's `F` line).

Usage:
  check_budget.py --ceilings FILE --qemu BOARD=OUTPUT [--qemu BOARD=OUTPUT ...] [--board BOARD]
  check_budget.py ... --update [--headroom H]   rewrite the ceilings from these medians
  check_budget.py --ceilings FILE --markdown [--benchmarks BENCHMARKS.md]
                                                the ceiling table (written between that file's
                                                budget markers with --benchmarks)
BOARD is a key of the file's `boards` (m7-double, m4f-float). With --board only that board is
checked (a ctest of one build); otherwise every board of the file must be given."""
import argparse
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report import qemu_counts, qemu_names  # noqa: E402

# fields of the image's `F <config> ...` line (bench_main.c)
FEATURES = ("faces", "cylinders", "mode", "fallback", "slide_decel_mm_s2", "delay_us", "tube_ep_um", "tube_ev_um_s",
            "tube_d_um_s2")


MARK_BEGIN = ("<!-- budget table: tools/bench/check_budget.py --ceilings tools/bench/budget.json --markdown "
              "--benchmarks BENCHMARKS.md -->")
MARK_END = "<!-- end of budget table -->"


def qemu_features(path):
    """{config: {feature: value}} from the `F` lines of the QEMU benchmark output."""
    out = {}
    with open(path) as f:
        for line in f:
            p = line.split()
            if len(p) == 2 + len(FEATURES) and p[0] == "F":
                out[int(p[1])] = dict(zip(FEATURES, map(int, p[2:])))
    return out


def everything_on(feat):
    """What is off of 'everything on' (certified mode, tracked fallback, the slide, latency
    prediction over a non-zero age, a non-zero tube), as a list of names."""
    off = []
    if feat.get("mode") != 0:
        off.append("certified mode")
    if feat.get("fallback") != 0:
        off.append("tracked fallback")
    if feat.get("slide_decel_mm_s2", 0) <= 0:
        off.append("slide")
    if feat.get("delay_us", 0) <= 0:
        off.append("latency prediction")
    if min(feat.get(k, 0) for k in ("tube_ep_um", "tube_ev_um_s", "tube_d_um_s2")) <= 0:
        off.append("tube")
    return off


def measure(path):
    """{name: {"median", "min", "max", "states", "features"}} and the calibration of one output."""
    steps, _, _, cal = qemu_counts(path)
    names = qemu_names(path)
    feats = qemu_features(path)
    out = {}
    for i, v in steps.items():
        name = names.get(i, (str(i), 0))[0]
        out[name] = {"median": statistics.median(v), "min": min(v), "max": max(v), "states": len(v),
                     "features": feats.get(i, {})}
    return out, cal


def round_up(x, to):
    return int(math.ceil(x / to) * to)


def markdown(budget):
    lines = ["| configuration | board | everything on | median when set | ceiling | headroom |",
             "|---|---|---|---|---|---|"]
    for e in budget["ceilings"]:
        b = budget["boards"][e["board"]]
        lines.append(f"| {e['configuration']} | {e['board']} ({b['machine']}, {b['real']}) | "
                     f"{'yes' if e.get('everything_on') else 'no'} | {e['median_when_set']:,} | {e['ceiling']:,} | "
                     f"{100 * (e['ceiling'] / max(e['median_when_set'], 1) - 1):.2f}% |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--ceilings", required=True, help="the ceiling file (tools/bench/budget.json)")
    ap.add_argument("--qemu", action="append", default=[], metavar="BOARD=OUTPUT",
                    help="the QEMU benchmark output of one board")
    ap.add_argument("--board", action="append", default=[], help="check only this board (repeatable)")
    ap.add_argument("--update", action="store_true",
                    help="rewrite the file's ceilings from these medians plus --headroom, rounded up to --round")
    ap.add_argument("--headroom", type=float, help="with --update: the fraction above the median (default: the file's)")
    ap.add_argument("--markdown", action="store_true", help="print the ceiling table and exit")
    ap.add_argument("--benchmarks", help="with --markdown: replace the table between this file's budget markers")
    a = ap.parse_args()

    with open(a.ceilings) as f:
        budget = json.load(f)
    if a.markdown:
        text = markdown(budget)
        print(text)
        if a.benchmarks:
            doc = open(a.benchmarks).read()
            i, j = doc.find(MARK_BEGIN), doc.find(MARK_END)
            if i < 0 or j < i:
                sys.exit(f"check_budget: {a.benchmarks} has no budget markers")
            with open(a.benchmarks, "w") as f:
                f.write(doc[:i + len(MARK_BEGIN)] + "\n\n" + text + "\n\n" + doc[j:])
        return 0
    outputs = {}
    for spec in a.qemu:
        board, sep, path = spec.partition("=")
        if not sep or board not in budget["boards"]:
            sys.exit(f"check_budget: --qemu {spec!r}: expected BOARD=OUTPUT with BOARD one of {sorted(budget['boards'])}")
        outputs[board] = path
    boards = a.board or sorted(budget["boards"])
    failures = []
    measured = {}
    for board in boards:
        if board not in budget["boards"]:
            failures.append(f"board {board} has no entry in {a.ceilings}")
        elif board not in outputs:
            failures.append(f"board {board}: no QEMU output given (--qemu {board}=FILE)")
        else:
            m, cal = measure(outputs[board])
            measured[board] = m
            if cal is None or cal[0] != cal[1]:
                failures.append(f"board {board}: icount calibration {cal} is not exact (run with -icount shift=0)")
    for e in budget["ceilings"]:
        board, name, ceiling = e["board"], e["configuration"], e["ceiling"]
        if board not in measured:
            continue
        where = f"configuration {name}, board {board} ({budget['boards'][board]['machine']}, " \
                f"{budget['boards'][board]['real']})"
        r = measured[board].get(name)
        if r is None:
            failures.append(f"{where}: not in the QEMU output")
            continue
        ratio = r["max"] / r["min"]
        median = int(r["median"]) if r["median"] == int(r["median"]) else r["median"]
        verdict = "ok" if median <= ceiling else "OVER"
        use = f"{100 * median / ceiling:6.2f}% of it" if ceiling > 0 else "-"
        print(f"budget: {name:<26} {board:<10} median {median:>8} (min {r['min']}, max {r['max']}, max/min "
              f"{ratio:.4f}, {r['states']} states)  ceiling {ceiling:>8}  {use}  {verdict}")
        if r["states"] != budget["states"]:
            failures.append(f"{where}: {r['states']} states measured, the ceilings are for {budget['states']}")
        if e.get("everything_on"):
            off = everything_on(r["features"])
            if off:
                failures.append(f"{where}: marked everything_on but has off: {', '.join(off)}")
        if not isinstance(ceiling, int) or ceiling <= 0:
            failures.append(f"{where}: ceiling {ceiling!r} is not a positive integer")
        elif median > ceiling:
            failures.append(f"{where}: median {median} instructions per step exceeds its ceiling {ceiling} "
                            f"(by {median - ceiling}, {100 * (median / ceiling - 1):.2f}%)")
        if a.update:
            headroom = budget["headroom"] if a.headroom is None else a.headroom
            e["median_when_set"] = int(math.ceil(r["median"]))
            e["ceiling"] = round_up(r["median"] * (1.0 + headroom), budget["round_to"])
    if a.update:
        if a.headroom is not None:
            budget["headroom"] = a.headroom
        with open(a.ceilings, "w") as f:
            json.dump(budget, f, indent=2)
            f.write("\n")
        print(f"check_budget: wrote {a.ceilings}")
        return 0
    if failures:
        for msg in failures:
            print(f"check_budget: FAIL: {msg}", file=sys.stderr)
        print(f"check_budget: {len(failures)} failure(s) against {a.ceilings}; a change that must raise a ceiling "
              f"raises it in the same commit, with the reason in BENCHMARKS.md", file=sys.stderr)
        return 1
    print(f"check_budget: every median within its ceiling ({a.ceilings}, boards {', '.join(boards)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
