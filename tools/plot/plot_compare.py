#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Plot `imcbf compare pendulum` (the paper's Fig. 4): angle and rate of the regulation filter and
the backup-set CBF QP against the safe set, and the applied input of each in its own panel, the
legends beside the panels.

Usage: plot_compare.py RUNS.csv OUT.png
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_save import save_png  # noqa: E402


def main(argv):
    if len(argv) != 3:
        print("usage: plot_compare.py RUNS.csv OUT.png", file=sys.stderr)
        return 2
    if not argv[2].lower().endswith(".png"):
        print(f"plot_compare.py: '{argv[2]}' is not a .png file name (the plot is a PNG image)", file=sys.stderr)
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
    # angle and rate of every controller against the safe set, then the applied input of each
    # controller in a panel of its own (the QP and the sharpest regulation chatter: overlaid, they
    # hide each other); legends beside the panels, so that no trace is hidden
    n = len(runs)
    fig = plt.figure(figsize=(11, 6 + 1.3 * n))
    grid = fig.add_gridspec(2 + n, 1, height_ratios=[2.2, 2.2] + [1.0] * n)
    ax = [fig.add_subplot(grid[0])]
    for k in range(1, 2 + n):
        ax.append(fig.add_subplot(grid[k], sharex=ax[0]))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (name, d) in enumerate(runs.items()):
        reg = name.startswith("regulation")
        style = {"color": colors[i % len(colors)], "ls": "-" if reg else "--", "lw": 1.4 if reg else 1.1}
        ax[0].plot(d["t"], d["theta"], label=name, **style)
        ax[1].plot(d["t"], d["omega"], label=name, **style)
        u_ax = ax[2 + i]
        u_ax.plot(d["t"], d["u"], color=style["color"], lw=0.8, label=f"u of {name}")
        u_ax.axhline(2.0, color="k", lw=0.8, ls=":", label="desired u = 2")
        u_ax.set_ylabel("u (rad/s^2)")
    ax[0].axhline(1.0, color="k", lw=1.0, label="safe set |theta| <= 1")
    ax[0].axhline(-1.0, color="k", lw=1.0)
    ax[1].axhline(2.0 ** 0.5, color="k", lw=1.0, label="safe set |theta'| <= sqrt(2)")
    ax[1].axhline(-(2.0 ** 0.5), color="k", lw=1.0)
    ax[0].set_ylabel("theta (rad)")
    ax[1].set_ylabel("theta' (rad/s)")
    ax[-1].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    fig.suptitle("Inverted pendulum, desired u = 2 rad/s^2: regulation filter vs backup-set CBF QP (paper Fig. 4)")
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.98))
    return save_png(fig, argv[2], "plot_compare.py")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
