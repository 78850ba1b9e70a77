#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Function length gate: no function longer than its folder's limit (lines from the line of its
name to its closing brace, as pmccabe counts them, comments and contracts inside included).

Usage:
  function_length.py check [--root DIR]          the folders of LIMITS, their tracked C/C++ files
  function_length.py check --limit N FILE...     the given files against one limit (self-tests)

Exit status: 0 every function within its limit; 1 a function is longer (each one named with its
file, line, length and limit); 2 usage error or pmccabe missing (Debian: pmccabe).
"""
import argparse
import pathlib
import shutil
import subprocess
import sys

# folder (relative to the repository root), limit in lines, file suffixes checked
LIMITS = [
    ("tools/cli", 80, (".cpp", ".c")),
]


def tracked_files(root, folder, suffixes):
    out = subprocess.run(["git", "-C", str(root), "ls-files", "--", folder],
                         check=True, capture_output=True, text=True).stdout
    return [root / p for p in out.split() if p.endswith(suffixes)]


def functions(pmccabe, files):
    """(file, first line, length in lines, name) of every function pmccabe finds in files."""
    if not files:
        return []
    out = subprocess.run([pmccabe] + [str(f) for f in files], check=True,
                         capture_output=True, text=True).stdout
    result = []
    for line in out.splitlines():
        cols = line.split("\t")
        if len(cols) < 6:
            continue
        where = cols[5]
        path, _, rest = where.partition("(")
        name = rest.partition("): ")[2]
        result.append((path, int(cols[3]), int(cols[4]), name))
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("command", choices=["check"])
    parser.add_argument("--root", default=str(pathlib.Path(__file__).resolve().parents[2]))
    parser.add_argument("--limit", type=int, help="one limit for the FILEs given")
    parser.add_argument("files", nargs="*")
    args = parser.parse_intermixed_args()
    pmccabe = shutil.which("pmccabe")
    if pmccabe is None:
        print("function_length: pmccabe not found (Debian: pmccabe)", file=sys.stderr)
        return 2
    if args.files and args.limit is None:
        print("function_length: FILEs need --limit", file=sys.stderr)
        return 2
    if args.files:
        groups = [("the files given", args.limit, [pathlib.Path(f) for f in args.files])]
    else:
        root = pathlib.Path(args.root)
        groups = [(folder, limit, tracked_files(root, folder, suffixes)) for folder, limit, suffixes in LIMITS]
    failed = 0
    for label, limit, files in groups:
        found = functions(pmccabe, files)
        if not found:
            print(f"function_length: FAIL: no function found in {label}")
            failed += 1
            continue
        longest = max(found, key=lambda f: f[2])
        over = [f for f in found if f[2] > limit]
        for path, first, length, name in over:
            print(f"function_length: FAIL: {path}:{first}: {name} is {length} lines, over the limit {limit} of {label}")
        failed += len(over)
        print(f"function_length: {label}: {len(found)} functions in {len(files)} files, longest "
              f"{longest[2]} lines ({longest[3]}), limit {limit}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
