# SPDX-License-Identifier: Apache-2.0
# Out-of-tree consumer test of the installed imcbf package.
#
# Usage:
#   cmake -DIMCBF_SOURCE_DIR=<imcbf source> -DIMCBF_BINARY_DIR=<built imcbf build dir>
#         -DWORK_DIR=<scratch dir> -P run_consumer_test.cmake
#
# 1. cmake --install <IMCBF_BINARY_DIR> --prefix <WORK_DIR>/prefix
# 2. configure test/consumer against that prefix only (CMake package and pkg-config)
#    and check that it searched none of the repository's host-tool dependencies
# 3. build it and run both executables (consumer_cmake, consumer_pkgconfig)
# Any failure is a FATAL_ERROR.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/no_host_deps.cmake)

foreach(var IN ITEMS IMCBF_SOURCE_DIR IMCBF_BINARY_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "consumer test: -D${var}=<dir> is required")
  endif()
endforeach()
file(REAL_PATH "${IMCBF_SOURCE_DIR}" IMCBF_SOURCE_DIR)
file(REAL_PATH "${IMCBF_BINARY_DIR}" IMCBF_BINARY_DIR)
set(CONSUMER_SOURCE_DIR "${IMCBF_SOURCE_DIR}/test/consumer")
if(NOT EXISTS "${CONSUMER_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "consumer test: no consumer project at ${CONSUMER_SOURCE_DIR}")
endif()
if(NOT EXISTS "${IMCBF_BINARY_DIR}/CMakeCache.txt")
  message(FATAL_ERROR "consumer test: ${IMCBF_BINARY_DIR} is not a configured imcbf build dir")
endif()

# ---------------------------------------------------------------- settings of the main build
load_cache("${IMCBF_BINARY_DIR}" READ_WITH_PREFIX MAIN_
  IMCBF_USE_FLOAT CMAKE_C_COMPILER CMAKE_GENERATOR CMAKE_BUILD_TYPE CMAKE_MAKE_PROGRAM)
if(MAIN_IMCBF_USE_FLOAT)
  set(USE_FLOAT ON)
else()
  set(USE_FLOAT OFF)
endif()
set(CONFIG_ARGS)
if(NOT "${MAIN_CMAKE_BUILD_TYPE}" STREQUAL "")
  set(CONFIG_ARGS --config "${MAIN_CMAKE_BUILD_TYPE}")
endif()

set(PREFIX "${WORK_DIR}/prefix")
set(CONSUMER_BINARY_DIR "${WORK_DIR}/build")
file(REMOVE_RECURSE "${PREFIX}" "${CONSUMER_BINARY_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# Run a command; FATAL_ERROR with its output if it fails.
function(consumer_run what)
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)
  if(NOT rc STREQUAL "0")
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "consumer test: ${what} FAILED (exit ${rc})\n"
      "command: ${cmd}\n--- stdout:\n${out}\n--- stderr:\n${err}")
  endif()
  if(err MATCHES "CMake Warning|CMake Deprecation Warning")
    message(FATAL_ERROR "consumer test: ${what} printed a CMake warning:\n${err}")
  endif()
  message(STATUS "consumer test: ${what}: ok")
  set(CONSUMER_LAST_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

# ---------------------------------------------------------------- 1. install, then move the prefix
# The package must be relocatable: it is installed into one folder and used from another.
set(STAGING "${WORK_DIR}/staging")
file(REMOVE_RECURSE "${STAGING}")
consumer_run("install of ${IMCBF_BINARY_DIR} into ${STAGING}"
  "${CMAKE_COMMAND}" --install "${IMCBF_BINARY_DIR}" --prefix "${STAGING}" ${CONFIG_ARGS})
file(RENAME "${STAGING}" "${PREFIX}")
file(GLOB_RECURSE TARGET_FILES LIST_DIRECTORIES false "${PREFIX}/*/imcbfTargets*.cmake")
foreach(f IN LISTS TARGET_FILES)
  file(READ "${f}" text)
  foreach(bad IN ITEMS "${STAGING}" "${IMCBF_BINARY_DIR}" "${IMCBF_SOURCE_DIR}" "/usr/lib")
    string(FIND "${text}" "${bad}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "consumer test: ${f} names the absolute path ${bad}: the package is not relocatable")
    endif()
  endforeach()
endforeach()
# With the imcbf program built: it and its plot scripts are installed, and it runs from the prefix.
if(EXISTS "${IMCBF_BINARY_DIR}/tools/imcbf")
  foreach(f IN ITEMS bin/imcbf share/imcbf/plot/plot_sim.py share/imcbf/plot/plot_compare.py
                  share/imcbf/plot/plot_save.py)
    if(NOT EXISTS "${PREFIX}/${f}")
      message(FATAL_ERROR "consumer test: ${PREFIX}/${f} not installed")
    endif()
  endforeach()
  consumer_run("run of the installed imcbf program" "${PREFIX}/bin/imcbf" scenarios)
  if(NOT CONSUMER_LAST_OUTPUT MATCHES "paper-horizontal")
    message(FATAL_ERROR "consumer test: the installed imcbf did not list its scenarios: ${CONSUMER_LAST_OUTPUT}")
  endif()
endif()

# GNUInstallDirs libdir may be lib, lib64 or lib/<multiarch>: locate the installed files.
file(GLOB_RECURSE PC_FILES LIST_DIRECTORIES false "${PREFIX}/*/imcbf.pc")
list(LENGTH PC_FILES n_pc)
if(NOT n_pc EQUAL 1)
  message(FATAL_ERROR "consumer test: expected exactly one installed imcbf.pc under ${PREFIX}, found ${n_pc}: ${PC_FILES}")
endif()
get_filename_component(PC_DIR "${PC_FILES}" DIRECTORY)
file(GLOB_RECURSE CONFIG_FILES LIST_DIRECTORIES false "${PREFIX}/*/imcbfConfig.cmake")
if(CONFIG_FILES STREQUAL "")
  message(FATAL_ERROR "consumer test: no imcbfConfig.cmake installed under ${PREFIX}")
endif()
if(NOT EXISTS "${PREFIX}/include/imcbf/imcbf.h")
  message(FATAL_ERROR "consumer test: ${PREFIX}/include/imcbf/imcbf.h not installed")
endif()
# The license: its text beside the package, its SPDX identifier in the package and the .pc file.
file(GLOB_RECURSE LICENSE_FILES LIST_DIRECTORIES false "${PREFIX}/*/doc/imcbf/LICENSE")
if(LICENSE_FILES STREQUAL "")
  message(FATAL_ERROR "consumer test: no share/doc/imcbf/LICENSE installed under ${PREFIX}")
endif()
file(STRINGS "${PC_FILES}" PC_LICENSE REGEX "^License: Apache-2.0$")
if(PC_LICENSE STREQUAL "")
  message(FATAL_ERROR "consumer test: ${PC_FILES} has no 'License: Apache-2.0' field")
endif()

# The installed .pc states the configure-time CMAKE_INSTALL_PREFIX, which an install with
# --prefix does not change: relocate it with pkg-config's standard --define-variable.
file(STRINGS "${PC_FILES}" PC_PREFIX_LINE REGEX "^prefix=")
string(REGEX REPLACE "^prefix=" "" PC_PREFIX "${PC_PREFIX_LINE}")
if(NOT PC_PREFIX STREQUAL PREFIX)
  message(STATUS "consumer test: imcbf.pc has prefix=${PC_PREFIX}; relocating to ${PREFIX} with --define-variable")
endif()
set(ENV{PKG_CONFIG_PATH} "${PC_DIR}")

# ---------------------------------------------------------------- 2. configure the consumer
set(GEN_ARGS)
if(NOT "${MAIN_CMAKE_GENERATOR}" STREQUAL "")
  list(APPEND GEN_ARGS -G "${MAIN_CMAKE_GENERATOR}")
  if(NOT "${MAIN_CMAKE_MAKE_PROGRAM}" STREQUAL "")
    list(APPEND GEN_ARGS "-DCMAKE_MAKE_PROGRAM=${MAIN_CMAKE_MAKE_PROGRAM}")
  endif()
endif()
if(NOT "${MAIN_CMAKE_C_COMPILER}" STREQUAL "")
  list(APPEND GEN_ARGS "-DCMAKE_C_COMPILER=${MAIN_CMAKE_C_COMPILER}")
endif()
if(NOT "${MAIN_CMAKE_BUILD_TYPE}" STREQUAL "")
  list(APPEND GEN_ARGS "-DCMAKE_BUILD_TYPE=${MAIN_CMAKE_BUILD_TYPE}")
endif()
consumer_run("configure of the consumer project (IMCBF_USE_FLOAT=${USE_FLOAT})"
  "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${CONSUMER_BINARY_DIR}" ${GEN_ARGS}
  "-DCMAKE_PREFIX_PATH=${PREFIX}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
  "-DPKG_CONFIG_ARGN=--define-variable=prefix=${PREFIX}"
  "-DIMCBF_USE_FLOAT=${USE_FLOAT}")

consumer_host_deps("${CONSUMER_BINARY_DIR}" found)
if(NOT found STREQUAL "")
  message(FATAL_ERROR "consumer test: find_package(imcbf) searched host-tool dependencies: ${found}")
endif()
message(STATUS "consumer test: no host-tool dependency searched by the consumer")
# The package must be the one just installed, not one found elsewhere on the system.
load_cache("${CONSUMER_BINARY_DIR}" READ_WITH_PREFIX CONS_ imcbf_DIR)
file(REAL_PATH "${CONS_imcbf_DIR}" CONS_imcbf_DIR)
file(REAL_PATH "${PREFIX}" PREFIX_REAL)
string(FIND "${CONS_imcbf_DIR}/" "${PREFIX_REAL}/" pos)
if(NOT pos EQUAL 0)
  message(FATAL_ERROR "consumer test: find_package(imcbf) used ${CONS_imcbf_DIR}, not the package installed in ${PREFIX}")
endif()

# ---------------------------------------------------------------- 3. build and run
consumer_run("build of the consumer project"
  "${CMAKE_COMMAND}" --build "${CONSUMER_BINARY_DIR}" ${CONFIG_ARGS})

foreach(exe IN ITEMS consumer_cmake consumer_pkgconfig)
  file(GLOB_RECURSE exe_path LIST_DIRECTORIES false
    "${CONSUMER_BINARY_DIR}/${exe}" "${CONSUMER_BINARY_DIR}/${exe}.exe")
  list(FILTER exe_path EXCLUDE REGEX "/CMakeFiles/")
  if(exe_path STREQUAL "")
    message(FATAL_ERROR "consumer test: executable ${exe} not found in ${CONSUMER_BINARY_DIR}")
  endif()
  list(GET exe_path 0 exe_path)
  consumer_run("run of ${exe}" "${exe_path}")
  string(STRIP "${CONSUMER_LAST_OUTPUT}" exe_out)
  message(STATUS "  ${exe_out}")
endforeach()

message(STATUS "consumer test: PASSED (CMake package and pkg-config, IMCBF_USE_FLOAT=${USE_FLOAT})")
