#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole test suite: double, float and ASan+UBSan builds under ctest, the Cortex-M7 cross
# build with zero warnings, the heap check, 60 s of each fuzz target, the planted-bug check, the
# MISRA check, the coverage gates and the MC/DC gate (tools/scripts/mcdc.sh --min 95); the Frama-C
# Eva and WP gates run in the default preset's ctest (label proofs). Exits non-zero on any failure.
# Firmware: the QEMU images of the Cortex-M7 and the Cortex-M4F (their host comparisons are the
# ctest tests qemu and qemu_m4f) and the Teensy 4.1 image.
# The benchmark in its short form (tools/bench/run-bench.sh --short), with the instruction budget
# (tools/bench/budget.json): a median above its ceiling fails it.
# The clang-tidy gate (tools/scripts/run-clang-tidy.sh, .clang-tidy; deviations T1.. in MISRA.md).
# The Python bindings' pytest suite and example (python/).
set -euo pipefail
cd "$(dirname "$0")/../.."
# A missing Frama-C, why3 prover, Arb, QEMU image or cross compiler fails its test here instead of
# being skipped (cmake/skip_or_fail.cmake, proofs/*/run_*.sh): this command is the CI gate.
export CI=true
bash tools/scripts/install-deps.sh test
jobs=2
# qemu-m7: the QEMU mps2-an500 images (Cortex-M7, double; compared by the ctest test qemu of the
# default build); qemu-m4f: the mps2-an386 images (Cortex-M4F, float; ctest qemu_m4f of the float
# build; the build fails if a double-precision helper is reachable from the filter step)
for preset in qemu-m7 qemu-m4f; do
  echo "=== ${preset}: cross build of the QEMU firmware images, warnings are errors"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs" 2>&1 | tee "build/${preset}.log" >/dev/null
  if grep -qi "warning" "build/${preset}.log"; then
    echo "${preset} build printed warnings" >&2
    exit 1
  fi
done
echo "=== teensy41: the Teensy 4.1 firmware image (.hex for teensy_loader_cli), warnings are errors; flash and RAM use (its vector table and its null-pointer trap are checked by the ctest tests teensy41_vectors and teensy41_null_trap)"
cmake --preset teensy41 >/dev/null
cmake --build --preset teensy41 -j"$jobs" 2>&1 | tee build/teensy41.log >/dev/null
if grep -qi "warning" build/teensy41.log; then
  echo "teensy41 build printed warnings" >&2
  exit 1
fi
grep "Teensy 4.1 image:" build/teensy41.log
for preset in default float asan; do
  echo "=== ${preset}: configure, build, ctest"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs" >/dev/null
  # the asan preset builds the C library, its C tests and the firmware core (no C++ host tools);
  # the float and asan presets skip label "slow" (the NLopt braking optima, the truth-plant replays
  # and the CI campaigns: the default preset runs them), except that the float build, the one the
  # Cortex-M4F flies, runs the slow scenario (braking included) and truth-replay gates too
  if [ "$preset" = default ]; then
    ctest --preset "$preset"
  else
    ctest --preset "$preset" -LE slow
    if [ "$preset" = float ]; then ctest --preset float -L slow -R '^(scenario_|robust_truth_)' --no-tests=error; fi
  fi
done
echo "=== python: the bindings' pytest suite and the paper-horizontal example on the shared library of the default build"
# run directly as well as in ctest (label python): a missing pytest or a suite that collects
# nothing (pytest exit code 5) fails this stage
IMCBF_LIBRARY=build/default/python/libimcbf_shared.so PYTHONPATH=python PYTHONDONTWRITEBYTECODE=1 \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests
IMCBF_LIBRARY=build/default/python/libimcbf_shared.so PYTHONPATH=python PYTHONDONTWRITEBYTECODE=1 \
  /usr/bin/python3 python/examples/paper_horizontal.py --latency
echo "=== qemu: host vs QEMU on the recorded stream (ctest qemu of the default build, Cortex-M7; qemu_m4f of the float build, Cortex-M4F)"
cat build/default/firmware/qemu-compare.txt build/float/firmware/qemu-compare.txt
echo "=== benchmark, short form (BENCHMARKS.md): every figure is produced, and the instruction budget: every median of tools/bench/budget.json at or below its ceiling (M7 double, M4F float)"
bash tools/bench/run-bench.sh --short --json build/bench-short.json
echo "=== arm-m7: cross build of libimcbf.a and libimcbf_protocol.a with arm-none-eabi-gcc, warnings are errors"
cmake --preset arm-m7 >/dev/null
cmake --build --preset arm-m7 -j"$jobs" 2>&1 | tee build/arm-m7.log >/dev/null
if grep -qi "warning" build/arm-m7.log; then
  echo "arm-m7 build printed warnings" >&2
  exit 1
fi
arm-none-eabi-size -t build/arm-m7/libimcbf.a | tail -n 1
arm-none-eabi-size -t build/arm-m7/libimcbf_protocol.a | tail -n 1
echo "=== no heap in the C library"
bash tools/scripts/check-no-heap.sh build/arm-m7/libimcbf.a
bash tools/scripts/check-no-heap.sh build/arm-m7/libimcbf_protocol.a
bash tools/scripts/check-no-heap.sh build/teensy41/firmware/libimcbf_app.a
echo "=== libFuzzer: every target for 60 s (clang, ASan+UBSan, FE_INVALID and FE_DIVBYZERO trapped)"
bash fuzz/run.sh 60
echo "=== planted bug (IMCBF_PLANTED_BUG): the campaign and the invariance fuzzer must catch it"
bash tools/scripts/planted-bug.sh
echo "=== MISRA-C:2012 check (cppcheck misra addon, deviations in MISRA.md)"
bash tools/misra/run_misra.sh
echo "=== clang-tidy: bugprone, cert, clang-analyzer on lib/ and firmware/app/, double and float, any finding fails (deviations T1-T3 in MISRA.md)"
bash tools/scripts/run-clang-tidy.sh
echo "=== coverage of lib/ by the C tests: gcovr, 100% lines, >= 95% branches (tools/scripts/coverage.sh)"
bash tools/scripts/coverage.sh
echo "=== MC/DC of lib/ by the C tests: clang 19, >= 95%, every uncovered condition justified (tools/scripts/mcdc.sh, docs/MCDC.md)"
bash tools/scripts/mcdc.sh --min 95
echo "all test stages passed"
