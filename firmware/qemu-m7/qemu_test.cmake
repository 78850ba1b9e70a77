# ctest test `qemu` (label qemu) of the host build: the QEMU image and the host build of the same
# application core replay the same recorded stream; fw_compare checks that they agree and prints
# the instructions per filter step. The image is cross-built by `cmake --preset qemu-m7`
# (run-tests.sh does it first); without it the test is skipped. Only in the double-precision,
# uninstrumented host build (the image is double precision).
find_program(IMCBF_QEMU_SYSTEM_ARM qemu-system-arm)
set(IMCBF_QEMU_ELF "${PROJECT_SOURCE_DIR}/build/qemu-m7/firmware/qemu-m7/imcbf_qemu.elf" CACHE FILEPATH
    "The QEMU mps2-an500 image compared by the ctest test qemu")
if(IMCBF_QEMU_SYSTEM_ARM AND IMCBF_BUILD_TOOLS AND NOT IMCBF_USE_FLOAT AND NOT IMCBF_SANITIZE AND NOT IMCBF_COVERAGE)
  add_test(NAME qemu COMMAND ${CMAKE_COMMAND}
    -DQEMU=${IMCBF_QEMU_SYSTEM_ARM} -DELF=${IMCBF_QEMU_ELF} -DSTREAM=${IMCBF_FW_STREAM}
    -DHOST_REPLAY=$<TARGET_FILE:host_replay> -DCOMPARE=$<TARGET_FILE:fw_compare>
    -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/run_compare.cmake)
  set_tests_properties(qemu PROPERTIES LABELS "qemu" TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
