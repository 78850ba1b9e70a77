#!/usr/bin/env bash
# The main job: the paper's two test cases (and horizontal-150) on the truth plant, a table side
# by side with the paper's figures, and plots, JSON and CSV in out/paper/.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh main
cmake --preset default >/dev/null
cmake --build --preset default -j2 >/dev/null
./build/default/tools/imcbf paper --out out/paper
