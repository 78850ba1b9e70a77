#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""ctest test_properties: no registered test uses PASS_REGULAR_EXPRESSION, with which ctest ignores
the exit code (cmake/checked_test.cmake checks both).

  check_test_properties.py CTEST BUILD_DIR   reads `ctest --show-only=json-v1` of BUILD_DIR
  check_test_properties.py --json FILE       reads that listing from FILE (the self-test)
Exit status: 0 none found, 1 some test uses it (each is named) or the listing cannot be read.
"""
import json
import subprocess
import sys


def offenders(listing):
    return sorted(t["name"] for t in listing["tests"]
                  if any(p["name"] == "PASS_REGULAR_EXPRESSION" for p in t.get("properties", [])))


def main(argv):
    try:
        if len(argv) == 2 and argv[0] == "--json":
            with open(argv[1], encoding="utf-8") as f:
                listing = json.load(f)
        elif len(argv) == 2:
            out = subprocess.run([argv[0], "--test-dir", argv[1], "--show-only=json-v1"], check=True,
                                 stdout=subprocess.PIPE, text=True).stdout
            listing = json.loads(out)
        else:
            print(__doc__, file=sys.stderr)
            return 1
        bad = offenders(listing)
    except (OSError, subprocess.CalledProcessError, json.JSONDecodeError, KeyError, TypeError) as e:
        print("check_test_properties.py: cannot read the test listing: {}".format(e), file=sys.stderr)
        return 1
    if bad:
        print("tests with PASS_REGULAR_EXPRESSION (the exit code is ignored; use imcbf_add_checked_test): "
              + ", ".join(bad), file=sys.stderr)
        return 1
    print("{} tests, none with PASS_REGULAR_EXPRESSION".format(len(listing["tests"])))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
