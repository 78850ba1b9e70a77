#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job: the paper's two test cases (and horizontal-150) on the truth plant, a table side
# by side with the paper's figures, and plots, JSON and CSV in out/paper/.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh main
cmake --preset default >/dev/null
cmake --build --preset default -j2 >/dev/null
# imcbf paper's exit code: 0 every target met, 1 a safety failure (a crossing), 3 a quality target
# missed with no safety failure (the table says which): the job has done its work then, so it
# reports and succeeds; anything else fails it.
rc=0
./build/default/tools/imcbf paper --out out/paper || rc=$?
if [ "$rc" -eq 3 ]; then
  echo "run-main: every scenario inside the fence; a quality target is MISSED (the table above)"
elif [ "$rc" -ne 0 ]; then
  exit "$rc"
fi
