# SPDX-License-Identifier: Apache-2.0
# Teensy 4.1 image (i.MX RT1062): `cmake --preset teensy41 && cmake --build --preset teensy41`
# builds imcbf_teensy41.elf and imcbf_teensy41.hex (for teensy_loader_cli) and prints flash and
# RAM use. See firmware/README.md.
add_executable(imcbf_teensy41 boot.c startup.c clock.c lpuart.c watchdog.c main.c mpu_map.c
               ${CMAKE_CURRENT_SOURCE_DIR}/../armv7m/mpu.c ${CMAKE_CURRENT_SOURCE_DIR}/../armv7m/mpu_enable.c)
target_include_directories(imcbf_teensy41 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../armv7m)
set_target_properties(imcbf_teensy41 PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/teensy41.ld)
target_link_libraries(imcbf_teensy41 PRIVATE imcbf_replay)
target_compile_options(imcbf_teensy41 PRIVATE ${IMCBF_WARNINGS})
target_link_options(imcbf_teensy41 PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/teensy41.ld -nostartfiles
                    --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -Wl,-Map=imcbf_teensy41.map)
add_custom_command(TARGET imcbf_teensy41 POST_BUILD
  COMMAND ${IMCBF_OBJCOPY} -O ihex imcbf_teensy41.elf imcbf_teensy41.hex
  COMMAND ${CMAKE_COMMAND} -DSIZE=${IMCBF_SIZE} -DELF=imcbf_teensy41.elf -P ${CMAKE_CURRENT_SOURCE_DIR}/print_size.cmake
  VERBATIM)
