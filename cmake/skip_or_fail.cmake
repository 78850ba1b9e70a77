# SPDX-License-Identifier: Apache-2.0
# include()d by the test scripts run with cmake -P that need a tool or a cross-built image.
# imcbf_skip_or_fail(<test> <what is missing>) ends the calling script: outside CI the test is
# skipped with "<test>: SKIPPED: <what>" (the tests' SKIP_REGULAR_EXPRESSION matches it); under
# CI=true a missing tool or image fails the test.
macro(imcbf_skip_or_fail test missing)
  if("$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "${test}: ${missing} (CI=true: a missing tool or image fails the test)")
  endif()
  message("${test}: SKIPPED: ${missing}")
  return()
endmacro()

# imcbf_add_missing_tool_test(<test> <labels> <what is missing>), in a CMakeLists.txt: the test
# <test> that a missing tool or library left without its real command. It runs
# cmake/missing_tool.cmake, which calls imcbf_skip_or_fail: skipped with the message outside CI,
# failed under CI=true (checked when ctest runs, not when CMake configures).
function(imcbf_add_missing_tool_test test labels missing)
  add_test(NAME ${test} COMMAND ${CMAKE_COMMAND} -DTEST=${test} "-DMISSING=${missing}"
           -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/missing_tool.cmake)
  set_tests_properties(${test} PROPERTIES LABELS "${labels}" SKIP_REGULAR_EXPRESSION "${test}: SKIPPED")
endfunction()
