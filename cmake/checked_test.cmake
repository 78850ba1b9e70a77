# SPDX-License-Identifier: Apache-2.0
# imcbf_add_checked_test(<name> <regex> <command> <arguments>...): a ctest test that passes only if
# the command exits 0 AND its output (stderr, then stdout) matches <regex> (cmake/check_run.cmake).
# Use it instead of PASS_REGULAR_EXPRESSION, with which ctest ignores the exit code. Set labels,
# fixtures and timeouts with set_tests_properties afterwards.
set(IMCBF_CHECK_RUN ${CMAKE_CURRENT_LIST_DIR}/check_run.cmake)
function(imcbf_add_checked_test name regex)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DRC=0 "-DREGEX=${regex}" -P ${IMCBF_CHECK_RUN} -- ${ARGN})
endfunction()
