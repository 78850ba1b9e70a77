#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Plot one `imcbf sim` run (the CSV written by --csv or --plot) in the spirit of the paper's
Figs. 5 and 7: a top-down view and a side view (height against the horizontal axis the flight
moves along most) of the path, each fitted to the flight with the faces near it drawn and
labelled; position against time with the faces; distance to the fence (samples outside it shaded
and marked, the closest approach annotated); speed, pilot versus filtered throttle and pitch
rate, and lambda. The title says whether the run stayed inside the fence or violated it.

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
from plot_save import save_png  # noqa: E402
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


def fitted(lo, hi, faces, pad_min=5.0):
    """Axis limits fitted to the flight (lo..hi) padded, widened only to the faces near it."""
    reach = max(2.0 * pad_min, hi - lo)  # a face within one flight's extent of the path is shown
    near = [v for v in faces if lo - reach <= v <= hi + reach]
    lo, hi = min([lo] + near), max([hi] + near)
    pad = max(pad_min, 0.08 * (hi - lo))
    return lo - pad, hi + pad, near


def face_line(ax, axis_name, v, vertical, lim):
    """One fence face seen edge-on, drawn and labelled with its equation."""
    if vertical:
        ax.plot([v, v], lim, **FENCE_STYLE)
        ax.annotate(f"{axis_name} = {v:g} m", (v, lim[0]), xytext=(3, 4), textcoords="offset points", color="r",
                    fontsize=8, rotation=90, va="bottom")
    else:
        ax.plot(lim, [v, v], **FENCE_STYLE)
        ax.annotate(f"{axis_name} = {v:g} m", (lim[0], v), xytext=(4, 3), textcoords="offset points", color="r",
                    fontsize=8)


def mark_violations(ax, xs, ys, bad):
    pts = [(x, y) for x, y, b in zip(xs, ys, bad) if b]
    if pts:
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "rx", ms=6, label="outside the fence")


def plane_view(ax, d, fence, h_axis, v_axis, title):
    """The path in the plane of two axes (0 = x, 1 = y, 2 = z) with the faces seen edge-on."""
    names = "xyz"
    keys = ("px", "py", "pz")
    hs, vs = d[keys[h_axis]], d[keys[v_axis]]
    bad = [h < 0.0 for h in d["h"]]
    lo_h, hi_h, near_h = fitted(min(hs), max(hs), axis_faces(fence, h_axis))
    lo_v, hi_v, near_v = fitted(min(vs), max(vs), axis_faces(fence, v_axis))
    if v_axis != 2:  # cylinders are vertical: seen in the top-down view only
        for c, r in fence["cylinders"]:
            lo_h, hi_h = min(lo_h, c[h_axis] - r), max(hi_h, c[h_axis] + r)
            lo_v, hi_v = min(lo_v, c[v_axis] - r), max(hi_v, c[v_axis] + r)
    ax.plot(hs, vs, label="path")
    ax.plot(hs[:1], vs[:1], "go", label="start")
    mark_violations(ax, hs, vs, bad)
    for v in near_h:
        face_line(ax, names[h_axis], v, True, (lo_v, hi_v))
    for v in near_v:
        face_line(ax, names[v_axis], v, False, (lo_h, hi_h))
    # slanted faces (normal in the plane, not along an axis)
    for n, b in fence["halfspaces"]:
        other = 3 - h_axis - v_axis
        if abs(n[other]) > 1e-9 or abs(abs(n[h_axis]) - 1.0) < 1e-6 or abs(abs(n[v_axis]) - 1.0) < 1e-6:
            continue
        if abs(n[v_axis]) > 1e-9:
            xa = [lo_h, hi_h]
            ax.plot(xa, [(b - n[h_axis] * x) / n[v_axis] for x in xa], **FENCE_STYLE)
    for c, r in (fence["cylinders"] if v_axis != 2 else []):
        ax.add_patch(Circle((c[h_axis], c[v_axis]), r, fill=False, **FENCE_STYLE))
    if near_h or near_v or fence["halfspaces"] or fence["cylinders"]:
        ax.plot([], [], label="fence", **FENCE_STYLE)  # one legend entry for every face
    ax.set_xlim(lo_h, hi_h)
    ax.set_ylim(lo_v, hi_v)
    ax.set_xlabel(f"{names[h_axis]} (m)")
    ax.set_ylabel(f"{names[v_axis]} (m)")
    ax.set_title(title)


