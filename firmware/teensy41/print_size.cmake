# SPDX-License-Identifier: Apache-2.0
# Prints the flash and RAM use of the Teensy image from `arm-none-eabi-size -A`:
# flash = everything loaded from FlexSPI (boot header, code, read-only data, initial data);
# ITCM = code and read-only data copied at reset (of the 128 KiB less the 32-byte null-pointer
# trap at 0, which holds nothing); DTCM = data, bss and stack.
execute_process(COMMAND ${SIZE} -A -d ${ELF} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "size failed")
endif()
set(sec_boot 0)
set(sec_text 0)
set(sec_exidx 0)
set(sec_data 0)
set(sec_bss 0)
set(sec_stack 0)
string(REPLACE "\n" ";" lines "${out}")
foreach(l IN LISTS lines)
  if(l MATCHES "^\\.(boot|text|ARM\\.exidx|data|bss|stack)[ \t]+([0-9]+)")
    set(name "${CMAKE_MATCH_1}")
    if(name STREQUAL "ARM.exidx")
      set(name exidx)
    endif()
    set(sec_${name} ${CMAKE_MATCH_2})
  endif()
endforeach()
math(EXPR flash "${sec_boot} + ${sec_text} + ${sec_exidx} + ${sec_data}")
math(EXPR itcm "${sec_text}")
math(EXPR dtcm "${sec_data} + ${sec_bss} + ${sec_stack}")
message("Teensy 4.1 image: flash ${flash} bytes (boot header and startup ${sec_boot}), "
        "ITCM ${itcm} of 131040 bytes, DTCM ${dtcm} of 262144 bytes (data ${sec_data}, bss ${sec_bss}, stack ${sec_stack})")
