# SPDX-License-Identifier: Apache-2.0
# Run by the ctest tests `qemu_fixed_time` and `qemu_m4f_fixed_time` (qemu_test.cmake): the
# benchmark image on board MACHINE over a small adversarial set (40 samples per configuration:
# nominal, on the fence, at the speed limit, NaN input, rejected state), then
# tools/bench/check_fixed_time.py (instructions per step within 5%).
include(${CMAKE_CURRENT_LIST_DIR}/require_image.cmake)
imcbf_require_qemu(${TEST})
execute_process(COMMAND ${QEMU} -M ${MACHINE} -nographic -monitor none -serial none -icount shift=0,sleep=off
                        -kernel ${ELF} -semihosting-config enable=on,target=native,arg=bench,arg=40
                OUTPUT_FILE ${OUT}/qemu-fixed-time.txt RESULT_VARIABLE rc_qemu TIMEOUT 240)
if(NOT rc_qemu EQUAL 0)
  message(FATAL_ERROR "the QEMU benchmark image exited with ${rc_qemu} (4: a configuration does not initialise; 99: fault)")
endif()
execute_process(COMMAND ${PYTHON} ${CHECK} ${OUT}/qemu-fixed-time.txt 1.05 RESULT_VARIABLE rc_check)
if(NOT rc_check EQUAL 0)
  message(FATAL_ERROR "instructions per filter step are not fixed (see ${OUT}/qemu-fixed-time.txt)")
endif()
