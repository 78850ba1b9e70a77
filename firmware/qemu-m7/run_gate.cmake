# SPDX-License-Identifier: Apache-2.0
# cmake -DTEST=<test> -DQEMU=<qemu-system-arm> -DELF=<image> -DPRESET=<preset> -DRC=<exit code>
#       -DREGEX=<regular expression> -P run_gate.cmake -- <program> <arguments...>
# A "gate closes" test of a QEMU image (qemu_test.cmake): skipped like the image's own tests when
# qemu-system-arm or the image is missing (a failure under CI=true, require_image.cmake), otherwise
# cmake/check_run.cmake: the program must exit with RC and print a match of REGEX.
include(${CMAKE_CURRENT_LIST_DIR}/require_image.cmake)
imcbf_require_qemu(${TEST})
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/check_run.cmake)
