#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Where the everything-on control period's instructions go, by phase (BENCHMARKS.md): the QEMU
exec trace of the benchmark image's `airframe+latency` configuration (firmware/qemu-m7/bench_main.c)
over 3 samples less the trace over 1 sample (initialisation and the harness cancel out), every
executed instruction attributed through the image's DWARF line table (addr2line -i: the chain of
inlined functions at that address) to the first function of the chain that a phase names; the
saturation and vector helpers of lib/imcbf_math.h are counted to the function they are inlined into
and also apart.

The images are built with -g in build/phases-<preset> (the same compiler flags otherwise: -g does
not change GCC's code, and the script checks that the image's median equals that of the benchmark
image of build/<preset>).

Usage: phases.py [--board m7-double|m4f-float ...] [--json FILE] [--markdown FILE]"""
import argparse
import collections
import json
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
EVERYTHING_ON = "6"  # bench_main.c: CONFIG_AIRFRAME_LATENCY
STEP_ALONE = "5"  # bench_main.c: CONFIG_AIRFRAME, the same filter without the latency prediction
BOARDS = {"m7-double": ("mps2-an500", "qemu-m7"), "m4f-float": ("mps2-an386", "qemu-m4f")}
# helpers that are inlined everywhere: attributed to their caller's phase, and counted apart
HELPERS = re.compile(r"^imcbf_(min|max|clamp|dot3|count_cap|fabs|sq|cross3|norm3|sign|finite|is_finite)\w*$")
# Phases that own everything inlined into them (the whole chain is searched, outermost first): the
# latency prediction integrates with the model's own RK4 step, the slide's passes scan the faces,
# the tube's authority evaluates the backup.
CONTEXT = [
    ("latency prediction (its loop and input ring)", re.compile(r"latency|predict_held|^hold$|^normalise_q$")),
    ("slide", re.compile(r"slide|quad_desired_velocity")),
    ("robust tube", re.compile(r"tube|quad_margin")),
]
# the others by the innermost function that is not a helper
PHASES = [
    ("fence scan", re.compile(r"fence|quad_inward_normal|quad_v_perp|push_reach")),
    ("backup controller", re.compile(r"quad_backup")),
    ("integration (model, rotation, re-bounding)",
     re.compile(r"step_lag_exact|quad_step|quad_rebound|quad_rotate|quad_thrust|quad_derivative|quad_state_axpy|"
                r"quad_state_copy|quad_scan_copy|quad_body|quad_dip|quad_throttle_for|span_coeffs|unit_bound|"
                r"^within$|state_in_box")),
    ("tracked fallback", re.compile(r"op_track|quad_pi$")),
    ("prediction loop (h_I minimum, plan, rest)",
     re.compile(r"imcbf_quad_predict$|imcbf_quad_op_predict|running_min|interval_bound|imcbf_quad_advance")),
    ("admission (validation of state and input, conversions)",
     re.compile(r"validate|check_|norms_ok|state_finite|_to_array|array_to_|quad_admit|quad_input_finite|"
                r"clear_report|copy_real")),
    ("engine (blend, plan, regulation, diagnostics)",
     re.compile(r"engine|step_certified|blend|plan_|decide_status|diag_clear|accept_input|copy_inputs|copy_states|"
                r"entry_error|filter_step|op_prepare|regulation|imcbf_exp|active_half|lambda")),
    ("libc/libm/libgcc", re.compile(r"^(mem\w+|__\w+|exp\w*|sqrt\w*|sin\w*|cos\w*|tan\w*|asuint64|asdouble)$")),
]


HARNESS = ("paint_stack", "stack_used", "put_u", "put_text", "main", "icount_now", "mix64", "uni", "sym", "root",
           "flush", "semihost_write", "strlen")
# libgcc's double-precision helpers: only the benchmark's state generator (bench_states.c) calls
# them (no double helper is reachable from the step on the M4F, check_no_double.py; the M7 has the
# double FPU, and its only helper calls are the generator's 64-bit integer conversions)
HARNESS_DOUBLE = re.compile(r"^__(aeabi_(d\w*|ul2d|l2d|f2d|ui2d|i2d|cdcmp\w*|cdrcmp\w*)|\w*df\w*|cmpdf2|\w*dsi\w*)$")


def qemu(machine, image, samples, log, config):
    subprocess.run(["qemu-system-arm", "-M", machine, "-nographic", "-monitor", "none", "-serial", "none",
                    "-icount", "shift=0,sleep=off", "-kernel", image, "-semihosting-config",
                    f"enable=on,target=native,arg=bench,arg={samples},arg={config}"] +
                   (["-d", "in_asm,exec,nochain", "-D", log] if log else []),
                   check=True, capture_output=True, text=True)


def median_of(machine, image, config, samples=200):
    out = subprocess.run(["qemu-system-arm", "-M", machine, "-nographic", "-monitor", "none", "-serial", "none",
                          "-icount", "shift=0,sleep=off", "-kernel", image, "-semihosting-config",
                          f"enable=on,target=native,arg=bench,arg={samples},arg={config}"],
                         check=True, capture_output=True, text=True).stdout
    return statistics.median(int(p.split()[4]) for p in out.splitlines() if p.startswith("S "))


def address_counts(log):
    """Executions per guest instruction address from a `-d in_asm,exec,nochain` log."""
    per_tb = {}
    pending = None
    counts = collections.Counter()
    tr = re.compile(r"^Trace \d+: (0x[0-9a-f]+) \[[0-9a-f]+/([0-9a-f]+)/")
    ins = re.compile(r"^0x([0-9a-f]+):")
    with open(log, errors="replace") as f:
        for line in f:
            if line.startswith("IN:"):
                pending = []
            elif pending is not None and ins.match(line):
                pending.append(int(ins.match(line).group(1), 16))
            else:
                m = tr.match(line)
                if m:
                    if pending is not None:
                        per_tb[m.group(1)] = pending
                        pending = None
                    for a in per_tb.get(m.group(1), ()):
                        counts[a] += 1
    return counts


def inline_chains(image, addresses):
    """{address: [function, ...] innermost first} from addr2line -f -i."""
    addrs = sorted(addresses)
    out = subprocess.run(["arm-none-eabi-addr2line", "-f", "-i", "-a", "-e", image] + [hex(a) for a in addrs],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    chains = {}
    cur = None
    i = 0
    while i < len(out):
        line = out[i]
        if re.match(r"^0x[0-9a-f]+$", line):
            cur = int(line, 16)
            chains[cur] = []
            i += 1
            continue
        chains[cur].append(line)  # function name; the next line is file:line
        i += 2
    return chains


def phase_of(chain):
    helper = bool(chain) and bool(HELPERS.match(chain[0]))
    for fn in reversed(chain):
        for name, pat in CONTEXT:
            if pat.search(fn):
                return name, helper, next((g for g in chain if not HELPERS.match(g)), fn)
    for fn in chain:
        if HELPERS.match(fn):
            continue
        for name, pat in PHASES:
            if pat.search(fn):
                return name, helper, fn
        return "other: " + fn, helper, fn
    return "other: ?", helper, "?"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--board", action="append", choices=sorted(BOARDS))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--json")
    ap.add_argument("--markdown")
    a = ap.parse_args()
    result = {}
    for board in a.board or sorted(BOARDS, reverse=True):
        machine, preset = BOARDS[board]
        bdir = os.path.join(ROOT, "build", f"phases-{preset}")
        subprocess.run(["cmake", "--preset", preset, "-B", bdir, "-DCMAKE_C_FLAGS_RELEASE=-O3 -DNDEBUG -g"],
                       cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", bdir, f"-j{a.jobs}", "--target", "imcbf_qemu_bench"], cwd=ROOT,
                       check=True, stdout=subprocess.DEVNULL)
        image = os.path.join(bdir, "firmware", "qemu-m7", "imcbf_qemu_bench.elf")
        product = os.path.join(ROOT, "build", preset, "firmware", "qemu-m7", "imcbf_qemu_bench.elf")
        med_g = median_of(machine, image, EVERYTHING_ON)
        if os.path.exists(product):
            med_p = median_of(machine, product, EVERYTHING_ON)
            if med_g != med_p:
                sys.exit(f"phases: the -g image's median {med_g} differs from the benchmark image's {med_p}")
        per_config = {}
        for config in (EVERYTHING_ON, STEP_ALONE):
            logs = [os.path.join(bdir, f"trace{n}.log") for n in (3, 1)]
            qemu(machine, image, 3, logs[0], config)
            qemu(machine, image, 1, logs[1], config)
            diff = address_counts(logs[0])
            diff.subtract(address_counts(logs[1]))
            for log in logs:
                os.remove(log)
            per_config[config] = {k: v for k, v in diff.items() if v > 0}
        chains = inline_chains(image, set(per_config[EVERYTHING_ON]) | set(per_config[STEP_ALONE]))
        tallies = {}
        for config, diff in per_config.items():
            phases = collections.Counter()
            helpers = collections.Counter()
            functions = collections.Counter()
            for addr, n in diff.items():
                ph, helper, fn = phase_of(chains.get(addr, []))
                if ph.startswith("other: ") and fn in HARNESS or fn.startswith("bench_") or HARNESS_DOUBLE.match(fn):
                    continue  # the harness around each step
                phases[ph] += n / 2.0
                functions[fn] += n / 2.0
                if helper:
                    helpers[ph] += n / 2.0
            tallies[config] = (phases, helpers, functions)
        phases, helpers, functions = tallies[STEP_ALONE]
        full = tallies[EVERYTHING_ON][0]
        latency = {k: full[k] - phases[k] for k in set(full) | set(phases)}
        med_alone = median_of(machine, image, STEP_ALONE)
        total = sum(phases.values())
        result[board] = {"median_per_period": med_g, "median_step_alone": med_alone,
                         "latency_prediction_by_medians": med_g - med_alone,
                         "step_alone_attributed": total,
                         "step_alone_phases": [{"phase": k, "instructions": round(v), "share": v / total,
                                                "of_which_saturation_helpers": round(helpers[k])}
                                               for k, v in phases.most_common()],
                         "latency_prediction_phases": [{"phase": k, "instructions": round(v)} for k, v in
                                                       sorted(latency.items(), key=lambda kv: -kv[1])
                                                       if abs(v) >= 50],
                         "step_alone_functions": [{"function": k, "instructions": round(v)}
                                                  for k, v in functions.most_common(25)]}
    lines = []
    for board, r in result.items():
        lines.append(f"{board}: everything on {r['median_per_period']:,.0f} per control period (median of 200 states) = the step "
                     f"alone (`airframe`) {r['median_step_alone']:,.0f} + the latency prediction and the output's "
                     f"recording {r['latency_prediction_by_medians']:,.0f}; the step alone's phases, over 2 traced "
                     f"steps ({r['step_alone_attributed']:,.0f} attributed per step):")
        lines.append("")
        lines.append("| phase | instructions per step | share | of which min/max/clamp/dot helpers |")
        lines.append("|---|---|---|---|")
        for p in r["step_alone_phases"]:
            lines.append(f"| {p['phase']} | {p['instructions']:,} | {100 * p['share']:.1f}% | "
                         f"{p['of_which_saturation_helpers']:,} |")
        lines.append("")
        parts = ", ".join(f"{p['phase']} {p['instructions']:,}" for p in r["latency_prediction_phases"])
        lines.append(f"The latency prediction's instructions by phase (everything on less the step alone, traced; "
                     f"differences below 50 left out): {parts}.")
        lines.append("")
    text = "\n".join(lines)
    print(text)
    for board, r in result.items():
        print(f"{board}: the step alone by function (innermost non-helper of the inline chain):")
        for fn in r["step_alone_functions"]:
            print(f"  {fn['function']:<32} {fn['instructions']:>8}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)
            f.write("\n")
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
