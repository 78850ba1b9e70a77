#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run_misra.sh: MISRA C:2012 check of the imcbf C library with cppcheck's MISRA addon.
#
# Usage (from anywhere):
#     tools/misra/run_misra.sh                      check lib/*.c, firmware/app/*.c,
#                                                   firmware/replay/fw_replay.c, the Teensy image
#                                                   (firmware/teensy41/*.c) and the MPU code
#                                                   (firmware/armv7m/*.c), with their headers
#     tools/misra/run_misra.sh --verify-rule-texts  check that rule-texts.txt covers every rule
#                                                   the addon knows, then exit
#
# Environment:
#     CPPCHECK   cppcheck program (default: cppcheck). Findings were classified with 2.10.
#     MISRA_PY   path of cppcheck's misra.py (only for --verify-rule-texts; found if unset).
#
# What it runs: cppcheck --addon=misra over lib/*.c with -I include -I lib, C11, all
# preprocessor configurations cppcheck finds (so both the double and the IMCBF_USE_FLOAT
# branches are checked), our rule headlines (rule-texts.txt; without them the addon merges
# findings), the documented deviations (suppressions.txt; each entry names its deviation
# in MISRA.md), inline suppressions (--inline-suppr) and --error-exitcode=1.
#
# Then one documented tool false positive is filtered (MISRA.md, F1): Rule 10.6 findings on
# statements of the exact form `lhs = <condition> ? 1U : 0U;`. Any other finding, any
# unparsable output and any cppcheck failure make the script exit non-zero.
#
# Exit status: 0 clean; 1 findings; 2 tool or usage error.

set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "${here}/../.." && pwd)"
rule_texts="${here}/rule-texts.txt"
suppressions="${here}/suppressions.txt"
cppcheck_bin="${CPPCHECK:-cppcheck}"

find_misra_py() {
    local d
    if [ -n "${MISRA_PY:-}" ]; then
        printf '%s\n' "${MISRA_PY}"
        return 0
    fi
    for d in /usr/lib/x86_64-linux-gnu/cppcheck/addons /usr/lib/aarch64-linux-gnu/cppcheck/addons \
             /usr/lib/cppcheck/addons /usr/share/cppcheck/addons /usr/local/share/Cppcheck/addons \
             /usr/local/lib/cppcheck/addons; do
        if [ -f "${d}/misra.py" ]; then
            printf '%s\n' "${d}/misra.py"
            return 0
        fi
    done
    return 1
}

if ! command -v "${cppcheck_bin}" >/dev/null 2>&1; then
    echo "run_misra.sh: ${cppcheck_bin} not found" >&2
    exit 2
fi

case "${1:-}" in
    "") ;;
    --verify-rule-texts)
        misra_py="$(find_misra_py)" || { echo "run_misra.sh: misra.py not found; set MISRA_PY" >&2; exit 2; }
        out="$(python3 "${misra_py}" --rule-texts="${rule_texts}" --verify-rule-texts)"
        echo "${out}"
        case "${out}" in *"Rule texts are correct."*) exit 0 ;; *) exit 1 ;; esac
        ;;
    -h|--help)
        sed -n '2,23p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
        exit 0
        ;;
    *)
        echo "run_misra.sh: unknown argument '$1' (try --help)" >&2
        exit 2
        ;;
esac

version="$("${cppcheck_bin}" --version 2>/dev/null || true)"
case "${version}" in
    "Cppcheck 2.10"*) ;;
    *) echo "run_misra.sh: note: findings were classified with Cppcheck 2.10; this is '${version}'" >&2 ;;
esac

tmp="$(mktemp -d)"
trap 'rm -rf "${tmp}"' EXIT

# The addon's arguments (the rule texts) can only be given through an addon JSON file.
printf '{ "script": "misra.py", "args": [ "--rule-texts=%s" ] }\n' "${rule_texts}" > "${tmp}/misra.json"

cd "${root}"
shopt -s nullglob
sources=(lib/*.c firmware/app/*.c firmware/replay/fw_replay.c firmware/teensy41/*.c firmware/armv7m/*.c)
if [ "${#sources[@]}" -eq 0 ]; then
    echo "run_misra.sh: no sources in ${root}/lib" >&2
    exit 2
fi

echo "run_misra.sh: ${version} --addon=misra on ${#sources[@]} files in ${root}/lib" >&2
rc=0
"${cppcheck_bin}" \
    --std=c11 --language=c \
    -I include -I lib -I firmware/app -I firmware/replay -I firmware/teensy41 -I firmware/armv7m \
    --addon="${tmp}/misra.json" \
    --suppressions-list="${suppressions}" \
    --inline-suppr \
    --error-exitcode=1 \
    --quiet \
    --template='{file}:{line}:{column}: {severity}: {message} [{id}]' \
    "${sources[@]}" 2> "${tmp}/findings.txt" || rc=$?

python3 - "${tmp}/findings.txt" "${rc}" <<'PY'
import re
import sys

findings_path, rc = sys.argv[1], int(sys.argv[2])
line_re = re.compile(r'^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<sev>\w+): (?P<msg>.*) \[(?P<id>[^\]]+)\]$')
# F1 (MISRA.md): misra.py 2.10 calls a conditional expression composite when its *first*
# operand is non-constant; MISRA C:2012 8.10.3 looks only at the second and third. A
# statement `lhs = cond ? 1U : 0U;` is therefore not a composite assignment.
f1_re = re.compile(r'=[^;]*\?\s*1U\s*:\s*0U\s*;\s*(/\*.*\*/\s*)?$')

def statement_at(path, lineno):
    """The source text from line `lineno` up to the first ';' (at most 20 lines)."""
    try:
        with open(path, encoding='utf-8', errors='replace') as fh:
            lines = fh.read().split('\n')
    except OSError:
        return ''
    text = ''
    for l in lines[lineno - 1:lineno + 19]:
        text += ' ' + l.strip()
        if ';' in l:
            break
    return text

kept, dropped = [], 0
with open(findings_path, encoding='utf-8', errors='replace') as fh:
    for raw in fh:
        s = raw.rstrip('\n')
        if not s.strip():
            continue
        m = line_re.match(s)
        if m and m.group('id') == 'misra-c2012-10.6' and \
                f1_re.search(statement_at(m.group('file'), int(m.group('line')))):
            dropped += 1
            continue
        kept.append(s)

for s in kept:
    print(s)
if dropped:
    print(f'run_misra.sh: {dropped} Rule 10.6 finding(s) on "x = c ? 1U : 0U;" filtered as tool false positive F1 (MISRA.md)',
          file=sys.stderr)
if kept:
    print(f'run_misra.sh: {len(kept)} finding(s) not covered by a documented deviation', file=sys.stderr)
    sys.exit(1)
if rc not in (0, 1) or (rc != 0 and dropped == 0):
    print(f'run_misra.sh: cppcheck exited with {rc} without findings (tool failure?)', file=sys.stderr)
    sys.exit(2)
print('run_misra.sh: no MISRA finding outside the documented deviations', file=sys.stderr)
sys.exit(0)
PY
