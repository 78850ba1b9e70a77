#!/usr/bin/python3
"""Plot one `imcbf sim` run (the CSV written by --csv or --plot) in the spirit of the paper's
Figs. 5 and 7: position and distance to the fence, speed, pilot versus filtered throttle and
rates, and lambda.

Usage: plot_sim.py RUN.csv OUT.png [TITLE]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no data rows")
    try:
        return {k: [float(r[k]) for r in rows] for k in rows[0]}
    except (TypeError, ValueError) as e:
        raise ValueError(f"{path}: not a numeric imcbf sim log ({e})") from e


def main(argv):
    if len(argv) not in (3, 4):
        print("usage: plot_sim.py RUN.csv OUT.png [TITLE]", file=sys.stderr)
        return 2
    try:
        d = load(argv[1])
        for key in ("t", "px", "pz", "speed", "h", "lambda", "thr_pilot", "thr_out", "pitch_pilot", "pitch_out"):
            if key not in d:
                raise ValueError(f"{argv[1]}: missing column '{key}'")
    except (OSError, ValueError) as e:
        print(f"plot_sim.py: {e}", file=sys.stderr)
        return 1
    title = argv[3] if len(argv) == 4 else argv[1]
    t = d["t"]
    fig, ax = plt.subplots(5, 1, figsize=(9, 12), sharex=True)
    ax[0].plot(t, d["px"], label="x (m)")
    ax[0].plot(t, d["pz"], label="z (m)")
    ax[0].set_ylabel("position (m)")
    ax[1].plot(t, d["h"], label="distance to the nearest face h (m)")
    ax[1].axhline(0.0, color="r", ls="--", lw=1, label="fence")
    ax[1].set_yscale("symlog", linthresh=1.0)
    ax[2].plot(t, [3.6 * v for v in d["speed"]], label="speed (km/h)")
    ax[3].plot(t, d["pitch_pilot"], label="pilot pitch rate (rad/s)", alpha=0.7)
    ax[3].plot(t, d["pitch_out"], label="filtered pitch rate (rad/s)")
    ax3b = ax[3].twinx()
    ax3b.plot(t, d["thr_pilot"], "g:", label="pilot throttle")
    ax3b.plot(t, d["thr_out"], "g-", lw=0.8, label="filtered throttle")
    ax3b.set_ylim(-0.05, 1.05)
    ax3b.legend(loc="lower right", fontsize=8)
    ax[4].plot(t, d["lambda"], label="lambda")
    ax[4].set_ylim(-0.05, 1.05)
    ax[4].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="upper left", fontsize=8)
    fig.suptitle(f"imcbf sim: {title}")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=90)
    plt.close(fig)
    print(f"wrote {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
