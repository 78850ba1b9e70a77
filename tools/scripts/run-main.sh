#!/usr/bin/env bash
# The main job: the paper's scenarios in closed loop, a printed summary and plots in out/demo/.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh main
cmake --preset default >/dev/null
cmake --build --preset default -j2 >/dev/null
mkdir -p out/demo
status=0
./build/default/tools/imcbf_demo --csv-dir out/demo || status=$?
/usr/bin/python3 tools/plot_demo.py out/demo
exit "$status"
