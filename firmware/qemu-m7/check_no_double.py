#!/usr/bin/env python3
"""Double-precision check of a single-precision-FPU image (the qemu-m4f preset's post-build step).

On a Cortex-M4F (FPv4-SP) every double operation is a libgcc soft-float call (`__aeabi_d*`,
`__*df*`), hundreds of instructions with a data-dependent duration: one inside the filter step
would break its fixed time. From the image's disassembly this builds the static call graph
(direct branches; an indirect call `blx rN` may reach any function whose address the image holds
in a literal pool) and fails if a double-precision helper is reachable from a root (the functions
of the measured per-period span). It also reports every function of the image that calls a
double-precision helper directly, the roots' or not (configuration-time code may use double).

Usage: check_no_double.py OBJDUMP ELF ROOT [ROOT...]
Exit 0: no double helper reachable from the roots; 1: one is (the path is printed); 2: usage,
a root that is not in the image, or an unreadable image."""
import re
import subprocess
import sys

DOUBLE_HELPER = re.compile(r"^(__aeabi_(d[a-z0-9]*|[ilu]*l?2d|f2d)|__\w*df\d?)$")
FUNC = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
BRANCH = re.compile(r"^\s*[0-9a-f]+:\s+(?:bl|blx|b|b\.[nw]|b[a-z]{2}(?:\.[nw])?|cbn?z)\s+(?:r\d+,\s*)?[0-9a-f]+ <([^>+]+)")
INDIRECT = re.compile(r"^\s*[0-9a-f]+:\s+blx\s+(r\d+|ip|lr)\s*$")
WORD = re.compile(r"^\s*[0-9a-f]+:\s+\.word\s+0x([0-9a-f]+)")


def parse(objdump, elf):
    try:
        text = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True, capture_output=True,
                              text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        sys.stderr.write(f"check_no_double: cannot disassemble {elf}: {e}\n")
        sys.exit(2)
    calls, indirect, addr, words = {}, set(), {}, set()
    fn = None
    for line in text.splitlines():
        m = FUNC.match(line)
        if m:
            fn = m.group(2)
            addr[int(m.group(1), 16)] = fn
            calls.setdefault(fn, set())
            continue
        if fn is None:
            continue
        m = BRANCH.match(line)
        if m and m.group(1) != fn:
            calls[fn].add(m.group(1))
        elif INDIRECT.match(line):
            indirect.add(fn)
        else:
            m = WORD.match(line)
            if m:
                words.add(int(m.group(1), 16) & ~1)
    address_taken = {addr[w] for w in words if w in addr}
    return calls, indirect, address_taken


def main():
    if len(sys.argv) < 4:
        sys.stderr.write(__doc__)
        sys.exit(2)
    objdump, elf, roots = sys.argv[1], sys.argv[2], sys.argv[3:]
    calls, indirect, address_taken = parse(objdump, elf)
    missing = [r for r in roots if r not in calls]
    if missing:
        sys.stderr.write(f"check_no_double: {elf}: no function {missing}\n")
        sys.exit(2)
    callers = sorted((f, sorted(c for c in callees if DOUBLE_HELPER.match(c)))
                     for f, callees in calls.items() if not DOUBLE_HELPER.match(f))
    callers = [(f, h) for f, h in callers if h]
    name = elf.rsplit("/", 1)[-1]
    for f, h in callers:
        print(f"check_no_double: {name}: {f} calls {' '.join(h)}")
    parent = {r: None for r in roots}
    todo = list(roots)
    while todo:
        f = todo.pop()
        nxt = set(calls.get(f, ()))
        if f in indirect:
            nxt |= address_taken
        for g in sorted(nxt):
            if g not in parent:
                parent[g] = f
                todo.append(g)
    bad = sorted(g for g in parent if DOUBLE_HELPER.match(g))
    if bad:
        for g in bad:
            path = [g]
            while parent[path[-1]] is not None:
                path.append(parent[path[-1]])
            print(f"check_no_double: {name}: double-precision helper reachable: {' <- '.join(path)}")
        sys.exit(1)
    print(f"check_no_double: {name}: no double-precision helper reachable from {' '.join(roots)} "
          f"({len(parent)} functions)")


if __name__ == "__main__":
    main()
