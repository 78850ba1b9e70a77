#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Write a copy of the ceiling file whose every ceiling of BOARD is one instruction below the median
that QEMU_OUTPUT measured, for the ctest tests that the budget gate (check_budget.py) closes. The
medians are computed here from the `N` and `S` lines, not by check_budget.py.
Usage: doctor_ceilings.py CEILINGS QEMU_OUTPUT BOARD OUT"""
import collections
import json
import statistics
import sys


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    ceilings, output, board, out = sys.argv[1:]
    names = {}
    counts = collections.defaultdict(list)
    with open(output) as f:
        for line in f:
            p = line.split()
            if len(p) == 4 and p[0] == "N":
                names[p[1]] = p[3]
            elif len(p) == 5 and p[0] == "S":
                counts[p[1]].append(int(p[4]))
    median = {names[c]: statistics.median(v) for c, v in counts.items() if c in names}
    with open(ceilings) as f:
        budget = json.load(f)
    doctored = 0
    for e in budget["ceilings"]:
        if e["board"] == board:
            if e["configuration"] not in median:
                sys.exit(f"doctor_ceilings: {e['configuration']} is not in {output}")
            e["ceiling"] = int(median[e["configuration"]]) - 1
            doctored += 1
    if doctored == 0:
        sys.exit(f"doctor_ceilings: no ceiling of board {board} in {ceilings}")
    with open(out, "w") as f:
        json.dump(budget, f, indent=2)
    print(f"doctor_ceilings: {doctored} ceilings of {board} set one below their median in {out}")


if __name__ == "__main__":
    main()
