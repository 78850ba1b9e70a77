#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""MC/DC report of lib/ from `llvm-cov show --show-mcdc` (tools/scripts/mcdc.sh runs it).

Union over the copies of each decision (a header's static inline functions have one copy per
translation unit): a condition counts as shown independent if it is in any copy. Every condition
not shown independent is looked up in the justification list (tools/scripts/mcdc-justified.txt:
`file | condition | reason`, the condition as its source text, whitespace collapsed); the
conditions without an entry are listed as unjustified.

Writes the missed-condition list, the Markdown document (per-file table, every uncovered
condition with its reason) and prints the per-file figures. Exit status 1 if --min is given and
the total is below it, an uncovered condition is unjustified or an entry is stale; 2 on bad
input.
"""
import argparse
import re
import sys


def condition_text(src, line, col):
    """Source text of the condition at (line, col): a balanced (...) or up to the next && / ||."""
    lines = src[line - 1:]
    s = lines[0][col - 1:] + ' ' + ' '.join(lines[1:6])
    depth = 0
    out = []
    i = 0
    while i < len(s):
        ch = s[i]
        if depth == 0 and (s.startswith('&&', i) or s.startswith('||', i) or ch in ')?;'):
            break
        if ch == '(':
            depth += 1
        elif ch == ')':
            depth -= 1
        out.append(ch)
        i += 1
        if depth == 0 and out and out[0] == '(':
            break
    return re.sub(r'\s+', ' ', ''.join(out)).strip()


def parse_show(path, root):
    dec, cur, d = {}, None, None
    for s in open(path, encoding='utf-8', errors='replace'):
        if s.startswith('/') and s.rstrip().endswith(':'):
            cur = s.rstrip()[:-1].replace(root, '')
            continue
        m = re.search(r'MC/DC Decision Region \((\d+):(\d+)\) to', s)
        if m:
            d = dec.setdefault((cur, int(m.group(1)), int(m.group(2))), {'n': 0, 'cov': set(), 'pos': {}})
            continue
        if d is None:
            continue
        m = re.search(r'Number of Conditions: (\d+)', s)
        if m:
            d['n'] = int(m.group(1))
        m = re.search(r'Condition C(\d+) --> \((\d+):(\d+)\)', s)
        if m:
            d['pos'][int(m.group(1))] = (int(m.group(2)), int(m.group(3)))
        m = re.search(r'C(\d+)-Pair: covered', s)
        if m:
            d['cov'].add(int(m.group(1)))
    return dec


def parse_justified(path):
    just = {}
    for n, s in enumerate(open(path, encoding='utf-8'), 1):
        s = s.strip()
        if not s or s.startswith('#'):
            continue
        parts = [p.strip() for p in s.split(' | ')]
        if len(parts) != 3 or not all(parts):
            sys.exit(f'{path}:{n}: expected "file | condition | reason"')
        just[(parts[0], re.sub(r'\s+', ' ', parts[1]))] = parts[2]
    return just


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--show', required=True)
    ap.add_argument('--root', required=True)
    ap.add_argument('--justified', required=True)
    ap.add_argument('--missed', required=True)
    ap.add_argument('--doc', required=True)
    ap.add_argument('--header', default='', help='lines placed under the title of the document')
    ap.add_argument('--min', type=float, default=None)
    a = ap.parse_args()
    dec = parse_show(a.show, a.root)
    if not dec:
        print(f'mcdc_report.py: no MC/DC decision in {a.show}', file=sys.stderr)
        return 2
    just = parse_justified(a.justified)
    srcs, per, missed, used = {}, {}, [], set()
    for (f, l, c), d in sorted(dec.items()):
        if f not in srcs:
            srcs[f] = open(a.root + f, encoding='utf-8').read().split('\n')
        t = per.setdefault(f, [0, 0])
        t[0] += d['n']
        t[1] += len(d['cov'])
        for k in range(1, d['n'] + 1):
            if k in d['cov']:
                continue
            cl, cc = d['pos'].get(k, (l, c))
            cond = condition_text(srcs[f], cl, cc)
            why = just.get((f, cond))
            if why is not None:
                used.add((f, cond))
            missed.append((f, cl, cc, k, d['n'], cond, why))
    tot_n = sum(v[0] for v in per.values())
    tot_k = sum(v[1] for v in per.values())
    pct = 100.0 * tot_k / tot_n
    unjust = [m for m in missed if m[6] is None]
    with open(a.missed, 'w', encoding='utf-8') as out:
        for f, cl, cc, k, n, cond, why in missed:
            print(f'{f}:{cl}:{cc}: C{k} of {n}: {cond}: {why if why else "UNJUSTIFIED"}', file=out)
    md = ['# MC/DC of the C library (lib/)', '']
    md += [s for s in a.header.split('\n') if s] + ['']
    md += ['| file | conditions | shown independent | MC/DC |', '|---|---:|---:|---:|']
    for f, (n, k) in sorted(per.items()):
        md.append(f'| `{f}` | {n} | {k} | {100.0 * k / n:.1f}% |')
    md.append(f'| **total** | **{tot_n}** | **{tot_k}** | **{pct:.1f}%** |')
    md += ['', f'## Conditions not shown independent ({len(missed)})', '']
    md += ['Each with the reason it cannot be (or is not) shown independent by a test of the',
           'library through its API. Location: file:line:column of the condition; "C2 of 3" is its',
           'place in the decision.', '']
    for f, cl, cc, k, n, cond, why in missed:
        md.append(f'- `{f}:{cl}:{cc}` C{k} of {n}, `{cond}`: {why if why else "**not justified**"}')
    if not missed:
        md.append('None.')
    with open(a.doc, 'w', encoding='utf-8') as out:
        out.write('\n'.join(md) + '\n')
    print('MC/DC, union over copies: file conditions covered %')
    for f, (n, k) in sorted(per.items()):
        print(f'  {f:28s} {n:4d} {k:4d} {100.0 * k / n:7.2f}')
    print(f'  {"TOTAL":28s} {tot_n:4d} {tot_k:4d} {pct:7.2f}')
    print(f'conditions not shown independent: {len(missed)}, of which {len(unjust)} without a justification')
    for m in unjust:
        print(f'  unjustified: {m[0]}:{m[1]}:{m[2]}: C{m[3]} of {m[4]}: {m[5]}')
    stale = sorted(set(just) - used)
    for f, cond in stale:
        print(f'  stale justification (its condition is shown independent or gone): {f} | {cond}')
    rc = 0
    if a.min is not None and pct < a.min:
        print(f'MC/DC gate: {pct:.2f}% < {a.min}%', file=sys.stderr)
        rc = 1
    if a.min is not None and unjust:
        print(f'MC/DC gate: {len(unjust)} uncovered condition(s) without a justification', file=sys.stderr)
        rc = 1
    if a.min is not None and stale:
        print(f'MC/DC gate: {len(stale)} stale justification(s) in {a.justified}', file=sys.stderr)
        rc = 1
    return rc


if __name__ == '__main__':
    sys.exit(main())
