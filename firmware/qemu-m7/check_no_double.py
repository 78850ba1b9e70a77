#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Double-precision check of a single-precision-FPU image (the qemu-m4f preset's post-build step).

On a Cortex-M4F (FPv4-SP) every double operation is a libgcc soft-float call (`__aeabi_d*`,
`__*df*`), hundreds of instructions with a data-dependent duration: one inside the filter step
would break its fixed time. From the image's disassembly this builds the static call graph
(direct branches; an indirect call `blx rN` may reach any function whose address, with the Thumb
bit, is a word of the loaded image: literal pools, constant tables of function pointers, data;
except the exception vector table `vectors` of startup.c, whose handlers the hardware enters.
GCC loads addresses from literal pools for these targets; with -mpure-code or -mslow-flash-data
it would build them with movw/movt, which this check does not follow) and fails if a double-precision helper is reachable from a root (the functions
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
CONTENTS = re.compile(r"^ ([0-9a-f]+) ((?:[0-9a-f]{2,8} ){1,4})")


def run(cmd):
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        sys.stderr.write(f"check_no_double: {' '.join(cmd)} failed: {e}\n")
        sys.exit(2)


def image_words(objdump, elf, skip):
    """Every aligned little-endian 32-bit word of the loaded sections (.text, which holds the
    literal pools and .rodata here, and .data), except those in the address range skip."""
    words = set()
    for line in run([objdump, "-s", "-j", ".text", "-j", ".data", elf]).splitlines():
        m = CONTENTS.match(line)
        if not m:
            continue
        data = bytes.fromhex("".join(m.group(2).split()))
        base = int(m.group(1), 16)
        for k in range((-base) % 4, len(data) - 3, 4):
            if not skip[0] <= base + k < skip[1]:
                words.add(int.from_bytes(data[k:k + 4], "little"))
    return words


def parse(objdump, elf):
    """Direct callees per function, the functions with an indirect call, the address-taken functions."""
    calls, indirect, addr = {}, set(), {}
    fn = None
    for line in run([objdump, "-d", "--no-show-raw-insn", elf]).splitlines():
        m = FUNC.match(line)
        if m:
            fn = m.group(2)
            addr[int(m.group(1), 16) | 1] = fn
            calls.setdefault(fn, set())
            continue
        if fn is None:
            continue
        m = BRANCH.match(line)
        if m and m.group(1) != fn:
            calls[fn].add(m.group(1))
        elif INDIRECT.match(line):
            indirect.add(fn)
    vectors = (0, 0)
    for line in run([objdump, "-t", elf]).splitlines():
        p = line.split()
        if p and p[-1] == "vectors" and len(p) >= 5:
            start = int(p[0], 16)
            vectors = (start, start + int(p[-2], 16))
    address_taken = {addr[w] for w in image_words(objdump, elf, vectors) if w in addr}
    return calls, indirect, address_taken


def main():
    if len(sys.argv) < 4:
        sys.stderr.write(__doc__)
        sys.exit(2)
    objdump, elf, roots = sys.argv[1], sys.argv[2], sys.argv[3:]
    calls, indirect, address_taken = parse(objdump, elf)
    if indirect and not address_taken:
        sys.stderr.write(f"check_no_double: {elf}: indirect calls in {sorted(indirect)} but no address-taken "
                         "function found: cannot resolve them\n")
        sys.exit(2)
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
