# SPDX-License-Identifier: Apache-2.0
# expect_failure.cmake: run a compiler command that must fail for a stated reason, and a control
# command that must succeed (so that the failure is not an unrelated breakage of the harness).
#
#   cmake -DFAIL_CMD=<args|...> -DEXPECT=<regex> -DCONTROL_CMD=<args|...> -P expect_failure.cmake
#
# Arguments are separated by '|'. The test passes only if FAIL_CMD exits non-zero with output
# that matches EXPECT and CONTROL_CMD exits 0.
foreach(var FAIL_CMD EXPECT CONTROL_CMD)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "expect_failure.cmake: ${var} is not set")
  endif()
endforeach()
string(REPLACE "|" ";" fail_cmd "${FAIL_CMD}")
string(REPLACE "|" ";" control_cmd "${CONTROL_CMD}")

execute_process(COMMAND ${control_cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "control command failed (rc=${rc}), the harness is broken:\n${control_cmd}\n${out}")
endif()

execute_process(COMMAND ${fail_cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc EQUAL 0)
  message(FATAL_ERROR "command succeeded but must fail:\n${fail_cmd}\n${out}")
endif()
if(NOT out MATCHES "${EXPECT}")
  message(FATAL_ERROR "command failed, but not for the expected reason (${EXPECT}):\n${fail_cmd}\n${out}")
endif()
message(STATUS "failed as expected (${EXPECT})")
