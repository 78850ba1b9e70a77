# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(imcbf VERSION 0.1.0 LANGUAGES C DESCRIPTION "Implicit-CBF geofence safety filter for racing drones")

# ---------------------------------------------------------------- options
# The library and its install are always built. Everything else (the host programs, the tests,
# the Python bindings, the documentation gate, the host firmware core) is on by default only when
# imcbf is the top-level project: a firmware that takes imcbf with add_subdirectory() or
# FetchContent gets the library alone and needs no host tool. The presets turn everything on.
option(IMCBF_USE_FLOAT "Build the library with single-precision imcbf_real_t" OFF)
option(IMCBF_BUILD_TOOLS "Build the host support code (testkit/), the host programs (tools/) and the host firmware core (firmware/)" ${PROJECT_IS_TOP_LEVEL})
option(IMCBF_BUILD_SIM "Build the C++ truth simulator and the imcbf program (needs SUNDIALS, Eigen, NLopt, CLI11, nlohmann-json)" ${PROJECT_IS_TOP_LEVEL})
option(IMCBF_BUILD_TESTS "Build the ctest suite: unit, property, fuzz replay and proof tests (host only; needs IMCBF_BUILD_TOOLS)" ${PROJECT_IS_TOP_LEVEL})
option(IMCBF_BUILD_PYTHON "Build the shared library of the Python bindings (python/) and, with the tests, their pytest suite" ${PROJECT_IS_TOP_LEVEL})
option(IMCBF_BUILD_DOCS "With IMCBF_BUILD_TESTS: the Doxygen target imcbf_docs and its zero-warning test (needs doxygen)" ${PROJECT_IS_TOP_LEVEL})
option(IMCBF_WERROR "Treat compiler warnings as errors (on in every preset and in CI)" OFF)
option(IMCBF_SANITIZE "Build with ASan and UBSan" OFF)
option(IMCBF_COVERAGE "Build with gcov instrumentation" OFF)
option(IMCBF_LIBFUZZER "Build the libFuzzer binaries of the C++ fuzz targets instead of their replay drivers (a clang build with -fsanitize=fuzzer-no-link in its flags; fuzz/build.sh configures it)" OFF)
set(IMCBF_FIRMWARE "" CACHE STRING "Firmware image to cross-build with an arm-none-eabi toolchain file: qemu-m7, qemu-m4f, teensy41, or empty for none")
set_property(CACHE IMCBF_FIRMWARE PROPERTY STRINGS "" qemu-m7 qemu-m4f teensy41)
option(IMCBF_PLANTED_BUG "TEST ONLY: compile a deliberate defect into the filter (proves the campaign and fuzzer can fail)" OFF)
option(IMCBF_PLANTED_BUG_TRACK "TEST ONLY: a deliberate defect in the tracked fallback (its predicted state is not advanced)" OFF)
option(IMCBF_PLANTED_BUG_SATURATION "TEST ONLY: a deliberate defect in the tube (it contracts at the full feedback rate where the backup saturates)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# Release unless told otherwise, for this project only (never a parent project's build type).
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type: Debug, Release, RelWithDebInfo or MinSizeRel" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(IMCBF_WARNINGS -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Wstrict-prototypes
                   -Wmissing-prototypes -Wcast-qual -Wundef -Wpedantic)
# -Werror for every target of this project (C and C++), through CMake's own switch: a user build
# can still lift it with `cmake --compile-no-warning-as-error`.
set(CMAKE_COMPILE_WARNING_AS_ERROR ${IMCBF_WERROR})

# ---------------------------------------------------------------- library
add_library(imcbf STATIC
  lib/imcbf_error.c
  lib/imcbf_validation.c
  lib/imcbf_quad.c
  lib/imcbf_fence.c
  lib/imcbf_backup.c
  lib/imcbf_engine.c
  lib/imcbf_regulation.c
  lib/imcbf_filter.c
  lib/imcbf_quad_predict.c
  lib/imcbf_generic.c
  lib/imcbf_pendulum.c
  lib/imcbf_latency.c
  lib/imcbf_monitor.c
  lib/imcbf_robust.c
  lib/imcbf_airframe.c)
add_library(imcbf::imcbf ALIAS imcbf)
# The wire codecs (SBUS, CRSF, VectorNav), a library of their own: the filter does not need them.
add_library(imcbf_protocol STATIC
  lib/imcbf_codec.c
  lib/imcbf_sbus.c
  lib/imcbf_crsf.c
  lib/imcbf_vn.c)
add_library(imcbf::protocol ALIAS imcbf_protocol)

# What both flight libraries share: headers, warnings, the real type, sanitizers, coverage.
function(imcbf_flight_library target)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lib)
  target_compile_options(${target} PRIVATE ${IMCBF_WARNINGS})
  if(IMCBF_USE_FLOAT)
    target_compile_definitions(${target} PUBLIC IMCBF_USE_FLOAT)
  endif()
  if(IMCBF_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=all)
  endif()
  if(IMCBF_COVERAGE)
    target_compile_options(${target} PUBLIC --coverage -O0)
    target_link_options(${target} PUBLIC --coverage)
  endif()
