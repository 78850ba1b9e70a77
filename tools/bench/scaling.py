#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""How the cost grows with the work (BENCHMARKS.md, "How the cost grows"): median instructions per
control period of the everything-on configuration (`airframe+latency` of
firmware/qemu-m7/bench_main.c) against the fence's number of constraints and against the horizon's
number of integrator steps, on the Cortex-M7 (double, QEMU mps2-an500) and the Cortex-M4F (float,
QEMU mps2-an386), with -icount shift=0 (exact counts). The fence is the bench box plus vertical
faces around it and keep-out poles (bench_main.c, `scaling_fence`).

With --capacity N the same runs are made on a scratch copy of the source tree whose compile-time
fence capacities (IMCBF_MAX_HALFSPACES, IMCBF_MAX_CYLINDERS) are N each, so that fences beyond the
product's capacity can be sized; that copy is not the product (its fixed-size work over the
capacity differs), and its rows say so.

Usage: scaling.py [--states N] [--capacity N] [--json FILE] [--markdown FILE] [--benchmarks BENCHMARKS.md]
  --benchmarks  replace the text between the scaling markers of that file with the table."""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
EVERYTHING_ON = 6  # bench_main.c: CONFIG_AIRFRAME_LATENCY
BOARDS = (("m7-double", "mps2-an500", "qemu-m7"), ("m4f-float", "mps2-an386", "qemu-m4f"))
# (faces, cylinders): the box alone, faces only, cylinders only, both at the product's capacity
CONSTRAINTS = ((6, 0), (10, 0), (16, 0), (6, 4), (6, 8), (16, 8))
CONSTRAINTS_WIDE = ((6, 0), (16, 0), (32, 0), (64, 0), (6, 10), (6, 26), (6, 58), (32, 32))
STEPS = (30, 60, 120, 240)  # at the configuration's 30 ms: horizons 0.9, 1.8, 3.6, 7.2 s
MARK_BEGIN = "<!-- scaling table: tools/bench/scaling.py --benchmarks BENCHMARKS.md -->"
MARK_END = "<!-- end of scaling table -->"


def run(machine, image, states, faces=0, cylinders=0, steps=0):
    """Median, min and max instructions of the everything-on configuration."""
    args = f"arg=bench,arg={states},arg={EVERYTHING_ON},arg={faces},arg={cylinders},arg={steps}"
    out = subprocess.run(["qemu-system-arm", "-M", machine, "-nographic", "-monitor", "none", "-serial", "none",
                          "-icount", "shift=0,sleep=off", "-kernel", image, "-semihosting-config",
                          f"enable=on,target=native,{args}"], capture_output=True, text=True, timeout=600)
    if out.returncode != 0:
        sys.exit(f"scaling: {image} exited with {out.returncode} for faces {faces}, cylinders {cylinders}, "
                 f"steps {steps} (4: the configuration does not initialise)")
    counts, feat, cal, n_steps = [], None, None, None
    for line in out.stdout.splitlines():
        p = line.split()
        if p and p[0] == "S":
            counts.append(int(p[4]))
        elif p and p[0] == "F":
            feat = (int(p[2]), int(p[3]))
        elif p and p[0] == "C":
            cal = (int(p[1]), int(p[2]))
        elif p and p[0] == "N":
            n_steps = int(p[2])
    if cal is None or cal[0] != cal[1] or not counts or feat is None:
        sys.exit(f"scaling: incomplete or uncalibrated output from {image}")
    want = (faces or 6, cylinders if faces else 0)
    if feat != want or (steps and n_steps != steps):
        sys.exit(f"scaling: the image ran faces/cylinders {feat} and {n_steps} steps, asked {want} and {steps}")
    return {"median": int(statistics.median(counts)), "min": min(counts), "max": max(counts),
            "faces": feat[0], "cylinders": feat[1], "steps": n_steps, "states": len(counts)}


def slope(xs, ys):
    """Least-squares slope and intercept."""
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return b, my - b * mx


def scratch_copy(capacity, jobs):
    """Build the benchmark images of a copy of the tree with fence capacities `capacity`."""
    src = os.path.join(ROOT, "build", f"scaling-cap{capacity}")
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.splitlines()
    for rel in files:
        if rel.startswith("build/") or not os.path.isfile(os.path.join(ROOT, rel)):
            continue
        dst = os.path.join(src, rel)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if not os.path.exists(dst) or os.path.getmtime(dst) < os.path.getmtime(os.path.join(ROOT, rel)):
            shutil.copy2(os.path.join(ROOT, rel), dst)
    types = os.path.join(src, "include", "imcbf", "imcbf_types.h")
    text = open(os.path.join(ROOT, "include", "imcbf", "imcbf_types.h")).read()
    new = re.sub(r"#define IMCBF_MAX_HALFSPACES \(\d+U\)", f"#define IMCBF_MAX_HALFSPACES ({capacity}U)", text)
    new = re.sub(r"#define IMCBF_MAX_CYLINDERS \(\d+U\)", f"#define IMCBF_MAX_CYLINDERS ({capacity}U)", new)
    if new == text:
        sys.exit("scaling: the capacity macros were not found in include/imcbf/imcbf_types.h")
    if not os.path.exists(types) or open(types).read() != new:
        open(types, "w").write(new)
    images = {}
    for board, _, preset in BOARDS:
        subprocess.run(["cmake", "--preset", preset], cwd=src, check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", "--preset", preset, f"-j{jobs}", "--target", "imcbf_qemu_bench"],
                       cwd=src, check=True, stdout=subprocess.DEVNULL)
        images[board] = os.path.join(src, "build", preset, "firmware", "qemu-m7", "imcbf_qemu_bench.elf")
    return images


def table(rows, capacity):
    lines = []
    for kind, label in (("constraints", "fence constraints (horizon 60 x 30 ms)"),
                        ("steps", "integrator steps over the horizon (the 6-face box, 30 ms steps)")):
        sub = [r for r in rows if r["kind"] == kind]
        if not sub:
            continue
        lines.append(f"Against the {label}:")
        lines.append("")
        lines.append("| build | faces | cylinders | constraints | steps | horizon s | M7 double median | M7 max/min "
                     "| M4F float median | M4F max/min |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|")
        for r in sub:
            m7, m4 = r["m7-double"], r["m4f-float"]
            lines.append(f"| {r['build']} | {r['faces']} | {r['cylinders']} | {r['faces'] + r['cylinders']} | "
                         f"{r['steps']} | {0.03 * r['steps']:.1f} | {m7['median']:,} | {m7['max'] / m7['min']:.3f} | "
                         f"{m4['median']:,} | {m4['max'] / m4['min']:.3f} |")
        lines.append("")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=1000)
    ap.add_argument("--capacity", type=int, default=0, help="also measure a scratch copy with this fence capacity")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--json")
    ap.add_argument("--markdown")
    ap.add_argument("--benchmarks", help="BENCHMARKS.md: replace the table between its scaling markers")
    a = ap.parse_args()
    builds = [("product", {b: os.path.join(ROOT, "build", p, "firmware", "qemu-m7", "imcbf_qemu_bench.elf")
                           for b, _, p in BOARDS}, CONSTRAINTS)]
    if a.capacity:
        builds.append((f"capacity {a.capacity}", scratch_copy(a.capacity, a.jobs),
                       [c for c in CONSTRAINTS_WIDE if c[0] <= a.capacity and c[1] <= a.capacity]))
    rows = []
    for build, images, constraints in builds:
        for b, _, p in BOARDS:
            if not os.path.exists(images[b]):
                sys.exit(f"scaling: {images[b]} not found; build it with: cmake --preset {p} && "
                         f"cmake --build --preset {p}")
        points = [("constraints", f, c, 0) for f, c in constraints]
        if build == "product":
            points += [("steps", 6, 0, s) for s in STEPS]
        for kind, f, c, s in points:
            row = {"build": build, "kind": kind}
            for board, machine, _ in BOARDS:
                r = run(machine, images[board], a.states, f, c, s)
                row.update(faces=r["faces"], cylinders=r["cylinders"], steps=r["steps"])
                row[board] = r
            rows.append(row)
            print(f"scaling: {build:<12} faces {row['faces']:>2} cylinders {row['cylinders']:>2} steps "
                  f"{row['steps']:>3}: M7 double {row['m7-double']['median']:>7}, M4F float "
                  f"{row['m4f-float']['median']:>7}")
    fits = {}
    for build, _, _ in builds:
        for board, _, _ in BOARDS:
            faces = [r for r in rows if r["build"] == build and r["kind"] == "constraints" and r["cylinders"] == 0]
            cyl = [r for r in rows if r["build"] == build and r["kind"] == "constraints" and r["faces"] == 6]
            stp = [r for r in rows if r["build"] == build and r["kind"] == "steps"]
            f = fits.setdefault(build, {}).setdefault(board, {})
            if len(faces) >= 2:
                f["per_face"], f["at_0_faces"] = slope([r["faces"] for r in faces], [r[board]["median"] for r in faces])
            if len(cyl) >= 2:
                f["per_cylinder"], _ = slope([r["cylinders"] for r in cyl], [r[board]["median"] for r in cyl])
            if len(stp) >= 2:
                f["per_step"], f["at_0_steps"] = slope([r["steps"] for r in stp], [r[board]["median"] for r in stp])
    text = table(rows, a.capacity)
    fit_lines = ["Least-squares slopes of the medians (instructions per control period):", ""]
    for build, per in fits.items():
        for board, f in per.items():
            parts = [f"{k.replace('_', ' ')} {v:,.0f}" for k, v in f.items()]
            fit_lines.append(f"- {build}, {board}: {', '.join(parts)}")
    text += "\n" + "\n".join(fit_lines) + "\n"
    print(text)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump({"states": a.states, "configuration": "airframe+latency (everything on)", "rows": rows,
                       "fits": fits}, fh, indent=2)
            fh.write("\n")
    if a.markdown:
        with open(a.markdown, "w") as fh:
            fh.write(text)
    if a.benchmarks:
        doc = open(a.benchmarks).read()
        i, j = doc.find(MARK_BEGIN), doc.find(MARK_END)
        if i < 0 or j < i:
            sys.exit(f"scaling: {a.benchmarks} has no scaling markers")
        doc = doc[:i + len(MARK_BEGIN)] + "\n\n" + text + "\n" + doc[j:]
        with open(a.benchmarks, "w") as fh:
            fh.write(doc)
        print(f"scaling: wrote the table into {a.benchmarks}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
