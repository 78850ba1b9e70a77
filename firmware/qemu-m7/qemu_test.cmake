# ctest test `qemu` (label qemu) of the host build: the QEMU image and the host build of the same
# application core replay the same recorded stream; fw_compare checks that they agree and prints
# the instructions per filter step. The image is cross-built by `cmake --preset qemu-m7`
# (run-tests.sh does it first) and found at IMCBF_QEMU_ELF; without it or without qemu-system-arm
# the test is skipped with a message saying how to get it, except under CI=true, where it fails
# (require_image.cmake). Only in the double-precision, uninstrumented host build (the image is
# double precision).
find_program(IMCBF_QEMU_SYSTEM_ARM qemu-system-arm)
set(IMCBF_QEMU_ELF "${PROJECT_SOURCE_DIR}/build/qemu-m7/firmware/qemu-m7/imcbf_qemu.elf" CACHE FILEPATH
    "The QEMU mps2-an500 image compared by the ctest test qemu")
set(IMCBF_QEMU_SKIP "qemu: SKIPPED|qemu_fixed_time: SKIPPED|qemu_null_trap: SKIPPED")
if(IMCBF_BUILD_TOOLS AND NOT IMCBF_USE_FLOAT AND NOT IMCBF_SANITIZE AND NOT IMCBF_COVERAGE)
  add_test(NAME qemu COMMAND ${CMAKE_COMMAND}
    -DQEMU=${IMCBF_QEMU_SYSTEM_ARM} -DELF=${IMCBF_QEMU_ELF} -DSTREAM=${IMCBF_FW_STREAM}
    -DHOST_REPLAY=$<TARGET_FILE:host_replay> -DCOMPARE=$<TARGET_FILE:fw_compare>
    -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/run_compare.cmake)
  set_tests_properties(qemu PROPERTIES LABELS "qemu" TIMEOUT 300 SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}")
  # the missing-image path itself: a clear message and a skip outside CI, a failure under CI=true
  if(IMCBF_BUILD_SIM)
    set(IMCBF_QEMU_MISSING -DQEMU=${IMCBF_QEMU_SYSTEM_ARM} -DELF=${CMAKE_CURRENT_BINARY_DIR}/no-such-image.elf
        -P ${CMAKE_CURRENT_LIST_DIR}/run_compare.cmake)
    add_test(NAME qemu_missing_image_message COMMAND ${CMAKE_COMMAND} -DRC=0
             "-DREGEX=qemu: SKIPPED: (qemu-system-arm not found|.*no-such-image.elf not found; build it with: cmake --preset qemu-m7)"
             -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -E env --unset=CI ${CMAKE_COMMAND} ${IMCBF_QEMU_MISSING})
    add_test(NAME qemu_missing_image_fails_in_ci COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=CI=true:"
             -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -E env CI=true ${CMAKE_COMMAND} ${IMCBF_QEMU_MISSING})
    set_tests_properties(qemu_missing_image_message qemu_missing_image_fails_in_ci PROPERTIES LABELS "qemu;packaging")
  endif()
endif()

# ctest test `qemu_fixed_time` (label qemu): the filter step's instruction count on the M7 is the
# same (within 5%) for nominal, fence, speed-limit, NaN-input and rejected-state samples.
set(IMCBF_QEMU_BENCH_ELF "${PROJECT_SOURCE_DIR}/build/qemu-m7/firmware/qemu-m7/imcbf_qemu_bench.elf" CACHE FILEPATH
    "The QEMU mps2-an500 benchmark image checked by the ctest test qemu_fixed_time")
find_program(IMCBF_PYTHON3 python3)
if(IMCBF_PYTHON3 AND NOT IMCBF_USE_FLOAT AND NOT IMCBF_SANITIZE AND NOT IMCBF_COVERAGE)
  add_test(NAME qemu_fixed_time COMMAND ${CMAKE_COMMAND}
    -DQEMU=${IMCBF_QEMU_SYSTEM_ARM} -DELF=${IMCBF_QEMU_BENCH_ELF} -DPYTHON=${IMCBF_PYTHON3}
    -DCHECK=${PROJECT_SOURCE_DIR}/tools/bench/check_fixed_time.py -DOUT=${CMAKE_CURRENT_BINARY_DIR}
    -P ${CMAKE_CURRENT_LIST_DIR}/run_fixed_time.cmake)
  set_tests_properties(qemu_fixed_time PROPERTIES LABELS "qemu" TIMEOUT 300 SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}")
elseif(NOT IMCBF_USE_FLOAT AND NOT IMCBF_SANITIZE AND NOT IMCBF_COVERAGE)
  include(${PROJECT_SOURCE_DIR}/cmake/skip_or_fail.cmake)
  imcbf_add_missing_tool_test(qemu_fixed_time "qemu" "python3 not found (Debian: python3)")
endif()
if(TEST qemu_fixed_time AND IMCBF_PYTHON3)
  # The gate can close: the same counts fail a 0.01% bound (the counts do vary by ~2%).
  add_test(NAME qemu_fixed_time_gate_closes
           COMMAND ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/bench/check_fixed_time.py
                   ${CMAKE_CURRENT_BINARY_DIR}/qemu-fixed-time.txt 1.0001)
  set_tests_properties(qemu_fixed_time PROPERTIES FIXTURES_SETUP qemu_fixed_time_counts)
  set_tests_properties(qemu_fixed_time_gate_closes PROPERTIES LABELS "qemu" WILL_FAIL TRUE
                       FIXTURES_REQUIRED qemu_fixed_time_counts)
endif()

# ctest test `qemu_null_trap` (label qemu): the MPU null-pointer trap of the Teensy image
# (firmware/armv7m) faults a read, a write and a call through a null pointer on the emulated M7.
set(IMCBF_QEMU_NULL_TRAP_ELF "${PROJECT_SOURCE_DIR}/build/qemu-m7/firmware/qemu-m7/imcbf_qemu_null_trap.elf" CACHE FILEPATH
    "The QEMU mps2-an500 null-pointer trap image checked by the ctest test qemu_null_trap")
add_test(NAME qemu_null_trap COMMAND ${CMAKE_COMMAND} -DQEMU=${IMCBF_QEMU_SYSTEM_ARM} -DELF=${IMCBF_QEMU_NULL_TRAP_ELF}
         -P ${CMAKE_CURRENT_LIST_DIR}/run_null_trap.cmake)
set_tests_properties(qemu_null_trap PROPERTIES LABELS "qemu" TIMEOUT 300 SKIP_REGULAR_EXPRESSION "${IMCBF_QEMU_SKIP}")
