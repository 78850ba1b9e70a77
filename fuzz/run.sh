#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Run every libFuzzer target for SECONDS (default 60) from its committed corpus; new inputs go
# to build/fuzz/corpus-<target>/, crashes to build/fuzz/ (artifact_prefix). Non-zero on a crash.
# A long run is recorded from its log build/fuzz/<target>.log with tools/scripts/evidence.py
# append-fuzz --target <target> --artifacts build/fuzz (docs/EVIDENCE.md).
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
bash fuzz/build.sh >/dev/null
# run_target T: T for SECONDS from its corpora, its summary lines printed; non-zero on a failing
# input or an early stop
run_target() {
  local t="$1" work="build/fuzz/corpus-$1" log="build/fuzz/$1.log" rc=0
  mkdir -p "$work"
  local dict=()
  [ -f "fuzz/$t.dict" ] && dict=(-dict="fuzz/$t.dict")
  # shellcheck disable=SC2046
  "build/fuzz/$t" -max_total_time="$secs" -print_final_stats=1 -artifact_prefix="build/fuzz/$t-" \
    "${dict[@]}" $(cat "fuzz/$t.options" 2>/dev/null || true) "$work" "fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  echo "=== $t for ${secs} s"
  grep -E "stat::number_of_executed_units|stat::peak_rss|ERROR|SUMMARY|Done" "$log" || true
  if compgen -G "build/fuzz/$t-[clot][reio][aam]*-*" >/dev/null; then
    echo "$t: failing input(s): $(compgen -G "build/fuzz/$t-[clot][reio][aam]*-*" | tr '\n' ' ')" >&2
    return 1
  fi
  # a run that stops early without an artifact (a bad option, a missing corpus) fails too
  if [ "$rc" -ne 0 ]; then
    echo "$t: the fuzzer exited $rc (see $log)" >&2
    return 1
  fi
}
# every target of the list IMCBF_FUZZ_TARGETS of fuzz/CMakeLists.txt, JOBS (default 2) at a time:
# each target still runs SECONDS on one core
jobs="${JOBS:-2}"
targets=($(sed -n 's/^set(IMCBF_FUZZ_TARGETS \(.*\))$/\1/p' fuzz/CMakeLists.txt))
[ ${#targets[@]} -gt 0 ] || { echo "fuzz/run.sh: no targets in fuzz/CMakeLists.txt" >&2; exit 1; }
failed=0
for ((i = 0; i < ${#targets[@]}; i += jobs)); do
  pids=()
  for t in "${targets[@]:i:jobs}"; do
    run_target "$t" > "build/fuzz/$t.summary" 2>&1 &
    pids+=($!)
  done
  for j in "${!pids[@]}"; do
    rc=0
    wait "${pids[$j]}" || rc=$?
    cat "build/fuzz/${targets[$((i + j))]}.summary"
    [ "$rc" -eq 0 ] || failed=1
  done
done
exit "$failed"
