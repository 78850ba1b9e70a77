#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Install the Debian 12 packages a job needs (idempotent). Usage: install-deps.sh build|test|main|mcdc
set -euo pipefail
# the C library and its tests; the C++ truth simulator and the imcbf program
need=(cmake gcc g++ make pkg-config libcmocka-dev
      libsundials-dev libeigen3-dev libnlopt-cxx-dev libcli11-dev nlohmann-json3-dev)
case "${1:-build}" in
  build) ;;
  test) need+=(gcc-arm-none-eabi libnewlib-arm-none-eabi doxygen cppcheck python3-matplotlib clang libclang-rt-14-dev qemu-system-arm)
        need+=(libopenmpi-dev openmpi-bin)  # optional for builds: MPI scale-out of imcbf campaign and its ctest tests
        need+=(libflint-arb-dev)  # proofs/enclosure/ (Arb ball arithmetic)
        need+=(frama-c-base why3 z3 cvc4 gcovr)  # proofs/ (Frama-C Eva, WP: Z3 and CVC4), tools/scripts/coverage.sh
        need+=(python3 git)  # tools/scripts/evidence.py (ctest evidence_file: commits are ancestors of HEAD), test/gates/
        need+=(pmccabe)  # tools/scripts/function_length.py (ctest function_length)
        need+=(python3-numpy python3-pytest)  # python/: the bindings' pytest suite and example (ctest label python)
        need+=(clang-tidy) ;;  # tools/scripts/run-clang-tidy.sh (Debian 12: clang-tidy 14)
  main) need+=(python3-matplotlib python3-numpy) ;;  # python3-numpy: the Python bindings (python/)
  mcdc) need+=(clang-19 llvm-19 libclang-rt-19-dev) ;;  # tools/scripts/mcdc.sh (MC/DC, -fcoverage-mcdc)
  *) echo "install-deps.sh: unknown job '$1' (build|test|main|mcdc)" >&2; exit 2 ;;
esac
missing=()
for p in "${need[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
