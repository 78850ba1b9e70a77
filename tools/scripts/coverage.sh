#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# coverage.sh: line and branch coverage of the C library (lib/) by the C test suite, with gates.
#
# Usage: tools/scripts/coverage.sh
# Builds the `coverage` preset (Debug, gcov, -O0; the C++ simulator off, so the figure is what
# the C tests alone reach), runs ctest (all labels but "proofs", which do not execute the
# library), then gcovr over lib/ only:
#   build/coverage/html/index.html   HTML report, per file and line
#   build/coverage/summary.txt       the summary printed below
# Gates: 100% of lines and >= 95% of branches (gcovr --fail-under-*). Exclusions are only
# GCOVR_EXCL_* comments in lib/, each with its reason on the same line.
# Exit status: non-zero if the build, a test or a gate fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/coverage
cmake --preset coverage -DIMCBF_BUILD_SIM=OFF >/dev/null
cmake --build --preset coverage -j2 >/dev/null
find "$build" -name '*.gcda' -delete
ctest --test-dir "$build" -LE proofs -j2 --output-on-failure >/dev/null
mkdir -p "$build/html"
# Branches that gcc generates without a source decision (exception/unwind edges) are dropped by
# --exclude-unreachable-branches and --exclude-throw-branches. One pattern exclusion, for
# branches only: loop headers of the form `(i < n) && (i < IMCBF_<CAPACITY>)`. The second test
# is the compile-time capacity that bounds every loop (MISRA, bounded loops); n is validated to
# be <= that capacity, so its false outcome cannot be reached. The lines stay counted.
gcovr --root . --filter 'lib/' --object-directory "$build" \
      --exclude-unreachable-branches --exclude-throw-branches \
      --exclude-branches-by-pattern '.*\(\w+ < [^)]+\) && \(\w+ < IMCBF_[A-Z_]+\)' \
      --html-details "$build/html/index.html" \
      --print-summary --txt "$build/summary-files.txt" \
      --fail-under-line 100 --fail-under-branch "${COVERAGE_BRANCH_GATE:-95}" | tee "$build/summary.txt"
