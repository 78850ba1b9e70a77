#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The plot of `imcbf sim --plot`: a top-down view with the fence (faces and keep-out cylinders),
h labelled as the distance to the fence, every panel's axes labelled, and nothing on stdout (the
program's JSON stays parseable).

Usage: check_plot.py IMCBF PLOT_SIM_PY WORK_DIR
"""
import importlib.util
import json
import os
import subprocess
import sys

from matplotlib.patches import Circle

FENCE = {"form": "distance",
         "halfspaces": [{"normal": [1.0, 0.0, 0.0], "offset_m": 40.0}, {"normal": [0.0, 0.0, -1.0], "offset_m": -0.5}],
         "cylinders": [{"center_m": [20.0, 5.0], "radius_m": 3.0}]}


def main(argv):
    imcbf, script, work = argv[1], argv[2], argv[3]
    os.makedirs(work, exist_ok=True)
    sys.path.insert(0, os.path.dirname(os.path.abspath(script)))  # its sibling module plot_save
    spec = importlib.util.spec_from_file_location("plot_sim", script)
    plot_sim = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plot_sim)
    n = 50
    d = {k: [0.0] * n for k in plot_sim.COLUMNS}
    d["t"] = [0.01 * k for k in range(n)]
    d["px"] = [0.5 * k for k in range(n)]
    d["h"] = [40.0 - 0.5 * k for k in range(n)]
    fig = plot_sim.figure(d, plot_sim.parse_fence(json.dumps(FENCE)), "check")
    ok = True
    axes = fig.get_axes()
    top = [a for a in axes if a.get_title() == "top-down view"]
    if len(top) != 1 or top[0].get_xlabel() != "x (m)" or top[0].get_ylabel() != "y (m)":
        print("FAIL no top-down view with x and y labelled")
        return 1
    top = top[0]
    if not any(isinstance(p, Circle) and abs(p.radius - 3.0) < 1e-9 for p in top.patches):
        ok = False
        print("FAIL the keep-out cylinder is not drawn in the top-down view")
    if not any(line.get_label() == "fence" for line in top.get_lines()):
        ok = False
        print("FAIL the fence face x = 40 m is not drawn in the top-down view")
    labels = [a.get_ylabel() for a in axes]
    if not any("distance to the fence" in y for y in labels):
        ok = False
        print(f"FAIL h is not labelled as the distance to the fence: {labels}")
    if any(y == "" for y in labels) or not any("throttle" in y for y in labels) or not any("rate" in y for y in labels):
        ok = False
        print(f"FAIL a panel has no y label, or the stick panels are unlabelled: {labels}")
    texts = " ".join(t.get_text() for a in axes for t in a.get_legend().get_texts())
    if "nearest face" in texts:
        ok = False
        print("FAIL a legend still says 'nearest face'")
    # a side view (height against the axis flown along), axes fitted to the flight, faces labelled
    side = [a for a in axes if a.get_title() == "side view"]
    if len(side) != 1 or side[0].get_xlabel() != "x (m)" or side[0].get_ylabel() != "z (m)":
        ok = False
        print("FAIL no side view with x and z labelled")
    lo, hi = top.get_xlim()
    if not (lo < 0.0 and 40.0 < hi < 80.0):
        ok = False
        print(f"FAIL the top-down view's x axis {lo:.0f}..{hi:.0f} is not fitted to the flight (0..24.5 m, face at 40 m)")
    face_texts = [t.get_text() for t in top.texts]
    if "x = 40 m" not in face_texts:
        ok = False
        print(f"FAIL the face x = 40 m is not labelled in the top-down view: {face_texts}")
    if "inside the fence" not in fig._suptitle.get_text():
        ok = False
        print(f"FAIL the title of a run inside the fence does not say so: {fig._suptitle.get_text()!r}")
    plot_sim.plt.close(fig)
    # a run that crossed: the title names the violation, the samples outside are marked
    far = dict(FENCE, halfspaces=FENCE["halfspaces"] + [{"normal": [1.0, 0.0, 0.0], "offset_m": 1000.0}])
    bad = dict(d, h=[2.0 - 0.1 * k for k in range(n)])
    fig = plot_sim.figure(bad, plot_sim.parse_fence(json.dumps(far)), "check")
    title = fig._suptitle.get_text()
    if "VIOLATED: 29 samples outside the fence" not in title:
        ok = False
        print(f"FAIL the title of a violating run does not name the violation: {title!r}")
    marked = [ln for a in fig.get_axes() for ln in a.get_lines() if ln.get_label() == "outside the fence"]
    if len(marked) < 2:
        ok = False
        print("FAIL the samples outside the fence are not marked in the views and the h panel")
    if fig.get_axes()[0].get_xlim()[1] > 100.0:
        ok = False
        print("FAIL a face 1000 m away stretches the top-down view")
    plot_sim.plt.close(fig)
    # the script itself refuses a name that is not .png with a message, not a traceback
    r = subprocess.run(["/usr/bin/python3", script, os.path.join(work, "none.csv"), os.path.join(work, "x.txt")],
                       capture_output=True, text=True)
    if r.returncode != 2 or "is not a .png file name" not in r.stderr or "Traceback" in r.stderr:
        ok = False
        print(f"FAIL plot_sim.py x.txt: exit {r.returncode}, stderr {r.stderr.strip()[-200:]!r}")
    # the program: its stdout is the JSON alone, with the fence in it
    png = os.path.join(work, "plot.png")
    r = subprocess.run([imcbf, "sim", "paper-freefall", "--no-braking-optimum", "--plot", png], capture_output=True, text=True)
    try:
        j = json.loads(r.stdout)
    except ValueError as e:
        print(f"FAIL stdout of sim --plot is not one JSON document ({e}): {r.stdout[-200:]!r}")
        return 1
    if r.returncode != 0 or not os.path.isfile(png) or "halfspaces" not in j.get("fence", {}):
        ok = False
        print(f"FAIL sim --plot: exit {r.returncode}, png written {os.path.isfile(png)}, fence in JSON {'fence' in j}")
    if ok:
        print("plot: top-down view with the fence, labelled axes, stdout parseable")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
