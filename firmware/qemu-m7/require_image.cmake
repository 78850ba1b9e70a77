# SPDX-License-Identifier: Apache-2.0
# include()d by the qemu test scripts (run_compare.cmake, run_fixed_time.cmake, run_null_trap.cmake).
# imcbf_require_qemu(<test>) stops the calling script when qemu-system-arm (${QEMU}) or the image
# (${ELF}, built by the preset ${PRESET}) is missing: outside CI the test is skipped with a message saying how to get it (the
# message matches the tests' SKIP_REGULAR_EXPRESSION); under CI=true a missing tool or image fails.
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/skip_or_fail.cmake)
macro(imcbf_require_qemu test)
  set(_imcbf_missing "")
  if(NOT QEMU OR NOT EXISTS "${QEMU}")
    set(_imcbf_missing "qemu-system-arm not found (Debian: qemu-system-arm)")
  elseif(NOT EXISTS "${ELF}")
    set(_imcbf_missing "${ELF} not found; build it with: cmake --preset ${PRESET} && cmake --build --preset ${PRESET}")
  endif()
  if(NOT _imcbf_missing STREQUAL "")
    imcbf_skip_or_fail(${test} "${_imcbf_missing}")
  endif()
endmacro()
