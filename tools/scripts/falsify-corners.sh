#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# The falsifier from the corners of the declared bounds on the truth plant, against the one
# configuration of 12.5 +- 12.5 ms latency (the default airframe otherwise): the corner attacks
# first (full-throttle climbs into the ceiling, sinks, bang-bang rates, full tilt; latency, thrust
# error, drag and rate lag at their ends), then GN_CRS2_LM and LN_BOBYQA, 4 s per evaluation.
#
#   tools/scripts/falsify-corners.sh IMCBF [EVALUATIONS] [OUT_DIR]
#
# IMCBF: the imcbf program (build/default/tools/imcbf); EVALUATIONS: default 10000; OUT_DIR:
# default out/falsify-corners, where falsify.json and worst.json (a sim --replay reproducer) go.
# Exit code: imcbf falsify's (0 only if the minimum found is >= 0, 1 if a run crossed).
set -eu
if [ $# -lt 1 ]; then
  echo "usage: $0 IMCBF [EVALUATIONS] [OUT_DIR]" >&2
  exit 2
fi
imcbf=$1
evaluations=${2:-10000}
out=${3:-out/falsify-corners}
mkdir -p "$out"
exec "$imcbf" falsify --plant truth --corners --duration 4 --latency 0.0125 --latency-offset 0.0125 --latency-jitter 0 \
  --evaluations "$evaluations" --seed 1 --json "$out/falsify.json" --worst "$out/worst.json"
