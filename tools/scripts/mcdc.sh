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
#   build/mcdc/missed.txt          every condition not shown independent, with its source line;
#                                  the union figures (below) go to the output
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
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang-19 -DCMAKE_CXX_COMPILER=clang++-19 -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="$flags" \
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
# Union over the copies of each decision (a header's static inline functions have one copy per
# translation unit): a condition counts as shown independent if it is in any copy. Also lists
# every condition not shown independent, marking loop guards against a compile-time capacity
# (`i < IMCBF_MAX_...`: their false outcome cannot be reached, see coverage.sh).
llvm-cov-19 show "${cov[@]}" --show-mcdc "$PWD/lib" >"$build/show.txt"
python3 - "$build/show.txt" "$PWD/" >"$build/missed.txt" <<'PY'
import re, sys
show, root = sys.argv[1], sys.argv[2]
dec, cur, lines = {}, None, {}
for s in open(show, encoding='utf-8', errors='replace'):
    if s.startswith('/') and s.rstrip().endswith(':'):
        cur = s.rstrip()[:-1].replace(root, '')
        continue
    m = re.search(r'MC/DC Decision Region \((\d+):(\d+)\) to', s)
    if m:
        key = (cur, int(m.group(1)), int(m.group(2)))
        d = dec.setdefault(key, {'n': 0, 'cov': set(), 'pos': {}})
        continue
    m = re.search(r'Number of Conditions: (\d+)', s)
    if m:
        d['n'] = int(m.group(1))
    m = re.search(r'Condition C(\d+) --> \((\d+):(\d+)\)', s)
    if m:
        d['pos'][int(m.group(1))] = (int(m.group(2)), int(m.group(3)))
    m = re.search(r'C(\d+)-Pair: covered', s)
    if m:
        d['cov'].add(int(m.group(1)))
def text(f, l):
    if f not in lines:
        lines[f] = open(root + f, encoding='utf-8').read().split('\n')
    return lines[f][l - 1]
per, guard = {}, 0
for (f, l, c), d in sorted(dec.items()):
    t = per.setdefault(f, [0, 0])
    t[0] += d['n']; t[1] += len(d['cov'])
    for k in range(1, d['n'] + 1):
        if k in d['cov']:
            continue
        cl, cc = d['pos'].get(k, (l, c))
        cond = text(f, cl)[cc - 1:].lstrip('(')
        g = re.match(r'\w+ < [A-Z][A-Z0-9_]*\)', cond) is not None
        guard += 1 if g else 0
        print(f'{f}:{cl}:{cc}: C{k} of {d["n"]}{" (capacity guard)" if g else ""}: {text(f, cl).strip()}')
tot = [sum(v[0] for v in per.values()), sum(v[1] for v in per.values())]
print('MC/DC, union over copies: file conditions covered %', file=sys.stderr)
for f, (n, k) in sorted(per.items()):
    print(f'  {f:28s} {n:4d} {k:4d} {100.0 * k / n:7.2f}', file=sys.stderr)
print(f'  {"TOTAL":28s} {tot[0]:4d} {tot[1]:4d} {100.0 * tot[1] / tot[0]:7.2f}', file=sys.stderr)
print(f'conditions not shown independent: {tot[0] - tot[1]}, of which {guard} capacity guards', file=sys.stderr)
PY
cat "$build/report.txt"
echo "decisions clang 19 did not instrument: $(wc -l <"$build/skipped.txt") ($build/skipped.txt)"
echo "decisions with more than 6 conditions (measured by clang 19, skipped by clang 18): $(wc -l <"$build/over6.txt") ($build/over6.txt)"
sed 's/^/  /' "$build/over6.txt"
echo "time: apt ${t_apt} s, build $((t_build - t_apt)) s, tests $((t_test - t_build)) s, report $((SECONDS - t_test)) s"
echo "HTML report: $build/html/index.html"
