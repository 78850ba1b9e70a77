# SPDX-License-Identifier: Apache-2.0
# Run by the ctest tests `qemu` and `qemu_m4f` (qemu_test.cmake): host replay and QEMU replay
# (board MACHINE) of the same stream, then fw_compare with tolerance TOL on h_I and lambda (the
# test's reason for it is in qemu_test.cmake). Frames and integer telemetry must be equal. Writes
# host.txt, qemu.txt and qemu-compare.txt (the printed figures) to OUT.
include(${CMAKE_CURRENT_LIST_DIR}/require_image.cmake)
imcbf_require_qemu(${TEST})
execute_process(COMMAND ${HOST_REPLAY} ${STREAM} OUTPUT_FILE ${OUT}/host.txt RESULT_VARIABLE rc_host)
if(NOT rc_host EQUAL 0)
  message(FATAL_ERROR "host_replay failed (${rc_host})")
endif()
string(TIMESTAMP t0 "%s")
execute_process(COMMAND ${QEMU} -M ${MACHINE} -nographic -monitor none -serial none -icount shift=0,sleep=off
                        -kernel ${ELF} -semihosting-config enable=on,target=native,arg=imcbf_qemu.elf,arg=${STREAM}
                OUTPUT_FILE ${OUT}/qemu.txt RESULT_VARIABLE rc_qemu TIMEOUT 240)
string(TIMESTAMP t1 "%s")
math(EXPR secs "${t1} - ${t0}")
if(NOT rc_qemu EQUAL 0)
  message(FATAL_ERROR "the QEMU image exited with ${rc_qemu} (99: fault; 2, 3: arguments or stream file; 11..14: stream error)")
endif()
execute_process(COMMAND ${COMPARE} ${OUT}/host.txt ${OUT}/qemu.txt ${TOL} OUTPUT_VARIABLE report RESULT_VARIABLE rc_cmp)
string(APPEND report "QEMU run: ${secs} s wall\n")
file(WRITE ${OUT}/qemu-compare.txt "${report}")
message("${report}")
if(NOT rc_cmp EQUAL 0)
  message(FATAL_ERROR "host and QEMU outputs differ (see ${OUT}/host.txt and ${OUT}/qemu.txt)")
endif()
