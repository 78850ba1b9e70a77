# SPDX-License-Identifier: Apache-2.0
# ctest tests of the QEMU images (label qemu), registered in the uninstrumented host build of the
# image's precision: the double build runs the Cortex-M7 images of the qemu-m7 preset (board
# mps2-an500), the float build the Cortex-M4F images of the qemu-m4f preset (board mps2-an386).
#   qemu / qemu_m4f: the image and the host build of the same application core replay the same
#     recorded stream; fw_compare checks that they agree and prints the instructions per step.
#   qemu_fixed_time / qemu_m4f_fixed_time: the filter step's instruction count is the same (within
#     5%) for nominal, fence, speed-limit, NaN-input and rejected-state samples.
#   qemu_null_trap (M7): the MPU null-pointer trap of the Teensy image.
# The images are cross-built by their presets (run-tests.sh does it first) and found at the cache
# paths below; without one or without qemu-system-arm a test is skipped with a message saying how to
# get it, except under CI=true, where it fails (require_image.cmake).
find_program(IMCBF_QEMU_SYSTEM_ARM qemu-system-arm)
find_program(IMCBF_PYTHON3 python3)
include(${PROJECT_SOURCE_DIR}/cmake/skip_or_fail.cmake)
if(IMCBF_SANITIZE OR IMCBF_COVERAGE)
  return()
endif()
if(IMCBF_USE_FLOAT)
  set(qemu_preset qemu-m4f)
  set(qemu_machine mps2-an386)
  set(qemu_tests qemu_m4f)
  # Both builds are IEEE-754 single precision without contraction and the frames must be equal,
  # but the library's expf, sinf and tanf are newlib's on the image and glibc's on the host, which
  # differ in the last place. The tube's share of the feedback (min over the backup's reserves)
  # can carry such a difference into h_I where a reserve is small. With the latency history made
  # of the frames sent (11-bit channels, the same bits on both sides) rather than the filter's own
  # outputs, the recorded stream shows h_I within 1.2e-7 m and lambda within 1.8e-7, every frame
  # and status equal; within 1e-5.
  set(qemu_tol 1e-5)
else()
  set(qemu_preset qemu-m7)
  set(qemu_machine mps2-an500)
  set(qemu_tests qemu)
  # both builds are IEEE-754 double without contraction; in practice they are bit-identical
  set(qemu_tol 1e-9)
endif()
# cache variables of their own per board (a build directory configured before keeps its entries)
set(qemu_dir "${PROJECT_SOURCE_DIR}/build/${qemu_preset}/firmware/qemu-m7")
string(TOUPPER "IMCBF_${qemu_tests}" qemu_var)
set(${qemu_var}_ELF "${qemu_dir}/imcbf_qemu.elf" CACHE FILEPATH
    "The QEMU image compared by the ctest test ${qemu_tests} (preset ${qemu_preset})")
set(${qemu_var}_BENCH_ELF "${qemu_dir}/imcbf_qemu_bench.elf" CACHE FILEPATH
    "The QEMU benchmark image checked by the ctest test ${qemu_tests}_fixed_time (preset ${qemu_preset})")
set(qemu_elf "${${qemu_var}_ELF}")
set(qemu_bench_elf "${${qemu_var}_BENCH_ELF}")
set(IMCBF_QEMU_SKIP "${qemu_tests}: SKIPPED|${qemu_tests}_fixed_time: SKIPPED|${qemu_tests}_fixed_time_gate_closes: SKIPPED|qemu_null_trap: SKIPPED")
set(qemu_args -DQEMU=${IMCBF_QEMU_SYSTEM_ARM} -DMACHINE=${qemu_machine} -DPRESET=${qemu_preset})

