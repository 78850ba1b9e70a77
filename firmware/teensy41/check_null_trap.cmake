# SPDX-License-Identifier: Apache-2.0
# ctest test `teensy41_null_trap`: the Teensy 4.1 image keeps the MPU's null-pointer trap
# (firmware/armv7m/mpu.h) empty and sets it up at reset, over its memory map:
# - no allocated section and no code or data symbol lies below 0x20 (the first 32 bytes of ITCM);
# - mpu_enable_map is in the image and the reset path (.boot) calls it;
# - the memory map it programs (fw_mpu_map) holds, word for word, the expected regions;
# - the stack starts DTCM, so that an overflow runs below it into the map's closed background.
#   cmake -DOBJCOPY=<arm-none-eabi-objcopy> -DELF=<imcbf_teensy41.elf> -P check_null_trap.cmake
# Without the image (built by `cmake --preset teensy41 && cmake --build --preset teensy41`) or
# the binutils the test is skipped with a message, except under CI=true, where it fails.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/skip_or_fail.cmake)
string(REGEX REPLACE "objcopy$" "nm" NM "${OBJCOPY}")
string(REGEX REPLACE "objcopy$" "objdump" OBJDUMP "${OBJCOPY}")
set(missing "")
if(NOT OBJCOPY OR NOT EXISTS "${NM}" OR NOT EXISTS "${OBJDUMP}")
  set(missing "arm-none-eabi-nm / objdump not found (Debian: binutils-arm-none-eabi)")
elseif(NOT EXISTS "${ELF}")
  set(missing "${ELF} not found; build it with: cmake --preset teensy41 && cmake --build --preset teensy41")
endif()
if(NOT missing STREQUAL "")
  imcbf_skip_or_fail(teensy41_null_trap "${missing}")
endif()
set(trap_end 32)
set(problems "")

# sections: objdump -h gives "idx name size vma lma off align" and a line of flags
execute_process(COMMAND "${OBJDUMP}" -h "${ELF}" OUTPUT_VARIABLE headers RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "teensy41_null_trap: objdump -h failed (${rc})")
endif()
string(REPLACE "\n" ";" lines "${headers}")
set(name "")
set(alloc_sections 0)
foreach(l IN LISTS lines)
  if(l MATCHES "^ *[0-9]+ ([^ ]+) +([0-9a-f]+) +([0-9a-f]+) +[0-9a-f]+ +[0-9a-f]+ +")
    set(name "${CMAKE_MATCH_1}")
    math(EXPR size "0x${CMAKE_MATCH_2}")
    math(EXPR vma "0x${CMAKE_MATCH_3}")
  elseif(NOT name STREQUAL "" AND l MATCHES "ALLOC")
    math(EXPR alloc_sections "${alloc_sections} + 1")
    if(size GREATER 0 AND vma LESS trap_end)
      list(APPEND problems "section ${name} at ${vma}")
    endif()
    if(name STREQUAL ".stack")
      set(stack_vma ${vma})
    endif()
    set(name "")
  else()
    set(name "")
  endif()
endforeach()
# the stack starts DTCM (0x20000000) and grows down: an overflow runs into the closed background
if(NOT DEFINED stack_vma OR NOT stack_vma EQUAL 536870912)
  message(FATAL_ERROR "teensy41_null_trap: the .stack section does not start DTCM at 0x20000000 (${stack_vma})")
endif()
if(alloc_sections LESS 3)
  message(FATAL_ERROR "teensy41_null_trap: could not read the section headers of ${ELF}")
endif()

# symbols: address, type, name; code, read-only data, data and bss (absolute symbols of the
# linker script, such as _stack_size, are numbers, not places)
execute_process(COMMAND "${NM}" "${ELF}" OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "teensy41_null_trap: nm failed (${rc})")
endif()
string(REPLACE "\n" ";" lines "${syms}")
set(placed 0)
foreach(l IN LISTS lines)
  if(l MATCHES "^([0-9a-f]+) ([tTrRdDbBwWvV]) (.+)$")
    math(EXPR placed "${placed} + 1")
    math(EXPR at "0x${CMAKE_MATCH_1}")
    if(at LESS trap_end)
      list(APPEND problems "symbol ${CMAKE_MATCH_3} at ${at}")
    endif()
  endif()
endforeach()
if(placed LESS 100)
  message(FATAL_ERROR "teensy41_null_trap: only ${placed} symbols read from ${ELF}")
endif()
if(problems)
  message(FATAL_ERROR "teensy41_null_trap: placed inside the null-pointer trap (below 0x20): ${problems}")
endif()

