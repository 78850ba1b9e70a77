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
# every target of the list IMCBF_FUZZ_TARGETS of fuzz/CMakeLists.txt
for t in $(sed -n 's/^set(IMCBF_FUZZ_TARGETS \(.*\))$/\1/p' fuzz/CMakeLists.txt); do
  work="build/fuzz/corpus-$t"
  mkdir -p "$work"
  dict=()
  [ -f "fuzz/$t.dict" ] && dict=(-dict="fuzz/$t.dict")
  echo "=== $t for ${secs} s"
  log="build/fuzz/$t.log"
  rc=0
  "build/fuzz/$t" -max_total_time="$secs" -print_final_stats=1 -artifact_prefix="build/fuzz/$t-" \
    "${dict[@]}" $(cat "fuzz/$t.options" 2>/dev/null || true) "$work" "fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  grep -E "stat::number_of_executed_units|stat::peak_rss|ERROR|SUMMARY|Done" "$log" || true
  if compgen -G "build/fuzz/$t-[clot][reio][aam]*-*" >/dev/null; then
    echo "$t: failing input(s): $(compgen -G "build/fuzz/$t-[clot][reio][aam]*-*" | tr '\n' ' ')" >&2
    exit 1
  fi
  # a run that stops early without an artifact (a bad option, a missing corpus) fails too
  if [ "$rc" -ne 0 ]; then
    echo "$t: the fuzzer exited $rc (see $log)" >&2
    exit 1
  fi
done
