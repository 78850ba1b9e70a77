#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Usage: mpirun2.sh MPIEXEC PROGRAM ARGS...: PROGRAM on 2 MPI ranks. --oversubscribe: 2 ranks on
# a machine with fewer free slots; --allow-run-as-root: OpenMPI refuses root otherwise (CI runs as root).
mpiexec="$1"
shift
root=""
[ "$(id -u)" = 0 ] && root=--allow-run-as-root
exec "$mpiexec" $root --oversubscribe -n 2 "$@"