# the setup: mpu_enable_map defined and called from the reset code in .boot (directly or
# through a veneer), with the image's map; the trap is the highest region of every map it programs
if(NOT syms MATCHES "[0-9a-f]+ T mpu_enable_map\n")
  message(FATAL_ERROR "teensy41_null_trap: mpu_enable_map is not in ${ELF}")
endif()
execute_process(COMMAND "${OBJDUMP}" -d -j .boot "${ELF}" OUTPUT_VARIABLE boot RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT boot MATCHES "\tbl\t[0-9a-f]+ <(__)?mpu_enable_map(_veneer)?>")
  message(FATAL_ERROR "teensy41_null_trap: the reset code does not call mpu_enable_map")
endif()

# the memory map in the image (firmware/teensy41/mpu_map.h), word for word: base, log2 of the
# size, RASR attributes of each region; written out here from the RT1062 memory map
set(expect_map
  0x00000000 32 0x10000000   # background: 4 GiB, no access, execute-never, strongly ordered
  0x00000000 17 0x07080000   # ITCM 128 KiB: read-only, executable, normal not cacheable
  0x20000000 18 0x13080000   # DTCM 256 KiB: read-write, execute-never
  0x20200000 20 0x130B0000   # OCRAM 1 MiB: read-write, execute-never, write-back
  0x40000000 26 0x13100000   # peripherals 64 MiB: read-write, execute-never, device
  0x60000000 24 0x070B0000)  # flash 16 MiB: read-only, executable, write-back
execute_process(COMMAND "${NM}" -S "${ELF}" OUTPUT_VARIABLE sized RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT sized MATCHES "([0-9a-f]+) ([0-9a-f]+) [TRDtrd] fw_mpu_map\n")
  message(FATAL_ERROR "teensy41_null_trap: the memory map fw_mpu_map is not in ${ELF}")
endif()
math(EXPR map_at "0x${CMAKE_MATCH_1}")
math(EXPR map_size "0x${CMAKE_MATCH_2}")
list(LENGTH expect_map n_expect)
math(EXPR want_size "${n_expect} * 4")
if(NOT map_size EQUAL want_size)
  message(FATAL_ERROR "teensy41_null_trap: fw_mpu_map is ${map_size} bytes, the expected map ${want_size}")
endif()
math(EXPR map_end "${map_at} + ${map_size}" OUTPUT_FORMAT HEXADECIMAL)
math(EXPR map_at_hex "${map_at}" OUTPUT_FORMAT HEXADECIMAL)
execute_process(COMMAND "${OBJDUMP}" -s -j .text --start-address=${map_at_hex} --stop-address=${map_end} "${ELF}"
                OUTPUT_VARIABLE dump RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "teensy41_null_trap: objdump -s of fw_mpu_map failed (${rc})")
endif()
# " 11830 00000000 20000000 00000010 00000000  ...." -> the words, little-endian
set(words "")
string(REPLACE "\n" ";" lines "${dump}")
foreach(l IN LISTS lines)
  if(l MATCHES "^ [0-9a-f]+ (([0-9a-f]+ ?)+)  ")
    string(REGEX MATCHALL "[0-9a-f]+" groups "${CMAKE_MATCH_1}")
    foreach(g IN LISTS groups)
      string(LENGTH "${g}" glen)
      if(glen EQUAL 8)
        string(REGEX REPLACE "^(..)(..)(..)(..)$" "\\4\\3\\2\\1" be "${g}")
        math(EXPR w "0x${be}")
        list(APPEND words ${w})
      endif()
    endforeach()
  endif()
endforeach()
list(LENGTH words n_words)
if(NOT n_words EQUAL n_expect)
  message(FATAL_ERROR "teensy41_null_trap: read ${n_words} words of fw_mpu_map, expected ${n_expect}")
endif()
math(EXPR last "${n_expect} - 1")
foreach(i RANGE ${last})
  list(GET words ${i} got)
  list(GET expect_map ${i} want)
  math(EXPR want "${want}")
  if(NOT got EQUAL want)
    math(EXPR region "${i} / 3")
    math(EXPR got_hex "${got}" OUTPUT_FORMAT HEXADECIMAL)
    message(FATAL_ERROR "teensy41_null_trap: fw_mpu_map region ${region}, word ${i}: ${got_hex}, expected ${want}")
  endif()
endforeach()
math(EXPR regions "${n_expect} / 3")
message("teensy41_null_trap: nothing below 0x20 (${alloc_sections} allocated sections, ${placed} symbols); the reset code calls mpu_enable_map; the image's memory map has the ${regions} expected regions (closed background, ITCM, DTCM, OCRAM, peripherals, flash) under the trap; the stack starts DTCM")
