#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Golden outputs of the filter step (test/golden): write them, compare a run with them.

    golden.py generate [--preset default|float ...] [--jobs N]
        configure and build imcbf_golden_step in each preset (default: both), run it and write
        test/golden/data/step_double.txt (default preset) and step_float.txt (float preset)
    golden.py compare --exe PROGRAM --golden FILE
        run PROGRAM and compare its lines with FILE field by field (ctest golden_step)
    golden.py doctor --golden FILE --out FILE --config NAME --index N --step S --field NAME
        copy FILE with one value changed far beyond the tolerance (the comparator's self-test)

Tolerances, |got - expected| <= abs + rel |expected| on every real (TOLERANCE below). The golden
files are written on the CI's compiler, on which a run reproduces them bit for bit; the tolerance
admits what a different compiler, libm or floating-point contraction (FMA) may legitimately move
(rounding differences, amplified over the horizon's integration) and stays far below the margins
of the filter, so that a change of the algorithm fails. Status, error and kind must match
exactly, except where a rounding difference may land on the other side of a decision threshold:
passive <-> blended when the expected lambda is within the tolerance of 1, blended <-> backup
when it is within the tolerance of 0 (each side's lambda on its side of the threshold; the blend
is continuous in lambda, so every real is still compared and a real change of lambda still
fails), and any of the three when the expected h_I is within the tolerance of 0, where the
certified check may pass or fail and the output switches between the candidate and the backup:
there only h_I is compared. Rejected states (statuses 3 and 4) never flip.

Exit status of compare: 0 every line matches, 1 a mismatch (each is printed, naming the state,
the configuration, the field, the expected and the got value), 2 a usage or run error.
"""
import argparse
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "test" / "golden" / "data"
PRESETS = {"default": "double", "float": "float"}

# abs is in the units of each field (m for h_I, 1 for throttle and lambda, rad/s for the rates).
# Measured against the committed files, on the same x86-64 host: gcc 12 and clang 19 at the
# presets' flags reproduce them bit for bit; the same compilers with FMA contraction
# (-march=haswell, clang's default -ffp-contract=on, gcc's -ffp-contract=fast) move double by at
# most 3e-12 m (h_I) and float by at most 7.4e-4 m (h_I) and 5e-4 rad/s (rates), and no status.
# double: 1e-9 m is 400 times the contracted build's largest move and 2e7 times below the
# filter's smallest margin (integration_margin, 20 mm), so only a change of the algorithm fails.
# float: 2e-3 m (2 mm, a tenth of integration_margin) with 1e-5 relative (~80 float ulps) is 4
# times the contracted build's largest move; float's rounding at 100 m (1.2e-5 m per operation,
# amplified over the horizon) leaves no room for the double tolerance. The double file is the
# sharp test of the arithmetic, the float file that of the float build's own paths.
TOLERANCE = {
    "double": {"abs": 1e-9, "rel": 1e-12},
    "float": {"abs": 2e-3, "rel": 1e-5},
}

KEY_FIELDS = ("config", "index", "step")
EXACT_FIELDS = ("kind", "error", "status")
REAL_FIELDS = ("throttle", "rate_x", "rate_y", "rate_z", "h_I", "lambda")
OUTPUT_FIELDS = ("throttle", "rate_x", "rate_y", "rate_z", "lambda")
COLUMNS = KEY_FIELDS + EXACT_FIELDS + REAL_FIELDS
# imcbf_status_t: the three that a rounding at a threshold may exchange
DECIDED = {0, 1, 2}


class GoldenError(Exception):
    pass


def parse(text, origin):
    """(precision, {key: row}, key order) of a golden text."""
    precision = None
    rows = {}
    order = []
    for n, line in enumerate(text.splitlines(), 1):
        if line.startswith("#"):
            words = line.split()
            if "precision" in words:
                precision = words[words.index("precision") + 1]
            continue
        if not line.strip():
            continue
        words = line.split()
        if len(words) != len(COLUMNS):
            raise GoldenError("{}:{}: {} fields, expected {}".format(origin, n, len(words), len(COLUMNS)))
        row = dict(zip(COLUMNS, words))
        try:
            for f in ("index", "step") + EXACT_FIELDS:
                row[f] = int(row[f])
            for f in REAL_FIELDS:
                row[f] = float(row[f])
        except ValueError as e:
            raise GoldenError("{}:{}: {}".format(origin, n, e)) from None
        key = (row["config"], row["index"], row["step"])
        if key in rows:
            raise GoldenError("{}:{}: config {} state {} step {} twice".format(origin, n, *key))
        rows[key] = row
        order.append(key)
    if precision not in TOLERANCE:
        raise GoldenError("{}: no '# ... precision double|float' header".format(origin))
    return precision, rows, order


def run_program(exe):
    try:
        res = subprocess.run([exe], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise GoldenError("cannot run {}: {}".format(exe, e)) from None
    if res.returncode != 0:
        raise GoldenError("{} exited with code {}: {}".format(exe, res.returncode, res.stderr.strip()))
    return res.stdout


def within(expected, got, tol):
    return abs(got - expected) <= tol["abs"] + tol["rel"] * abs(expected)


def near_threshold(row, tol):
    """(near h_I = 0, near lambda = 0, near lambda = 1) of an expected line."""
    a = tol["abs"]
    lam = row["lambda"]
    return abs(row["h_I"]) <= a, abs(lam) <= a, abs(1.0 - lam) <= a


def status_may_flip(exp, got, tol):
    """(a status change exp -> got is a threshold crossing, only h_I is comparable).

    passive (0) <-> blended (1) across lambda = 1 and blended <-> backup (2) across lambda = 0:
    the blend is continuous there, so every field is still compared. Any of the three across
    h_I = 0, where the certified check passes or fails: the output switches branch."""
    near_h, near_0, near_1 = near_threshold(exp, tol)
    pair = {exp["status"], got["status"]}
    if not pair <= DECIDED:
        return False, False
    if near_h:
        return True, True
    # the status follows lambda there (imcbf_decide_status): each side's lambda must be on its
    # side of the threshold, so a status that changed alone is still a mismatch
    sides = {exp["status"]: exp["lambda"], got["status"]: got["lambda"]}
    if pair == {0, 1}:
        return near_1 and sides[0] >= 1.0 and sides[1] < 1.0, False
    if pair == {1, 2}:
        return near_0 and sides[1] > 0.0 and sides[2] <= 0.0, False
    return False, False


def compare_rows(exp, got, tol):
    """(mismatch messages, notes) of one line."""
    where = "state {} config {}".format(exp["index"], exp["config"])
    step = "step {}".format(exp["step"])
    bad = []
    notes = []
    reals = REAL_FIELDS
    for f in ("kind", "error"):
        if exp[f] != got[f]:
            bad.append("{} field {}: expected {} got {} ({}, must match exactly)".format(where, f, exp[f], got[f], step))
    if exp["status"] != got["status"]:
        flip, h_only = status_may_flip(exp, got, tol)
        if flip:
            notes.append("{} {}: status {} -> {} at a decision threshold (h_I {!r}, lambda {!r})".format(
                where, step, exp["status"], got["status"], exp["h_I"], exp["lambda"]))
            if h_only:
                reals = ("h_I",)
        else:
            bad.append("{} field status: expected {} got {} ({}, must match exactly)".format(
                where, exp["status"], got["status"], step))
    for f in reals:
        if not within(exp[f], got[f], tol):
            bad.append("{} field {}: expected {!r} got {!r} ({}, |diff| {:.3g} > {:g} + {:g} |expected|)".format(
                where, f, exp[f], got[f], step, abs(got[f] - exp[f]), tol["abs"], tol["rel"]))
    return bad, notes


def cmd_compare(args):
    golden_path = pathlib.Path(args.golden)
    try:
        g_prec, g_rows, g_order = parse(golden_path.read_text(encoding="utf-8"), str(golden_path))
        r_prec, r_rows, _ = parse(run_program(args.exe), args.exe)
    except (OSError, GoldenError) as e:
        print("golden: {}".format(e), file=sys.stderr)
        return 2
    if g_prec != r_prec:
        print("golden: {} is {} but {} prints {}".format(golden_path, g_prec, args.exe, r_prec), file=sys.stderr)
        return 2
    tol = TOLERANCE[g_prec]
    bad = []
    notes = []
    worst = {f: 0.0 for f in REAL_FIELDS}
    for key in g_order:
        exp = g_rows[key]
        got = r_rows.get(key)
        if got is None:
            bad.append("state {1} config {0} step {2}: in the golden file, not in the run".format(*key))
            continue
        b, n = compare_rows(exp, got, tol)
        bad += b
        notes += n
        for f in REAL_FIELDS:
            worst[f] = max(worst[f], abs(got[f] - exp[f]))
    for key in r_rows:
        if key not in g_rows:
            bad.append("state {1} config {0} step {2}: in the run, not in the golden file".format(*key))
    marginal = sum(1 for r in g_rows.values() if near_threshold(r, tol)[0])
    for n in notes:
        print("golden: note: {}".format(n))
    print("golden: largest |diff| " + ", ".join("{} {:.3g}".format(f, worst[f]) for f in REAL_FIELDS))
    print("golden: {} of the golden lines have |h_I| within the tolerance of 0 (their status may flip)".format(marginal))
    if bad:
        for b in bad:
            print("golden: MISMATCH {}".format(b), file=sys.stderr)
        print("golden: {} mismatches against {} ({} tolerance: abs {:g}, rel {:g})".format(
            len(bad), golden_path, g_prec, tol["abs"], tol["rel"]), file=sys.stderr)
        return 1
    print("golden: {} lines of {} match {} (abs {:g}, rel {:g})".format(
        len(g_order), g_prec, golden_path.name, tol["abs"], tol["rel"]))
    return 0


def cmd_doctor(args):
    src = pathlib.Path(args.golden)
    if args.field not in REAL_FIELDS:
        print("golden: doctor changes a real field: {}".format(", ".join(REAL_FIELDS)), file=sys.stderr)
        return 2
    col = COLUMNS.index(args.field)
    lines = src.read_text(encoding="utf-8").splitlines(keepends=True)
    changed = 0
    for i, line in enumerate(lines):
        words = line.split()
        if line.startswith("#") or len(words) != len(COLUMNS):
            continue
        if words[0] == args.config and int(words[1]) == args.index and int(words[2]) == args.step:
            # 1 unit (1 m of h_I) plus 1 %: far beyond every tolerance, even on -1e30
            value = float(words[col])
            words[col] = repr(value + 1.0 + 0.01 * abs(value))
            lines[i] = " ".join(words) + "\n"
            changed += 1
    if changed != 1:
        print("golden: config {} state {} step {}: {} lines in {}, expected 1".format(
            args.config, args.index, args.step, changed, src), file=sys.stderr)
        return 2
    pathlib.Path(args.out).write_text("".join(lines), encoding="utf-8")
    print("golden: wrote {} with {} of config {} state {} step {} changed by 1 + 1 %".format(
        args.out, args.field, args.config, args.index, args.step))
    return 0


def compiler_line(build):
    """The first line of the build's C compiler's --version, for the file's header."""
    cache = build / "CMakeCache.txt"
    cc = None
    for line in cache.read_text(encoding="utf-8").splitlines():
        if line.startswith("CMAKE_C_COMPILER:"):
            cc = line.split("=", 1)[1]
    if not cc:
        return "unknown"
    out = subprocess.run([cc, "--version"], stdout=subprocess.PIPE, text=True, check=True).stdout
    return out.splitlines()[0] if out else cc


def cmd_generate(args):
    for preset in args.preset:
        precision = PRESETS[preset]
        build = ROOT / "build" / preset
        subprocess.run(["cmake", "--preset", preset], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", "--preset", preset, "-j{}".format(args.jobs), "--target",
                        "imcbf_golden_step"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        exe = build / "test" / "golden" / "imcbf_golden_step"
        text = run_program(str(exe))
        parsed_precision, rows, _ = parse(text, str(exe))
        if parsed_precision != precision:
            raise GoldenError("{} prints {}, expected {}".format(exe, parsed_precision, precision))
        out = DATA / "step_{}.txt".format(precision)
        DATA.mkdir(parents=True, exist_ok=True)
        header = ("# written by tools/scripts/golden.py generate (preset {}, {}); regenerate, never edit\n"
                  .format(preset, compiler_line(build)))
        out.write_text(header + text, encoding="utf-8")
        print("golden: wrote {} ({} lines)".format(out.relative_to(ROOT), len(rows)))
    return 0


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate", help="build, run and write the golden files")
    g.add_argument("--preset", action="append", choices=sorted(PRESETS), help="default: both")
    g.add_argument("--jobs", type=int, default=2)
    c = sub.add_parser("compare", help="run the program and compare with a golden file")
    c.add_argument("--exe", required=True)
    c.add_argument("--golden", required=True)
    d = sub.add_parser("doctor", help="a golden file with one value changed")
    d.add_argument("--golden", required=True)
    d.add_argument("--out", required=True)
    d.add_argument("--config", required=True)
    d.add_argument("--index", type=int, required=True)
    d.add_argument("--step", type=int, required=True)
    d.add_argument("--field", required=True)
    args = p.parse_args(argv)
    try:
        if args.cmd == "generate":
            args.preset = args.preset or ["default", "float"]
            return cmd_generate(args)
        if args.cmd == "compare":
            return cmd_compare(args)
        return cmd_doctor(args)
    except (OSError, subprocess.CalledProcessError, GoldenError) as e:
        print("golden: {}".format(e), file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
