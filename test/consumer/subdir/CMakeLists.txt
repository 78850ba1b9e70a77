# SPDX-License-Identifier: Apache-2.0
# A firmware-like consumer that takes the imcbf source tree with add_subdirectory(): it must get
# the library alone, with no host tool searched. Driven by run_subdir_consumer_test.cmake.
cmake_minimum_required(VERSION 3.25)
project(imcbf_subdir_consumer LANGUAGES C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

set(IMCBF_SOURCE_DIR "" CACHE PATH "The imcbf source tree to add with add_subdirectory()")
if(NOT EXISTS "${IMCBF_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "subdir consumer: -DIMCBF_SOURCE_DIR=<imcbf source tree> is required")
endif()
add_subdirectory("${IMCBF_SOURCE_DIR}" imcbf)

# the consumer's own expectation of the precision (main.c checks it against imcbf_real_t)
if(IMCBF_USE_FLOAT)
  set(CONSUMER_EXPECT_FLOAT 1)
else()
  set(CONSUMER_EXPECT_FLOAT 0)
endif()
add_executable(consumer_subdir ../main.c)
target_link_libraries(consumer_subdir PRIVATE imcbf::imcbf)
target_compile_definitions(consumer_subdir PRIVATE CONSUMER_EXPECT_FLOAT=${CONSUMER_EXPECT_FLOAT})
target_compile_options(consumer_subdir PRIVATE -Wall -Wextra -Wpedantic -Werror)
