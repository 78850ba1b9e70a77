#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run_wp.sh: Frama-C WP proofs of the ACSL contracts in include/imcbf/*.h and of the filter step's
# input functions (Frama-C 25, Why3 1.5, Z3 4.8.12, CVC4 1.8 from Debian 12; Alt-Ergo is not packaged there).
#
# Usage: proofs/wp/run_wp.sh [--update | --broken | --step]
# Runs WP with -wp-rte (run-time error goals added) on
#   gated:    imcbf_crc8_dvb_s2, imcbf_crc16_xmodem, imcbf_error_message, imcbf_status_message
#             (integer, memory and loop goals: valid reads, assigns, loop invariants, variants)
#   gated:    imcbf_regulation in the real model (-wp-model typed+real, -wp-rte): lambda in [0, 1],
#             lambda = 0 when h_I <= 0, lambda = 1 (pass-through) when exp(-arg) < tol, assigns,
#             the domain of imcbf_exp_neg; uses the contracts of imcbf_exp_neg (libm assumption)
#             and imcbf_is_finite (IEEE-754 assumption), proofs/theory.md section 6
#   recorded: imcbf_regulation in the float model (WP's default): the clauses that Z3 does not
#             prove there (it runs out of memory in the floating-point theory) are listed, not gated.
#   gated:    the filter step's input functions in the real model, with CVC4 (Z3 alone
#             times out on their heap goals): imcbf_blend (lib/imcbf_engine.h: u = lambda u_des +
#             (1 - lambda) u_backup; pass-through at lambda = 1, full backup at lambda = 0, u
#             between the two, assigns, loop invariants and variant, valid accesses) and
#             imcbf_clamp_box (lib/imcbf_engine.h: the clamp into U, a box, of every model: output
#             in the box, each value min(max(u, lo), hi), an input in the box passes unchanged,
#             assigns, loop invariants and variant, valid accesses)
#   gated:    the shared step itself, real model (lib/imcbf_engine.c): imcbf_engine_step (out
#             written and in U, diag.error = the return value, status and return agreeing,
#             passive means out = the pilot input clamped into U, a rejected state not read into
#             the output, exact assigns), its mode decisions step_certified and step_paper, the
#             admission (entry_error, accept_input), the plan functions and the copies, all with
#             -wp-rte; the model operations are called through imcbf_model_ops_t with `calls`
#             annotations and proved against their contracts (lib/imcbf_model_ops.h), which are
#             assumed here (-rte-no-pointer-call: the call-point goals prove each pointer is one
#             of the two models' operations, which WP 25's missing \valid_function cannot state)
# imcbf_min, imcbf_max and imcbf_clamp are inlined (-inline-calls): they carry no contract.
# Every goal's status (Valid or NotProved: Z3's Unknown/Failed/Timeout vary from run to run) goes to build/proofs/wp/results.txt; proofs/wp/results.txt is the committed
# copy. The run fails if any gated goal is not Valid, if a gated run's own "Proved goals: P / T"
# has P < T, if a gated function has no run-time-error goal (-wp-rte dropped), or if any goal that
# the committed copy lists as Valid is not Valid now. --update rewrites the committed copy.
# --broken: the gate-closes check. WP on imcbf_crc8_dvb_s2 built with -DIMCBF_PROOF_BROKEN_WP
# (the byte loop runs to i <= len: one read past the buffer); succeeds only if WP ran and reports
# exactly the goal that this bug breaks, typed_imcbf_crc8_dvb_s2_assert_rte_mem_access, NotProved.
# Exit status: 0 pass, 1 a gated goal is not proved (with --broken: the broken goal proved),
# 2 usage, 3 frama-c failed or produced no goals (crash, parse error, prover missing),
# 77 frama-c, why3, Z3 or CVC4 missing (ctest SKIP); under CI=true (as run-tests.sh sets it) a
# missing tool is a failure instead: exit 1.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "${here}/../.." && pwd)"
out="${WP_OUT:-${root}/build/proofs/wp}"
mode="${1:-}"
case "$mode" in ""|--update|--broken|--step) ;; *) echo "usage: run_wp.sh [--update | --broken | --step]" >&2; exit 2 ;; esac
# missing <what>: skip (77) with a message, or fail under CI=true
missing() {
    if [ "${CI:-}" = true ]; then echo "run_wp.sh: FAIL: $1 (CI=true: a missing prover fails the gate)" >&2; exit 1; fi
    echo "run_wp.sh: SKIPPED: $1" >&2
    exit 77
}
if ! command -v frama-c >/dev/null 2>&1 || ! command -v why3 >/dev/null 2>&1; then
    missing "frama-c or why3 not found (Debian: frama-c-base why3 z3 cvc4)"
