#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run_eva.sh: Frama-C Eva gate of the imcbf C library (double build, or the float build with
# --float; x86_64 machdep).
#
# Usage: proofs/eva/run_eva.sh [--float] [--broken] <entry>...
#   entries: filter          eva_filter (proofs/eva/eva_filter.c): defaults, validation, init,
#                            2 steps from any state and pilot input (non-finite bit patterns
#                            included), evaluate/predict/reset, 8 cases
#            filter_loop     eva_filter, one case (certified, LAG_EXACT), a loop of 16 steps
#            filter_misuse   eva_filter_misuse: NULL arguments, uninitialised instance, short buffers
#            latency         eva_latency: the latency predictor (init, push, predict), predictions
#                            over a delay from 6 histories of inputs in U
#            monitor         eva_monitor: the model monitor (init, update, latency, margin)
#            generic         eva_generic (proofs/eva/eva_generic.c): the generic engine with the
#                            pendulum model, a loop of 16 steps, any desired input
#            codecs          eva_codecs (proofs/eva/eva_codecs.c): SBUS, CRSF, VectorNav
#   --float   analyse the single-precision build (-DIMCBF_USE_FLOAT: imcbf_real_t is binary32,
#             the harness's reals too); reports are named <entry>_float.
#   --broken  analyse the library built with -DIMCBF_PROOF_BROKEN_REBOUND (the state re-bounding
#             clamps of the prediction removed) and succeed only if Eva then reports alarms:
#             the check that this gate can close.
#
# Options given to Eva: -warn-special-float non-finite (an operation that may give NaN or Inf is
# an alarm), -eva-precision 1 for filter (enough for 0 alarms; 2 costs twice the time), 2 for
# the others (EVA_PRECISION overrides all). Each entry's report is written to
# build/proofs/eva/<entry>.log and its property statuses to <entry>.csv.
#
# Each entry also has a least statement coverage and a number of cases that must reach the end
# of the entry (below): an entry whose init starts failing cannot pass with 0 alarms.
# Exit status: 0 every entry has 0 alarms, 0 unknown/invalid properties, no Eva warning, its
# coverage and its cases (with --broken: at least one alarm); 1 the gate failed (or frama-c is not installed and CI=true);
# 77 frama-c is not installed (ctest SKIP).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "${here}/../.." && pwd)"
out="${EVA_OUT:-${root}/build/proofs/eva}"
broken=0
float=0
while [ $# -gt 0 ]; do
    case "$1" in
        --broken) broken=1; shift ;;
        --float) float=1; shift ;;
        *) break ;;
    esac
