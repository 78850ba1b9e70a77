#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Tests of tools/scripts/evidence.py (append, append-fuzz, merge, check) on scratch evidence files.

  test_evidence.py            the unhappy and happy paths on campaign outputs and libFuzzer logs
                              written here
  test_evidence.py RealShards the two --first-run shards and the whole campaign that the ctest
                              fixtures campaign_small / campaign_shards write (IMCBF_SHARD_A,
                              IMCBF_SHARD_B, IMCBF_WHOLE): appended, they merge to the whole
"""
import contextlib
import copy
import importlib.util
import io
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
spec = importlib.util.spec_from_file_location("evidence", os.path.join(ROOT, "tools", "scripts", "evidence.py"))
evidence = importlib.util.module_from_spec(spec)
spec.loader.exec_module(evidence)


def head():
    return subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], check=True, stdout=subprocess.PIPE, text=True).stdout.strip()


def tree(path):
    return subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD:" + path], check=True, stdout=subprocess.PIPE,
                          text=True).stdout.strip()


def identity(clean=True, lib=None):
    """The "build" of an imcbf built from HEAD (lib: another tree id of lib/)."""
    return {"commit": head(), "clean": clean, "lib_tree": lib or tree("lib"), "include_tree": tree("include")}


def campaign(first, n, min_h=0.25, min_index=None, violations=0, not_in_si=0, wall=10.0, ranks=1, duration=0.5,
             build=None):
    """The fields of an `imcbf campaign --json` output that evidence.py reads."""
    return {"runs": n - not_in_si, "partial": False, "violations": violations, "min_robustness_m": min_h,
            "min_robustness_index": first if min_index is None else min_index, "runs_requested": n,
            "not_in_si": not_in_si, "seed": 7, "plant": "model", "duration_s": duration, "first_run": first,
            "population": None, "ranks": ranks, "wall_time_s": wall, "build": build or identity()}


def fuzz_log(executions=3216222, seconds=3601, rate=893, rss=445, done=True, stats=True, extra=""):
    """The end of a libFuzzer run's output with -print_final_stats=1."""
    lines = ["INFO: Seed: 1", "#9\tINITED cov: 583 ft: 1001 corp: 8/1600b exec/s: 0 rss: 32Mb", extra]
    if done:
        lines.append("Done {} runs in {} second(s)".format(executions, seconds))
    if stats:
        lines += ["stat::number_of_executed_units: {}".format(executions),
                  "stat::average_exec_per_sec:     {}".format(rate),
                  "stat::new_units_added:          2275", "stat::slowest_unit_time_sec:    0",
                  "stat::peak_rss_mb:              {}".format(rss)]
    return "\n".join(lines) + "\n"


