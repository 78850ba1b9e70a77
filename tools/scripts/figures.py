#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The figures the documents quote about the library's behaviour: one generated file, one check.

  figures.py generate [--build DIR] [--out docs/figures.json]
      Runs the programs of the build (default build/default) and writes every figure into one
      JSON file: the benchmark's host program (imcbf_bench_host: steps, workspace), the library's
      sizes and the robust margin through the Python bindings (python/imcbf), `imcbf paper` and
      `imcbf paper --margins` (the paper's cases on the truth plant), `imcbf accuracy` (h_I against
      CVODE on the standard state set). About two minutes of CPU. The figures are flat keys
      ("paper.paper-horizontal.top_speed_kmh") with numbers.
  figures.py check [--figures docs/figures.json] DOC.md...
      Every quoted figure of the documents is written as <!--fig:KEY-->TEXT<!--/fig--> (the
      comments do not show when the Markdown is rendered; a marker right after a backquote is an
      example, not a figure). TEXT must be the figure of KEY rounded
      to as many decimals as TEXT has (thousands separators "," allowed). Exit 0 when all agree,
      1 with one line per figure that differs or names no key, 2 on bad usage.
  figures.py list [--figures docs/figures.json]
      Print every key and value.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIGURES = os.path.join(ROOT, "docs", "figures.json")
MARK = re.compile(r"(?<!`)<!--fig:([A-Za-z0-9_.+-]+)-->(.*?)<!--/fig-->", re.S)
NUMBER = re.compile(r"^[-+]?[0-9][0-9,]*(\.[0-9]+)?$")
PAPER_METRICS = ("top_speed_kmh", "peak_descent_kmh", "min_distance_m", "braking_efficiency", "braking_efficiency_nlopt",
                 "braking_start_distance_m", "held_at_face_s", "held_tangential_mps", "violations")
ACCURACY_METRICS = ("max_abs_err_m", "mean_abs_err_m", "max_between_samples_m", "max_face_err_m", "overstated",
                    "steps", "dt_s")


def run(cmd, env=None):
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout, p.stderr