fi
mkdir -p "$out"
[ -f "$HOME/.why3.conf" ] || why3 config detect >/dev/null 2>&1 || true
# a configuration written before z3 or cvc4 was installed: detect again
provers=$(why3 config list-provers 2>/dev/null || true)
if command -v z3 >/dev/null 2>&1 && command -v cvc4 >/dev/null 2>&1 &&
   ! { grep -q '^Z3 ' <<<"$provers" && grep -q '^CVC4 ' <<<"$provers"; }; then
    why3 config detect >/dev/null 2>&1 || true
fi
for p in Z3 CVC4; do
    if ! why3 config list-provers 2>/dev/null | grep -q "^$p "; then
        missing "why3 knows no $p prover (Debian: z3 cvc4, then why3 config detect)"
    fi
done
gated=imcbf_crc8_dvb_s2,imcbf_crc16_xmodem,imcbf_error_message,imcbf_status_message
common=(-machdep x86_64 -cpp-extra-args="-Iinclude -Ilib" -wp -wp-par 1)
step_fns=imcbf_blend,imcbf_clamp_box,entry_error,accept_input,copy_inputs,copy_states,imcbf_decide_status,imcbf_diag_clear,imcbf_plan_scratch,imcbf_plan_commit,imcbf_plan_input,imcbf_plan_advance,active_half_start,segment_offset
cd "$root"
# run_fc <log> <frama-c args...>: exit 3 if frama-c fails or WP scheduled no goal
run_fc() {
    local log="$1"; shift
    if ! frama-c "$@" >"$log" 2>&1; then echo "FAIL: frama-c exited non-zero (see $log)"; exit 3; fi
    grep -q '^\[wp\] Proved goals: *[0-9]* / [1-9]' "$log" || { echo "FAIL: WP proved nothing / no goal (see $log)"; exit 3; }
}
if [ "$mode" = --step ]; then
    # the contract of the shared step and of its two mode decisions: recorded, not gated (about
    # 20 minutes of CPU on the development machine, and goals the provers do not close,
    # proofs/wp/README.md); rewrites proofs/wp/step_results.txt
    start=$(date +%s)
    run_fc "$out/step_contract.log" "${common[@]/-Iinclude/-DIMCBF_PROOF_WP -Iinclude}" lib/imcbf_engine.c \
        -inline-calls imcbf_min,imcbf_max,imcbf_clamp,imcbf_count_cap,imcbf_check_times -wp-init-const \
        -wp-prover cvc4,z3 -wp-rte -rte-no-pointer-call -warn-special-float none \
        -wp-fct imcbf_engine_step,step_certified,step_paper -wp-model typed+real -wp-timeout 10
    sed -n -e 's/^\[wp\] \[[^]]*\] Goal \([A-Za-z0-9_]*\) : \([A-Za-z]*\).*/\1 \2/p' \
           -e 's/^\[wp\] \[\(Failed\|Unknown\|Timeout\)\] Goal \([A-Za-z0-9_]*\)$/\2 \1/p' "$out/step_contract.log" |
        sed 's/ \(Unknown\|Failed\|Timeout\)$/ NotProved/' | sort -u >"$here/step_results.txt"
    for f in imcbf_engine_step step_certified step_paper; do
        t=$(grep -c "^typed_real_${f}_" "$here/step_results.txt" || true); v=$(grep -c "^typed_real_${f}_.* Valid$" "$here/step_results.txt" || true)
        echo "  $f (real model, recorded): $v / $t"
    done
    echo "wp step contract ($(( $(date +%s) - start ))s): $(grep -c " Valid$" "$here/step_results.txt") / $(wc -l <"$here/step_results.txt") goals proved; wrote $here/step_results.txt"
    exit 0
