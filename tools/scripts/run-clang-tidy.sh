#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run-clang-tidy.sh: the clang-tidy gate (bugprone-*, cert-*, clang-analyzer-*; .clang-tidy) on
# the C library (lib/*.c and the headers of lib/ and include/imcbf/) and the portable firmware
# core (firmware/app/), in the double and in the IMCBF_USE_FLOAT configuration.
#
# Usage: tools/scripts/run-clang-tidy.sh
# Configures two C-only build trees for their compile databases (nothing is compiled):
#   build/tidy-double, build/tidy-float   each with findings.txt, clang-tidy's output
# Before the gate, a planted file (one defect per family) must give a finding of each of
# bugprone, cert and clang-analyzer, so a broken configuration cannot pass silently.
# Disabled checks and NOLINT sites are numbered deviations T1.. in MISRA.md.
# Environment: CLANG_TIDY (default clang-tidy; Debian 12's is clang-tidy 14).
# Exit status: 0 no finding; 1 findings (or a failed self-check); 2 tool error.
set -euo pipefail
cd "$(dirname "$0")/../.."
tidy="${CLANG_TIDY:-clang-tidy}"
config=.clang-tidy
command -v "$tidy" >/dev/null 2>&1 || { echo "run-clang-tidy.sh: $tidy not found" >&2; exit 2; }
[ -f "$config" ] || { echo "run-clang-tidy.sh: $config missing" >&2; exit 2; }
sources=(lib/*.c firmware/app/*.c)
finding_re='^[^ :]+:[0-9]+:[0-9]+: (warning|error): '

# Self-check: one planted defect per family, each must be reported.
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/planted.c" <<'EOF'
#include <stdint.h>
#include <stdlib.h>
double planted_widening(const double *a, uint32_t i, uint32_t n) { return a[i * n]; }
int planted_cert(const char *s) { return atoi(s); }
int planted_analyzer(int x) { int d = 0; return x / d; }
EOF
"$tidy" --config-file="$config" --quiet "$tmp/planted.c" -- -std=c11 >"$tmp/planted.txt" 2>&1 || true
for want in bugprone-implicit-widening-of-multiplication-result cert-err34-c clang-analyzer-core.DivideZero; do
  if ! grep -q "\[$want" "$tmp/planted.txt"; then
    echo "run-clang-tidy.sh: self-check failed, the planted $want defect was not reported:" >&2
    cat "$tmp/planted.txt" >&2
    exit 1
  fi
done

# The gate: both configurations in parallel (one clang-tidy process each).
declare -A pid
for cfg in double float; do
  dir="build/tidy-$cfg"
  float=OFF; [ "$cfg" = float ] && float=ON
  cmake -S . -B "$dir" -DIMCBF_BUILD_SIM=OFF -DIMCBF_BUILD_TESTS=OFF -DIMCBF_BUILD_TOOLS=OFF -DIMCBF_WERROR=ON \
        -DIMCBF_USE_FLOAT="$float" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
  "$tidy" -p "$dir" --config-file="$config" --quiet "${sources[@]}" >"$dir/findings.txt" 2>&1 &
  pid[$cfg]=$!
done
status=0
for cfg in double float; do
  rc=0
  wait "${pid[$cfg]}" || rc=$?
  out="build/tidy-$cfg/findings.txt"
  n=$(grep -cE "$finding_re" "$out" || true)
  echo "clang-tidy ($cfg): ${#sources[@]} files, $n finding(s), exit $rc"
  if [ "$n" -gt 0 ]; then
    grep -oE '\[[A-Za-z0-9.,-]+\]$' "$out" | sort | uniq -c >&2 || true
    grep -E "$finding_re" "$out" >&2
    status=1
  elif [ "$rc" -ne 0 ]; then
    cat "$out" >&2
    status=2
  fi
done
exit "$status"
