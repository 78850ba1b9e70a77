#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The benchmark (BENCHMARKS.md): host ns per filter step (double and float builds), Cortex-M7
# instructions per step on QEMU mps2-an500 with -icount shift=0 (double and float images) and
# Cortex-M4F instructions per step on QEMU mps2-an386 (float image), the h_I accuracy of each
# configuration (`imcbf accuracy`), workspace, stack high-water mark and flash on both cores, the
# ratio of the paper's measured cost to ours, and where the default step's instructions go. Prints
# a table and writes JSON. Then the instruction budget: every median of the ceiling file
# (tools/bench/budget.json) at or below its ceiling on the M7 (double) and the M4F (float), or the
# script fails naming the configuration, the board, the median and the ceiling
# (tools/bench/check_budget.py); and how the cost grows with the fence's constraints and the
# horizon (tools/bench/scaling.py; FILE's name with -scaling.json); the full form also the
# everything-on period's instructions by phase (tools/bench/phases.py; -phases.json).
#
# Usage: run-bench.sh [--json FILE] [--short]
#   --short  CI form: few states for the host and accuracy figures (checks that every figure is
#            produced, not their values); the QEMU counts on the ceiling file's 1,000 states all the
#            same (seconds), so the budget is the same gate in both forms.
set -euo pipefail
cd "$(dirname "$0")/../.."
json=out/bench.json
short=0
while [ $# -gt 0 ]; do
  case "$1" in
    --json) [ $# -ge 2 ] || { echo "run-bench.sh: --json needs a file" >&2; exit 2; }; json="$2"; shift 2 ;;
    --short) short=1; shift ;;
    *) echo "usage: run-bench.sh [--json FILE] [--short]" >&2; exit 2 ;;
  esac
done
# the QEMU counts: the ceiling file's number of states in both forms (exact counts, a few seconds)
m7_states=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["states"])' tools/bench/budget.json)
if [ "$short" = 1 ]; then states=50; acc_states=20; repeat=2; scaling_states=100; else states=2000; acc_states=1000; repeat=5; scaling_states=1000; fi
bash tools/scripts/install-deps.sh test
command -v qemu-system-arm >/dev/null || { echo "run-bench.sh: qemu-system-arm not found (Debian: qemu-system-arm)" >&2; exit 1; }
jobs=2
work=build/bench
mkdir -p "$work" "$(dirname "$json")"
for preset in default float qemu-m7 qemu-m7-float qemu-m4f; do
  echo "=== bench: build ${preset}"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs" >/dev/null
done
qemu_run() {  # machine image samples config|"" [qemu options...] > output
  local machine="$1" image="$2" samples="$3" config="$4"
  shift 4
  qemu-system-arm -M "$machine" -nographic -monitor none -serial none -icount shift=0,sleep=off -kernel "$image" \
    -semihosting-config enable=on,target=native,arg=bench,arg="$samples"${config:+,arg=$config} "$@"
}
for prec in double float; do
  if [ "$prec" = double ]; then host=build/default; m7=build/qemu-m7; else host=build/float; m7=build/qemu-m7-float; fi
  echo "=== bench: host ns per step (${prec})"
  "$host/tools/imcbf_bench_host" --states "$states" --repeat "$repeat" --json "$work/host-$prec.json"
  echo "=== bench: Cortex-M7 instructions per step on QEMU (${prec}, ${m7_states} states per configuration)"
  qemu_run mps2-an500 "$m7/firmware/qemu-m7/imcbf_qemu_bench.elf" "$m7_states" "" > "$work/qemu-$prec.txt"
  echo "=== bench: h_I accuracy (${prec}, ${acc_states} states of the standard set)"
  "$host/tools/imcbf" accuracy --states "$acc_states" --json "$work/accuracy-$prec.json" >/dev/null
done
echo "=== bench: Cortex-M4F instructions per step on QEMU mps2-an386 (float, ${m7_states} states per configuration)"
qemu_run mps2-an386 build/qemu-m4f/firmware/qemu-m7/imcbf_qemu_bench.elf "$m7_states" "" > "$work/qemu-m4f.txt"
echo "=== bench: per-function breakdown of the default step (QEMU exec trace, 3 steps minus 1 step)"
elf=build/qemu-m7/firmware/qemu-m7/imcbf_qemu_bench.elf
qemu_run mps2-an500 "$elf" 3 0 -d in_asm,exec,nochain -D "$work/trace3.log" >/dev/null
qemu_run mps2-an500 "$elf" 1 0 -d in_asm,exec,nochain -D "$work/trace1.log" >/dev/null
check=()
[ "$short" = 1 ] && check=(--check)
/usr/bin/python3 tools/bench/report.py \
  --host-double "$work/host-double.json" --qemu-double "$work/qemu-double.txt" \
  --map-double build/qemu-m7/firmware/qemu-m7/imcbf_qemu_bench.map --accuracy-double "$work/accuracy-double.json" \
  --host-float "$work/host-float.json" --qemu-float "$work/qemu-float.txt" \
  --map-float build/qemu-m7-float/firmware/qemu-m7/imcbf_qemu_bench.map --accuracy-float "$work/accuracy-float.json" \
  --qemu-m4f "$work/qemu-m4f.txt" --map-m4f build/qemu-m4f/firmware/qemu-m7/imcbf_qemu_bench.map \
  --trace "$work/trace3.log" --trace-base "$work/trace1.log" --trace-steps 2 --json "$json" "${check[@]}"
rm -f "$work/trace3.log" "$work/trace1.log"
echo "wrote $json"
echo "=== bench: instruction budget (tools/bench/budget.json): every median at or below its ceiling"
/usr/bin/python3 tools/bench/check_budget.py --ceilings tools/bench/budget.json \
  --qemu m7-double="$work/qemu-double.txt" --qemu m4f-float="$work/qemu-m4f.txt"
echo "=== bench: how the cost grows with the fence's constraints and the horizon (everything on, ${scaling_states} states per point)"
scaling_wide=()
# the full form also measures a scratch copy with the fence capacities raised to 64 (32 and 64 constraints)
[ "$short" = 0 ] && scaling_wide=(--capacity 64 --jobs "$jobs")
/usr/bin/python3 tools/bench/scaling.py --states "$scaling_states" "${scaling_wide[@]}" --json "${json%.json}-scaling.json"
if [ "$short" = 0 ]; then
  echo "=== bench: where the everything-on control period's instructions go, by phase (QEMU exec trace and DWARF lines, M7 double and M4F float)"
  /usr/bin/python3 tools/bench/phases.py --jobs "$jobs" --json "${json%.json}-phases.json"
fi
