# SPDX-License-Identifier: Apache-2.0
# Run by the ctest test `qemu_null_trap` (qemu_test.cmake): the null-trap image (null_trap_main.c)
# once per access. With the MPU trap of firmware/armv7m a read, a write and a call through a null
# pointer must each end in the MemManage handler with the expected status (exit 0); the same read
# without the trap must complete (exit 1), so that the fault is the trap's doing.
include(${CMAKE_CURRENT_LIST_DIR}/require_image.cmake)
imcbf_require_qemu(qemu_null_trap)
set(expected "read=0;write=0;call=0;read-no-mpu=1")
set(bad "")
foreach(case IN LISTS expected)
  string(REPLACE "=" ";" kv "${case}")
  list(GET kv 0 access)
  list(GET kv 1 want)
  execute_process(COMMAND ${QEMU} -M ${MACHINE} -nographic -monitor none -serial none -kernel ${ELF}
                          -semihosting-config enable=on,target=native,arg=null_trap,arg=${access}
                  RESULT_VARIABLE rc TIMEOUT 60)
  message("qemu_null_trap: ${access}: exit ${rc} (expected ${want})")
  if(NOT rc STREQUAL "${want}")
    list(APPEND bad "${access} exited ${rc}, expected ${want} (1: no fault, 2: no MPU, 3: another fault or status, 4: bad argument)")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "qemu_null_trap: ${bad}")
endif()
