#!/usr/bin/env bash
# mcdc.sh: MC/DC (modified condition/decision coverage) of the C library (lib/) by the C tests,
# measured with clang 19 (-fcoverage-mcdc; Debian 12's clang-19 and llvm-19).
#
# Usage: tools/scripts/mcdc.sh
# Installs clang-19, llvm-19 and libclang-rt-19-dev (install-deps.sh mcdc), configures the C
# library, its C tests and the firmware core with clang-19 -O0 -fprofile-instr-generate
# -fcoverage-mapping -fcoverage-mcdc into build/mcdc (no C++ tools), runs the tests that
# execute the library (labels unit, property, invariance, fuzz: the scope of coverage.sh;
# the invariance tests with 1,000 runs, as in the coverage build), merges the raw profiles with
# llvm-profdata-19 and writes, for lib/ only:
#   build/mcdc/report.txt          llvm-cov-19 report --show-mcdc-summary (per file and total)
#   build/mcdc/html/index.html     llvm-cov-19 show --show-mcdc, per line and decision
#   build/mcdc/skipped.txt         decisions clang 19 did not instrument (its compiler warnings;
#                                  clang 19 has no 6-condition limit any more, see below)
#   build/mcdc/over6.txt           decisions with more than 6 conditions (clang 18's limit, which
#                                  the clang 19 defaults of -fmcdc-max-conditions lifted to 32767):
#                                  clang 19 measures them; listed for comparison
# Header files (lib/*.h): their static inline functions are compiled into several translation
# units; llvm-cov report counts each function as its best-covered copy, not the union of copies.
# Exit status: non-zero if the build or a test fails. MC/DC is measured and printed, not gated.
set -euo pipefail
cd "$(dirname "$0")/../.."
SECONDS=0
bash tools/scripts/install-deps.sh mcdc
t_apt=$SECONDS
build=build/mcdc
flags="-O0 -fprofile-instr-generate -fcoverage-mapping -fcoverage-mcdc"
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang-19 -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fprofile-instr-generate" -DIMCBF_BUILD_SIM=OFF >/dev/null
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
cat "$build/report.txt"
echo "decisions clang 19 did not instrument: $(wc -l <"$build/skipped.txt") ($build/skipped.txt)"
echo "decisions with more than 6 conditions (measured by clang 19, skipped by clang 18): $(wc -l <"$build/over6.txt") ($build/over6.txt)"
sed 's/^/  /' "$build/over6.txt"
echo "time: apt ${t_apt} s, build $((t_build - t_apt)) s, tests $((t_test - t_build)) s, report $((SECONDS - t_test)) s"
echo "HTML report: $build/html/index.html"
