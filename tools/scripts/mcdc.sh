#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# mcdc.sh: MC/DC (modified condition/decision coverage) of the C library (lib/) by the C tests,
# measured with clang 19 (-fcoverage-mcdc; Debian 12's clang-19 and llvm-19).
#
# Usage: tools/scripts/mcdc.sh [--min PERCENT] [--doc]
#   --min PERCENT  gate: fail if the total MC/DC of lib/ is below PERCENT, or if a condition not
#                  shown independent has no justification in tools/scripts/mcdc-justified.txt, or
#                  a justification there matches no such condition (stale)
#   --doc          copy the document (below) to docs/MCDC.md
# Installs clang-19, llvm-19 and libclang-rt-19-dev (install-deps.sh mcdc), configures the C
# library, its C tests and the firmware core with clang-19 -O0 -fprofile-instr-generate
# -fcoverage-mapping -fcoverage-mcdc into build/mcdc (no simulator; the C++ compiler is clang++-19,
# for the proofs' enclosure checker the configuration includes, which is built but not run), runs
# the tests that execute the library (labels unit, property, invariance, fuzz: the scope of
# coverage.sh; the invariance tests with 1,000 runs, as in the coverage build), merges the raw
# profiles with llvm-profdata-19 and writes, for lib/ only:
#   build/mcdc/report.txt          llvm-cov-19 report --show-mcdc-summary (per file and total)
#   build/mcdc/html/index.html     llvm-cov-19 show --show-mcdc, per line and decision
#   build/mcdc/missed.txt          every condition not shown independent, with its justification
#                                  (or UNJUSTIFIED); the union figures go to the output
#   build/mcdc/MCDC.md             the document: per-file table, every condition not shown
#                                  independent with its justification (docs/MCDC.md with --doc)
#   build/mcdc/skipped.txt         decisions clang 19 did not instrument (its compiler warnings;
#                                  clang 19 has no 6-condition limit any more, see below)
#   build/mcdc/over6.txt           decisions with more than 6 conditions (clang 18's limit, which
#                                  the clang 19 defaults of -fmcdc-max-conditions lifted to 32767):
#                                  clang 19 measures them; listed for comparison
# Header files (lib/*.h): their static inline functions are compiled into several translation
# units; llvm-cov report counts each function as its best-covered copy, tools/scripts/mcdc_report.py
# the union of the copies (a condition shown independent in any copy counts).
# Exit status: non-zero if the build or a test fails, or (with --min) the gate fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
min=""
doc=0
while [ $# -gt 0 ]; do
  case "$1" in
    --min) min="${2:?--min needs a percentage}"; shift 2 ;;
    --doc) doc=1; shift ;;
    *) echo "usage: mcdc.sh [--min PERCENT] [--doc]" >&2; exit 2 ;;
  esac
done
SECONDS=0
bash tools/scripts/install-deps.sh mcdc
t_apt=$SECONDS
build=build/mcdc
flags="-O0 -fprofile-instr-generate -fcoverage-mapping -fcoverage-mcdc"
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang-19 -DCMAKE_CXX_COMPILER=clang++-19 -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fprofile-instr-generate" -DIMCBF_BUILD_SIM=OFF -DIMCBF_WERROR=ON >/dev/null
# Clean rebuild of the library so that its compiler warnings (skipped decisions) are all seen.
cmake --build "$build" --target clean >/dev/null
cmake --build "$build" -j2 2>&1 | tee "$build/build.log" >/dev/null
grep -E '^[^ ]*lib/[^ ]*: warning: .*(MC/DC|mcdc)' "$build/build.log" | sort -u >"$build/skipped.txt" || true
for f in lib/*.c; do
  clang-19 -std=c11 -Iinclude -Ilib -O0 -fprofile-instr-generate -fcoverage-mapping -fcoverage-mcdc \
           -Xclang -fmcdc-max-conditions=6 -c -o /dev/null "$f" 2>&1 | grep 'warning: unsupported MC/DC' || true
done >"$build/over6.txt"
t_build=$SECONDS
rm -rf "$build/profiles"
mkdir -p "$build/profiles"
LLVM_PROFILE_FILE="$PWD/$build/profiles/%p-%m.profraw" IMCBF_INVARIANCE_RUNS=1000 \
  ctest --test-dir "$build" -L '^(unit|property|invariance|fuzz)$' -j2 --output-on-failure >"$build/ctest.log"
t_test=$SECONDS
llvm-profdata-19 merge -sparse -o "$build/imcbf.profdata" "$build"/profiles/*.profraw
# Every executable that links the library, as llvm-cov objects (the first is the main object).
objs=()
while IFS= read -r exe; do
  if [ ${#objs[@]} -eq 0 ]; then objs+=("$exe"); else objs+=(-object "$exe"); fi
done < <(find "$build" -type f -perm -u+x \( -name 'test_*' -o -name 'fuzz_*_replay' \) | sort)
cov=(-instr-profile="$build/imcbf.profdata" "${objs[@]}")
llvm-cov-19 report "${cov[@]}" --show-mcdc-summary --show-region-summary=false \
  "$PWD/lib" >"$build/report.txt"
llvm-cov-19 show "${cov[@]}" --show-mcdc --format=html --output-dir="$build/html" "$PWD/lib"
# Union over the copies of each decision, the uncovered conditions and their justifications
# (tools/scripts/mcdc-justified.txt), the document and the gate: tools/scripts/mcdc_report.py.
llvm-cov-19 show "${cov[@]}" --show-mcdc "$PWD/lib" >"$build/show.txt"
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ -n "$(git status --porcelain -- lib include test tools/scripts 2>/dev/null)" ]; then commit="$commit (with local changes)"; fi
header="Generated by \`bash tools/scripts/mcdc.sh --doc\` at commit $commit with $(clang-19 --version | head -n 1)
(\`-fcoverage-mcdc\`), from the C tests of labels unit, property, invariance (1,000 runs) and fuzz
(the corpus replays). A condition is shown independent when a pair of executed test vectors
differs in it alone and changes the decision (clang's unique-cause MC/DC; \`&&\` and \`||\`
short-circuit). Header functions (\`lib/*.h\`) count as the union of their copies in every
translation unit. The justification of each uncovered condition is kept in
\`tools/scripts/mcdc-justified.txt\`; \`mcdc.sh --min 95\` (a stage of \`tools/scripts/run-tests.sh\`)
fails below 95% and on any uncovered condition without a justification or stale justification."
cat "$build/report.txt"
gate=()
if [ -n "$min" ]; then gate=(--min "$min"); fi
rc=0
python3 tools/scripts/mcdc_report.py --show "$build/show.txt" --root "$PWD/" \
  --justified tools/scripts/mcdc-justified.txt --missed "$build/missed.txt" --doc "$build/MCDC.md" \
  --header "$header" "${gate[@]}" || rc=$?
if [ "$doc" = 1 ]; then cp "$build/MCDC.md" docs/MCDC.md; echo "wrote docs/MCDC.md"; fi
echo "decisions clang 19 did not instrument: $(wc -l <"$build/skipped.txt") ($build/skipped.txt)"
echo "decisions with more than 6 conditions (measured by clang 19, skipped by clang 18): $(wc -l <"$build/over6.txt") ($build/over6.txt)"
sed 's/^/  /' "$build/over6.txt"
echo "time: apt ${t_apt} s, build $((t_build - t_apt)) s, tests $((t_test - t_build)) s, report $((SECONDS - t_test)) s"
echo "HTML report: $build/html/index.html; uncovered conditions: $build/missed.txt; document: $build/MCDC.md"
exit "$rc"
