# SPDX-License-Identifier: Apache-2.0
# cmake -DTEST=<test> -DMISSING=<what is missing> -P missing_tool.cmake: the command of a test whose
# tool or library CMake did not find (imcbf_add_missing_tool_test in skip_or_fail.cmake).
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/skip_or_fail.cmake)
imcbf_skip_or_fail(${TEST} "${MISSING}")
