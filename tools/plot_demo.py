#!/usr/bin/python3
"""Plot the closed-loop demo's CSV files (written by imcbf_demo --csv-dir DIR) with matplotlib.

Usage: plot_demo.py DIR   -> DIR/<scenario>.png for every DIR/<scenario>.csv
"""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no data rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def plot(name, d, out):
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    t = d["t"]
    vertical = "freefall" in name
    if vertical:
        ax[0].plot(t, d["pz"], label="altitude z (m)")
        ax[0].axhline(0.5, color="r", ls="--", label="barrier z = 0.5 m")
        ax[1].plot(t, [3.6 * v for v in d["vz"]], label="vertical speed (km/h)")
        ax[2].plot(t, d["thr_pilot"], label="pilot throttle")
        ax[2].plot(t, d["thr_out"], label="filtered throttle")
    else:
        ax[0].plot(t, d["px"], label="x (m)")
        ax[0].axhline(120.0, color="r", ls="--", label="wall x = 120 m")
        ax[1].plot(t, [3.6 * v for v in d["vx"]], label="speed toward the wall (km/h)")
        ax[2].plot(t, d["pitch_pilot"], label="pilot pitch rate (rad/s)")
        ax[2].plot(t, d["pitch_out"], label="filtered pitch rate (rad/s)")
    ax[3].plot(t, d["lambda"], label="lambda")
    ax[3].set_ylim(-0.05, 1.05)
    ax[3].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="best", fontsize=8)
    fig.suptitle(f"imcbf demo: {name} (library's own model, 400 Hz)")
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print("usage: plot_demo.py DIR", file=sys.stderr)
        return 2
    files = sorted(pathlib.Path(argv[1]).glob("*.csv"))
    if not files:
        print(f"plot_demo.py: no CSV files in {argv[1]}", file=sys.stderr)
        return 2
    for f in files:
        try:
            plot(f.stem, load(f), f.with_suffix(".png"))
        except (ValueError, KeyError) as e:
            print(f"plot_demo.py: {e}", file=sys.stderr)
            return 1
        print(f"wrote {f.with_suffix('.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
