# SPDX-License-Identifier: Apache-2.0
# Out-of-tree consumer of an installed imcbf: checks the CMake package (imcbf::imcbf)
# and the pkg-config file (imcbf.pc) both give a working compile and link.
# Driven by run_consumer_test.cmake; not part of the main build.
cmake_minimum_required(VERSION 3.25)
project(imcbf_consumer LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

# What the installed library was built with. Used only as an expectation that main.c
# checks: the IMCBF_USE_FLOAT define itself must come from the package / .pc file.
option(IMCBF_USE_FLOAT "The installed imcbf was built with single precision" OFF)
if(IMCBF_USE_FLOAT)
  set(CONSUMER_EXPECT_FLOAT 1)
else()
  set(CONSUMER_EXPECT_FLOAT 0)
endif()

set(CONSUMER_WARNINGS -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Wstrict-prototypes
                      -Wmissing-prototypes -Wcast-qual -Wundef -Wpedantic -Werror)

# ------------------------------------------------ 1. CMake package
find_package(imcbf 0.1 REQUIRED CONFIG)
message(STATUS "imcbf package: ${imcbf_DIR} (version ${imcbf_VERSION})")
if(NOT imcbf_LICENSE STREQUAL "Apache-2.0")
  message(FATAL_ERROR "the imcbf package states the license '${imcbf_LICENSE}', expected Apache-2.0")
endif()
add_executable(consumer_cmake main.c)
target_link_libraries(consumer_cmake PRIVATE imcbf::imcbf)
target_compile_definitions(consumer_cmake PRIVATE CONSUMER_EXPECT_FLOAT=${CONSUMER_EXPECT_FLOAT})
target_compile_options(consumer_cmake PRIVATE ${CONSUMER_WARNINGS})

# ------------------------------------------------ 2. pkg-config
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMCBF REQUIRED IMPORTED_TARGET imcbf)
message(STATUS "imcbf.pc: version ${IMCBF_VERSION}, cflags '${IMCBF_CFLAGS}', libs '${IMCBF_LDFLAGS}'")
add_executable(consumer_pkgconfig main.c)
target_link_libraries(consumer_pkgconfig PRIVATE PkgConfig::IMCBF)
target_compile_definitions(consumer_pkgconfig PRIVATE CONSUMER_EXPECT_FLOAT=${CONSUMER_EXPECT_FLOAT})
target_compile_options(consumer_pkgconfig PRIVATE ${CONSUMER_WARNINGS})
