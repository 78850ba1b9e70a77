#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Self-test of tools/scripts/spdx.py on a scratch git repository.

    check_spdx.py <spdx.py> <scratch dir>

check fails on a source file without the line and names it, leaves the excluded folders and
non-source files alone; apply adds the line (after a #! line) and check then passes.
"""
import pathlib
import shutil
import subprocess
import sys


def run(*args, cwd=None):
    return subprocess.run(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def main():
    spdx, scratch = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    shutil.rmtree(scratch, ignore_errors=True)
    files = {
        "src/a.c": "int a(void);\n",
        "src/b.py": "#!/usr/bin/env python3\nprint(1)\n",
        "src/CMakeLists.txt": "add_library(a a.c)\n",
        "src/ok.h": "/* SPDX-License-Identifier: Apache-2.0 */\n#define OK 1\n",
        "src/run": "#!/bin/sh\necho run\n",
        "src/notes.txt": "not a source file\n",
        "lib/x.c": "int x(void);\n",
        "include/y.h": "int y(void);\n",
    }
    for path, text in files.items():
        (scratch / path).parent.mkdir(parents=True, exist_ok=True)
        (scratch / path).write_text(text)
    if run("git", "init", "-q", cwd=scratch).returncode != 0 or run("git", "add", ".", cwd=scratch).returncode != 0:
        print("check_spdx: git init/add failed")
        return 1
    errors = []
    r = run(sys.executable, str(spdx), "check", "--root", str(scratch))
    if r.returncode != 1:
        errors.append(f"check exited {r.returncode} with four files missing the line, expected 1")
    for path in ("src/a.c", "src/b.py", "src/CMakeLists.txt", "src/run"):
        if f"{path}: no" not in r.stdout:
            errors.append(f"check did not name {path}")
    for path in ("src/ok.h", "src/notes.txt", "lib/x.c", "include/y.h"):
        if f"{path}:" in r.stdout:
            errors.append(f"check named {path}, which needs no line or is excluded")
    r = run(sys.executable, str(spdx), "apply", "--root", str(scratch))
    if r.returncode != 0:
        errors.append(f"apply exited {r.returncode}")
    if not (scratch / "src/b.py").read_text().startswith("#!/usr/bin/env python3\n# SPDX-License-Identifier: Apache-2.0\n"):
        errors.append("apply did not put the line right after the #! line of src/b.py")
    if not (scratch / "src/a.c").read_text().startswith("/* SPDX-License-Identifier: Apache-2.0 */\nint a"):
        errors.append("apply did not put the C comment first in src/a.c")
    if (scratch / "lib/x.c").read_text() != files["lib/x.c"] or (scratch / "src/notes.txt").read_text() != files["src/notes.txt"]:
        errors.append("apply changed an excluded or non-source file")
    r = run(sys.executable, str(spdx), "check", "--root", str(scratch))
    if r.returncode != 0:
        errors.append(f"check exited {r.returncode} after apply:\n{r.stdout}")
    for e in errors:
        print(f"check_spdx: {e}")
    if not errors:
        print("check_spdx: check fails on a missing line and passes after apply")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
