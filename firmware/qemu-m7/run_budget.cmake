# SPDX-License-Identifier: Apache-2.0
# Run by the ctest tests `qemu_budget` and `qemu_m4f_budget` (qemu_test.cmake): the benchmark
# image on board MACHINE over the ceiling file's number of states, then
# tools/bench/check_budget.py for BOARD against the committed ceilings (tools/bench/budget.json),
# then a copy of the ceilings one instruction below the measured medians for the test that the
# gate closes (tools/bench/doctor_ceilings.py; OUT/budget-doctored.json).
include(${CMAKE_CURRENT_LIST_DIR}/require_image.cmake)
imcbf_require_qemu(${TEST})
file(READ ${CEILINGS} budget_json)
string(JSON states GET "${budget_json}" states)
execute_process(COMMAND ${QEMU} -M ${MACHINE} -nographic -monitor none -serial none -icount shift=0,sleep=off
                        -kernel ${ELF} -semihosting-config enable=on,target=native,arg=bench,arg=${states}
                OUTPUT_FILE ${OUT}/qemu-budget.txt RESULT_VARIABLE rc_qemu TIMEOUT 240)
if(NOT rc_qemu EQUAL 0)
  message(FATAL_ERROR "the QEMU benchmark image exited with ${rc_qemu} (4: a configuration does not initialise; 99: fault)")
endif()
execute_process(COMMAND ${PYTHON} ${BENCH_DIR}/check_budget.py --ceilings ${CEILINGS} --board ${BOARD}
                        --qemu ${BOARD}=${OUT}/qemu-budget.txt RESULT_VARIABLE rc_check)
if(NOT rc_check EQUAL 0)
  message(FATAL_ERROR "a median exceeds its ceiling in ${CEILINGS} (or a figure is missing; see above)")
endif()
execute_process(COMMAND ${PYTHON} ${BENCH_DIR}/doctor_ceilings.py ${CEILINGS} ${OUT}/qemu-budget.txt ${BOARD}
                        ${OUT}/budget-doctored.json RESULT_VARIABLE rc_doctor)
if(NOT rc_doctor EQUAL 0)
  message(FATAL_ERROR "doctor_ceilings.py failed")
endif()
# and a copy whose `default` entry of BOARD claims everything on (it has no latency prediction),
# for the test that the everything-on check closes
string(JSON n LENGTH "${budget_json}" ceilings)
math(EXPR last "${n} - 1")
set(marked "${budget_json}")
foreach(i RANGE ${last})
  string(JSON name GET "${budget_json}" ceilings ${i} configuration)
  string(JSON board GET "${budget_json}" ceilings ${i} board)
  if(name STREQUAL "default" AND board STREQUAL "${BOARD}")
    string(JSON marked SET "${marked}" ceilings ${i} everything_on true)
  endif()
endforeach()
file(WRITE ${OUT}/budget-not-everything-on.json "${marked}")
