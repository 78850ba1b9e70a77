#!/usr/bin/env bash
# run_wp.sh: Frama-C WP proofs of the ACSL contracts in include/imcbf/*.h (Frama-C 25, Why3 1.5,
# Z3 4.8.12 from Debian 12; Alt-Ergo is not packaged there).
#
# Usage: proofs/wp/run_wp.sh [--update]
# Runs WP with -wp-rte (run-time error goals added) on
#   gated:    imcbf_crc8_dvb_s2, imcbf_crc16_xmodem, imcbf_error_message, imcbf_status_message
#             (integer, memory and loop goals: valid reads, assigns, loop invariants, variants)
#   recorded: imcbf_regulation (lambda in [0, 1], lambda = 0 when h_I <= 0), in the float model
#             and in the real model (-wp-model typed+real); these goals do not prove with Z3 today
#             (exp() has no usable value spec, errno assigns): they are listed, not gated.
# Every goal's status (Valid or NotProved: Z3's Unknown/Failed/Timeout vary from run to run) goes to build/proofs/wp/results.txt; proofs/wp/results.txt is the committed
# copy. The run fails if any gated goal is not Valid, or if any goal that the committed copy
# lists as Valid is not Valid now. --update rewrites the committed copy.
# Exit status: 0 pass, 1 fail, 77 frama-c or why3 missing (ctest SKIP).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "${here}/../.." && pwd)"
out="${WP_OUT:-${root}/build/proofs/wp}"
if ! command -v frama-c >/dev/null 2>&1 || ! command -v why3 >/dev/null 2>&1; then
    echo "run_wp.sh: frama-c or why3 not found (Debian: frama-c-base why3 z3); skipping" >&2
    exit 77
fi
mkdir -p "$out"
[ -f "$HOME/.why3.conf" ] || why3 config detect >/dev/null 2>&1
gated=imcbf_crc8_dvb_s2,imcbf_crc16_xmodem,imcbf_error_message,imcbf_status_message
common=(-machdep x86_64 -cpp-extra-args="-Iinclude -Ilib" -wp -wp-prover z3 -wp-par 1)
cd "$root"
start=$(date +%s)
frama-c "${common[@]}" lib/imcbf_protocol.c lib/imcbf_error.c -wp-rte -wp-fct "$gated" -wp-timeout 10 \
    >"$out/gated.log" 2>&1
frama-c "${common[@]}" lib/imcbf_engine.c -wp-fct imcbf_regulation -wp-timeout 2 >"$out/regulation_float.log" 2>&1
frama-c "${common[@]}" lib/imcbf_engine.c -wp-fct imcbf_regulation -wp-model typed+real -wp-timeout 2 \
    >"$out/regulation_real.log" 2>&1
secs=$(( $(date +%s) - start ))
# "goal status" per line, prover timings stripped, sorted: a change of status shows in a diff
cat "$out/gated.log" "$out/regulation_float.log" "$out/regulation_real.log" |
    sed -n 's/^\[wp\] \[[^]]*\] Goal \([A-Za-z0-9_]*\) : \([A-Za-z]*\).*/\1 \2/p' |
    sed 's/ \(Unknown\|Failed\|Timeout\)$/ NotProved/' | sort -u >"$out/results.txt"
echo "WP goals proved / total, per function (${secs}s):"
for f in imcbf_crc8_dvb_s2 imcbf_crc16_xmodem imcbf_error_message imcbf_status_message; do
    t=$(grep -c "^typed_${f}_" "$out/results.txt" || true); v=$(grep -c "^typed_${f}_.* Valid$" "$out/results.txt" || true)
    echo "  $f (float model, gated): $v / $t"
done
for m in typed typed_real; do
    t=$(grep -c "^${m}_imcbf_regulation_" "$out/results.txt" || true); v=$(grep -c "^${m}_imcbf_regulation_.* Valid$" "$out/results.txt" || true)
    echo "  imcbf_regulation ($([ $m = typed ] && echo float || echo real) model, recorded): $v / $t"
done
if [ "${1:-}" = "--update" ]; then cp "$out/results.txt" "$here/results.txt"; echo "updated $here/results.txt"; fi
status=0
IFS=, read -r -a fns <<<"$gated"
for f in "${fns[@]}"; do
    if [ "$(grep -c "^typed_${f}_" "$out/results.txt" || true)" -eq 0 ]; then echo "FAIL: no goal for $f"; status=1; fi
    if grep "^typed_${f}_" "$out/results.txt" | grep -v " Valid$"; then echo "FAIL: gated goals of $f not proved"; status=1; fi
done
while read -r goal st; do
    [ "$st" = Valid ] || continue
    grep -qx "$goal Valid" "$out/results.txt" || { echo "FAIL: $goal was Valid (proofs/wp/results.txt), is not now"; status=1; }
done <"$here/results.txt"
exit "$status"
