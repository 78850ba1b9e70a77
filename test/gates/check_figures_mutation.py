#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The figures gate fails when a quoted figure is changed: every marked figure of the documents,
changed in its last digit in a scratch copy, makes `figures.py check` exit 1 and name it.

Usage: check_figures_mutation.py FIGURES_PY WORK_DIR DOC.md...
"""
import os
import re
import subprocess
import sys

MARK = re.compile(r"(?<!`)(<!--fig:([A-Za-z0-9_.+-]+)-->)(.*?)(<!--/fig-->)", re.S)


def bump(text):
    """The number with its last digit changed (9 -> 8, else + 1)."""
    i = max(k for k, ch in enumerate(text) if ch.isdigit())
    return text[:i] + ("8" if text[i] == "9" else str(int(text[i]) + 1)) + text[i + 1:]


def main(argv):
    figures_py, work, docs = argv[1], argv[2], argv[3:]
    os.makedirs(work, exist_ok=True)
    fails, tried = [], 0
    for doc in docs:
        text = open(doc, encoding="utf-8").read()
        for m in MARK.finditer(text):
            tried += 1
            changed = text[:m.start(3)] + bump(m.group(3)) + text[m.end(3):]
            scratch = os.path.join(work, "mutated-" + os.path.basename(doc))
            open(scratch, "w", encoding="utf-8").write(changed)
            r = subprocess.run(["/usr/bin/python3", figures_py, "check", scratch], capture_output=True, text=True)
            if r.returncode != 1 or f"figure '{m.group(2)}' is quoted as {bump(m.group(3)).strip()}" not in r.stdout:
                fails.append(f"{doc}: '{m.group(2)}' changed to {bump(m.group(3))}: exit {r.returncode}, {r.stdout.strip()[-200:]}")
    for f in fails:
        print("FAIL " + f)
    print(f"figures mutation: {tried} figures changed one at a time, {len(fails)} not caught")
    return 1 if fails or tried == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
