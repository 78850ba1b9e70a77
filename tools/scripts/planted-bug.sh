#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The planted bugs must be caught. For each test-only defect, off by default and refused in
# firmware builds:
#   IMCBF_PLANTED_BUG             the prediction over-states the distance to the fence by 0.5 m
#   IMCBF_PLANTED_BUG_TRACK       the tracked fallback does not advance the plan's predicted state
#   IMCBF_PLANTED_BUG_SATURATION  the tube contracts at the full feedback rate where the backup saturates
# the library is built with it in build/planted-bug (one build tree: switching the defect
# rebuilds the library alone, the C++ tools are compiled once), its outputs in
# build/planted-bug/out-<name>. For the first two the script asserts
# that (1) imcbf campaign on the model plant reports violating runs, whose reproducer replays
# exactly, and (2) the invariance fuzzer (clang, libFuzzer) crashes within 60 s from an empty
# corpus. The saturation defect is invisible on the exact model (the tube only matters where the
# plant differs from the model), so it is held to what flies a plant inside the declared bounds:
# (1) the falsifier from the corners of the declared bounds on the truth plant reports a crossing
# whose reproducer replays exactly, (2) the corner population of the truth plant (the first 300
# runs of seed 1, the population of the ctest campaign_truth_corners) reports violating runs whose
# first reproducer replays exactly, (3) the tracked replays of every uncertainty term on the
# truth plant (test_robust_truth terms) find a term outside its tube, and (4) the truth-plant
# invariance fuzzer (fuzz_invariance_truth, the falsifier's parameter space) crashes within 60 s
# from an empty corpus. Exits non-zero if a check misses a bug.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/planted-bug
# configure_with BUG: the build tree with the defect BUG on and the others off
configure_with() {
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DIMCBF_WERROR=ON -DIMCBF_PLANTED_BUG=OFF \
    -DIMCBF_PLANTED_BUG_TRACK=OFF -DIMCBF_PLANTED_BUG_SATURATION=OFF "-D$1=ON" >/dev/null 2>&1
}
# campaign_catches BUG DIR PLANT RUNS [CAMPAIGN OPTIONS...]: imcbf campaign (the build tree's, seed 1,
# outputs in DIR) must report violating runs (exit code 1, checked field by field) whose first reproducer replays
# the violation exactly
campaign_catches() {
  local bug=$1 dir=$2 plant=$3 runs=$4
  shift 4
  rm -rf "$dir/repro-$plant"
  local rc=0
  "$build/tools/imcbf" campaign --plant "$plant" --runs "$runs" --seed 1 --no-progress "$@" --json "$dir/campaign-$plant.json" \
    --reproducers "$dir/repro-$plant" --max-reproducers 1 || rc=$?
  cmake -DRUNS="$runs" -DSEED=1 -DPLANT="$plant" -DVIOLATIONS=some -DJSON="$dir/campaign-$plant.json" -P test/campaign/check_campaign.cmake
  if [ "$rc" -ne 1 ]; then echo "planted bug $bug: campaign ($plant plant) exit code $rc, expected 1" >&2; exit 1; fi
  local repro
  repro=$(ls "$dir/repro-$plant"/*.json | head -n 1)
  rc=0
  "$build/tools/imcbf" sim --replay "$repro" > "$dir/replay-$plant.json" || rc=$?
  if [ "$rc" -ne 1 ] || ! grep -q '"reproduced": true' "$dir/replay-$plant.json"; then
    echo "planted bug $bug: the reproducer $repro did not replay the violation exactly" >&2
    exit 1
  fi
  echo "planted bug $bug: the campaign ($plant plant, $runs runs) caught it; $repro replays exactly"
}
# fuzz_catches BUG TARGET OUT: OUT/TARGET, built with the defect, crashes within 60 s from an empty
# corpus (the target's own options)
fuzz_catches() {
  local bug=$1 target=$2 out=$3
  mkdir -p "$out/empty"
  "$out/$target" -max_total_time=60 -seed=1 $(cat "fuzz/$target.options") -artifact_prefix="$out/" "$out/empty" \
    > "$out/log.txt" 2>&1 || true
  if ! compgen -G "$out/crash-*" >/dev/null; then
    echo "planted bug $bug: $target found no crash in 60 s" >&2
    exit 1
  fi
  echo "planted bug $bug: $target crashed after $(grep -Eo '^#[0-9]+' "$out/log.txt" | tail -n 1 | tr -d '#') inputs"
}
bug=IMCBF_PLANTED_BUG_SATURATION
b=$build/out-$bug
rm -rf "$b"
mkdir -p "$b/falsify"
configure_with "$bug"
cmake --build "$build" -j2 --target imcbf_cli test_robust_truth >/dev/null
rc=0
"$build/tools/imcbf" falsify --plant truth --corners --duration 4 --latency 0.0125 --latency-offset 0.0125 \
  --latency-jitter 0 --evaluations 20 --seed 1 --no-progress --json "$b/falsify/falsify.json" \
  --worst "$b/falsify/worst.json" || rc=$?
if [ "$rc" -ne 1 ]; then echo "planted bug $bug: the corner falsifier exit code $rc, expected 1 (a crossing)" >&2; exit 1; fi
rc=0
"$build/tools/imcbf" sim --replay "$b/falsify/worst.json" > "$b/falsify/replay.json" || rc=$?
if [ "$rc" -ne 1 ] || ! grep -q '"reproduced": true' "$b/falsify/replay.json"; then
  echo "planted bug $bug: the falsifier's worst case did not replay the crossing exactly" >&2
  exit 1
fi
echo "planted bug $bug: the corner falsifier caught it ($(grep -Eo '"min_robustness_m": [-0-9.e]+' "$b/falsify/falsify.json")); its worst case replays exactly"
campaign_catches "$bug" "$b" truth 300 --corners --duration 4 --latency 0.0125 --latency-offset 0.0125 --latency-jitter 0
rc=0
"$build/test/test_robust_truth" terms > "$b/terms.txt" 2>&1 || rc=$?
if [ "$rc" -eq 0 ] || ! grep -q "tracked tube holds).*FAILED" "$b/terms.txt"; then
  echo "planted bug $bug: the tracked replays found every term inside its tube" >&2
  exit 1
fi
echo "planted bug $bug: the tracked replays caught it: $(grep -c 'tracked tube holds).*FAILED' "$b/terms.txt") term(s) outside the tube"
# fuzz_invariance_truth: built in the fuzz stage's clang tree (build/fuzz/cmake: the defect
# switched on there rebuilds the library alone; fuzz/build.sh switches it off again)
OUT="$b/fuzz" FUZZ_CMAKE_DIR=build/fuzz/cmake FUZZ_TARGETS=fuzz_invariance_truth CMAKE_ARGS="-D$bug=ON" \
  bash fuzz/build.sh >/dev/null
fuzz_catches "$bug" fuzz_invariance_truth "$b/fuzz"
for bug in IMCBF_PLANTED_BUG IMCBF_PLANTED_BUG_TRACK; do
b=$build/out-$bug
rm -rf "$b"
mkdir -p "$b"
configure_with "$bug"
cmake --build "$build" -j2 --target imcbf_cli >/dev/null
campaign_catches "$bug" "$b" model 500 --duration 0.5
OUT="$b/fuzz" FUZZ_TARGETS=fuzz_invariance \
  CFLAGS="-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -D$bug" bash fuzz/build.sh >/dev/null
fuzz_catches "$bug" fuzz_invariance "$b/fuzz"
done
