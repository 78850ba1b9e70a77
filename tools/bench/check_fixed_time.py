#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Fixed-time check (ctest qemu_fixed_time): every configuration's instructions per filter step on
the QEMU image stay within a factor `limit` (default 1.05) over the samples, which include NaN
inputs, rejected states, states on the fence and at the speed limit. A data-dependent path in a
real-time filter is a correctness issue, so this is a test, not a benchmark figure.
Usage: check_fixed_time.py QEMU_OUTPUT [limit]"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report import qemu_counts  # noqa: E402


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    limit = float(sys.argv[2]) if len(sys.argv) == 3 else 1.05
    steps, kinds, _, cal = qemu_counts(sys.argv[1])
    if not steps or cal is None:
        sys.exit("check_fixed_time: no step counts or no calibration line in the QEMU output")
    if cal[0] != cal[1]:
        sys.exit(f"check_fixed_time: icount calibration {cal[1]} != {cal[0]}: not run with -icount shift=0")
    bad = 0
    for c in sorted(steps):
        v = steps[c]
        ratio = max(v) / min(v)
        per_kind = {k: (min(x), max(x)) for k, x in sorted(kinds[c].items())}
        print(f"configuration {c}: {len(v)} steps, min {min(v)} max {max(v)} max/min {ratio:.4f} "
              f"(per sample kind min..max: {per_kind})")
        if ratio > limit:
            bad += 1
    if bad:
        sys.exit(f"check_fixed_time: {bad} configuration(s) exceed max/min {limit}")
    print(f"fixed time: every configuration within max/min {limit}")


if __name__ == "__main__":
    main()
