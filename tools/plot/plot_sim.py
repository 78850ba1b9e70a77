#!/usr/bin/python3
"""Plot one `imcbf sim` run (the CSV written by --csv or --plot) in the spirit of the paper's
Figs. 5 and 7: a top-down view of the path with the fence, position against time with the fence
faces, distance to the fence, speed, pilot versus filtered throttle and pitch rate, and lambda.

Usage: plot_sim.py RUN.csv OUT.png [TITLE [FENCE_JSON]]
FENCE_JSON is the "fence" object of `imcbf sim`'s JSON (as text): {"halfspaces": [{"normal":
[x, y, z], "offset_m": b}], "cylinders": [{"center_m": [x, y], "radius_m": r}]}; without it the
fence is not drawn. Messages go to stderr; nothing is written to stdout.
"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

COLUMNS = ("t", "px", "py", "pz", "speed", "h", "lambda", "thr_pilot", "thr_out", "pitch_pilot", "pitch_out")
FENCE_STYLE = {"color": "r", "ls": "--", "lw": 1}


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no data rows")
    try:
        d = {k: [float(r[k]) for r in rows] for k in rows[0]}
    except (TypeError, ValueError) as e:
        raise ValueError(f"{path}: not a numeric imcbf sim log ({e})") from e
    for key in COLUMNS:
        if key not in d:
            raise ValueError(f"{path}: missing column '{key}'")
    return d


def parse_fence(text):
    if not text:
        return {"halfspaces": [], "cylinders": []}
    try:
        f = json.loads(text)
        hs = [(list(map(float, h["normal"])), float(h["offset_m"])) for h in f.get("halfspaces", [])]
        cy = [(list(map(float, c["center_m"])), float(c["radius_m"])) for c in f.get("cylinders", [])]
    except (ValueError, KeyError, TypeError) as e:
        raise ValueError(f"fence: not an imcbf fence object ({e})") from e
    return {"halfspaces": hs, "cylinders": cy}


def axis_faces(fence, axis):
    """Positions of the faces whose normal is along one axis (0 = x, 1 = y, 2 = z)."""
    out = []
    for n, b in fence["halfspaces"]:
        if abs(abs(n[axis]) - 1.0) < 1e-6:
            out.append(b / n[axis])
    return out


def top_down(ax, d, fence):
    ax.plot(d["px"], d["py"], label="path")
    ax.plot(d["px"][:1], d["py"][:1], "go", label="start")
    xs, ys = list(d["px"]), list(d["py"])
    for c, r in fence["cylinders"]:
        xs += [c[0] - r, c[0] + r]
        ys += [c[1] - r, c[1] + r]
    lo_x, hi_x, lo_y, hi_y = min(xs), max(xs), min(ys), max(ys)
    pad = max(5.0, 0.1 * max(hi_x - lo_x, hi_y - lo_y))
    for v in axis_faces(fence, 0):
        lo_x, hi_x = min(lo_x, v), max(hi_x, v)
    for v in axis_faces(fence, 1):
        lo_y, hi_y = min(lo_y, v), max(hi_y, v)
    lim_x, lim_y = (lo_x - pad, hi_x + pad), (lo_y - pad, hi_y + pad)
    first = True
    for n, b in fence["halfspaces"]:
        if abs(n[2]) > 1.0 - 1e-6:
            continue  # floor or ceiling: not seen from above
        label = "fence" if first else None
        first = False
        if abs(n[1]) < 1e-9:
            x = b / n[0]
            ax.plot([x, x], lim_y, label=label, **FENCE_STYLE)
        else:
            xa = list(lim_x)
            ax.plot(xa, [(b - n[0] * x) / n[1] for x in xa], label=label, **FENCE_STYLE)
    for c, r in fence["cylinders"]:
        ax.add_patch(Circle((c[0], c[1]), r, fill=False, label="fence" if first else None, **FENCE_STYLE))
        first = False
    ax.set_xlim(*lim_x)
    ax.set_ylim(*lim_y)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("top-down view")


def figure(d, fence, title):
    t = d["t"]
    fig = plt.figure(figsize=(9, 16))
    grid = fig.add_gridspec(7, 1, height_ratios=[2.2, 1, 1, 1, 1, 1, 1])
    top = fig.add_subplot(grid[0])
    top_down(top, d, fence)
    ax = [fig.add_subplot(grid[1])]
    for k in range(2, 7):
        ax.append(fig.add_subplot(grid[k], sharex=ax[0]))
    ax[0].plot(t, d["px"], label="x (m)")
    ax[0].plot(t, d["pz"], label="z (m)")
    lo, hi = min(d["px"] + d["pz"]), max(d["px"] + d["pz"])
    reach = 0.25 * (hi - lo) + 5.0  # faces far from the path would only squash it
    near = [v for v in axis_faces(fence, 0) + axis_faces(fence, 2) if lo - reach <= v <= hi + reach]
    for i, v in enumerate(near):
        ax[0].axhline(v, label="fence faces (x, z)" if i == 0 else None, **FENCE_STYLE)
    ax[0].set_ylabel("position (m)")
    ax[1].plot(t, d["h"], label="distance to the fence h (m)")
    ax[1].axhline(0.0, label="fence", **FENCE_STYLE)
    ax[1].set_yscale("symlog", linthresh=1.0)
    ax[1].set_ylabel("distance to the fence (m)")
    ax[2].plot(t, [3.6 * v for v in d["speed"]], label="speed (km/h)")
    ax[2].set_ylabel("speed (km/h)")
    ax[3].plot(t, d["pitch_pilot"], label="pilot pitch rate", alpha=0.7)
    ax[3].plot(t, d["pitch_out"], label="filtered pitch rate")
    ax[3].set_ylabel("pitch rate (rad/s)")
    ax[4].plot(t, d["thr_pilot"], "g:", label="pilot throttle")
    ax[4].plot(t, d["thr_out"], "g-", lw=0.8, label="filtered throttle")
    ax[4].set_ylim(-0.05, 1.05)
    ax[4].set_ylabel("throttle (0..1)")
    ax[5].plot(t, d["lambda"], label="lambda")
    ax[5].set_ylim(-0.05, 1.05)
    ax[5].set_ylabel("lambda (1)")
    ax[5].set_xlabel("time (s)")
    for a in [top] + ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="upper left", fontsize=8)
    fig.suptitle(f"imcbf sim: {title}")
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.985))
    return fig


def main(argv):
    if len(argv) not in (3, 4, 5):
        print("usage: plot_sim.py RUN.csv OUT.png [TITLE [FENCE_JSON]]", file=sys.stderr)
        return 2
    try:
        d = load(argv[1])
        fence = parse_fence(argv[4] if len(argv) == 5 else "")
    except (OSError, ValueError) as e:
        print(f"plot_sim.py: {e}", file=sys.stderr)
        return 1
    fig = figure(d, fence, argv[3] if len(argv) >= 4 else argv[1])
    try:
        fig.savefig(argv[2], dpi=90)
    except OSError as e:
        print(f"plot_sim.py: cannot write '{argv[2]}': {e}", file=sys.stderr)
        return 1
    finally:
        plt.close(fig)
    print(f"wrote {argv[2]}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
