#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Build the libFuzzer targets (OSS-Fuzz/ClusterFuzzLite style: honours CC, CFLAGS and
# LIB_FUZZING_ENGINE when set, defaults to clang with ASan+UBSan). Output: $OUT (default
# build/fuzz/).
set -euo pipefail
cd "$(dirname "$0")/.."
CC="${CC:-clang}"
OUT="${OUT:-build/fuzz}"
ENGINE="${LIB_FUZZING_ENGINE:--fsanitize=fuzzer}"
CFLAGS="${CFLAGS:--O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all}"
mkdir -p "$OUT"
LIB_SRC=(lib/*.c testkit/closedloop.c testkit/imcbf_vn_encode.c)
# the targets: FUZZ_TARGETS, or the list IMCBF_FUZZ_TARGETS of fuzz/CMakeLists.txt
all_targets=$(sed -n 's/^set(IMCBF_FUZZ_TARGETS \(.*\))$/\1/p' fuzz/CMakeLists.txt)
cxx_targets=()
for t in ${FUZZ_TARGETS:-$all_targets}; do
  if [ -f "fuzz/$t.cpp" ]; then cxx_targets+=("$t"); continue; fi
  # shellcheck disable=SC2086
  $CC $CFLAGS $ENGINE -std=c11 -D_GNU_SOURCE -Iinclude -Ilib -Itestkit "fuzz/$t.c" "${LIB_SRC[@]}" -lm -o "$OUT/$t"
done
# the C++ targets (the truth plant of tools/): a clang build of the project with the same
# sanitizers and libFuzzer's coverage instrumentation (IMCBF_LIBFUZZER), in FUZZ_CMAKE_DIR
# (default $OUT/cmake); its binaries copied to $OUT. Every planted bug is off unless CMAKE_ARGS
# turns one on (tools/scripts/planted-bug.sh), so a reused build tree never keeps one.
if [ ${#cxx_targets[@]} -gt 0 ]; then
  CXX="${CXX:-clang++}"
  cmake_dir="${FUZZ_CMAKE_DIR:-$OUT/cmake}"
  mkdir -p "$(dirname "$cmake_dir")"
  # shellcheck disable=SC2086
  cmake -S . -B "$cmake_dir" -DCMAKE_BUILD_TYPE=None "-DCMAKE_C_COMPILER=$CC" "-DCMAKE_CXX_COMPILER=$CXX" \
    "-DCMAKE_C_FLAGS=$CFLAGS -fsanitize=fuzzer-no-link" "-DCMAKE_CXX_FLAGS=$CFLAGS -fsanitize=fuzzer-no-link" \
    -DIMCBF_LIBFUZZER=ON -DIMCBF_WERROR=ON -DIMCBF_BUILD_PYTHON=OFF -DIMCBF_BUILD_DOCS=OFF \
    -DIMCBF_PLANTED_BUG=OFF -DIMCBF_PLANTED_BUG_TRACK=OFF -DIMCBF_PLANTED_BUG_SATURATION=OFF ${CMAKE_ARGS:-} \
    > "$cmake_dir-configure.log" 2>&1 || { cat "$cmake_dir-configure.log" >&2; exit 1; }
  cmake --build "$cmake_dir" -j"${JOBS:-2}" --target "${cxx_targets[@]}" >/dev/null
  for t in "${cxx_targets[@]}"; do cp "$cmake_dir/fuzz/$t" "$OUT/$t"; done
fi
echo "built: $(ls "$OUT")"
