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
for t in ${FUZZ_TARGETS:-$all_targets}; do
  # shellcheck disable=SC2086
  $CC $CFLAGS $ENGINE -std=c11 -D_GNU_SOURCE -Iinclude -Ilib -Itestkit "fuzz/$t.c" "${LIB_SRC[@]}" -lm -o "$OUT/$t"
done
echo "built: $(ls "$OUT")"