def generate(build, out):
    imcbf = os.path.join(build, "tools", "imcbf")
    bench = os.path.join(build, "tools", "imcbf_bench_host")
    shared = os.path.join(build, "python", "libimcbf_shared.so")
    for f in (imcbf, bench, shared):
        if not os.path.isfile(f):
            sys.exit(f"figures.py: {f} not found: build the default preset first (cmake --build --preset default)")
    fig = {}
    with tempfile.TemporaryDirectory() as tmp:
        # the benchmark's host program: steps and workspace of every configuration
        rc, _, err = run([bench, "--states", "50", "--repeat", "1", "--json", os.path.join(tmp, "bench.json")])
        if rc != 0:
            sys.exit(f"figures.py: imcbf_bench_host failed: {err}")
        for c in json.load(open(os.path.join(tmp, "bench.json")))["configurations"]:
            fig[f"bench.{c['name']}.steps"] = c["steps"]
            fig[f"bench.{c['name']}.workspace_bytes"] = c["workspace_bytes"]
        # sizes and the robust margin, through the bindings on the same library
        env = dict(os.environ, IMCBF_LIBRARY=shared, PYTHONPATH=os.path.join(ROOT, "python"), PYTHONDONTWRITEBYTECODE="1")
        probe = (
            "import json, imcbf\n"
            "from imcbf import _lib\n"
            "d = imcbf.Config.default()\n"
            "a, delay = imcbf.Config.from_airframe(imcbf.Airframe())\n"
            "print(json.dumps({'library.filter_sizeof_bytes': _lib.LAYOUT['filter_size'],\n"
            "  'library.config_sizeof_bytes': _lib.LAYOUT['config_size'],\n"
            "  'default.steps': d.steps, 'default.plan_reals': d.plan_len, 'default.horizon_s': d.horizon_s,\n"
            "  'default.control_period_s': d.control_period,\n"
            "  'exact_model.robust_margin_at_horizon_m': imcbf.Config.exact_model().robust_margin(d.horizon_s),\n"
            "  'airframe.robust_margin_at_horizon_m': a.robust_margin(a.horizon_s),\n"
            "  'airframe.latency_compensation_s': delay, 'airframe.horizon_s': a.horizon_s}))\n")
        # where the filter starts to act and where h_I reaches 0, flying level at 30 m/s toward the
        # wall x = 120 m of paper-horizontal's box (bisection on the distance, h_I decreases with it)
        probe += (
            "import numpy as np\n"
            "def at(cfg, wanted):\n"
            "    cfg.set_box([-250, -50, 0.5], [120, 50, 150])\n"
            "    f = imcbf.Filter(cfg)\n"
            "    def ok(dist):\n"
            "        x = np.zeros(13); x[0] = 120.0 - dist; x[2] = 20.0; x[3] = 1.0; x[7] = 30.0\n"
            "        h, diag = f.evaluate(x)\n"
            "        return (diag.lambda_ < 1.0) if wanted == 'blend' else (h <= 0.0)\n"
            "    lo, hi = 0.0, 200.0\n"
            "    for _ in range(50):\n"
            "        mid = 0.5 * (lo + hi)\n"
            "        lo, hi = (lo, mid) if not ok(mid) else (mid, hi)\n"
            "    return 0.5 * (lo + hi)\n"
            "print(json.dumps({k + '.' + w + '_at_30mps_m': at(c, w) for k, c in (('exact_model', imcbf.Config.exact_model()),\n"
            "  ('airframe', imcbf.Config.from_airframe(imcbf.Airframe())[0])) for w in ('blend', 'hI_zero')}))\n")
        rc, out_text, err = run(["/usr/bin/python3", "-c", probe], env=env)
        if rc != 0:
            sys.exit(f"figures.py: the bindings' probe failed: {err}")
        for line in out_text.splitlines():
            fig.update(json.loads(line))
        # the paper's cases, plain and with the default airframe's margins
        for variant, flags in (("paper", []), ("paper_margins", ["--margins"])):
            d = os.path.join(tmp, variant)
            rc, _, err = run([imcbf, "paper", "--out", d] + flags)
            if rc not in (0, 3):  # 3: a quality target missed, still figures to quote
                sys.exit(f"figures.py: imcbf paper {' '.join(flags)} exit {rc}: {err[-500:]}")
            fig[f"{variant}.exit_code"] = rc
            for j in json.load(open(os.path.join(d, "summary.json"))):
                name = j["scenario"].replace("+margins", "")
                for m in PAPER_METRICS:
                    if m in j and isinstance(j[m], (int, float)):
                        fig[f"{variant}.{name}.{m}"] = j[m]
        # h_I against CVODE on the standard state set
        acc = os.path.join(tmp, "accuracy.json")
        rc, _, err = run([imcbf, "accuracy", "--states", "1000", "--json", acc])
        if rc not in (0, 1):
            sys.exit(f"figures.py: imcbf accuracy exit {rc}: {err[-500:]}")
        a = json.load(open(acc))
        fig["accuracy.states"] = a["states"]
        for row in a["integrators"]:
            for m in ACCURACY_METRICS:
                fig[f"accuracy.{row['name']}.{m}"] = row[m]
    doc = {"generated_by": "python3 tools/scripts/figures.py generate", "figures": dict(sorted(fig.items()))}
    with open(out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print(f"wrote {out}: {len(fig)} figures")


def load(path):
    try:
        return json.load(open(path))["figures"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"figures.py: {path}: not a figures file ({e})")


def formatted(value, text):
    """value written as text is written: the same number of decimals, with or without separators."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    s = f"{value:,.{decimals}f}" if "," in text else f"{value:.{decimals}f}"
    return s


def check(figures_path, docs):
    fig = load(figures_path)
    fails, seen = [], 0
    for doc in docs:
        text = open(doc, encoding="utf-8").read()
        for m in MARK.finditer(text):
            seen += 1
            key, quoted = m.group(1), m.group(2).strip()
            line = text.count("\n", 0, m.start()) + 1
            if key not in fig:
                fails.append(f"{doc}:{line}: figure '{key}' is not in {os.path.relpath(figures_path, ROOT)}")
            elif not NUMBER.match(quoted):
                fails.append(f"{doc}:{line}: figure '{key}': '{quoted}' is not a number")
            elif formatted(fig[key], quoted) != quoted:
                fails.append(f"{doc}:{line}: figure '{key}' is quoted as {quoted}, the generated value is "
                             f"{formatted(fig[key], quoted)} ({fig[key]})")
    for f in fails:
        print(f)
    print(f"figures: {seen} quoted, {len(fails)} differing" + ("" if fails else ", all agree with the generated file"))
    return 1 if fails or seen == 0 else 0


def main(argv):
    ap = argparse.ArgumentParser(prog="figures.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate")
    g.add_argument("--build", default=os.path.join(ROOT, "build", "default"))
    g.add_argument("--out", default=FIGURES)
    c = sub.add_parser("check")
    c.add_argument("--figures", default=FIGURES)
    c.add_argument("docs", nargs="+")
    li = sub.add_parser("list")
    li.add_argument("--figures", default=FIGURES)
    a = ap.parse_args(argv[1:])
    if a.cmd == "generate":
        generate(a.build, a.out)
        return 0
    if a.cmd == "check":
        return check(a.figures, a.docs)
    for k, v in load(a.figures).items():
        print(f"{k} {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