if(IMCBF_BUILD_TOOLS)
  add_test(NAME ${qemu_tests} COMMAND ${CMAKE_COMMAND} -DTEST=${qemu_tests} ${qemu_args}
    -DELF=${qemu_elf} -DSTREAM=${IMCBF_FW_STREAM} -DTOL=${qemu_tol}
    -DHOST_REPLAY=$<TARGET_FILE:host_replay> -DCOMPARE=$<TARGET_FILE:fw_compare>
    -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/run_compare.cmake)
  set_tests_properties(${qemu_tests} PROPERTIES LABELS "qemu" TIMEOUT 300 SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}")
  # the missing-image path itself: a clear message and a skip outside CI, a failure under CI=true
  if(IMCBF_BUILD_SIM AND NOT IMCBF_USE_FLOAT)
    set(IMCBF_QEMU_MISSING -DTEST=qemu ${qemu_args} -DELF=${CMAKE_CURRENT_BINARY_DIR}/no-such-image.elf
        -P ${CMAKE_CURRENT_LIST_DIR}/run_compare.cmake)
    add_test(NAME qemu_missing_image_message COMMAND ${CMAKE_COMMAND} -DRC=0
             "-DREGEX=qemu: SKIPPED: (qemu-system-arm not found|.*no-such-image.elf not found; build it with: cmake --preset qemu-m7)"
             -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -E env --unset=CI ${CMAKE_COMMAND} ${IMCBF_QEMU_MISSING})
    add_test(NAME qemu_missing_image_fails_in_ci COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=CI=true:"
             -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -E env CI=true ${CMAKE_COMMAND} ${IMCBF_QEMU_MISSING})
    set_tests_properties(qemu_missing_image_message qemu_missing_image_fails_in_ci PROPERTIES LABELS "qemu;packaging")
  endif()
endif()

if(IMCBF_PYTHON3)
  add_test(NAME ${qemu_tests}_fixed_time COMMAND ${CMAKE_COMMAND} -DTEST=${qemu_tests}_fixed_time ${qemu_args}
    -DELF=${qemu_bench_elf} -DPYTHON=${IMCBF_PYTHON3}
    -DCHECK=${PROJECT_SOURCE_DIR}/tools/bench/check_fixed_time.py -DOUT=${CMAKE_CURRENT_BINARY_DIR}
    -P ${CMAKE_CURRENT_LIST_DIR}/run_fixed_time.cmake)
  set_tests_properties(${qemu_tests}_fixed_time PROPERTIES LABELS "qemu" TIMEOUT 300
                       SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}")
  # The gate can close: the same counts fail a 0.01% bound (the counts do vary by ~2%); the exit
  # code and the message are both required, so a missing counts file does not pass.
  add_test(NAME ${qemu_tests}_fixed_time_gate_closes COMMAND ${CMAKE_COMMAND}
           -DTEST=${qemu_tests}_fixed_time_gate_closes ${qemu_args} -DELF=${qemu_bench_elf} -DRC=1
           "-DREGEX=configuration\\(s\\) exceed max/min 1.0001" -P ${CMAKE_CURRENT_LIST_DIR}/run_gate.cmake --
           ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/bench/check_fixed_time.py
           ${CMAKE_CURRENT_BINARY_DIR}/qemu-fixed-time.txt 1.0001)
  set_tests_properties(${qemu_tests}_fixed_time PROPERTIES FIXTURES_SETUP ${qemu_tests}_fixed_time_counts)
  set_tests_properties(${qemu_tests}_fixed_time_gate_closes PROPERTIES LABELS "qemu"
                       FIXTURES_REQUIRED ${qemu_tests}_fixed_time_counts SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}")
  # The instruction budget (tools/bench/budget.json, BENCHMARKS.md): the medians of this board
  # within their committed ceilings; and the gate closes: ceilings one instruction below the medians
  # just measured fail, with exit code 1 and a message naming the configuration, the board, the
  # median and the ceiling (both are required).
  if(IMCBF_USE_FLOAT)
    set(qemu_board m4f-float)
  else()
    set(qemu_board m7-double)
  endif()
  add_test(NAME ${qemu_tests}_budget COMMAND ${CMAKE_COMMAND} -DTEST=${qemu_tests}_budget ${qemu_args}
    -DELF=${qemu_bench_elf} -DPYTHON=${IMCBF_PYTHON3} -DBOARD=${qemu_board}
    -DCEILINGS=${PROJECT_SOURCE_DIR}/tools/bench/budget.json -DBENCH_DIR=${PROJECT_SOURCE_DIR}/tools/bench
    -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/run_budget.cmake)
  set_tests_properties(${qemu_tests}_budget PROPERTIES LABELS "qemu" TIMEOUT 300
                       SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}|${qemu_tests}_budget: SKIPPED"
                       FIXTURES_SETUP ${qemu_tests}_budget_counts)
  add_test(NAME ${qemu_tests}_budget_gate_closes COMMAND ${CMAKE_COMMAND}
           -DTEST=${qemu_tests}_budget_gate_closes ${qemu_args} -DELF=${qemu_bench_elf} -DRC=1
           "-DREGEX=FAIL: configuration default, board ${qemu_board} \\([^)]*\\): median [0-9]+ instructions per step exceeds its ceiling [0-9]+"
           -P ${CMAKE_CURRENT_LIST_DIR}/run_gate.cmake --
           ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/bench/check_budget.py
           --ceilings ${CMAKE_CURRENT_BINARY_DIR}/budget-doctored.json --board ${qemu_board}
           --qemu ${qemu_board}=${CMAKE_CURRENT_BINARY_DIR}/qemu-budget.txt)
  set_tests_properties(${qemu_tests}_budget_gate_closes PROPERTIES LABELS "qemu"
                       FIXTURES_REQUIRED ${qemu_tests}_budget_counts
                       SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}|${qemu_tests}_budget_gate_closes: SKIPPED")
  # an entry marked everything on whose configuration has a feature off fails too
  add_test(NAME ${qemu_tests}_budget_everything_on_closes COMMAND ${CMAKE_COMMAND}
           -DTEST=${qemu_tests}_budget_everything_on_closes ${qemu_args} -DELF=${qemu_bench_elf} -DRC=1
           "-DREGEX=FAIL: configuration default, board ${qemu_board} \\([^)]*\\): marked everything_on but has off: latency prediction"
           -P ${CMAKE_CURRENT_LIST_DIR}/run_gate.cmake --
           ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/bench/check_budget.py
           --ceilings ${CMAKE_CURRENT_BINARY_DIR}/budget-not-everything-on.json --board ${qemu_board}
           --qemu ${qemu_board}=${CMAKE_CURRENT_BINARY_DIR}/qemu-budget.txt)
  set_tests_properties(${qemu_tests}_budget_everything_on_closes PROPERTIES LABELS "qemu"
                       FIXTURES_REQUIRED ${qemu_tests}_budget_counts
                       SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}|${qemu_tests}_budget_everything_on_closes: SKIPPED")
