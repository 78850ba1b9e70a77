# SPDX-License-Identifier: Apache-2.0
# QEMU MPS2 images: mps2-an500 (Cortex-M7, FPv5-D16; `cmake --preset qemu-m7`, double, and
# `qemu-m7-float`) and mps2-an386 (Cortex-M4F, FPv4-SP-D16; `cmake --preset qemu-m4f`, float
# only). The application core replaying a recorded stream over semihosting, run by the ctest test
# `qemu` of the host build (qemu_test.cmake; `qemu_m4f` of the float host build), the benchmark
# image and the null-pointer trap image. The two boards share the memory map (mps2.ld) and the
# SysTick clock (icount.h).
#
# The runtime (startup, semihosting, instruction counter) is a library of its own, and
# imcbf_qemu_executable() links any program into an mps2-an500 image: a benchmark only needs its
# own main() (return value = exit code of qemu-system-arm), e.g.
#   add_executable(bench_step bench_step.c)
#   imcbf_qemu_executable(bench_step)
add_library(imcbf_qemu_rt STATIC startup.c semihost.c icount.c)
target_include_directories(imcbf_qemu_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(imcbf_qemu_rt PRIVATE ${IMCBF_WARNINGS})

function(imcbf_qemu_executable target)
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/mps2.ld)
  # whole archive: Reset_Handler and the vector table are only referenced by the linker script
  target_link_libraries(${target} PRIVATE -Wl,--whole-archive imcbf_qemu_rt -Wl,--no-whole-archive)
  target_compile_options(${target} PRIVATE ${IMCBF_WARNINGS})
  target_link_options(${target} PRIVATE -T${CMAKE_CURRENT_FUNCTION_LIST_DIR}/mps2.ld -nostartfiles
                      --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -Wl,-Map=${target}.map)
  add_custom_command(TARGET ${target} POST_BUILD COMMAND ${IMCBF_SIZE} ${target}.elf VERBATIM)
endfunction()

# On the single-precision FPU every double operation is a libgcc soft-float call: the build of the
# benchmark image fails if one is reachable from the filter's per-period functions, the measured
# span (check_no_double.py; it also lists every function of the image that uses one). The replay
# image is not gated: its application core converts latitude and longitude in double and its
# telemetry callback formats through double, and the check resolves the step's indirect calls to
# every address-taken function, which includes that callback.
if(IMCBF_FIRMWARE STREQUAL "qemu-m4f")
  if(NOT IMCBF_USE_FLOAT)
    message(FATAL_ERROR "IMCBF_FIRMWARE=qemu-m4f needs IMCBF_USE_FLOAT=ON (the Cortex-M4F has a single-precision FPU)")
  endif()
  find_program(IMCBF_OBJDUMP arm-none-eabi-objdump REQUIRED)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
endif()
function(imcbf_qemu_check_no_double target)
  if(IMCBF_FIRMWARE STREQUAL "qemu-m4f")
    add_custom_command(TARGET ${target} POST_BUILD
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/check_no_double.py ${IMCBF_OBJDUMP}
              $<TARGET_FILE:${target}> imcbf_filter_step imcbf_filter_step_timed VERBATIM)
  endif()
endfunction()

add_executable(imcbf_qemu main.c)
target_link_libraries(imcbf_qemu PRIVATE imcbf_replay)
imcbf_qemu_executable(imcbf_qemu)

# The benchmark image (BENCHMARKS.md): instructions per imcbf_filter_step with -icount shift=0 and
# the step's stack high-water mark, over the state set shared with the host benchmark.
add_executable(imcbf_qemu_bench bench_main.c ${PROJECT_SOURCE_DIR}/testkit/bench_states.c)
target_include_directories(imcbf_qemu_bench PRIVATE ${PROJECT_SOURCE_DIR}/testkit)
target_link_libraries(imcbf_qemu_bench PRIVATE imcbf::imcbf m)
imcbf_qemu_executable(imcbf_qemu_bench)
imcbf_qemu_check_no_double(imcbf_qemu_bench)

# The null-pointer trap image (ctest `qemu_null_trap`): the MPU code of the Teensy image
# (firmware/armv7m) faults a read, a write and a call through a null pointer.
add_executable(imcbf_qemu_null_trap null_trap_main.c ${PROJECT_SOURCE_DIR}/firmware/armv7m/mpu.c
               ${PROJECT_SOURCE_DIR}/firmware/armv7m/mpu_enable.c)
target_include_directories(imcbf_qemu_null_trap PRIVATE ${PROJECT_SOURCE_DIR}/firmware/armv7m)
imcbf_qemu_executable(imcbf_qemu_null_trap)
