#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The evidence file of the long runs: docs/evidence.json, with its Markdown view docs/EVIDENCE.md.

Each record is one long run, of one of three kinds. "campaign": a campaign, or one shard of it by
run-index range: the commit it ran at (full hash), the command, the run-index range, runs, wall
time, ranks and cores, runs/s per core and the result (violating runs, min robustness h). "fuzz":
one libFuzzer run of one target of fuzz/ (the list IMCBF_FUZZ_TARGETS of fuzz/CMakeLists.txt):
the commit, the command, libFuzzer's seconds, executions and execs/s, cores, peak RSS and the
findings (crash, leak, timeout and oom artifacts; 0 is a run without a finding). "falsify": one
`imcbf falsify` search: the commit, the command, plant, seed, configuration, evaluations, the
infeasible ones, wall time, evaluations/s and the smallest robustness found (its worst case is a
`sim --replay` reproducer).

  evidence.py append CAMPAIGN.json --command "imcbf campaign ..." [--commit HASH] [--cores N]
                     [--date YYYY-MM-DD] [--note TEXT] [--file docs/evidence.json]
      adds the record of a finished `imcbf campaign --json` output (a shard with --first-run, or
      rank 0's merged JSON of an MPI run), checks the whole file, then rewrites docs/EVIDENCE.md.
  evidence.py append-falsify FALSIFY.json --command "imcbf falsify ..." [--commit HASH]
                     [--date YYYY-MM-DD] [--note TEXT] [--file docs/evidence.json]
      adds the record of a finished `imcbf falsify --json` output (refused if interrupted).
  evidence.py append-fuzz LOG --target T --command "..." --commit HASH [--artifacts DIR]
                     [--date YYYY-MM-DD] [--note TEXT] [--file docs/evidence.json]
      adds the record of a finished libFuzzer run (-print_final_stats=1) from its log: refused if
      the log shows a crash (sanitizer ERROR, SUMMARY or runtime error lines) or has no "Done N
      runs in S second(s)" line or final stats; the findings are the files T-crash-*, T-leak-*,
      T-timeout-*, T-oom-* in DIR (0 without --artifacts).
  evidence.py merge [--file docs/evidence.json]
      sums the records of each campaign (plant, seed and configuration) exactly: runs, run
      indices flown without a start in S_I, violating runs, the smallest min h, and lists the run
      ranges covered. Overlapping ranges are an error. Sums the fuzz runs of each target: hours,
      executions, findings.
  evidence.py check [--file docs/evidence.json] [--md docs/EVIDENCE.md]
      every record parses and is consistent (campaign: runs + not_in_si = the range's length,
      runs/s per core = runs / wall time / cores within the rounding, violations > 0 exactly when
      min h < 0; fuzz: a target of fuzz/, execs/s = executions / seconds within libFuzzer's integer
      rounding, one core), ranges of one campaign do not overlap, every commit is an ancestor of
      HEAD (git merge-base --is-ancestor) and the Markdown view is the one this script renders.
  evidence.py render [--file docs/evidence.json] [--md docs/EVIDENCE.md]
      rewrites the Markdown view.

Library identity: a record names the sources its binary was built from in "build": the commit,
whether the work tree was clean, and the git tree ids of lib/ and include/ ("source": "embedded",
written into the binary by cmake/build_id.cmake and copied from the campaign's --json output; or
"commit", computed here from --commit for a fuzz run). A record is CURRENT when it was built
clean and its lib/ and include/ tree ids are HEAD's; every other record (another library, a work
tree with changes, or a record that names no identity) is SUPERSEDED: listed, never added to the
totals (`merge`, the view's totals). A clean embedded identity must be its commit's trees.

Exit status: 0 ok; 1 a check failed or the input is invalid; 2 usage; 77 (check only) every other
check passed but the directory is not a git checkout, so the ancestry was not checked (under
CI=true that is a failure, exit 1).
"""
import argparse
import datetime
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_FILE = os.path.join(ROOT, "docs", "evidence.json")
DEFAULT_MD = os.path.join(ROOT, "docs", "EVIDENCE.md")
# schema 1: a record's "kind" selects its fields (a kind added keeps the records of the others as they are)
SCHEMA = 1
# runs/s per core is recorded rounded to 3 significant digits: a relative error of 0.5e-2 at most
RATE_RTOL = 5e-3
CAMPAIGN_FIELDS = {
    "id": str, "kind": str, "date": str, "commit": str, "command": str, "plant": str, "seed": int,
    "config": dict, "first_run": int, "last_run": int, "runs": int, "not_in_si": int, "ranks": int,
    "cores": int, "wall_time_s": (int, float), "runs_per_s_per_core": (int, float), "violations": int,
    "min_robustness_m": (int, float), "min_robustness_index": (int, type(None)), "note": str,
}
FUZZ_FIELDS = {
    "id": str, "kind": str, "date": str, "commit": str, "command": str, "target": str, "seconds": int,
    "executions": int, "execs_per_s": int, "cores": int, "findings": int, "peak_rss_mb": int, "note": str,
}
FALSIFY_FIELDS = {
    "id": str, "kind": str, "date": str, "commit": str, "command": str, "plant": str, "seed": int,
    "config": dict, "evaluations": int, "infeasible_evaluations": int, "cores": int,
    "wall_time_s": (int, float), "evaluations_per_s_per_core": (int, float), "min_robustness_m": (int, float),
    "note": str,
}
KIND_FIELDS = {"campaign": CAMPAIGN_FIELDS, "fuzz": FUZZ_FIELDS, "falsify": FALSIFY_FIELDS}
# optional in every kind (records written before the identity existed have none: superseded)
OPTIONAL_FIELDS = {"build": dict}
BUILD_FIELDS = {"commit": str, "clean": bool, "lib_tree": str, "include_tree": str, "source": str}
BUILD_SOURCES = ("embedded", "commit")
HASH = re.compile(r"[0-9a-f]{40}")
FUZZ_CMAKE = os.path.join(ROOT, "fuzz", "CMakeLists.txt")


class EvidenceError(Exception):
    pass


# The filter under test, as records name it: a change of the library's behaviour (its default
# backup, its tube, its lag-exact step) starts another campaign, whose run ranges start again from 0.
FILTER_NOW = "default, slide backup, Gauss-Lobatto step, unit-bounded directions"


def campaign_key(r):
    """Records of one campaign: same plant, seed and configuration (duration, population, filter)."""
    return (r["plant"], r["seed"], json.dumps(r["config"], sort_keys=True))


def campaign_label(key):
    plant, seed, config = key
    cfg = json.loads(config)
    pop = cfg.get("population")
    return "{} plant, seed {}, {} s runs{}{}".format(
        plant, seed, cfg.get("duration_s"), "" if pop is None else ", population " + json.dumps(pop, sort_keys=True),
        "" if cfg.get("filter") is None else ", filter: " + cfg["filter"])


def per_core(runs, wall, cores):
    return runs / wall / cores


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        raise EvidenceError("{}: {}".format(path, e))
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA or not isinstance(doc.get("records"), list):
        raise EvidenceError("{}: expected an object with \"schema\": {} and a \"records\" list".format(path, SCHEMA))
    return doc


def fuzz_targets():
    """The libFuzzer targets of fuzz/: the list IMCBF_FUZZ_TARGETS of fuzz/CMakeLists.txt."""
    try:
        with open(FUZZ_CMAKE, encoding="utf-8") as f:
            m = re.search(r"set\(IMCBF_FUZZ_TARGETS\s+([^)]*)\)", f.read())
    except OSError as e:
        raise EvidenceError("the fuzz targets: {}".format(e))
    if m is None or not m.group(1).split():
        raise EvidenceError("{}: no set(IMCBF_FUZZ_TARGETS ...)".format(FUZZ_CMAKE))
    return m.group(1).split()


def check_build(b, commit, name):
    """The fields of a record's library identity."""
    errs = []
    for k, t in BUILD_FIELDS.items():
        if k not in b:
            errs.append("record {}: build without '{}'".format(name, k))
        elif not isinstance(b[k], t) or (t is str and isinstance(b[k], bool)):
            errs.append("record {}: build field '{}' has the wrong type ({!r})".format(name, k, b[k]))
    errs += ["record {}: unknown build field '{}'".format(name, k) for k in b if k not in BUILD_FIELDS]
    if errs:
        return errs
    for k in ("commit", "lib_tree", "include_tree"):
        if not HASH.fullmatch(b[k]):
            errs.append("record {}: build {} '{}' is not a full 40-digit hash".format(name, k, b[k]))
    if b["source"] not in BUILD_SOURCES:
        errs.append("record {}: build source '{}' (one of {})".format(name, b["source"], ", ".join(BUILD_SOURCES)))
    if b["commit"] != commit:
        errs.append("record {}: built from {} but the record names commit {}".format(name, b["commit"], commit))
    return errs


def library_of(repo, rev="HEAD"):
    """The git tree ids (lib/, include/) of a commit; None if repo is not a checkout or rev has none."""
    ids = []
    for d in ("lib", "include"):
        p = git(repo, "rev-parse", "--verify", "--quiet", "{}:{}".format(rev, d))
        if p.returncode != 0:
            return None
        ids.append(p.stdout.strip())
    return tuple(ids)


def superseded_why(r, head_library):
    """None for a record of HEAD's library, else why it is superseded."""
    b = r.get("build")
    if b is None:
        return "names no library identity"
    if not b["clean"]:
        return "built from a work tree with changes"
    if head_library is None:
        return "HEAD's library is unknown (not a git checkout)"
    if (b["lib_tree"], b["include_tree"]) != head_library:
        return "another library (lib {}, include {})".format(b["lib_tree"][:10], b["include_tree"][:10])
    return None


def split_current(records, head_library):
    """(the records of HEAD's library, [(superseded record, why)])."""
    current, old = [], []
    for r in records:
        why = superseded_why(r, head_library)
        if why is None:
            current.append(r)
        else:
            old.append((r, why))
    return current, old


def check_campaign(r, name):
    errs = []
    if r["plant"] not in ("model", "truth"):
        errs.append("record {}: plant '{}'".format(name, r["plant"]))
    for k in ("seed", "first_run", "runs", "not_in_si", "violations"):
        if r[k] < 0:
            errs.append("record {}: {} = {} is negative".format(name, k, r[k]))
    for k in ("ranks", "cores"):
        if r[k] < 1:
            errs.append("record {}: {} = {}".format(name, k, r[k]))
    if r["last_run"] < r["first_run"]:
        errs.append("record {}: run range {}-{} is empty".format(name, r["first_run"], r["last_run"]))
    length = r["last_run"] - r["first_run"] + 1
    if r["runs"] + r["not_in_si"] != length:
        errs.append("record {}: runs {} + not_in_si {} != {}, the length of run range {}-{}".format(
            name, r["runs"], r["not_in_si"], length, r["first_run"], r["last_run"]))
    if r["violations"] > r["runs"]:
        errs.append("record {}: {} violating runs of {}".format(name, r["violations"], r["runs"]))
    if r["runs"] == 0:
        errs.append("record {}: no run flown".format(name))
    wall, rate, h = r["wall_time_s"], r["runs_per_s_per_core"], r["min_robustness_m"]
    if not (math.isfinite(wall) and wall > 0):
        errs.append("record {}: wall time {}".format(name, wall))
    elif not math.isfinite(rate) or abs(rate - per_core(r["runs"], wall, r["cores"])) > RATE_RTOL * per_core(r["runs"], wall, r["cores"]):
        errs.append("record {}: runs/s per core {} but runs / wall / cores = {} / {} / {} = {:.4g}".format(
            name, rate, r["runs"], wall, r["cores"], per_core(r["runs"], wall, r["cores"])))
    if not math.isfinite(h):
        errs.append("record {}: min robustness {}".format(name, h))
    elif (r["violations"] > 0) != (h < 0):
        errs.append("record {}: {} violating runs but min robustness {} m".format(name, r["violations"], h))
    idx = r["min_robustness_index"]
    if idx is not None and not r["first_run"] <= idx <= r["last_run"]:
        errs.append("record {}: min robustness index {} outside run range {}-{}".format(name, idx, r["first_run"], r["last_run"]))
    if "duration_s" not in r["config"]:
        errs.append("record {}: config without duration_s".format(name))
    if not isinstance(r["config"].get("filter"), str) or not r["config"]["filter"]:
        errs.append("record {}: config without the label of its filter".format(name))
    return errs


def check_fuzz(r, name):
    errs = []
    targets = fuzz_targets()
    if r["target"] not in targets:
        errs.append("record {}: target '{}' is not one of fuzz/'s ({})".format(name, r["target"], ", ".join(targets)))
    elif not re.search(r"(^|[/\s]){}(\s|$)".format(re.escape(r["target"])), r["command"]):
        errs.append("record {}: the command does not run target {}".format(name, r["target"]))
    if r["cores"] != 1:
        errs.append("record {}: cores = {} (a libFuzzer run is one process on one core)".format(name, r["cores"]))
    for k in ("seconds", "executions", "peak_rss_mb"):
        if r[k] < 1:
            errs.append("record {}: {} = {}".format(name, k, r[k]))
    for k in ("execs_per_s", "findings"):
        if r[k] < 0:
            errs.append("record {}: {} = {} is negative".format(name, k, r[k]))
    if r["seconds"] >= 1 and r["executions"] >= 1:
        # libFuzzer prints executions / whole seconds since start, truncated; its "Done" line may
        # have been printed a second tick before the stats
        lo, hi = r["executions"] // (r["seconds"] + 1), r["executions"] // r["seconds"]
        if not lo <= r["execs_per_s"] <= hi:
            errs.append("record {}: execs/s {} but executions / seconds = {} / {} = {:.4g}".format(
                name, r["execs_per_s"], r["executions"], r["seconds"], r["executions"] / r["seconds"]))
    return errs


def check_falsify(r, name):
    errs = []
    if r["plant"] not in ("model", "truth"):
        errs.append("record {}: plant '{}'".format(name, r["plant"]))
    if r["seed"] < 0:
        errs.append("record {}: seed = {} is negative".format(name, r["seed"]))
    if r["cores"] != 1:
        errs.append("record {}: cores = {} (imcbf falsify is one process on one core)".format(name, r["cores"]))
    if r["evaluations"] < 1:
        errs.append("record {}: no evaluation".format(name))
    if not 0 <= r["infeasible_evaluations"] <= r["evaluations"]:
        errs.append("record {}: {} infeasible evaluations of {}".format(name, r["infeasible_evaluations"], r["evaluations"]))
    wall, rate, h = r["wall_time_s"], r["evaluations_per_s_per_core"], r["min_robustness_m"]
    if not (math.isfinite(wall) and wall > 0):
        errs.append("record {}: wall time {}".format(name, wall))
    elif not math.isfinite(rate) or abs(rate - per_core(r["evaluations"], wall, 1)) > RATE_RTOL * per_core(r["evaluations"], wall, 1):
        errs.append("record {}: evaluations/s {} but evaluations / wall = {} / {} = {:.4g}".format(
            name, rate, r["evaluations"], wall, per_core(r["evaluations"], wall, 1)))
    if not math.isfinite(h):
        errs.append("record {}: min robustness {}".format(name, h))
    if "duration_s" not in r["config"]:
        errs.append("record {}: config without duration_s".format(name))
    return errs


CHECK_KIND = {"campaign": check_campaign, "fuzz": check_fuzz, "falsify": check_falsify}


def check_record(r):
    """Field types and the figures' consistency of one record; returns the problems found."""
    name = r.get("id", "?") if isinstance(r, dict) else "?"
    if not isinstance(r, dict):
        return ["record {}: not an object".format(name)]
    fields = KIND_FIELDS.get(r.get("kind"))
    if fields is None:
        return ["record {}: kind {!r} (one of {})".format(name, r.get("kind"), ", ".join(KIND_FIELDS))]
    errs = []
    for k, t in fields.items():
        if k not in r:
            errs.append("record {}: missing field '{}'".format(name, k))
        elif isinstance(r[k], bool) or not isinstance(r[k], t):
            errs.append("record {}: field '{}' has the wrong type ({!r})".format(name, k, r[k]))
    for k in r:
        if k not in fields and k not in OPTIONAL_FIELDS:
            errs.append("record {}: unknown field '{}'".format(name, k))
        elif k in OPTIONAL_FIELDS and not isinstance(r[k], OPTIONAL_FIELDS[k]):
            errs.append("record {}: field '{}' has the wrong type ({!r})".format(name, k, r[k]))
    if errs:
        return errs
    if "build" in r:
        errs += check_build(r["build"], r["commit"], name)
    if not re.fullmatch(r"[0-9a-f]{40}", r["commit"]):
        errs.append("record {}: commit '{}' is not a full 40-digit hash".format(name, r["commit"]))
    try:
        datetime.date.fromisoformat(r["date"])
    except ValueError:
        errs.append("record {}: date '{}' is not YYYY-MM-DD".format(name, r["date"]))
    return errs + CHECK_KIND[r["kind"]](r, name)


def merge(records):
    """Per campaign: exact sums over its shards and the covered ranges; raises on an overlap."""
    groups = {}
    for r in records:
        if r["kind"] == "campaign":
            groups.setdefault(campaign_key(r), []).append(r)
    out = []
    for key in sorted(groups):
        rs = sorted(groups[key], key=lambda r: r["first_run"])
        for a, b in zip(rs, rs[1:]):
            if b["first_run"] <= a["last_run"]:
                raise EvidenceError("records {} (runs {}-{}) and {} (runs {}-{}) overlap: {}".format(
                    a["id"], a["first_run"], a["last_run"], b["id"], b["first_run"], b["last_run"], campaign_label(key)))
        ranges = []
        for r in rs:
            if ranges and r["first_run"] == ranges[-1][1] + 1:
                ranges[-1][1] = r["last_run"]
            else:
                ranges.append([r["first_run"], r["last_run"]])
        worst = min(rs, key=lambda r: (r["min_robustness_m"], r["first_run"]))
        out.append({
            "campaign": campaign_label(key), "records": [r["id"] for r in rs], "ranges": ranges,
            "runs": sum(r["runs"] for r in rs), "not_in_si": sum(r["not_in_si"] for r in rs),
            "violations": sum(r["violations"] for r in rs), "min_robustness_m": worst["min_robustness_m"],
            "min_robustness_record": worst["id"], "wall_time_s": sum(r["wall_time_s"] for r in rs),
            "commits": sorted({r["commit"] for r in rs}),
        })
    return out


def merge_fuzz(records):
    """Per fuzz target: the sums over its runs (hours, executions, findings)."""
    groups = {}
    for r in records:
        if r["kind"] == "fuzz":
            groups.setdefault(r["target"], []).append(r)
    return [{
        "target": t, "records": [r["id"] for r in rs], "seconds": sum(r["seconds"] for r in rs),
        "hours": sum(r["seconds"] for r in rs) / 3600.0, "executions": sum(r["executions"] for r in rs),
        "findings": sum(r["findings"] for r in rs), "commits": sorted({r["commit"] for r in rs}),
    } for t, rs in sorted(groups.items())]


def merge_falsify(records):
    """Per falsifier search (plant and configuration): evaluations summed, the smallest min h."""
    groups = {}
    for r in records:
        if r["kind"] == "falsify":
            groups.setdefault((r["plant"], json.dumps(r["config"], sort_keys=True)), []).append(r)
    return [{
        "search": "{} plant, {} s runs, population {}".format(plant, json.loads(cfg).get("duration_s"),
                                                              json.dumps(json.loads(cfg).get("population"), sort_keys=True)),
        "records": [r["id"] for r in rs], "evaluations": sum(r["evaluations"] for r in rs),
        "min_robustness_m": min(r["min_robustness_m"] for r in rs), "commits": sorted({r["commit"] for r in rs}),
    } for (plant, cfg), rs in sorted(groups.items())]


def findings_text(n):
    """A finding stands out in the view."""
    if n == 0:
        return "0"
    return "**{} ({})**".format(fmt_int(n), "a finding" if n == 1 else "findings")


def check_doc(doc):
    errs = []
    ids = set()
    for r in doc["records"]:
        e = check_record(r)
        errs += e
        if not e:
            if r["id"] in ids:
                errs.append("record {}: duplicate id".format(r["id"]))
            ids.add(r["id"])
    if errs:
        raise EvidenceError("\n".join(errs))
    merge(doc["records"])


def git(repo, *args):
    return subprocess.run(["git", "-C", repo] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def check_ancestry(doc, repo):
    """None if every commit is an ancestor of HEAD, 'not a git checkout' or raises EvidenceError."""
    if git(repo, "rev-parse", "--verify", "HEAD").returncode != 0:
        return "not a git checkout"
    errs = []
    shallow = git(repo, "rev-parse", "--is-shallow-repository").stdout.strip() == "true"
    if shallow:
        # a shallow clone has not got the history: fetch it if the origin can be reached
        git(repo, "fetch", "--quiet", "--unshallow")
        shallow = git(repo, "rev-parse", "--is-shallow-repository").stdout.strip() == "true"
    if shallow:
        # The history is not there to check: said plainly, and not a failure even under CI=true,
        # so that a CI that clones shallow still runs the figure checks above.
        print("evidence.py: a shallow clone whose history cannot be fetched: the ancestry of the records is NOT checked")
        return None
    for r in doc["records"]:
        p = git(repo, "merge-base", "--is-ancestor", r["commit"], "HEAD")
        if p.returncode != 0:
            errs.append("record {}: commit {} is not an ancestor of HEAD{}{}".format(
                r["id"], r["commit"], " ({})".format(p.stderr.strip()) if p.stderr.strip() else "",
                ""))
            continue
        b = r.get("build")
        if b is not None and b["clean"] and (b["lib_tree"], b["include_tree"]) != library_of(repo, r["commit"]):
            errs.append("record {}: a clean build of {} but its lib/ and include/ tree ids are not that commit's".format(
                r["id"], r["commit"]))
    if errs:
        raise EvidenceError("\n".join(errs))
    return None


def fmt_int(n):
    return "{:,}".format(n)


def commits_text(commits):
    return "{} commit{}".format(len(commits), "" if len(commits) == 1 else "s")


def library_text(r, head_library):
    why = superseded_why(r, head_library)
    return "current" if why is None else "superseded: " + why


def render(doc, head_library):
    current, old = split_current(doc["records"], head_library)
    lines = [
        "# Evidence of the long runs",
        "",
        "Generated by `python3 tools/scripts/evidence.py render` from [evidence.json](evidence.json), the",
        "machine-readable record (do not edit this view by hand). `evidence.py append CAMPAIGN.json",
        "--command \"...\"` adds a campaign's `--json` output, `evidence.py append-fuzz LOG --target T",
        "--command \"...\" --commit HASH` a libFuzzer run's log; the ctest `evidence_file` checks that every",
        "commit is an ancestor of HEAD, that the figures are consistent, that the run ranges of one",
        "campaign do not overlap and that this view is current.",
        "",
        "A record is *current* when its binary was built from a clean tree whose `lib/` and `include/` are",
        "HEAD's (the git tree ids it names); every other record is *superseded*: listed here, never added",
        "to the totals. Only current records make the totals below and the figures the README and the",
        "user guide quote.",
        "",
        "## Campaign runs",
        "",
        "| id | date | commit | library | command | run indices | runs | not in S_I | wall s | ranks / cores | runs/s per core | violating runs | min h, m | note |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in doc["records"]:
        if r["kind"] != "campaign":
            continue
        lines.append("| {} | {} | `{}` | {} | `{}` | {}-{} | {} | {} | {:g} | {} / {} | {:g} | {} | {:+.3f}{} | {} |".format(
            r["id"], r["date"], r["commit"], library_text(r, head_library), r["command"], fmt_int(r["first_run"]), fmt_int(r["last_run"]),
            fmt_int(r["runs"]), fmt_int(r["not_in_si"]), r["wall_time_s"], r["ranks"], r["cores"],
            r["runs_per_s_per_core"], fmt_int(r["violations"]), r["min_robustness_m"],
            "" if r["min_robustness_index"] is None else " (run {})".format(r["min_robustness_index"]),
            r["note"].replace("|", "\\|")))
    lines += ["", "## Merged by campaign, current library only (`evidence.py merge`)", ""]
    merged = merge(current)
    if not merged:
        lines.append("- No campaign record of the current library.")
    for m in merged:
        lines.append("- {}: run indices {}; {} runs ({} not in S_I), {} violating, min h {:+.3f} m ({}); records {}; "
                     "{}".format(
                         m["campaign"], ", ".join("{}-{}".format(fmt_int(a), fmt_int(b)) for a, b in m["ranges"]),
                         fmt_int(m["runs"]), fmt_int(m["not_in_si"]), fmt_int(m["violations"]), m["min_robustness_m"],
                         m["min_robustness_record"], ", ".join(m["records"]), commits_text(m["commits"])))
    lines += [
        "", "## Fuzz runs", "",
        "libFuzzer's own figures: seconds from the `Done N runs in S second(s)` line, executions and execs/s",
        "(executions over whole seconds, truncated) from `-print_final_stats=1`; findings are the crash, leak,",
        "timeout and oom artifacts (0: the run ended without a finding).",
        "",
        "| id | date | commit | library | command | target | seconds | executions | execs/s per core | cores | findings | peak RSS, MB | note |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in doc["records"]:
        if r["kind"] != "fuzz":
            continue
        lines.append("| {} | {} | `{}` | {} | `{}` | {} | {} | {} | {} | {} | {} | {} | {} |".format(
            r["id"], r["date"], r["commit"], library_text(r, head_library), r["command"], r["target"], fmt_int(r["seconds"]), fmt_int(r["executions"]),
            fmt_int(r["execs_per_s"]), r["cores"], findings_text(r["findings"]), fmt_int(r["peak_rss_mb"]),
            r["note"].replace("|", "\\|")))
    lines += ["", "## Fuzz totals by target, current library only (`evidence.py merge`)", ""]
    fuzz = merge_fuzz(current)
    if not fuzz:
        lines.append("- No fuzz record of the current library.")
    for m in fuzz:
        lines.append("- {}: {:.2f} h, {} executions, findings {}; records {}; {}".format(
            m["target"], m["hours"], fmt_int(m["executions"]), findings_text(m["findings"]), ", ".join(m["records"]),
            commits_text(m["commits"])))
    lines += [
        "", "## Falsifier searches", "",
        "`imcbf falsify`: the corner attacks, then a global and a local search (NLopt) over start states,",
        "pilots and the population's parameters; min h is the smallest robustness found after the first",
        "control period (a negative value is a crossing, and the search's worst case replays it).",
        "",
        "| id | date | commit | library | command | evaluations | infeasible | wall s | evaluations/s per core | min h, m | note |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in doc["records"]:
        if r["kind"] != "falsify":
            continue
        lines.append("| {} | {} | `{}` | {} | `{}` | {} | {} | {:g} | {:g} | {:+.3f} | {} |".format(
            r["id"], r["date"], r["commit"], library_text(r, head_library), r["command"], fmt_int(r["evaluations"]),
            fmt_int(r["infeasible_evaluations"]), r["wall_time_s"], r["evaluations_per_s_per_core"],
            r["min_robustness_m"], r["note"].replace("|", "\\|")))
    lines += ["", "## Falsifier totals, current library only (`evidence.py merge`)", ""]
    fals = merge_falsify(current)
    if not fals:
        lines.append("- No falsifier record of the current library.")
    for m in fals:
        lines.append("- {}: {} evaluations, min h {:+.3f} m; records {}; {}".format(
            m["search"], fmt_int(m["evaluations"]), m["min_robustness_m"], ", ".join(m["records"]),
            commits_text(m["commits"])))
    lines += ["", "## Superseded", ""]
    n_runs = sum(r["runs"] for r, _ in old if r["kind"] == "campaign")
    n_hours = sum(r["seconds"] for r, _ in old if r["kind"] == "fuzz") / 3600.0
    lines.append("{} record{} ({} campaign runs, {:.2f} fuzz hours) of another library than HEAD's, or naming none: "
                 "not in the totals.".format(len(old), "" if len(old) == 1 else "s", fmt_int(n_runs), n_hours))
    return "\n".join(lines) + "\n"


def write(path, text):
    tmp = path + ".part"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def resolve_commit(commit, repo):
    """The full hash of --commit (a commit of repo), or of HEAD when it is None."""
    if commit is None:
        p = git(repo, "rev-parse", "HEAD")
        if p.returncode != 0:
            raise EvidenceError("no --commit and {} is not a git checkout".format(repo))
    else:
        p = git(repo, "rev-parse", "--verify", "--quiet", commit + "^{commit}")
        if p.returncode != 0:
            raise EvidenceError("--commit {}: not a commit of {}".format(commit, repo))
    return p.stdout.strip()


# a sanitizer's or libFuzzer's report of a failing input
CRASH_LINE = re.compile(r"^(?:==\d+==\s*)?ERROR:|^SUMMARY:|: runtime error: ", re.M)
FINDING_KINDS = ("crash", "leak", "timeout", "oom")


def log_figure(text, log, pattern, what):
    """The integer groups of the one line of the log that matches pattern."""
    found = re.findall(pattern, text, re.M)
    if len(found) != 1:
        raise EvidenceError("{}: {} {} line{} (one expected: a finished run with -print_final_stats=1)".format(
            log, "no" if not found else len(found), what, "" if len(found) == 1 else "s"))
    return found[0]


def fuzz_build(commit, repo):
    """The identity of a fuzz run: the lib/ and include/ trees of --commit (the target built from it)."""
    lib = library_of(repo, commit)
    if lib is None:
        raise EvidenceError("--commit {}: no lib/ and include/ in it".format(commit))
    return {"commit": commit, "clean": True, "lib_tree": lib[0], "include_tree": lib[1], "source": "commit"}


def record_from_fuzz_log(text, args, repo):
    crash = CRASH_LINE.search(text)
    if crash:
        line = text[crash.start():].splitlines()[0]
        raise EvidenceError("{}: the run found a failing input ({}): not a run without a finding".format(args.log, line.strip()))
    runs, seconds = log_figure(text, args.log, r"^Done (\d+) runs in (\d+) second\(s\)$", "\"Done N runs in S second(s)\"")
    executions = log_figure(text, args.log, r"^stat::number_of_executed_units: *(\d+)$", "stat::number_of_executed_units")
    rate = log_figure(text, args.log, r"^stat::average_exec_per_sec: *(\d+)$", "stat::average_exec_per_sec")
    rss = log_figure(text, args.log, r"^stat::peak_rss_mb: *(\d+)$", "stat::peak_rss_mb")
    if runs != executions:
        raise EvidenceError("{}: Done {} runs but stat::number_of_executed_units {}".format(args.log, runs, executions))
    if args.target not in fuzz_targets():
        raise EvidenceError("--target {}: not one of fuzz/'s targets ({})".format(args.target, ", ".join(fuzz_targets())))
    findings = 0
    if args.artifacts is not None:
        if not os.path.isdir(args.artifacts):
            raise EvidenceError("--artifacts {}: not a directory".format(args.artifacts))
        findings = sum(1 for f in os.listdir(args.artifacts)
                       if any(f.startswith("{}-{}-".format(args.target, k)) for k in FINDING_KINDS))
    commit = resolve_commit(args.commit, repo)
    return {
        "id": args.id or "{}-{}".format(args.target, commit[:7]),
        "kind": "fuzz",
        "date": args.date or datetime.datetime.now(datetime.timezone.utc).date().isoformat(),
        "commit": commit,
        "command": args.command,
        "target": args.target,
        "seconds": int(seconds),
        "executions": int(executions),
        "execs_per_s": int(rate),
        "cores": 1,
        "findings": findings,
        "peak_rss_mb": int(rss),
        "note": args.note,
        "build": fuzz_build(commit, repo),
    }


def embedded_build(c, path, commit_arg, repo):
    """The build identity an imcbf --json output names (source "embedded") and its full commit;
    raises if it names none, if it is malformed or if --commit names another commit."""
    build = c.get("build")
    if not isinstance(build, dict):
        raise EvidenceError("{}: names no build identity (\"build\"): written by an imcbf older than the identity; "
                            "rebuild and run it again".format(path))
    build = dict(build, source="embedded")
    errs = check_build(build, build.get("commit"), path)
    if errs:
        raise EvidenceError("\n".join(errs))
    if commit_arg is not None and resolve_commit(commit_arg, repo) != build["commit"]:
        raise EvidenceError("--commit {}: the binary was built from {}".format(commit_arg, build["commit"]))
    if not build["clean"]:
        print("evidence.py: warning: {} was built from a work tree with changes: its record is superseded "
              "(not in the totals)".format(path), file=sys.stderr)
    return build, resolve_commit(build["commit"], repo)


def record_from_campaign(c, args, repo):
    need = ("runs", "runs_requested", "first_run", "not_in_si", "violations", "min_robustness_m",
            "min_robustness_index", "seed", "plant", "duration_s", "population", "ranks", "wall_time_s", "partial")
    missing = [k for k in need if k not in c]
    if missing:
        raise EvidenceError("{}: not an imcbf campaign --json output (missing {})".format(args.campaign, ", ".join(missing)))
    if c["partial"]:
        raise EvidenceError("{}: an interrupted (partial) campaign is not evidence".format(args.campaign))
    build, commit = embedded_build(c, args.campaign, args.commit, repo)
    cores = args.cores if args.cores is not None else c["ranks"]
    last = c["first_run"] + c["runs_requested"] - 1
    return {
        "id": args.id or "{}-s{}-{}-{}".format(c["plant"], c["seed"], c["first_run"], last),
        "kind": "campaign",
        "date": args.date or datetime.datetime.now(datetime.timezone.utc).date().isoformat(),
        "commit": commit,
        "command": args.command,
        "plant": c["plant"],
        "seed": c["seed"],
        "config": dict({"duration_s": c["duration_s"], "population": c["population"], "filter": args.filter},
                       **({"corners": True} if c.get("corners") else {})),
        "first_run": c["first_run"],
        "last_run": last,
        "runs": c["runs"],
        "not_in_si": c["not_in_si"],
        "ranks": c["ranks"],
        "cores": cores,
        "wall_time_s": round(c["wall_time_s"], 1),
        "runs_per_s_per_core": float("{:.3g}".format(per_core(c["runs"], round(c["wall_time_s"], 1), cores))),
        "violations": c["violations"],
        "min_robustness_m": c["min_robustness_m"],
        "min_robustness_index": c["min_robustness_index"],
        "note": args.note,
        "build": build,
    }


def record_from_falsify(c, args, repo):
    need = ("evaluations", "evaluations_requested", "infeasible_evaluations", "min_robustness_m", "seed", "plant",
            "duration_s", "population", "wall_time_s", "partial")
    missing = [k for k in need if k not in c]
    if missing:
        raise EvidenceError("{}: not an imcbf falsify --json output (missing {})".format(args.falsify, ", ".join(missing)))
    if c["partial"] or c["evaluations"] < c["evaluations_requested"]:
        raise EvidenceError("{}: an interrupted (partial) search is not evidence".format(args.falsify))
    build, commit = embedded_build(c, args.falsify, args.commit, repo)
    wall = round(c["wall_time_s"], 1)
    return {
        "id": args.id or "falsify-{}-s{}-{}".format(c["plant"], c["seed"], c["evaluations"]),
        "kind": "falsify",
        "date": args.date or datetime.datetime.now(datetime.timezone.utc).date().isoformat(),
        "commit": commit,
        "command": args.command,
        "plant": c["plant"],
        "seed": c["seed"],
        "config": dict({"duration_s": c["duration_s"], "population": c["population"]},
                       **({"corners": True} if c.get("corners") else {})),
        "evaluations": c["evaluations"],
        "infeasible_evaluations": c["infeasible_evaluations"],
        "cores": 1,
        "wall_time_s": wall,
        "evaluations_per_s_per_core": float("{:.3g}".format(per_core(c["evaluations"], wall, 1))),
        "min_robustness_m": c["min_robustness_m"],
        "note": args.note,
        "build": build,
    }


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    app = sub.add_parser("append", help="add the record of a campaign's --json output")
    app.add_argument("campaign", help="the JSON written by imcbf campaign --json")
    app.add_argument("--command", required=True, help="the command line that ran it")
    app.add_argument("--commit", help="the commit it ran at: must be the one its binary names (default: that one)")
    app.add_argument("--cores", type=int, help="cores used (default: the ranks)")
    app.add_argument("--date", help="YYYY-MM-DD (default: today, UTC)")
    app.add_argument("--id", help="record id (default: <plant>-s<seed>-<first>-<last>)")
    app.add_argument("--note", default="", help="free text: machine, load, where the figures are discussed")
    app.add_argument("--filter", default=FILTER_NOW,
                     help="the filter under test, part of the campaign's identity: runs of one range with a changed "
                          "filter are another campaign (default: '%(default)s')")
    fa = sub.add_parser("append-falsify", help="add the record of an imcbf falsify --json output")
    fa.add_argument("falsify", help="the JSON written by imcbf falsify --json")
    fa.add_argument("--command", required=True, help="the command line that ran it")
    fa.add_argument("--commit", help="the commit it ran at: must be the one its binary names (default: that one)")
    fa.add_argument("--date", help="YYYY-MM-DD (default: today, UTC)")
    fa.add_argument("--id", help="record id (default: falsify-<plant>-s<seed>-<evaluations>)")
    fa.add_argument("--note", default="", help="free text: machine, load")
    fz = sub.add_parser("append-fuzz", help="add the record of a libFuzzer run from its log")
    fz.add_argument("log", help="the run's output (stdout and stderr), with -print_final_stats=1")
    fz.add_argument("--target", required=True, help="the target of fuzz/ that ran")
    fz.add_argument("--command", required=True, help="the command line that ran it")
    fz.add_argument("--commit", required=True, help="the commit the target was built at")
    fz.add_argument("--artifacts", help="the directory of the run's -artifact_prefix: its crash, leak, timeout and oom "
                                        "files of the target are the findings (default: none counted)")
    fz.add_argument("--date", help="YYYY-MM-DD (default: today, UTC)")
    fz.add_argument("--id", help="record id (default: <target>-<short commit>)")
    fz.add_argument("--note", default="", help="free text: machine, load, build")
    mrg = sub.add_parser("merge", help="exact sums per campaign, covered ranges; fuzz totals per target")
    chk = sub.add_parser("check", help="the checks of the ctest evidence_file")
    rnd = sub.add_parser("render", help="rewrite the Markdown view")
    for p in (app, fa, fz, mrg, chk, rnd):
        p.add_argument("--file", default=DEFAULT_FILE, help="the evidence file (default docs/evidence.json)")
        p.add_argument("--repo", help="the git checkout (default: the evidence file's directory)")
    for p in (app, fa, fz, chk, rnd):
        p.add_argument("--md", help="the Markdown view (append, append-fuzz, render: docs/EVIDENCE.md with the default file; check: checked only if given)")
    args = ap.parse_args(argv)
    repo = args.repo or os.path.dirname(os.path.abspath(args.file))
    head_library = library_of(repo)
    md_out = getattr(args, "md", None)
    if md_out is None and args.cmd in ("append", "append-falsify", "append-fuzz", "render") and os.path.abspath(args.file) == DEFAULT_FILE:
        md_out = DEFAULT_MD
    try:
        if args.cmd in ("append", "append-falsify", "append-fuzz"):
            doc = load(args.file)
            if args.cmd in ("append", "append-falsify"):
                path = args.campaign if args.cmd == "append" else args.falsify
                try:
                    with open(path, encoding="utf-8") as f:
                        c = json.load(f)
                except (OSError, json.JSONDecodeError) as e:
                    raise EvidenceError("{}: {}".format(path, e))
                if not isinstance(c, dict):
                    raise EvidenceError("{}: not a JSON object".format(path))
                rec = (record_from_campaign if args.cmd == "append" else record_from_falsify)(c, args, repo)
            else:
                try:
                    with open(args.log, encoding="utf-8", errors="replace") as f:
                        rec = record_from_fuzz_log(f.read(), args, repo)
                except OSError as e:
                    raise EvidenceError(str(e))
            if args.id is None:  # the default id made unique: another configuration over the same range, another run
                ids = {r.get("id") for r in doc["records"] if isinstance(r, dict)}
                base, n = rec["id"], 2
                while rec["id"] in ids:
                    rec["id"], n = "{}-{}".format(base, n), n + 1
            doc["records"].append(rec)
            check_doc(doc)
            write(args.file, json.dumps(doc, indent=2) + "\n")
            if md_out is not None:
                write(md_out, render(doc, head_library))
            print("appended record {} to {}".format(doc["records"][-1]["id"], args.file))
        elif args.cmd == "merge":
            doc = load(args.file)
            check_doc(doc)
            current, old = split_current(doc["records"], head_library)
            print(json.dumps({"campaigns": merge(current), "fuzz_targets": merge_fuzz(current),
                              "falsifier": merge_falsify(current),
                              "superseded": [{"id": r["id"], "why": why} for r, why in old]}, indent=2))
        elif args.cmd == "render":
            if md_out is None:
                raise EvidenceError("render: give --md for a file other than docs/evidence.json")
            doc = load(args.file)
            check_doc(doc)
            write(md_out, render(doc, head_library))
        else:
            doc = load(args.file)
            check_doc(doc)
            if args.md is not None:
                try:
                    with open(args.md, encoding="utf-8") as f:
                        md = f.read()
                except OSError as e:
                    raise EvidenceError(str(e))
                if md != render(doc, head_library):
                    raise EvidenceError("{} is not the view of {}: run python3 tools/scripts/evidence.py render".format(args.md, args.file))
            why = check_ancestry(doc, repo)
            n = len(doc["records"])
            if why is not None:
                if os.environ.get("CI") == "true":
                    raise EvidenceError("{}: {}, so no commit's ancestry can be checked (CI=true: a failure)".format(repo, why))
                print("evidence.py: {} records consistent; SKIPPED: ancestry not checked, {} is {}".format(n, repo, why))
                return 77
            current, old = split_current(doc["records"], head_library)
            for r, why in old:
                print("evidence.py: record {}: superseded ({})".format(r["id"], why))
            print("evidence.py: {} records consistent, every commit an ancestor of HEAD; {} of the current library, "
                  "{} superseded (not in the totals)".format(n, len(current), len(old)))
    except EvidenceError as e:
        print("evidence.py: FAIL: {}".format(e), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