endfunction()
imcbf_flight_library(imcbf)
imcbf_flight_library(imcbf_protocol)
# libm by name (glibc on the host, newlib on the cross presets): the exported package then says
# "m", not a path of the build machine, and a firmware that links imcbf::imcbf gets exp, tan, ...
target_link_libraries(imcbf PUBLIC m)
# A firmware build (cross-compiled library or a firmware image) holds flight code only:
# lib/imcbf_math.h turns the test-only sabotage switches into an #error there.
if(CMAKE_CROSSCOMPILING OR IMCBF_FIRMWARE)
  target_compile_definitions(imcbf PRIVATE IMCBF_FIRMWARE_BUILD)
  if(IMCBF_PLANTED_BUG OR IMCBF_PLANTED_BUG_TRACK OR IMCBF_PLANTED_BUG_SATURATION)
    message(FATAL_ERROR "IMCBF_PLANTED_BUG(_TRACK, _SATURATION)=ON is for host test builds only, never for a firmware or cross build")
  endif()
endif()
if(IMCBF_PLANTED_BUG)
  message(WARNING "IMCBF_PLANTED_BUG=ON: the filter is broken on purpose (test builds only)")
  target_compile_definitions(imcbf PRIVATE IMCBF_PLANTED_BUG)
endif()
if(IMCBF_PLANTED_BUG_TRACK)
  message(WARNING "IMCBF_PLANTED_BUG_TRACK=ON: the tracked fallback is broken on purpose (test builds only)")
  target_compile_definitions(imcbf PRIVATE IMCBF_PLANTED_BUG_TRACK)
endif()
if(IMCBF_PLANTED_BUG_SATURATION)
  message(WARNING "IMCBF_PLANTED_BUG_SATURATION=ON: the tube ignores the backup's saturation on purpose (test builds only)")
  target_compile_definitions(imcbf PRIVATE IMCBF_PLANTED_BUG_SATURATION)
endif()

# ---------------------------------------------------------------- install / export
set(IMCBF_LICENSE "Apache-2.0")  # SPDX identifier: the package's imcbf_LICENSE and the .pc file's License
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(TARGETS imcbf imcbf_protocol EXPORT imcbfTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/imcbf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT imcbfTargets NAMESPACE imcbf:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/imcbf)
configure_package_config_file(cmake/imcbfConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/imcbfConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/imcbf)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/imcbfConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/imcbfConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/imcbfConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/imcbf)
if(IMCBF_USE_FLOAT)
  set(IMCBF_PC_CFLAGS "-DIMCBF_USE_FLOAT")
else()
  set(IMCBF_PC_CFLAGS "")
endif()
# Relocatable: the prefix is found from the .pc file location, so `cmake --install --prefix` works.
file(RELATIVE_PATH IMCBF_PC_RELPREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(cmake/imcbf.pc.in ${CMAKE_CURRENT_BINARY_DIR}/imcbf.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/imcbf.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---------------------------------------------------------------- host programs and tests
if(NOT CMAKE_CROSSCOMPILING)
  if(IMCBF_BUILD_TESTS AND NOT IMCBF_BUILD_TOOLS)
    message(FATAL_ERROR "IMCBF_BUILD_TESTS=ON needs IMCBF_BUILD_TOOLS=ON (the tests link the closed-loop harness in testkit/)")
  endif()
  if(IMCBF_BUILD_SIM)
    # Host C++17 for the truth simulator, the imcbf program and their tests (never the firmware).
    enable_language(CXX)
    set(CMAKE_CXX_STANDARD 17)
    set(CMAKE_CXX_STANDARD_REQUIRED ON)
    set(CMAKE_CXX_EXTENSIONS OFF)
    find_package(Eigen3 3.3 REQUIRED NO_MODULE)
    find_package(SUNDIALS REQUIRED)
    find_package(NLopt REQUIRED)
    find_package(CLI11 REQUIRED)
    find_package(nlohmann_json 3 REQUIRED)
    # optional: MPI scale-out of imcbf campaign (Debian libopenmpi-dev, openmpi-bin)
    find_package(MPI COMPONENTS C QUIET)
  endif()
  if(IMCBF_BUILD_TOOLS)
    add_subdirectory(testkit)
    add_subdirectory(tools)
  endif()
  if(IMCBF_BUILD_TESTS)
    enable_testing()
    include(cmake/checked_test.cmake)  # imcbf_add_checked_test: exit code and output both checked
    include(cmake/skip_or_fail.cmake)
    if(IMCBF_BUILD_DOCS)
      include(cmake/Doxygen.cmake)
    endif()
    add_subdirectory(test)
    add_subdirectory(fuzz)
    if(NOT IMCBF_USE_FLOAT AND NOT IMCBF_SANITIZE AND NOT IMCBF_COVERAGE)
      add_subdirectory(proofs)  # Frama-C gates, label "proofs" (proofs/CMakeLists.txt)
    endif()
  endif()
endif()

# The Python bindings (python/imcbf over a shared build of the library): host, uninstrumented.
if(IMCBF_BUILD_PYTHON AND NOT CMAKE_CROSSCOMPILING AND NOT IMCBF_FIRMWARE AND NOT IMCBF_SANITIZE AND NOT IMCBF_COVERAGE)
  add_subdirectory(python)
endif()

# ---------------------------------------------------------------- firmware (app core, replay, images)
# On the host: the application core, the replay tools and their tests; cross: the image IMCBF_FIRMWARE.
if((NOT CMAKE_CROSSCOMPILING AND IMCBF_BUILD_TOOLS) OR (CMAKE_CROSSCOMPILING AND IMCBF_FIRMWARE))
  add_subdirectory(firmware)
endif()
