# SPDX-License-Identifier: Apache-2.0
# Run a program and require both its exit code and a message:
#   cmake -DRC=<exit code> -DREGEX=<regular expression> [-DFORBID=<regular expression>] [-DEXPECT_FILE=<path>]
#         [-DABSENT_FILE=<path>] -P check_run.cmake -- <program> <arguments...>
# The regular expression is matched against stderr followed by stdout, and FORBID, when given,
# must not match it; EXPECT_FILE, when given, must exist afterwards (it is removed first);
# ABSENT_FILE, when given, must not exist afterwards (it is removed first). ctest's PASS_REGULAR_EXPRESSION alone ignores the
# exit code: tests that match output run through this script (imcbf_add_checked_test).
cmake_minimum_required(VERSION 3.25)
set(cmd "")
set(after_separator OFF)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE 1 ${last})
  if(after_separator)
    list(APPEND cmd "${CMAKE_ARGV${i}}")
  elseif(CMAKE_ARGV${i} STREQUAL "--")
    set(after_separator ON)
  endif()
endforeach()
if(DEFINED EXPECT_FILE)
  file(REMOVE "${EXPECT_FILE}")
endif()
if(DEFINED ABSENT_FILE)
  file(REMOVE "${ABSENT_FILE}")
endif()
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("exit code ${rc}\nstderr:\n${err}\nstdout:\n${out}")
if(NOT rc STREQUAL "${RC}")
  message(FATAL_ERROR "exit code ${rc}, expected ${RC}")
endif()
if(NOT "${err}${out}" MATCHES "${REGEX}")
  message(FATAL_ERROR "the output does not match '${REGEX}'")
endif()
if(DEFINED EXPECT_FILE AND NOT EXISTS "${EXPECT_FILE}")
  message(FATAL_ERROR "${EXPECT_FILE} was not written")
endif()
if(DEFINED FORBID AND "${err}${out}" MATCHES "${FORBID}")
  message(FATAL_ERROR "the output matches '${FORBID}', which it must not")
endif()
if(DEFINED ABSENT_FILE AND EXISTS "${ABSENT_FILE}")
  message(FATAL_ERROR "${ABSENT_FILE} was left behind")
endif()