def top_down(ax, d, fence):
    plane_view(ax, d, fence, 0, 1, "top-down view")


def side_axis(d):
    """The horizontal axis the flight moves along most (x or y)."""
    span = [max(d[k]) - min(d[k]) for k in ("px", "py")]
    return 0 if span[0] >= span[1] else 1


def verdict(d):
    bad = sum(1 for h in d["h"] if h < 0.0)
    low = min(d["h"])
    if bad:
        return True, f"VIOLATED: {bad} samples outside the fence, min h {low:.3f} m"
    return False, f"inside the fence, closest approach {low:.3f} m"


def figure(d, fence, title):
    t = d["t"]
    fig = plt.figure(figsize=(10, 17))
    grid = fig.add_gridspec(7, 2, height_ratios=[2.4, 1, 1, 1, 1, 1, 1])
    top = fig.add_subplot(grid[0, 0])
    top_down(top, d, fence)
    side = fig.add_subplot(grid[0, 1])
    s_axis = side_axis(d)
    plane_view(side, d, fence, s_axis, 2, "side view")
    ax = [fig.add_subplot(grid[1, :])]
    for k in range(2, 7):
        ax.append(fig.add_subplot(grid[k, :], sharex=ax[0]))
    # position: the coordinates that move (and z), with the faces near each
    moving = [(k, n) for k, n in (("px", "x"), ("py", "y")) if max(d[k]) - min(d[k]) > 1.0] + [("pz", "z")]
    all_pos = [v for k, _ in moving for v in d[k]]
    lo, hi = min(all_pos), max(all_pos)
    reach = 0.25 * (hi - lo) + 5.0  # faces far from the path would only squash it
    for k, n in moving:
        line, = ax[0].plot(t, d[k], label=f"{n} (m)")
        for v in axis_faces(fence, "xyz".index(n)):
            if lo - reach <= v <= hi + reach:
                ax[0].axhline(v, color=line.get_color(), ls="--", lw=1, label=f"face {n} = {v:g} m")
    ax[0].set_ylabel("position (m)")
    bad = [h < 0.0 for h in d["h"]]
    ax[1].plot(t, d["h"], label="distance to the fence h (m)")
    ax[1].axhline(0.0, label="fence", **FENCE_STYLE)
    ax[1].fill_between(t, d["h"], 0.0, where=bad, color="r", alpha=0.4)
    mark_violations(ax[1], t, d["h"], bad)
    k_min = min(range(len(t)), key=lambda k: d["h"][k])
    ax[1].annotate(f"min h {d['h'][k_min]:.3f} m", (t[k_min], d["h"][k_min]), xytext=(10, 12),
                   textcoords="offset points", fontsize=8, arrowprops={"arrowstyle": "->", "lw": 0.8})
    ax[1].set_yscale("symlog", linthresh=0.1)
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
    for a in [top, side] + ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="upper left", fontsize=7, framealpha=0.8)
    violated, what = verdict(d)
    fig.suptitle(f"imcbf sim: {title}: {what}", color="r" if violated else "k", fontweight="bold" if violated else "normal")
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.985))
    return fig


def main(argv):
    if len(argv) not in (3, 4, 5):
        print("usage: plot_sim.py RUN.csv OUT.png [TITLE [FENCE_JSON]]", file=sys.stderr)
        return 2
    if not argv[2].lower().endswith(".png"):
        print(f"plot_sim.py: '{argv[2]}' is not a .png file name (the plot is a PNG image)", file=sys.stderr)
        return 2
    try:
        d = load(argv[1])
        fence = parse_fence(argv[4] if len(argv) == 5 else "")
    except (OSError, ValueError) as e:
        print(f"plot_sim.py: {e}", file=sys.stderr)
        return 1
    fig = figure(d, fence, argv[3] if len(argv) >= 4 else argv[1])
    return save_png(fig, argv[2], "plot_sim.py")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