class Scratch(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.file = os.path.join(self.tmp.name, "evidence.json")
        with open(self.file, "w", encoding="utf-8") as f:
            json.dump({"schema": 1, "records": []}, f)

    def tearDown(self):
        self.tmp.cleanup()

    def run_cli(self, *args, env=None):
        """evidence.py's exit status and stderr; the environment's CI is removed unless given."""
        old = dict(os.environ)
        os.environ.pop("CI", None)
        os.environ.update(env or {})
        err, out = io.StringIO(), io.StringIO()
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
                rc = evidence.main(list(args))
        finally:
            os.environ.clear()
            os.environ.update(old)
        return rc, err.getvalue() + out.getvalue()

    def append(self, c, *extra):
        path = os.path.join(self.tmp.name, "c.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(c, f)
        return self.run_cli("append", path, "--file", self.file, "--repo", ROOT, "--command", "imcbf campaign", *extra)

    def records(self):
        with open(self.file, encoding="utf-8") as f:
            return json.load(f)["records"]

    def write_records(self, records):
        with open(self.file, "w", encoding="utf-8") as f:
            json.dump({"schema": 1, "records": records}, f)

    def append_fuzz(self, text, *extra, target="fuzz_api"):
        path = os.path.join(self.tmp.name, "fuzz.log")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return self.run_cli("append-fuzz", path, "--file", self.file, "--repo", ROOT, "--target", target,
                            "--command", "build/fuzz/{} -max_total_time=3600".format(target), "--commit", head(), *extra)

    def check(self, *extra, env=None):
        return self.run_cli("check", "--file", self.file, "--repo", ROOT, *extra, env=env)


class Append(Scratch):
    def refused(self, c, text, *extra):
        """append refuses the output c with a message that holds text."""
        rc, msg = self.append(c, *extra)
        self.assertEqual(rc, 1, msg)
        self.assertIn(text, msg)

    def test_shards_merge_exactly(self):
        self.assertEqual(self.append(campaign(0, 1000, min_h=0.3, min_index=17, wall=12.3))[0], 0)
        self.assertEqual(self.append(campaign(1000, 1000, min_h=0.2, min_index=1500, not_in_si=3, wall=11.0), "--cores", "2")[0], 0)
        rs = self.records()
        self.assertEqual([r["commit"] for r in rs], [head(), head()])
        self.assertEqual((rs[0]["first_run"], rs[0]["last_run"], rs[0]["runs"]), (0, 999, 1000))
        self.assertEqual((rs[1]["first_run"], rs[1]["last_run"], rs[1]["runs"], rs[1]["not_in_si"]), (1000, 1999, 997, 3))
        self.assertAlmostEqual(rs[0]["runs_per_s_per_core"], 81.3)   # 1000 / 12.3 / 1, 3 digits
        self.assertAlmostEqual(rs[1]["runs_per_s_per_core"], 45.3)   # 997 / 11.0 / 2
        (m,) = evidence.merge(rs)
        self.assertEqual(m["ranges"], [[0, 1999]])
        self.assertEqual((m["runs"], m["not_in_si"], m["violations"]), (1997, 3, 0))
        self.assertEqual((m["min_robustness_m"], m["min_robustness_record"]), (0.2, rs[1]["id"]))
        self.assertEqual(self.check()[0], 0)

    def test_gap_reported_as_two_ranges(self):
        self.append(campaign(0, 100))
        self.append(campaign(300, 100))
        (m,) = evidence.merge(self.records())
        self.assertEqual(m["ranges"], [[0, 99], [300, 399]])

    def test_overlap_refused_file_unchanged(self):
        self.assertEqual(self.append(campaign(0, 1000))[0], 0)
        before = self.records()
        rc, msg = self.append(campaign(999, 10))
        self.assertEqual(rc, 1)
        self.assertIn("overlap", msg)
        self.assertEqual(self.records(), before)

    def test_other_configuration_is_another_campaign(self):
        self.append(campaign(0, 100))
        self.assertEqual(self.append(campaign(0, 100, duration=1.0))[0], 0)
        self.assertEqual(len(evidence.merge(self.records())), 2)

    def test_other_filter_is_another_campaign(self):
        self.append(campaign(0, 100))
        rc, msg = self.append(campaign(0, 100))
        self.assertEqual(rc, 1)  # the same filter over the same range: an overlap
        self.assertIn("overlap", msg)
        self.assertEqual(self.append(campaign(0, 100), "--filter", "another backup")[0], 0)
        ms = evidence.merge(self.records())
        self.assertEqual(len(ms), 2)
        self.assertTrue(any("filter: another backup" in m["campaign"] for m in ms))

    def test_partial_refused(self):
        c = campaign(0, 10)
        c["partial"] = True
        self.refused(c, "partial")

    def test_not_a_campaign_output(self):
        c = campaign(0, 10)
        del c["first_run"]
        self.refused(c, "missing first_run")

    def test_unknown_commit_refused(self):
        self.refused(campaign(0, 10), "not a commit", "--commit", "f" * 40)

    def test_commit_is_the_binarys(self):
        self.assertEqual(self.append(campaign(0, 10))[0], 0)
        (r,) = self.records()
        self.assertEqual(r["build"], dict(identity(), source="embedded"))
        self.refused(campaign(10, 10), "the binary was built from " + head(), "--commit", head() + "~1")

    def test_output_without_identity_refused(self):
        c = campaign(0, 10)
        del c["build"]
        self.refused(c, "names no build identity")
        c["build"] = dict(identity(), lib_tree="xyz")
        self.refused(c, "lib_tree 'xyz' is not a full 40-digit hash")
        self.assertEqual(self.records(), [])


class Library(Scratch):
    """Records of another library than HEAD's are superseded: listed, not in the totals."""

    def test_current_and_superseded(self):
        self.assertEqual(self.append(campaign(0, 100, min_h=0.5))[0], 0)
        rc, msg = self.append(campaign(100, 100, min_h=-0.1, violations=1, build=identity(clean=False)))
        self.assertEqual(rc, 0, msg)
        self.assertIn("work tree with changes", msg)
        rs = self.records()
        other = dict(rs[0], id="other-lib", first_run=200, last_run=299, min_robustness_index=200,
                     build=dict(rs[0]["build"], lib_tree="1" * 40, source="commit"))
        older = {k: v for k, v in dict(rs[0], id="no-identity", first_run=300, last_run=399,
                                       min_robustness_index=300).items() if k != "build"}
        self.write_records(rs + [other, older])
        rc, msg = self.check()
        self.assertEqual(rc, 1, msg)  # a source "commit" identity must be its commit's trees
        self.assertIn("record other-lib: a clean build of", msg)
        other["build"]["source"] = "embedded"
        other["build"]["clean"] = True
        self.write_records(rs + [older])
        rc, msg = self.check()
        self.assertEqual(rc, 0, msg)
        self.assertIn("1 of the current library, 2 superseded", msg)
        self.assertIn("superseded (built from a work tree with changes)", msg)
        # another library: the tree ids of lib/ differ from HEAD's
        lib = evidence.library_of(ROOT)
        why = evidence.superseded_why(other, lib)
        self.assertIn("another library", why)
        self.assertIsNone(evidence.superseded_why(rs[0], lib))
        self.assertEqual(evidence.superseded_why(older, lib), "names no library identity")
        current, old = evidence.split_current(rs + [other, older], lib)
        self.assertEqual([r["id"] for r in current], [rs[0]["id"]])
        (m,) = evidence.merge(current)
        self.assertEqual((m["runs"], m["violations"], m["min_robustness_m"]), (100, 0, 0.5))
        md = evidence.render({"schema": 1, "records": rs + [other, older]}, lib)
        self.assertIn("runs 0-99; 100 runs", md.replace("run indices ", "runs "))
        self.assertIn("3 records (300 campaign runs, 0.00 fuzz hours)", md)
        self.assertIn("| superseded: another library (lib 1111111111", md)
        self.assertNotIn("-0.100 m", md.split("## Merged")[1])
        rc, out = self.run_cli("merge", "--file", self.file, "--repo", ROOT)
        self.assertEqual(rc, 0)
        merged = json.loads(out)
        self.assertEqual([c["runs"] for c in merged["campaigns"]], [100])
        self.assertEqual(sorted(x["id"] for x in merged["superseded"]), sorted([rs[1]["id"], "no-identity"]))

    def test_build_names_another_commit(self):
        self.append(campaign(0, 10))
        (r,) = self.records()
        r["build"]["commit"] = "1" * 40
        self.write_records([r])
        rc, msg = self.check()
        self.assertEqual(rc, 1)
        self.assertIn("built from 1111111111111111111111111111111111111111 but the record names commit", msg)

    def test_bad_build_fields(self):
        self.append(campaign(0, 10))
        (r,) = self.records()
        r["build"]["clean"] = "yes"
        r["build"]["extra"] = 1
        del r["build"]["source"]
        self.write_records([r])
        rc, msg = self.check()
        self.assertEqual(rc, 1)
        self.assertIn("build field 'clean' has the wrong type", msg)
        self.assertIn("unknown build field 'extra'", msg)
        self.assertIn("build without 'source'", msg)


class Check(Scratch):
    def setUp(self):
        super().setUp()
        self.append(campaign(0, 1000, wall=20.0))
        self.good = self.records()[0]

    def bad(self, **fields):
        r = copy.deepcopy(self.good)
        r.update(fields)
        if "commit" in fields:
            r["build"]["commit"] = fields["commit"]
        self.write_records([r])
        rc, msg = self.check()
        self.assertEqual(rc, 1, msg)
        return msg

    def test_good(self):
        self.assertEqual(self.check()[0], 0)

    def test_runs_not_range_length(self):
        self.assertIn("the length of run range", self.bad(runs=999))

    def test_rate_inconsistent(self):
        self.assertIn("runs/s per core", self.bad(runs_per_s_per_core=51.0))   # 1000 / 20 / 1 = 50
        self.assertIn("runs/s per core", self.bad(cores=2))

    def test_rate_within_rounding(self):
        r = dict(self.good, runs_per_s_per_core=50.2)    # 0.4 % off: rounding to 3 digits
        self.write_records([r])
        self.assertEqual(self.check()[0], 0)

    def test_violations_and_min_h_disagree(self):
        self.assertIn("violating runs but min robustness", self.bad(violations=1))
        self.assertIn("violating runs but min robustness", self.bad(min_robustness_m=-0.01))

    def test_short_hash(self):
        self.assertIn("full 40-digit hash", self.bad(commit=self.good["commit"][:12]))

    def test_not_an_ancestor(self):
        self.assertIn("not an ancestor of HEAD", self.bad(commit="0" * 40))

    def test_missing_and_unknown_fields(self):
        r = copy.deepcopy(self.good)
        del r["wall_time_s"]
        r["extra"] = 1
        self.write_records([r])
        rc, msg = self.check()
        self.assertEqual(rc, 1)
        self.assertIn("missing field 'wall_time_s'", msg)
        self.assertIn("unknown field 'extra'", msg)

    def test_overlap_in_file(self):
        r = dict(self.good, id="second", first_run=500, last_run=1499, min_robustness_index=None)
        self.write_records([self.good, r])
        rc, msg = self.check()
        self.assertEqual(rc, 1)
        self.assertIn("overlap", msg)

    def test_not_json(self):
        with open(self.file, "w", encoding="utf-8") as f:
            f.write("{\"schema\": 1, \"records\": [")
        self.assertEqual(self.check()[0], 1)

    def test_markdown_view_current(self):
        md = os.path.join(self.tmp.name, "EVIDENCE.md")
        self.assertEqual(self.run_cli("render", "--file", self.file, "--repo", ROOT, "--md", md)[0], 0)
        self.assertEqual(self.check("--md", md)[0], 0)
        with open(md, "a", encoding="utf-8") as f:
            f.write("hand edit\n")
        rc, msg = self.check("--md", md)
        self.assertEqual(rc, 1)
        self.assertIn("is not the view", msg)

    def test_outside_a_checkout(self):
        outside = tempfile.mkdtemp(dir=self.tmp.name)
        env = {"GIT_CEILING_DIRECTORIES": self.tmp.name}
        rc, msg = self.run_cli("check", "--file", self.file, "--repo", outside, env=env)
        self.assertEqual(rc, 77, msg)
        self.assertIn("SKIPPED", msg)
        env["CI"] = "true"
        rc, msg = self.run_cli("check", "--file", self.file, "--repo", outside, env=env)
        self.assertEqual(rc, 1, msg)
        self.assertIn("CI=true", msg)

    def test_commit_of_another_branch(self):
        """A commit that exists but is not in HEAD's history fails (a scratch repository)."""
        repo = os.path.join(self.tmp.name, "repo")
        g = ["git", "-C", repo, "-c", "user.name=t", "-c", "user.email=t@t", "-c", "init.defaultBranch=main"]
        subprocess.run(["git", "init", "-q", repo], check=True)
        subprocess.run(g + ["commit", "-q", "--allow-empty", "-m", "a"], check=True)
        subprocess.run(g + ["checkout", "-q", "-b", "side"], check=True)
        subprocess.run(g + ["commit", "-q", "--allow-empty", "-m", "b"], check=True)
        side = subprocess.run(g + ["rev-parse", "HEAD"], check=True, stdout=subprocess.PIPE, text=True).stdout.strip()
        subprocess.run(g + ["checkout", "-q", "HEAD~1"], check=True)
        self.write_records([{k: v for k, v in dict(self.good, commit=side).items() if k != "build"}])
        rc, msg = self.run_cli("check", "--file", self.file, "--repo", repo)
        self.assertEqual(rc, 1)
        self.assertIn("not an ancestor of HEAD", msg)
        subprocess.run(g + ["checkout", "-q", "side"], check=True)
        self.assertEqual(self.run_cli("check", "--file", self.file, "--repo", repo)[0], 0)


class Filter(Scratch):
    def test_new_campaigns_have_the_current_filter(self):
        self.assertEqual(self.append(campaign(0, 100))[0], 0)
        self.assertEqual(self.records()[0]["config"]["filter"], evidence.FILTER_NOW)

    def test_records_with_older_labels_stay_apart(self):
        """The committed records name their filter; merged with a new run over their range, they stay apart."""
        with open(evidence.DEFAULT_FILE, encoding="utf-8") as f:
            older = [r for r in json.load(f)["records"]
                     if r["kind"] == "campaign" and r["config"]["filter"] != evidence.FILTER_NOW]
        self.assertTrue(older)
        new = dict(older[0], id="new", config=dict(older[0]["config"], filter=evidence.FILTER_NOW))
        ms = evidence.merge(older + [new])
        self.assertEqual(len(ms), len(evidence.merge(older)) + 1)
        self.assertEqual([m["records"] for m in ms if "filter: " + evidence.FILTER_NOW in m["campaign"]], [["new"]])

    def test_record_without_a_filter_label(self):
        self.append(campaign(0, 100))
        r = self.records()[0]
        del r["config"]["filter"]
        self.write_records([r])
        rc, msg = self.check()
        self.assertEqual(rc, 1)
        self.assertIn("label of its filter", msg)


class FuzzAppend(Scratch):
    def test_log_appended(self):
        rc, msg = self.append_fuzz(fuzz_log(), "--date", "2026-12-17", "--note", "n")
        self.assertEqual(rc, 0, msg)
        (r,) = self.records()
        self.assertEqual(r, {"id": "fuzz_api-" + head()[:7], "kind": "fuzz", "date": "2026-12-17", "commit": head(),
                             "command": "build/fuzz/fuzz_api -max_total_time=3600", "target": "fuzz_api",
                             "seconds": 3601, "executions": 3216222, "execs_per_s": 893, "cores": 1, "findings": 0,
                             "peak_rss_mb": 445, "note": "n",
                             "build": {"commit": head(), "clean": True, "lib_tree": tree("lib"),
                                       "include_tree": tree("include"), "source": "commit"}})
        self.assertEqual(self.check()[0], 0)
        md = evidence.render({"schema": 1, "records": self.records()}, evidence.library_of(ROOT))
        self.assertIn("| fuzz_api | 3,601 | 3,216,222 | 893 | 1 | 0 | 445 | n |", md)
        self.assertIn("- fuzz_api: 1.00 h, 3,216,222 executions, findings 0;", md)

    def test_no_final_stats(self):
        rc, msg = self.append_fuzz(fuzz_log(stats=False))
        self.assertEqual(rc, 1)
        self.assertIn("no stat::number_of_executed_units line", msg)
        self.assertEqual(self.records(), [])

    def test_no_done_line(self):
        rc, msg = self.append_fuzz(fuzz_log(done=False))
        self.assertEqual(rc, 1)
        self.assertIn("no \"Done N runs in S second(s)\" line", msg)

    def test_two_runs_in_one_log(self):
        rc, msg = self.append_fuzz(fuzz_log() + fuzz_log())
        self.assertEqual(rc, 1)
        self.assertIn("2 \"Done N runs", msg)

    def test_crash_refused(self):
        for line in ("==4242==ERROR: AddressSanitizer: heap-buffer-overflow on address 0x602",
                     "lib/imcbf_engine.c:140:9: runtime error: signed integer overflow",
                     "SUMMARY: libFuzzer: timeout"):
            rc, msg = self.append_fuzz(fuzz_log(extra=line))
            self.assertEqual(rc, 1, line)
            self.assertIn("found a failing input", msg)
        self.assertEqual(self.records(), [])

    def test_inconsistent_rate_refused(self):
        rc, msg = self.append_fuzz(fuzz_log(rate=950))   # 3216222 / 3601 = 893.2
        self.assertEqual(rc, 1)
        self.assertIn("execs/s 950 but executions / seconds", msg)
        self.assertEqual(self.records(), [])

    def test_unknown_target(self):
        rc, msg = self.append_fuzz(fuzz_log(), target="fuzz_nothing")
        self.assertEqual(rc, 1)
        self.assertIn("not one of fuzz/'s targets", msg)

    def test_targets_are_fuzz_cmake_list(self):
        self.assertEqual(sorted(evidence.fuzz_targets()), ["fuzz_api", "fuzz_invariance", "fuzz_invariance_bounds", "fuzz_invariance_truth", "fuzz_protocol"])

    def test_bad_commit(self):
        path = os.path.join(self.tmp.name, "fuzz.log")
        with open(path, "w", encoding="utf-8") as f:
            f.write(fuzz_log())
        for commit in ("f" * 40, "not-a-hash"):
            rc, msg = self.run_cli("append-fuzz", path, "--file", self.file, "--repo", ROOT, "--target", "fuzz_api",
                                   "--command", "build/fuzz/fuzz_api", "--commit", commit)
            self.assertEqual(rc, 1, commit)
            self.assertIn("not a commit", msg)

    def test_artifacts_are_findings(self):
        art = os.path.join(self.tmp.name, "art")
        os.mkdir(art)
        for name in ("fuzz_api-crash-0a1b", "fuzz_api-timeout-2c3d", "fuzz_api-slow-unit-4e5f", "fuzz_protocol-crash-6a7b"):
            open(os.path.join(art, name), "w").close()
        self.assertEqual(self.append_fuzz(fuzz_log(), "--artifacts", art)[0], 0)
        self.assertEqual(self.records()[0]["findings"], 2)
        md = evidence.render({"schema": 1, "records": self.records()}, evidence.library_of(ROOT))
        self.assertIn("| **2 (findings)** |", md)
        self.assertIn("findings **2 (findings)**", md)
        rc, msg = self.append_fuzz(fuzz_log(), "--artifacts", os.path.join(self.tmp.name, "none"))
        self.assertEqual(rc, 1)
        self.assertIn("not a directory", msg)


class FuzzCheck(Scratch):
    def setUp(self):
        super().setUp()
        self.assertEqual(self.append_fuzz(fuzz_log())[0], 0)
        self.good = self.records()[0]

    def bad(self, **fields):
        r = dict(self.good, **fields)
        if "commit" in fields:
            r["build"] = dict(r["build"], commit=fields["commit"])
        self.write_records([r])
        rc, msg = self.check()
        self.assertEqual(rc, 1, msg)
        return msg

    def test_rate(self):
        self.assertIn("execs/s 900 but", self.bad(execs_per_s=900))
        self.assertIn("execs/s 893 but", self.bad(seconds=1800))
        # a second's tick between the Done line and the stats: 3216222 // 3602 = 892
        self.write_records([dict(self.good, execs_per_s=892)])
        self.assertEqual(self.check()[0], 0)

    def test_unknown_target_and_command(self):
        self.assertIn("not one of fuzz/'s", self.bad(target="fuzz_other"))
        self.assertIn("does not run target fuzz_protocol", self.bad(target="fuzz_protocol"))

    def test_figures(self):
        self.assertIn("one process on one core", self.bad(cores=2))
        self.assertIn("findings = -1 is negative", self.bad(findings=-1))
        self.assertIn("executions = 0", self.bad(executions=0, execs_per_s=0))
        self.assertIn("wrong type", self.bad(execs_per_s=893.2))
        self.assertIn("full 40-digit hash", self.bad(commit=self.good["commit"][:7]))
        self.assertIn("not an ancestor of HEAD", self.bad(commit="0" * 40))
        self.assertIn("kind 'fuzzing'", self.bad(kind="fuzzing"))
        self.assertIn("unknown field 'plant'", self.bad(plant="model"))

    def test_merge_keeps_kinds_apart(self):
        self.assertEqual(self.append_fuzz(fuzz_log(executions=1000, seconds=10, rate=100))[0], 0)
        self.assertEqual(self.append(campaign(0, 100))[0], 0)
        rs = self.records()
        self.assertEqual(rs[1]["id"], self.good["id"] + "-2")
        (m,) = evidence.merge(rs)
        self.assertEqual(m["records"], [rs[2]["id"]])
        (f,) = evidence.merge_fuzz(rs)
        self.assertEqual((f["target"], f["seconds"], f["executions"], f["findings"]), ("fuzz_api", 3611, 3217222, 0))
        self.assertEqual(self.check()[0], 0)


def falsify(evaluations=10000, min_h=0.4, infeasible=0, wall=1250.0, partial=False, requested=None, build=None):
    """The fields of an `imcbf falsify --json` output that evidence.py reads."""
    return {"evaluations": evaluations, "evaluations_requested": evaluations if requested is None else requested,
            "infeasible_evaluations": infeasible, "min_robustness_m": min_h, "seed": 1, "plant": "truth",
            "duration_s": 4.0, "population": {"latency_s": 0.0125}, "corners": True, "wall_time_s": wall,
            "partial": partial, "build": build or identity()}


class FalsifyAppend(Scratch):
    def append_falsify(self, c, *extra):
        path = os.path.join(self.tmp.name, "f.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(c, f)
        return self.run_cli("append-falsify", path, "--file", self.file, "--repo", ROOT, "--command", "imcbf falsify",
                            *extra)

    def test_record_and_totals(self):
        self.assertEqual(self.append_falsify(falsify(min_h=0.4))[0], 0)
        self.assertEqual(self.append_falsify(falsify(evaluations=600, min_h=0.2, wall=60.0), "--id", "second")[0], 0)
        (r, r2) = self.records()
        self.assertEqual((r["kind"], r["evaluations"], r["cores"], r["evaluations_per_s_per_core"]),
                         ("falsify", 10000, 1, 8.0))
        (m,) = evidence.merge_falsify(self.records())
        self.assertEqual((m["evaluations"], m["min_robustness_m"], m["records"]), (10600, 0.2, [r["id"], "second"]))
        self.assertEqual(self.check()[0], 0)
        # a crossing found is a record too (its worst case is the reproducer), and counted
        self.assertEqual(self.append_falsify(falsify(min_h=-0.1), "--id", "third")[0], 0)
        self.assertEqual(evidence.merge_falsify(self.records())[0]["min_robustness_m"], -0.1)

    def test_refused(self):
        for c, text in ((falsify(partial=True), "interrupted"), (falsify(evaluations=10, requested=20), "interrupted"),
                        ({"evaluations": 3}, "not an imcbf falsify --json output")):
            rc, msg = self.append_falsify(c)
            self.assertEqual(rc, 1, msg)
            self.assertIn(text, msg)
        c = falsify()
        del c["build"]
        rc, msg = self.append_falsify(c)
        self.assertEqual(rc, 1, msg)
        self.assertIn("names no build identity", msg)
        self.assertEqual(self.records(), [])

    def test_inconsistent_record(self):
        self.assertEqual(self.append_falsify(falsify())[0], 0)
        recs = self.records()
        for field, value, text in (("evaluations_per_s_per_core", 9.0, "evaluations/s"), ("cores", 2, "cores = 2"),
                                   ("infeasible_evaluations", 20000, "infeasible"), ("evaluations", 0, "no evaluation")):
            bad = copy.deepcopy(recs)
            bad[0][field] = value
            self.write_records(bad)
            rc, msg = self.check()
            self.assertEqual(rc, 1, msg)
            self.assertIn(text, msg)

    def test_other_library_superseded(self):
        self.assertEqual(self.append_falsify(falsify(build=identity(lib="0" * 40)))[0], 0)
        self.assertEqual(evidence.merge_falsify(evidence.split_current(self.records(), evidence.library_of(ROOT))[0]), [])


class RealShards(Scratch):
    """The real --first-run shards of the ctest fixtures add up to the whole campaign."""

    def test_shards_add_up(self):
        paths = [os.environ.get(k) for k in ("IMCBF_SHARD_A", "IMCBF_SHARD_B", "IMCBF_WHOLE")]
        self.assertTrue(all(paths), "set IMCBF_SHARD_A, IMCBF_SHARD_B and IMCBF_WHOLE")
        for p in paths[:2]:
            rc, msg = self.run_cli("append", p, "--file", self.file, "--repo", ROOT, "--command", "imcbf campaign (ctest shard)")
            self.assertEqual(rc, 0, msg)
        with open(paths[2], encoding="utf-8") as f:
            whole = json.load(f)
        (m,) = evidence.merge(self.records())
        self.assertEqual(m["ranges"], [[whole["first_run"], whole["first_run"] + whole["runs_requested"] - 1]])
        self.assertEqual((m["runs"], m["not_in_si"], m["violations"], m["min_robustness_m"]),
                         (whole["runs"], whole["not_in_si"], whole["violations"], whole["min_robustness_m"]))
        self.assertEqual(self.check()[0], 0)


if __name__ == "__main__":
    # no argument: every class but RealShards (it needs the fixtures' files)
    argv = sys.argv if len(sys.argv) > 1 else sys.argv + ["Append", "Check", "Library", "Filter", "FuzzAppend", "FuzzCheck", "FalsifyAppend"]
    unittest.main(argv=argv, verbosity=2)
