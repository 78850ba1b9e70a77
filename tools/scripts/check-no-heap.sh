#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fails if the static library references any heap function (malloc family or free).
set -euo pipefail
lib="${1:?usage: check-no-heap.sh LIB.a}"
nm_tool="${NM:-nm}"
case "$lib" in *arm*) nm_tool=arm-none-eabi-nm ;; esac
# external references: undefined in some member and defined in none
defined=$("$nm_tool" --defined-only "$lib" | awk 'NF==3 {print $3}' | sort -u)
undefined=$("$nm_tool" -u "$lib" | awk 'NF==2 {print $2}' | sort -u | comm -23 - <(printf '%s\n' "$defined"))
bad=$(printf '%s\n' "$undefined" | grep -E '^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|_malloc_r|_free_r|_calloc_r|_realloc_r|sbrk|_sbrk)$' || true)
if [ -n "$bad" ]; then
  echo "heap functions referenced by $lib: $bad" >&2
  exit 1
fi
echo "no heap function referenced by $lib ($(printf '%s\n' "$undefined" | wc -l) undefined symbols: $(printf '%s ' $undefined))"
