#!/usr/bin/env bash
# The whole test suite: double, float and ASan+UBSan builds under ctest, the Cortex-M7 cross
# build with zero warnings, the heap check, 60 s of each fuzz target, the MISRA check and the
# coverage gates; the Frama-C Eva gates run in the default preset's ctest (label proofs).
# Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh test
jobs=2
for preset in default float asan; do
  echo "=== ${preset}: configure, build, ctest"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs" >/dev/null
  # under ASan+UBSan the NLopt braking optimum takes minutes per scenario: skip label "slow"
  if [ "$preset" = asan ]; then ctest --preset "$preset" -LE slow; else ctest --preset "$preset"; fi
done
echo "=== arm-m7: cross build of libimcbf.a with arm-none-eabi-gcc, warnings are errors"
cmake --preset arm-m7 >/dev/null
cmake --build --preset arm-m7 -j"$jobs" 2>&1 | tee build/arm-m7.log >/dev/null
if grep -qi "warning" build/arm-m7.log; then
  echo "arm-m7 build printed warnings" >&2
  exit 1
fi
arm-none-eabi-size -t build/arm-m7/libimcbf.a | tail -n 1
echo "=== no heap in the C library"
bash tools/scripts/check-no-heap.sh build/arm-m7/libimcbf.a
echo "=== libFuzzer: every target for 60 s (clang, ASan+UBSan, FE_INVALID and FE_DIVBYZERO trapped)"
bash fuzz/run.sh 60
echo "=== MISRA-C:2012 check (cppcheck misra addon, deviations in MISRA.md)"
bash tools/misra/run_misra.sh
echo "=== coverage of lib/ by the C tests: gcovr, 100% lines, >= 95% branches (tools/scripts/coverage.sh)"
bash tools/scripts/coverage.sh
echo "all test stages passed"
