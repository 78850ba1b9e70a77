# SPDX-License-Identifier: Apache-2.0
# Out-of-tree firmware consumer of the installed Cortex-M7 package.
#
# Usage:
#   cmake -DIMCBF_SOURCE_DIR=<imcbf source> -DWORK_DIR=<scratch dir> -P run_arm_consumer_test.cmake
#
# 1. configure and build the library with cmake/arm-none-eabi-m7.cmake (the arm-m7 preset's
#    settings) and install it into <WORK_DIR>/prefix
# 2. configure test/consumer/arm against that prefix with the same toolchain file and link it
# Without arm-none-eabi-gcc the test is skipped with a message, except under CI=true (then it fails).
cmake_minimum_required(VERSION 3.25)
foreach(var IN ITEMS IMCBF_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "arm consumer test: -D${var}=<dir> is required")
  endif()
endforeach()
find_program(ARM_GCC arm-none-eabi-gcc)
include(${IMCBF_SOURCE_DIR}/cmake/skip_or_fail.cmake)
if(NOT ARM_GCC)
  imcbf_skip_or_fail(consumer_arm_m7 "arm-none-eabi-gcc not found (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi)")
endif()
set(TOOLCHAIN "${IMCBF_SOURCE_DIR}/cmake/arm-none-eabi-m7.cmake")
set(LIB_BUILD "${WORK_DIR}/lib-build")
set(PREFIX "${WORK_DIR}/prefix")
set(CONSUMER_BUILD "${WORK_DIR}/consumer-build")
file(REMOVE_RECURSE "${PREFIX}" "${CONSUMER_BUILD}")

function(arm_run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "arm consumer test: ${what} FAILED (exit ${rc})\n--- stdout:\n${out}\n--- stderr:\n${err}")
  endif()
  message(STATUS "arm consumer test: ${what}: ok")
endfunction()

arm_run("configure of the library (arm-none-eabi-m7)" "${CMAKE_COMMAND}" -S "${IMCBF_SOURCE_DIR}" -B "${LIB_BUILD}"
  "-DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN}" -DCMAKE_BUILD_TYPE=Release -DIMCBF_BUILD_TESTS=OFF -DIMCBF_BUILD_TOOLS=OFF)
arm_run("build of the libraries" "${CMAKE_COMMAND}" --build "${LIB_BUILD}" --target imcbf imcbf_protocol -j 2)
arm_run("install into ${PREFIX}" "${CMAKE_COMMAND}" --install "${LIB_BUILD}" --prefix "${PREFIX}")
arm_run("configure of the consumer" "${CMAKE_COMMAND}" -S "${IMCBF_SOURCE_DIR}/test/consumer/arm" -B "${CONSUMER_BUILD}"
  "-DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${PREFIX}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
arm_run("link of the consumer (libm from the package)" "${CMAKE_COMMAND}" --build "${CONSUMER_BUILD}")
if(NOT EXISTS "${CONSUMER_BUILD}/consumer_arm")
  message(FATAL_ERROR "arm consumer test: ${CONSUMER_BUILD}/consumer_arm was not linked")
endif()
message(STATUS "arm consumer test: PASSED")
