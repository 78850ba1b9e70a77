# SPDX-License-Identifier: Apache-2.0
# Out-of-tree firmware consumer of an installed Cortex-M7 imcbf (cross-built with
# cmake/arm-none-eabi-m7.cmake): find_package(imcbf) must give a program that links, libm
# included. Driven by ../run_arm_consumer_test.cmake; not part of the main build.
cmake_minimum_required(VERSION 3.25)
project(imcbf_arm_consumer LANGUAGES C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
find_package(imcbf 0.1 REQUIRED CONFIG)
message(STATUS "imcbf package: ${imcbf_DIR}")
add_executable(consumer_arm main.c)
target_link_libraries(consumer_arm PRIVATE imcbf::imcbf)
target_compile_options(consumer_arm PRIVATE -Wall -Wextra -Werror)
# newlib without an operating system: the stub system calls
target_link_options(consumer_arm PRIVATE --specs=nosys.specs -Wl,--gc-sections)
