#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Merge the benchmark's parts into one JSON and print the summary (see BENCHMARKS.md).

Inputs (all written by tools/bench/run-bench.sh): the host benchmark JSON of the double and the
float build, the QEMU benchmark outputs (`S`/`K`/`N` lines of firmware/qemu-m7/bench_main.c) and link
maps of both precisions on the Cortex-M7 and of the float image on the Cortex-M4F, the
`imcbf accuracy --json` tables of both precisions, and optionally a QEMU exec trace of the default
configuration for the per-function breakdown. Beside each configuration it prints the ratio of the
paper's measured cost (PAPER) to ours.
With --check, exits non-zero if any figure the JSON promises is missing (CI's short form)."""
import argparse
import collections
import json
import re
import statistics
import sys

# The paper's filter (its generated `barrier()`, github.com/DrewSingletary/racing_drone_geofencing),
# measured once with this benchmark's method; the paper's code is not part of this repository, so
# the figures are constants. M7: the same 1,000 states (bench_states.c, seed 1), QEMU mps2-an500,
# -icount shift=0, SysTick calibration, median per step. Host: an x86-64 machine, quiet, -O2
# (recorded without more detail: the host ratio is indicative). The Teensy figure is the paper's own (Singletary et al., "Onboard Safety Guarantees for
# Racing Drones: High-Speed Geofencing With Control Barrier Functions", Sec. V.B "Filter Software
# and Execution": "approximately 350 us", at the navigation rate of 400 Hz).
PAPER = {
    "m7_instructions_per_step_median_O2": 229200,
    "m7_instructions_per_step_median_O3": 178880,
    "m7_max_over_min_range": [1.27, 1.36],
    "host_ns_per_step_O2": 20800,
    "teensy41_us_per_step": 350,
    "method": "the paper's generated barrier() built for the Cortex-M7 (FPv5-D16) at -O2 and -O3 and run on "
              "the benchmark's 1,000 states under QEMU mps2-an500 -icount shift=0 (median instructions per "
              "call; max/min 1.27-1.36, input-dependent through its trigonometric calls); host ns per call "
              "at -O2 on a quiet x86-64 machine; the Teensy 4.1 time is stated in the paper (Sec. V.B)",
}
# Our images are built -O3 (CMAKE_BUILD_TYPE Release): the M7 ratio is against the paper's -O3 count.
PAPER_M7 = PAPER["m7_instructions_per_step_median_O3"]
PAPER_HOST_NS = PAPER["host_ns_per_step_O2"]

# Objects that are the filter's own flash: the library and what it pulls from libm/libc/libgcc.
FILTER_OBJECTS = re.compile(r"(libimcbf\.a|libm\.a|libc_nano\.a|libc\.a|libgcc\.a)\(")


def qemu_counts(path):
    """{config: [instructions per step]}, {config: (stack, workspace)}, calibration (expected, measured)."""
    steps = collections.defaultdict(list)
    kinds = collections.defaultdict(lambda: collections.defaultdict(list))
    extra = {}
    cal = None
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "S" and len(p) == 5:
                c, _, kind, n = map(int, p[1:])
                steps[c].append(n)
                kinds[c][kind].append(n)
            elif p[0] == "K" and len(p) == 4:
                extra[int(p[1])] = (int(p[2]), int(p[3]))
            elif p[0] == "C" and len(p) == 3:
                cal = (int(p[1]), int(p[2]))
    return steps, kinds, extra, cal


def qemu_names(path):
    """{config: (name, horizon steps)} from the `N` lines of the QEMU benchmark output."""
    names = {}
    with open(path) as f:
        for line in f:
            p = line.split()
            if len(p) == 4 and p[0] == "N":
                names[int(p[1])] = (p[3], int(p[2]))
    return names


def m7_figures(row, steps, kinds, extra, i):
    """The M7 figures of configuration i into row."""
    s = stats(steps[i])
    row["m7_instructions_per_step"] = s
    row["m7_max_over_min"] = s["max"] / s["min"]
    row["m7_median_by_kind"] = {str(k): int(statistics.median(v)) for k, v in sorted(kinds[i].items())}
    row["m7_states"] = len(steps[i])
    row["stack_bytes"] = extra[i][0]
    row["workspace_bytes"] = extra[i][1]  # on the M7 (pointers and padding differ on the host)


def flash_bytes(map_path):
    """Bytes of .text/.rodata/.data kept from the library and the toolchain's libraries."""
    text = open(map_path).read()
    start = text.find("Linker script and memory map")
    if start < 0:
        raise SystemExit(f"report.py: {map_path} is not a GNU ld map file")
    body = text[start:]
    total = 0
    pat = re.compile(r"^ (\.(?:text|rodata|data)\S*)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)$", re.M)
    for m in pat.finditer(re.sub(r"^( \.\S+)\n\s+", r"\1 ", body, flags=re.M)):
        if FILTER_OBJECTS.search(m.group(4)):
            total += int(m.group(3), 16)
    return total


# Functions of the benchmark image (bench_main.c, bench_states.c, the QEMU runtime), not of the filter.
HARNESS = ("paint_stack", "stack_used", "bench_sample", "put_u", "put_text", "flush", "parse_arg", "mix64", "uni",
           "sym", "root", "main", "icount_now", "icount_init", "icount_calibrate", "semihost_write", "semihost_open",
           "semihost_cmdline", "semihost_exit", "strlen",
           # bench_states.c's 64-bit integer to double conversion (libgcc), not used by the library
           "__aeabi_ul2d", "__floatdidf", "__adddf3", "__aeabi_dadd")


def function_counts(trace_path):
    """Instructions per function from a QEMU `-d in_asm,exec,nochain` log."""
    per_tb = {}
    pending = None
    per_fn = collections.Counter()
    tr = re.compile(r"^Trace \d+: (0x[0-9a-f]+) \[[0-9a-f]+/[0-9a-f]+/[0-9a-f]+/[0-9a-f]+\] (\S*)")
    with open(trace_path, errors="replace") as f:
        for line in f:
            if line.startswith("IN:"):
                pending = 0
            elif pending is not None and line.startswith("0x"):
                pending += 1
            else:
                m = tr.match(line)
                if m:
                    if pending is not None:
                        per_tb[m.group(1)] = pending
                        pending = None
                    per_fn[m.group(2) or "?"] += per_tb.get(m.group(1), 0)
    return per_fn


def breakdown(trace_path, base_path, steps, top=12):
    """Per-step instructions per function: (trace of n + steps filter steps - trace of n steps) / steps,
    so that initialisation and the harness cancel out exactly."""
    diff = function_counts(trace_path)
    diff.subtract(function_counts(base_path))
    for harness in HARNESS:  # the benchmark's own code around each step is not the filter's cost
        diff.pop(harness, None)
    per_step = {k: v / steps for k, v in diff.items() if v > 0}
    total = sum(per_step.values())
    ranked = sorted(per_step.items(), key=lambda kv: -kv[1])[:top]
    return [{"function": k, "instructions": round(v), "share": v / total} for k, v in ranked] if total else []


def stats(v):
    return {"min": min(v), "median": int(statistics.median(v)), "max": max(v)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for prec in ("double", "float"):
        ap.add_argument(f"--host-{prec}", required=True)
        ap.add_argument(f"--qemu-{prec}", required=True)
        ap.add_argument(f"--map-{prec}", required=True)
        ap.add_argument(f"--accuracy-{prec}", required=True)
    ap.add_argument("--qemu-m4f", required=True, help="QEMU benchmark output of the float image on the Cortex-M4F")
    ap.add_argument("--map-m4f", required=True, help="link map of that image")
    ap.add_argument("--trace", help="QEMU exec trace of the default configuration (per-function breakdown)")
    ap.add_argument("--trace-base", help="the same with --trace-steps fewer filter steps")
    ap.add_argument("--trace-steps", type=int, default=1, help="filter steps --trace has beyond --trace-base")
    ap.add_argument("--json", required=True)
    ap.add_argument("--check", action="store_true", help="fail if a promised figure is missing")
    a = ap.parse_args()

    configurations = []
    calibration = {}
    for prec in ("double", "float"):
        host = json.load(open(getattr(a, f"host_{prec}")))
        acc = json.load(open(getattr(a, f"accuracy_{prec}")))
        acc_by_name = {r["name"]: r for r in acc["integrators"]}
        steps, kinds, extra, cal = qemu_counts(getattr(a, f"qemu_{prec}"))
        calibration[prec] = {"expected": cal[0], "measured": cal[1]} if cal else None
        flash = flash_bytes(getattr(a, f"map_{prec}"))
        for i, h in enumerate(host["configurations"]):
            name = h["name"]
            ar = acc_by_name.get(name, {})
            row = {"name": name, "real": prec, "steps": h["steps"],
                   "host_ns_per_step_median": h["host_ns_per_step_median"],
                   "host_ns_per_step_min": h["host_ns_per_step_min"],
                   "host_ns_per_step_max": h["host_ns_per_step_max"],
                   "host_workspace_bytes": h["workspace_bytes"], "flash_bytes": flash}
            if i in steps:
                m7_figures(row, steps, kinds, extra, i)
            for key in ("max_abs_err_m", "max_face_err_m", "max_backup_set_err_m", "max_abs_err_in_si_m",
                        "mean_abs_err_m", "overstated", "states"):
                if key in ar:
                    row["accuracy_states" if key == "states" else key] = ar[key]
            configurations.append(row)
        # the image's own configurations (bench_main.c: the airframe's filter, and with the latency
        # prediction in the measured span): M7 figures only
        for i, (name, n_steps) in sorted(qemu_names(getattr(a, f"qemu_{prec}")).items()):
            if i >= len(host["configurations"]) and i in steps:
                row = {"name": name, "real": prec, "steps": n_steps, "m7_only": True, "flash_bytes": flash}
                m7_figures(row, steps, kinds, extra, i)
                configurations.append(row)

    # the Cortex-M4F (mps2-an386) runs the float image: its figures join the float rows
    steps, kinds, extra, cal = qemu_counts(a.qemu_m4f)
    calibration["m4f_float"] = {"expected": cal[0], "measured": cal[1]} if cal else None
    flash = flash_bytes(a.map_m4f)
    m4f_index = {name: i for i, (name, _) in qemu_names(a.qemu_m4f).items()}
    for r in configurations:
        i = m4f_index.get(r["name"])
        if r["real"] == "float" and i in steps:
            m4f = {}
            m7_figures(m4f, steps, kinds, extra, i)
            r.update({"m4f_" + k.removeprefix("m7_"): v for k, v in m4f.items()})
            r["m4f_flash_bytes"] = flash
    for r in configurations:
        if "m7_instructions_per_step" in r:
            r["paper_over_m7"] = PAPER_M7 / r["m7_instructions_per_step"]["median"]
        if "host_ns_per_step_median" in r:
            r["paper_over_host"] = PAPER_HOST_NS / r["host_ns_per_step_median"]

    def pick(prec):
        return next((r for r in configurations if r["name"] == "default" and r["real"] == prec), {})

    out = {"default": pick("double"), "default_float": pick("float"), "configurations": configurations,
           "icount_calibration": calibration,
           "paper_reference": PAPER}
    if a.trace and a.trace_base:
        out["breakdown_default_double"] = {"filter_steps": a.trace_steps,
                                           "functions": breakdown(a.trace, a.trace_base, a.trace_steps)}
    with open(a.json, "w") as f:
        json.dump(out, f, indent=2)
        f.write("\n")

    nan = float("nan")
    print(f"paper's filter: M7 median {PAPER['m7_instructions_per_step_median_O2']} instructions per step at -O2, "
          f"{PAPER_M7} at -O3; host {PAPER_HOST_NS} ns at -O2; Teensy 4.1 {PAPER['teensy41_us_per_step']} us "
          f"(paper, Sec. V.B). paper/M7 is against -O3 (ours are -O3), paper/host against -O2.")
    hdr = f"{'configuration':<26} {'real':<6} {'steps':>5} {'M7 min':>8} {'M7 med':>8} {'M7 max':>8} {'max/min':>7} " \
          f"{'paper/M7':>8} {'host ns':>8} {'paper/host':>10} {'err m':>8} {'face m':>8} {'work B':>7} {'stack B':>7} " \
          f"{'flash B':>7}"
    print(hdr)
    for r in configurations:
        m = r.get("m7_instructions_per_step", {})
        print(f"{r['name']:<26} {r['real']:<6} {r['steps']:>5} {m.get('min', 0):>8} {m.get('median', 0):>8} "
              f"{m.get('max', 0):>8} {r.get('m7_max_over_min', 0):>7.3f} {r.get('paper_over_m7', nan):>8.2f} "
              f"{r.get('host_ns_per_step_median', nan):>8.0f} {r.get('paper_over_host', nan):>10.2f} "
              f"{r.get('max_abs_err_m', nan):>8.4f} {r.get('max_face_err_m', nan):>8.4f} "
              f"{r.get('workspace_bytes', 0):>7} {r.get('stack_bytes', 0):>7} {r['flash_bytes']:>7}")
    print("Cortex-M4F (QEMU mps2-an386, FPv4-SP), the float image:")
    print(f"{'configuration':<26} {'steps':>5} {'M4F min':>8} {'M4F med':>8} {'M4F max':>8} {'max/min':>7} "
          f"{'err m':>8} {'work B':>7} {'stack B':>7} {'flash B':>7}")
    for r in configurations:
        m = r.get("m4f_instructions_per_step")
        if m:
            print(f"{r['name']:<26} {r['steps']:>5} {m['min']:>8} {m['median']:>8} {m['max']:>8} "
                  f"{r['m4f_max_over_min']:>7.3f} {r.get('max_abs_err_m', nan):>8.4f} {r['m4f_workspace_bytes']:>7} "
                  f"{r['m4f_stack_bytes']:>7} {r['m4f_flash_bytes']:>7}")
    if "breakdown_default_double" in out:
        print("where the default step's M7 instructions go (double):")
        for b in out["breakdown_default_double"]["functions"]:
            print(f"  {b['function']:<28} {b['instructions']:>8} per step  {100 * b['share']:5.1f}%")
    if a.check:
        need = ["m7_instructions_per_step", "host_ns_per_step_median", "max_abs_err_m", "workspace_bytes",
                "stack_bytes", "flash_bytes"]
        m7_need = ["m7_instructions_per_step", "workspace_bytes", "stack_bytes", "flash_bytes"]
        missing = [(r["name"], r["real"], k) for r in configurations for k in (m7_need if r.get("m7_only") else need)
                   if k not in r]
        for name in ("airframe", "airframe+latency"):
            for prec in ("double", "float"):
                if not any(r["name"] == name and r["real"] == prec for r in configurations):
                    missing.append((name, prec, "row"))
        m4f_need = ["m4f_instructions_per_step", "m4f_max_over_min", "m4f_stack_bytes", "m4f_workspace_bytes",
                    "m4f_flash_bytes"]
        missing += [(r["name"], "float", k) for r in configurations if r["real"] == "float" for k in m4f_need
                    if k not in r]
        for k in ("default", "default_float"):
            if not out[k]:
                missing.append((k, "-", "object"))
        missing += [(k, "-", "calibration") for k, v in calibration.items() if v is None]
        wrong = {k: v for k, v in calibration.items() if v and v["expected"] != v["measured"]}
        if wrong:
            sys.exit(f"report.py --check: icount calibration off (not run with -icount shift=0?): {wrong}")
        if missing:
            sys.exit(f"report.py --check: missing figures: {missing}")
        print("report.py --check: every figure present")


if __name__ == "__main__":
    main()
