#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""SPDX license identifiers of the source files.

    python3 tools/scripts/spdx.py check [--root DIR]   exit 1 and list every source file without
                                                        the identifier line
    python3 tools/scripts/spdx.py apply [--root DIR]   add the line to every such file

The source files are the files git tracks (git ls-files) that are C, C++, headers, CMake,
configure templates, shell, Python or linker scripts. The line is

    /* SPDX-License-Identifier: Apache-2.0 */   C, C++, headers, linker scripts
    # SPDX-License-Identifier: Apache-2.0       CMake, templates, shell, Python

and it goes first, or right after a "#!" line (and a Python coding line). It counts wherever it
sits in the first lines of a file (LOOKAHEAD), so a file that has it is never changed.
"""
import argparse
import pathlib
import re
import subprocess
import sys

IDENTIFIER = "SPDX-License-Identifier: Apache-2.0"
LOOKAHEAD = 5  # the identifier must sit in the first lines of a file

# Folders left out, each with the reason. The library's own folders are frozen while a long
# evidence campaign names their git tree ids: their files get the line in the next change of
# the library, and these two entries go away with it.
EXCLUDED = {
    "lib/": "the library's sources: get the line with the next change of the library",
    "include/": "the library's public headers: get the line with the next change of the library",
}

C_STYLE = (".c", ".h", ".cpp", ".hpp", ".ld")
HASH_STYLE = (".cmake", ".sh", ".py", ".in")
HASH_NAMES = ("CMakeLists.txt",)


def comment_style(path):
    """'c', 'hash' or None (not a source file) for a repository-relative path."""
    name = path.rsplit("/", 1)[-1]
    if name.endswith(C_STYLE):
        return "c"
    if name.endswith(HASH_STYLE) or name in HASH_NAMES:
        return "hash"
    return None


def tracked_files(root):
    out = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], check=True,
                         stdout=subprocess.PIPE).stdout.decode()
    return sorted(p for p in out.split("\0") if p)


def is_script(root, path):
    """A tracked file without a known suffix that starts with a shell or Python #! line."""
    try:
        with open(root / path, "rb") as f:
            first = f.readline(200)
    except OSError:
        return False
    return re.match(rb"#!.*\b(ba)?sh\b|#!.*\bpython3?\b", first) is not None


def sources(root):
    """(path, style) of every source file outside EXCLUDED."""
    for path in tracked_files(root):
        if any(path.startswith(prefix) for prefix in EXCLUDED):
            continue
        style = comment_style(path)
        if style is None and "." not in path.rsplit("/", 1)[-1] and is_script(root, path):
            style = "hash"
        if style is not None and (root / path).is_file():
            yield path, style


def has_identifier(text):
    return any(IDENTIFIER in line for line in text.splitlines()[:LOOKAHEAD])


def with_identifier(text, style):
    line = f"/* {IDENTIFIER} */\n" if style == "c" else f"# {IDENTIFIER}\n"
    lines = text.splitlines(keepends=True)
    at = 0
    if lines and lines[0].startswith("#!"):
        at = 1
        if len(lines) > 1 and re.match(r"#.*coding[:=]", lines[1]):
            at = 2
    return "".join(lines[:at] + [line] + lines[at:])


def main():
    parser = argparse.ArgumentParser(description="SPDX license identifiers of the source files")
    parser.add_argument("mode", choices=("check", "apply"))
    parser.add_argument("--root", default=pathlib.Path(__file__).resolve().parents[2], type=pathlib.Path,
                        help="the repository (default: the one this script is in)")
    args = parser.parse_args()
    root = args.root.resolve()
    missing = []
    count = 0
    for path, style in sources(root):
        count += 1
        text = (root / path).read_text(encoding="utf-8")
        if has_identifier(text):
            continue
        missing.append(path)
        if args.mode == "apply":
            (root / path).write_text(with_identifier(text, style), encoding="utf-8")
    excluded = ", ".join(sorted(EXCLUDED))
    if args.mode == "apply":
        print(f"spdx: added the line to {len(missing)} of {count} source files (excluded: {excluded})")
        return 0
    for path in missing:
        print(f"{path}: no '{IDENTIFIER}' line in its first {LOOKAHEAD} lines")
    if count == 0:
        print("spdx: no source file found (is this a git checkout?)")
        return 1
    print(f"spdx: {count - len(missing)} of {count} source files carry the line (excluded: {excluded})")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