done
if [ $# -eq 0 ]; then echo "usage: run_eva.sh [--float] [--broken] filter|filter_loop|filter_misuse|latency|monitor|generic|codecs ..." >&2; exit 2; fi
if ! command -v frama-c >/dev/null 2>&1; then
    if [ "${CI:-}" = true ]; then
        echo "run_eva.sh: FAIL: frama-c not found (Debian: frama-c-base) (CI=true: a missing tool fails the gate)" >&2
        exit 1
    fi
    echo "run_eva.sh: SKIPPED: frama-c not found (Debian: frama-c-base)" >&2
    exit 77
fi
mkdir -p "$out"
# the codecs entry consolidates its loop invariants with WP (Why3 + Z3)
if command -v why3 >/dev/null 2>&1 && [ ! -f "$HOME/.why3.conf" ]; then why3 config detect >/dev/null 2>&1 || true; fi
filter_srcs=(lib/imcbf_filter.c lib/imcbf_airframe.c lib/imcbf_latency.c lib/imcbf_quad_predict.c lib/imcbf_engine.c lib/imcbf_regulation.c lib/imcbf_robust.c lib/imcbf_quad.c lib/imcbf_fence.c lib/imcbf_backup.c lib/imcbf_validation.c)
# WP after Eva (the filter entries): the annotations of the classification of the state and
# the pilot input by their bits. Finiteness in WP's float model (no floating-point operation in
# these goals, which Z3 and CVC4 prove); the component ranges in the real model, exact for
# comparisons of values already proved finite.
classify_wp=(-then -wp -wp-prover z3,cvc4 -wp-timeout 10
             -wp-fct accept_input,state_finite,imcbf_quad_validate_state,quad_admit
             -wp-prop pilot_finite,state_finite,admitted_finite,finite,flag,bound,@variant
             -then -wp-model typed+real -wp-fct within,state_in_box,imcbf_quad_validate_state,quad_admit
             -wp-prop in_box,within,admitted_in_box -wp)
defs=()
# the broken variant analyses one case of eva_filter (LAG_EXACT, certified mode) to stay cheap
[ "$broken" -eq 1 ] && defs+=(-DIMCBF_PROOF_BROKEN_REBOUND -DEVA_ONE_CASE -DEVA_STEPS=1)
[ "$float" -eq 1 ] && defs+=(-DIMCBF_USE_FLOAT)
status=0
for entry in "$@"; do
    extra=()
    edefs=()
    case "$entry" in
        # the classification of the state and pilot input by their bits carries assertions (a
        # value admitted is finite) that Eva reduces its states by and leaves unknown: WP proves
        # them from the classifiers' contracts before the report
        filter) main=eva_filter; prec=1; srcs=("${filter_srcs[@]}" proofs/eva/eva_filter.c); extra=("${classify_wp[@]}")
                edefs=(-DEVA_STEPS=2) ;;
        # one case (certified mode, LAG_EXACT) over a loop of 16 steps: a stored plan followed past
        # its first segment (the 8 cases x 16 steps cost ~8 times as much; not run in CI)
        filter_loop) main=eva_filter; prec=1; srcs=("${filter_srcs[@]}" proofs/eva/eva_filter.c); extra=("${classify_wp[@]}")
                     edefs=(-DEVA_STEPS=16 -DEVA_ONE_CASE) ;;
        filter_misuse) main=eva_filter_misuse; prec=2; srcs=("${filter_srcs[@]}" proofs/eva/eva_filter.c); extra=("${classify_wp[@]}") ;;
        # the CRC loops carry ACSL loop invariants that Eva alone leaves unknown: WP proves them
        # (as in proofs/wp/run_wp.sh) before the report, so their consolidated status is Valid
        codecs) main=eva_codecs; prec=2; srcs=(lib/imcbf_codec.c lib/imcbf_sbus.c lib/imcbf_crsf.c lib/imcbf_vn.c proofs/eva/eva_codecs.c)
                extra=(-then -wp -wp-fct imcbf_crc8_dvb_s2,imcbf_crc16_xmodem -wp-prover z3 -wp-timeout 10) ;;
        # the state measured may hold any non-finite bit pattern: split at the return of its
        # validation, the state that the fallback copies and the predictor integrates is the
        # admitted one (reduced by the classification's assertions), not joined with the rejected
        latency) main=eva_latency; prec=1; srcs=("${filter_srcs[@]}" proofs/eva/eva_filter.c); extra=(-eva-split-return-function imcbf_quad_validate_state:0 "${classify_wp[@]}") ;;
        monitor) main=eva_monitor; prec=1; srcs=("${filter_srcs[@]}" lib/imcbf_monitor.c proofs/eva/eva_filter.c); extra=("${classify_wp[@]}") ;;
        generic) main=eva_generic; prec=1; srcs=(lib/imcbf_generic.c lib/imcbf_pendulum.c lib/imcbf_engine.c lib/imcbf_regulation.c lib/imcbf_robust.c lib/imcbf_validation.c proofs/eva/eva_generic.c)
                 extra=(-then -wp -wp-prover z3,cvc4 -wp-timeout 10 -wp-fct accept_input -wp-prop pilot_finite,flag,bound,@variant) ;;
        *) echo "run_eva.sh: unknown entry '$entry'" >&2; exit 2 ;;
    esac
    # the least statement coverage (percent of the reached functions' statements) and the cases
    # that must reach the end of their entry (Frama_C_show_each_case_reached): a case whose
    # configuration or init starts failing, or a harness that stops early, fails the gate
    case "$entry" in
        filter) min_cov=88; cases=8 ;;
        filter_loop) min_cov=80; cases=1 ;;
        filter_misuse) min_cov=70; cases=0 ;;
        codecs) min_cov=95; cases=0 ;;
        latency) min_cov=89; cases=8 ;;
        monitor) min_cov=80; cases=1 ;;
        generic) min_cov=82; cases=1 ;;
    esac
    [ "$broken" -eq 1 ] && cases=0
    tag="$entry"; [ "$float" -eq 1 ] && tag="${tag}_float"; [ "$broken" -eq 1 ] && tag="${tag}_broken"
    log="${out}/${tag}.log"; csv="${out}/${tag}.csv"
    start=$(date +%s)
    # the CPU time (user) of frama-c, which the README records: wall time depends on the load
    TIMEFORMAT=%0U
    if ! cpu=$( { time (cd "$root" && frama-c -machdep x86_64 -cpp-extra-args="-Iinclude -Ilib ${defs[*]:-} ${edefs[*]:-}" "${srcs[@]}" \
        -eva -main "$main" -warn-special-float non-finite -eva-precision "${EVA_PRECISION:-$prec}" \
        -eva-no-show-progress "${extra[@]}" -then -report-csv "$csv" -report-no-proven >"$log" 2>&1) ; } 2>&1 ); then
        echo "FAIL $tag: frama-c exited non-zero (see $log)"; status=1; continue
    fi
    secs=$(( $(date +%s) - start ))
    alarms=$(sed -n 's/^ *\([0-9][0-9]*\) alarms\{0,1\} generated by the analysis.*/\1/p' "$log" | tail -n 1)
    reached=$(grep -o '[0-9]* statements reached (out of [0-9]*): [0-9]*% coverage' "$log" | tail -n 1 || true)
    eva_warn=$(sed -n 's/.*by the Eva analyzer: *\([0-9]*\) errors *\([0-9]*\) warnings.*/\1 \2/p' "$log" | tail -n 1)
    # a run with no message at all prints this line instead of the per-plugin counts
    if [ -z "$eva_warn" ] && grep -q "No errors or warnings raised during the analysis" "$log"; then eva_warn="0 0"; fi
    # properties that are not proved valid: every csv row except the header (-report-no-proven)
    # Contracts written in the public headers (include/imcbf) are WP's to prove: proofs/wp/run_wp.sh
    # gates or records them; Eva's own unknowns on them are listed, not counted.
    # The stated assumptions (proofs/theory.md section 6) are postconditions named libm_* and
    # ieee_* in lib/imcbf_math.h (the value bound of exp, the exponent-bit finiteness test): Eva
    # cannot decide them, WP takes them as given, test_math checks them; listed, not counted.
    is_assumption='$2 == "imcbf_math.h" && $5 == "postcondition" && $7 ~ /^(libm|ieee)_/'
    # the harness's Frama_C_show_each_* calls (Eva builtins that print their arguments) get a
    # generated specification that nothing proves: not counted
    is_builtin='$4 ~ /^Frama_C_show_each_/'
    # lib/imcbf_model_ops.h declares the operations of both models; the model an entry does not
    # link (the generic engine's in the quadrotor entries, and the reverse) has no body there, so
    # the kernel gives it a generated specification that nothing calls or proves: not counted
    is_other_model='$2 == "imcbf_model_ops.h" && ($5 == "assigns clause" || $5 == "from clause")'
    open_props=$(sed -n '2,$p' "$csv" | awk -F'\t' "\$1 != \"include/imcbf\" && !(${is_assumption}) && !(${is_builtin}) && !(${is_other_model})" | wc -l)
    header_props=$(sed -n '2,$p' "$csv" | awk -F'\t' '$1 == "include/imcbf"' | wc -l)
    assumed=$(sed -n '2,$p' "$csv" | awk -F'\t' "${is_assumption}" | wc -l)
    [ "$header_props" -gt 0 ] && echo "eva $tag: $header_props header contract clause(s) not proved by Eva (WP's, see proofs/wp/results.txt)"
    [ "$assumed" -gt 0 ] && echo "eva $tag: $assumed assumption clause(s) (libm_*, ieee_* in lib/imcbf_math.h) not decided by Eva"
    [ -z "$alarms" ] && alarms=unparsed
    echo "eva $tag: alarms=$alarms open_properties=$open_props eva_errors_warnings=${eva_warn:-unparsed} ($reached) ${secs}s wall, ${cpu}s CPU"
    if [ "$broken" -eq 1 ]; then
        if [ "$alarms" = unparsed ] || [ "$alarms" -eq 0 ]; then
            echo "FAIL $tag: the broken variant raised no alarm: the gate cannot close"; status=1
        else
            echo "ok   $tag: the broken variant is caught ($alarms alarms)"
        fi
        continue
    fi
    cov=$(sed -n 's/.*statements reached (out of [0-9]*): \([0-9]*\)% coverage.*/\1/p' "$log" | tail -n 1)
    reached_cases=$(grep -o 'Frama_C_show_each_case_reached: {[0-9; ]*}' "$log" | grep -o '[0-9][0-9]*' | sort -u | wc -l || true)
    echo "eva $tag: statement coverage ${cov:-unparsed}% (gate >= ${min_cov}%), cases reaching the end ${reached_cases} (gate ${cases})"
    if [ -z "$cov" ] || [ "$cov" -lt "$min_cov" ]; then echo "FAIL $tag: statement coverage ${cov:-unparsed}% below ${min_cov}%"; status=1; fi
    if [ "$reached_cases" -lt "$cases" ]; then echo "FAIL $tag: only ${reached_cases} of ${cases} cases reach the end of the entry"; status=1; fi
    if [ "$alarms" != 0 ] || [ "$open_props" -ne 0 ] || [ "${eva_warn:-x}" != "0 0" ] || grep -q "degenerat\|NON TERMINATING" "$log"; then
        echo "FAIL $tag:"; grep -A2 '\[eva:alarm\]' "$log" | head -n 40 || true
        sed -n '2,$p' "$csv" | head -n 20
        status=1
    fi
done
exit "$status"