fi
if [ "$mode" = --broken ]; then
    goal=typed_imcbf_crc8_dvb_s2_assert_rte_mem_access
    start=$(date +%s)
    run_fc "$out/broken.log" "${common[@]/-Iinclude/-DIMCBF_PROOF_BROKEN_WP -Iinclude}" lib/imcbf_crsf.c \
        -wp-prover z3 -wp-rte -wp-fct imcbf_crc8_dvb_s2 -wp-timeout 10
    st=$(sed -n "s/^\[wp\] \[[^]]*\] Goal ${goal} : \([A-Za-z]*\).*/\1/p" "$out/broken.log" | head -n 1)
    echo "wp broken variant ($(( $(date +%s) - start ))s): $goal ${st:-absent}"
    case "$st" in
        Unknown|Failed|Timeout) echo "ok   the broken variant is caught"; exit 0 ;;
        "") echo "FAIL: goal $goal not generated (see $out/broken.log)"; exit 3 ;;
        *) echo "FAIL: the broken variant proves $goal: the gate cannot close"; exit 1 ;;
    esac
fi
start=$(date +%s)
# the gated runs name a second prover, tried on a goal only when the first does not prove it: Z3
# alone takes ~11 s on imcbf_error_message's ensures and fails it on a loaded machine, CVC4 0.2 s
run_fc "$out/gated.log" "${common[@]}" lib/imcbf_crsf.c lib/imcbf_vn.c lib/imcbf_error.c -wp-prover z3,cvc4 -wp-rte -wp-fct "$gated" -wp-timeout 30
inl=(-inline-calls imcbf_min,imcbf_max,imcbf_clamp)
run_fc "$out/regulation_float.log" "${common[@]}" lib/imcbf_regulation.c "${inl[@]}" -wp-prover z3 -wp-fct imcbf_regulation -wp-timeout 2
run_fc "$out/regulation_real.log" "${common[@]}" lib/imcbf_regulation.c "${inl[@]}" -wp-prover z3,cvc4 -wp-rte -wp-fct imcbf_regulation -wp-model typed+real -wp-timeout 5
# the step functions' annotations are compiled in with -DIMCBF_PROOF_WP only: real-model
# properties (between does not hold under rounding) that Eva, which sees the C semantics, must not assume
run_fc "$out/step_real.log" "${common[@]/-Iinclude/-DIMCBF_PROOF_WP -Iinclude}" lib/imcbf_engine.c \
    -inline-calls imcbf_min,imcbf_max,imcbf_clamp,imcbf_count_cap,imcbf_check_times -wp-init-const \
    -wp-prover cvc4,z3 -wp-rte -rte-no-pointer-call -warn-special-float none -wp-fct "$step_fns" \
    -wp-model typed+real -wp-timeout 10
# the lemma the plan's index bounds use (proved on its own: -wp-fct selects no lemma)
run_fc "$out/lemmas_real.log" "${common[@]/-Iinclude/-DIMCBF_PROOF_WP -Iinclude}" lib/imcbf_engine.c \
    -wp-prover cvc4,z3 -wp-prop imcbf_mul_mono -wp-model typed+real -wp-timeout 10
secs=$(( $(date +%s) - start ))
# "goal status" per line, prover timings stripped, sorted: a change of status shows in a diff
cat "$out/gated.log" "$out/regulation_float.log" "$out/regulation_real.log" "$out/step_real.log" "$out/lemmas_real.log" |
    sed -n -e 's/^\[wp\] \[[^]]*\] Goal \([A-Za-z0-9_]*\) : \([A-Za-z]*\).*/\1 \2/p' \
           -e 's/^\[wp\] \[\(Failed\|Unknown\|Timeout\)\] Goal \([A-Za-z0-9_]*\)$/\2 \1/p' |
    sed 's/ \(Unknown\|Failed\|Timeout\)$/ NotProved/' | sort -u >"$out/results.txt"