else()
  imcbf_add_missing_tool_test(${qemu_tests}_fixed_time "qemu" "python3 not found (Debian: python3)")
endif()

if(IMCBF_USE_FLOAT)
  # The post-build gate of the M4F benchmark image (check_no_double.py, run by the qemu-m4f build)
  # can close: the benchmark's own state generator computes in double, so a double-precision
  # helper is reachable from it and the check fails, naming the path.
  find_program(IMCBF_ARM_OBJDUMP arm-none-eabi-objdump)
  if(IMCBF_PYTHON3 AND IMCBF_ARM_OBJDUMP)
    add_test(NAME qemu_m4f_no_double_gate_closes COMMAND ${CMAKE_COMMAND} -DTEST=qemu_m4f_no_double_gate_closes
             ${qemu_args} -DELF=${qemu_bench_elf} -DRC=1
             "-DREGEX=double-precision helper reachable: __[a-z0-9_]+ <- [^\n]*bench_sample"
             -P ${CMAKE_CURRENT_LIST_DIR}/run_gate.cmake -- ${IMCBF_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/check_no_double.py
             ${IMCBF_ARM_OBJDUMP} ${qemu_bench_elf} bench_sample)
    set_tests_properties(qemu_m4f_no_double_gate_closes PROPERTIES LABELS "qemu"
                         SKIP_REGULAR_EXPRESSION "qemu_m4f_no_double_gate_closes: SKIPPED")
  else()
    imcbf_add_missing_tool_test(qemu_m4f_no_double_gate_closes "qemu"
                                "python3 or arm-none-eabi-objdump not found (Debian: python3 gcc-arm-none-eabi)")
  endif()
else()
  # ctest test `qemu_null_trap` (label qemu): the MPU null-pointer trap of the Teensy image
  # (firmware/armv7m) faults a read, a write and a call through a null pointer on the emulated M7.
  set(IMCBF_QEMU_NULL_TRAP_ELF "${qemu_dir}/imcbf_qemu_null_trap.elf" CACHE FILEPATH
      "The QEMU mps2-an500 null-pointer trap image checked by the ctest test qemu_null_trap")
  add_test(NAME qemu_null_trap COMMAND ${CMAKE_COMMAND} ${qemu_args} -DELF=${IMCBF_QEMU_NULL_TRAP_ELF}
           -P ${CMAKE_CURRENT_LIST_DIR}/run_null_trap.cmake)
  set_tests_properties(qemu_null_trap PROPERTIES LABELS "qemu" TIMEOUT 300 SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}")
endif()
