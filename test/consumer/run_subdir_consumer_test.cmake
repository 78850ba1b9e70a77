# SPDX-License-Identifier: Apache-2.0
# A consumer that takes the imcbf source tree with add_subdirectory() (test/consumer/subdir).
#
# Usage:
#   cmake -DIMCBF_SOURCE_DIR=<imcbf source> -DIMCBF_BINARY_DIR=<configured imcbf build dir>
#         -DWORK_DIR=<scratch dir> -P run_subdir_consumer_test.cmake
#
# 1. configure test/consumer/subdir (the same compiler, generator and precision as the main build)
# 2. check that none of the repository's host-tool dependencies was searched, that imcbf's
#    host parts defaulted to OFF and that the same check finds them in the main build's cache
# 3. build the consumer (the library and nothing else of imcbf) and run it
# Any failure is a FATAL_ERROR.
cmake_minimum_required(VERSION 3.25)
foreach(var IN ITEMS IMCBF_SOURCE_DIR IMCBF_BINARY_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "subdir consumer test: -D${var}=<dir> is required")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/no_host_deps.cmake)

load_cache("${IMCBF_BINARY_DIR}" READ_WITH_PREFIX MAIN_
  IMCBF_USE_FLOAT CMAKE_C_COMPILER CMAKE_GENERATOR CMAKE_MAKE_PROGRAM)
set(BUILD "${WORK_DIR}/build")
file(REMOVE_RECURSE "${BUILD}")
set(GEN_ARGS)
if(NOT "${MAIN_CMAKE_GENERATOR}" STREQUAL "")
  list(APPEND GEN_ARGS -G "${MAIN_CMAKE_GENERATOR}")
  if(NOT "${MAIN_CMAKE_MAKE_PROGRAM}" STREQUAL "")
    list(APPEND GEN_ARGS "-DCMAKE_MAKE_PROGRAM=${MAIN_CMAKE_MAKE_PROGRAM}")
  endif()
endif()
if(MAIN_IMCBF_USE_FLOAT)
  set(USE_FLOAT ON)
else()
  set(USE_FLOAT OFF)
endif()

function(subdir_run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)
  if(NOT rc STREQUAL "0")
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "subdir consumer test: ${what} FAILED (exit ${rc})\ncommand: ${cmd}\n"
      "--- stdout:\n${out}\n--- stderr:\n${err}")
  endif()
  if(err MATCHES "CMake Warning|CMake Deprecation Warning")
    message(FATAL_ERROR "subdir consumer test: ${what} printed a CMake warning:\n${err}")
  endif()
  message(STATUS "subdir consumer test: ${what}: ok")
  set(SUBDIR_LAST_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

# ---------------------------------------------------------------- 1. configure
subdir_run("configure of the consumer (add_subdirectory, IMCBF_USE_FLOAT=${USE_FLOAT})"
  "${CMAKE_COMMAND}" -S "${IMCBF_SOURCE_DIR}/test/consumer/subdir" -B "${BUILD}" ${GEN_ARGS}
  "-DCMAKE_C_COMPILER=${MAIN_CMAKE_C_COMPILER}" -DCMAKE_BUILD_TYPE=Release
  "-DIMCBF_SOURCE_DIR=${IMCBF_SOURCE_DIR}" "-DIMCBF_USE_FLOAT=${USE_FLOAT}")

# ---------------------------------------------------------------- 2. what was searched
consumer_host_deps("${BUILD}" found)
if(NOT found STREQUAL "")
  message(FATAL_ERROR "subdir consumer test: the configure searched host-tool dependencies: ${found}")
endif()
load_cache("${BUILD}" READ_WITH_PREFIX SUB_ IMCBF_BUILD_TOOLS IMCBF_BUILD_SIM IMCBF_BUILD_TESTS
  IMCBF_BUILD_PYTHON IMCBF_BUILD_DOCS IMCBF_WERROR)
foreach(opt IN ITEMS IMCBF_BUILD_TOOLS IMCBF_BUILD_SIM IMCBF_BUILD_TESTS IMCBF_BUILD_PYTHON IMCBF_BUILD_DOCS IMCBF_WERROR)
  if(NOT DEFINED SUB_${opt} OR SUB_${opt})
    message(FATAL_ERROR "subdir consumer test: ${opt} is '${SUB_${opt}}' in a subproject, expected OFF")
  endif()
endforeach()
# the control: the same check does find the dependencies of the full build
consumer_host_deps("${IMCBF_BINARY_DIR}" main_found)
if(main_found STREQUAL "")
  message(FATAL_ERROR "subdir consumer test: the check found no host-tool dependency in the main build's cache either: it checks nothing")
endif()
list(LENGTH main_found n_main)
message(STATUS "subdir consumer test: no host-tool dependency searched (the main build's cache shows ${n_main})")

# ---------------------------------------------------------------- 3. build (all) and run
subdir_run("build of the consumer" "${CMAKE_COMMAND}" --build "${BUILD}" -j 2)
foreach(host_program IN ITEMS tools/imcbf fuzz/fuzz_api_replay firmware/gen_stream python/libimcbf_shared.so)
  if(EXISTS "${BUILD}/imcbf/${host_program}")
    message(FATAL_ERROR "subdir consumer test: the consumer's build made imcbf's ${host_program}")
  endif()
endforeach()
subdir_run("run of consumer_subdir" "${BUILD}/consumer_subdir")
string(STRIP "${SUBDIR_LAST_OUTPUT}" out)
message(STATUS "  ${out}")
message(STATUS "subdir consumer test: PASSED")