echo "WP goals proved / total, per function (${secs}s):"
for f in imcbf_crc8_dvb_s2 imcbf_crc16_xmodem imcbf_error_message imcbf_status_message; do
    t=$(grep -c "^typed_${f}_" "$out/results.txt" || true); v=$(grep -c "^typed_${f}_.* Valid$" "$out/results.txt" || true)
    echo "  $f (float model, gated): $v / $t"
done
for m in typed typed_real; do
    t=$(grep -c "^${m}_imcbf_regulation_" "$out/results.txt" || true); v=$(grep -c "^${m}_imcbf_regulation_.* Valid$" "$out/results.txt" || true)
    echo "  imcbf_regulation ($([ $m = typed ] && echo "float model, recorded" || echo "real model, gated")): $v / $t"
done
IFS=, read -r -a step_list <<<"$step_fns"
for f in "${step_list[@]}"; do
    t=$(grep -c "^typed_real_${f}_" "$out/results.txt" || true); v=$(grep -c "^typed_real_${f}_.* Valid$" "$out/results.txt" || true)
    echo "  $f (real model, gated): $v / $t"
done
t=$(grep -c "^typed_real_lemma_imcbf_mul_mono " "$out/results.txt" || true); v=$(grep -c "^typed_real_lemma_imcbf_mul_mono Valid$" "$out/results.txt" || true)
echo "  lemma imcbf_mul_mono (real model, gated): $v / $t"
if [ "$mode" = "--update" ]; then cp "$out/results.txt" "$here/results.txt"; echo "updated $here/results.txt"; fi
status=0
IFS=, read -r -a fns <<<"$gated"
for f in "${fns[@]}"; do
    if [ "$(grep -c "^typed_${f}_" "$out/results.txt" || true)" -eq 0 ]; then echo "FAIL: no goal for $f"; status=1; fi
    if grep "^typed_${f}_" "$out/results.txt" | grep -v " Valid$"; then echo "FAIL: gated goals of $f not proved"; status=1; fi
done
IFS=, read -r -a real_fns <<<"imcbf_regulation,$step_fns"
for f in "${real_fns[@]}"; do
    if [ "$(grep -c "^typed_real_${f}_" "$out/results.txt" || true)" -eq 0 ]; then echo "FAIL: no real-model goal for $f"; status=1; fi
    if grep "^typed_real_${f}_" "$out/results.txt" | grep -v " Valid$"; then echo "FAIL: gated real-model goals of $f not proved"; status=1; fi
done
# every gated function runs with -wp-rte: the RTE plugin annotated it (functions without a
# memory access or an operation that can fail, such as imcbf_decide_status, get no RTE goal)
for f in "${fns[@]}" "${real_fns[@]}"; do
    if ! grep -qx "\[rte:annot\] annotating function ${f}" "$out/gated.log" "$out/regulation_real.log" "$out/step_real.log"; then
        echo "FAIL: $f was not run with -wp-rte"; status=1
    fi
done
# every goal WP scheduled in a gated run is proved: the log's own "Proved goals: P / T" has P = T
# (a goal the line parsing above missed still counts here)
if [ "$t" -ne 1 ] || [ "$v" -ne 1 ]; then echo "FAIL: lemma imcbf_mul_mono: $v / $t proved"; status=1; fi
for g in gated regulation_real step_real lemmas_real; do
    pt=$(sed -n 's/^\[wp\] Proved goals: *\([0-9]*\) \/ \([0-9]*\)$/\1 \2/p' "$out/$g.log" | tail -n 1)
    read -r p t <<<"$pt"
    echo "  $g.log: proved $p / $t"
    if [ -z "$t" ] || [ "$p" != "$t" ]; then echo "FAIL: $g.log proves ${p:-?} of ${t:-?} goals"; status=1; fi
done
while read -r goal st; do
    [ "$st" = Valid ] || continue
    grep -qx "$goal Valid" "$out/results.txt" || { echo "FAIL: $goal was Valid (proofs/wp/results.txt), is not now"; status=1; }
done <"$here/results.txt"
exit "$status"
