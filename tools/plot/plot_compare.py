#!/usr/bin/python3
"""Plot `imcbf compare pendulum` (the paper's Fig. 4): angle, rate and applied input of the
regulation filter and the backup-set CBF QP.

Usage: plot_compare.py RUNS.csv OUT.png
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        print("usage: plot_compare.py RUNS.csv OUT.png", file=sys.stderr)
        return 2
    runs = defaultdict(lambda: defaultdict(list))
    try:
        with open(argv[1], newline="") as f:
            for r in csv.DictReader(f):
                for k in ("t", "theta", "omega", "u"):
                    runs[r["controller"]][k].append(float(r[k]))
    except (OSError, KeyError, ValueError) as e:
        print(f"plot_compare.py: {argv[1]}: {e}", file=sys.stderr)
        return 1
    if not runs:
        print(f"plot_compare.py: {argv[1]}: no data", file=sys.stderr)
        return 1
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for name, d in runs.items():
        style = "-" if name.startswith("regulation") else "--"
        ax[0].plot(d["t"], d["theta"], style, label=name)
        ax[1].plot(d["t"], d["omega"], style, label=name)
        ax[2].plot(d["t"], d["u"], style, label=name)
    ax[0].axhline(1.0, color="r", lw=0.8, label="safe set |theta| <= 1")
    ax[0].set_ylabel("theta (rad)")
    ax[1].set_ylabel("theta' (rad/s)")
    ax[2].set_ylabel("applied u (rad/s^2)")
    ax[2].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle("Inverted pendulum, desired u = 2 rad/s^2: regulation filter vs backup-set CBF QP")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=90)
    print(f"wrote {argv[2]}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
