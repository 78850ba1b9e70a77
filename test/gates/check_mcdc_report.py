#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Self-test of the MC/DC gate (tools/scripts/mcdc_report.py, run by tools/scripts/mcdc.sh --min).

A two-file tree in llvm-cov's `show --show-mcdc` format, one decision per file (the header's in
two copies): one condition of four is not shown independent (75%). The gate passes with that
condition justified and a minimum of 75; it fails below the minimum, on the condition without a justification, and on a stale
justification. Usage: check_mcdc_report.py <path of mcdc_report.py>. Exit 0 if every case behaves.
"""
import os
import subprocess
import sys
import tempfile

SRC = {
    'lib/a.c': 'int f(int a, int b)\n{\n    return ((a > 0) && (b > 0)) ? 1 : 0;\n}\n',
    'lib/b.h': 'static inline int g(int a, int n)\n{\n    return ((a < n) || (a == 7)) ? 1 : 0;\n}\n',
}


def decision(line, cols, covered):
    out = [f'  |---> MC/DC Decision Region ({line}:{cols[0]}) to ({line}:40)', '  |',
           f'  |  Number of Conditions: {len(cols)}']
    out += [f'  |     Condition C{k + 1} --> ({line}:{c})' for k, c in enumerate(cols)]
    out += ['  |']
    for k in range(len(cols)):
        out.append(f'  |  C{k + 1}-Pair: ' + ('covered: (1,2)' if covered[k] else 'not covered'))
    return out


def show(root):
    # b.h has two copies (two translation units): its C2 is covered in the second only, so the
    # union counts it; a.c's C2 is covered nowhere.
    lines = [f'{root}/lib/a.c:'] + decision(3, (13, 24), (True, False))
    lines += [f'{root}/lib/b.h:'] + decision(3, (13, 24), (True, False))
    lines += [f'{root}/lib/b.h:'] + decision(3, (13, 24), (True, True))
    return '\n'.join(lines) + '\n'


def run(report, root, justified, minimum):
    path = os.path.join(root, 'justified.txt')
    with open(path, 'w', encoding='utf-8') as f:
        f.write('# file | condition | reason\n' + ''.join(j + '\n' for j in justified))
    p = subprocess.run([sys.executable, report, '--show', os.path.join(root, 'show.txt'), '--root', root + '/',
                        '--justified', path, '--missed', os.path.join(root, 'missed.txt'),
                        '--doc', os.path.join(root, 'MCDC.md'), '--min', str(minimum)],
                       capture_output=True, text=True, check=False)
    return p.returncode, p.stdout + p.stderr


def main():
    report = sys.argv[1]
    ok = True
    with tempfile.TemporaryDirectory() as root:
        for name, text in SRC.items():
            os.makedirs(os.path.dirname(os.path.join(root, name)), exist_ok=True)
            with open(os.path.join(root, name), 'w', encoding='utf-8') as f:
                f.write(text)
        with open(os.path.join(root, 'show.txt'), 'w', encoding='utf-8') as f:
            f.write(show(root))
        good = 'lib/a.c | (b > 0) | a reason'
        cases = [
            ('justified, at the minimum', [good], 75, 0, 'TOTAL                           4    3   75.00'),
            ('below the minimum', [good], 76, 1, 'MC/DC gate: 75.00% < 76.0%'),
            ('unjustified condition', [], 75, 1, 'unjustified: lib/a.c:3:24: C2 of 2: (b > 0)'),
            ('stale justification', [good, 'lib/b.h | (a == 7) | covered now'], 75, 1,
             'stale justification (its condition is shown independent or gone): lib/b.h | (a == 7)'),
        ]
        for name, justified, minimum, want_rc, want_text in cases:
            rc, out = run(report, root, justified, minimum)
            if rc != want_rc or want_text not in out:
                print(f'FAIL {name}: exit {rc} (want {want_rc}), output lacks "{want_text}":\n{out}')
                ok = False
            else:
                print(f'ok   {name}: exit {rc}')
        with open(os.path.join(root, 'MCDC.md'), encoding='utf-8') as f:
            doc = f.read()
        if '| **total** | **4** | **3** | **75.0%** |' not in doc or '`lib/a.c:3:24` C2 of 2, `(b > 0)`' not in doc:
            print(f'FAIL document:\n{doc}')
            ok = False
        else:
            print('ok   document: total and the uncovered condition')
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
