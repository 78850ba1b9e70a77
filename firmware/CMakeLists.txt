# SPDX-License-Identifier: Apache-2.0
# Firmware: the portable application core (app/), the stream replay shared by the host and the
# QEMU image (replay/), and the target images (qemu-m7/, teensy41/, cross builds only, selected
# with IMCBF_FIRMWARE; qemu-m4f builds the images of qemu-m7/ for the Cortex-M4F board). See
# firmware/README.md.

add_library(imcbf_app STATIC app/imcbf_app.c app/imcbf_vn_setup.c)
target_include_directories(imcbf_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(imcbf_app PUBLIC imcbf::imcbf imcbf::protocol)
target_compile_options(imcbf_app PRIVATE ${IMCBF_WARNINGS})

add_library(imcbf_replay STATIC replay/fw_replay.c)
target_include_directories(imcbf_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/replay)
target_link_libraries(imcbf_replay PUBLIC imcbf_app)
target_compile_options(imcbf_replay PRIVATE ${IMCBF_WARNINGS})

if(NOT CMAKE_CROSSCOMPILING)
  if(IMCBF_BUILD_TOOLS)
    # the host replay tools: warnings of the project, -Werror through IMCBF_WERROR like every target
    set(IMCBF_FW_HOST_WARNINGS -Wall -Wextra -Wdouble-promotion)
    add_executable(gen_stream replay/gen_stream.c)
    target_link_libraries(gen_stream PRIVATE imcbf_replay imcbf_closedloop m)
    target_compile_options(gen_stream PRIVATE ${IMCBF_FW_HOST_WARNINGS})
    add_executable(host_replay replay/host_replay.c)
    target_link_libraries(host_replay PRIVATE imcbf_replay)
    target_compile_options(host_replay PRIVATE ${IMCBF_FW_HOST_WARNINGS})
    add_executable(fw_compare replay/fw_compare.c)
    target_link_libraries(fw_compare PRIVATE m)
    target_compile_options(fw_compare PRIVATE ${IMCBF_FW_HOST_WARNINGS})
    # The recorded stream, generated at build time by the committed generator.
    set(IMCBF_FW_STREAM ${CMAKE_CURRENT_BINARY_DIR}/stream.bin)
    add_custom_command(OUTPUT ${IMCBF_FW_STREAM} COMMAND gen_stream ${IMCBF_FW_STREAM} DEPENDS gen_stream
                       COMMENT "Generating the recorded receiver + navigation stream")
    add_custom_target(fw_stream ALL DEPENDS ${IMCBF_FW_STREAM})
  endif()
  if(IMCBF_BUILD_TESTS)
    add_subdirectory(app/test)
    add_subdirectory(armv7m/test)
    include(${CMAKE_CURRENT_SOURCE_DIR}/qemu-m7/qemu_test.cmake)
    # the Teensy 4.1 image of this source tree's teensy41 preset: every vector has a handler
    find_program(IMCBF_ARM_OBJCOPY arm-none-eabi-objcopy)
    add_test(NAME teensy41_vectors COMMAND ${CMAKE_COMMAND} -DOBJCOPY=${IMCBF_ARM_OBJCOPY}
             -DELF=${PROJECT_SOURCE_DIR}/build/teensy41/firmware/teensy41/imcbf_teensy41.elf -DOUT=${CMAKE_CURRENT_BINARY_DIR}
             -P ${CMAKE_CURRENT_SOURCE_DIR}/teensy41/check_vectors.cmake)
    set_tests_properties(teensy41_vectors PROPERTIES LABELS "firmware" SKIP_REGULAR_EXPRESSION "teensy41_vectors: SKIPPED")
    # ... and nothing is placed in the MPU's null-pointer trap, which the reset code sets up
    add_test(NAME teensy41_null_trap COMMAND ${CMAKE_COMMAND} -DOBJCOPY=${IMCBF_ARM_OBJCOPY}
             -DELF=${PROJECT_SOURCE_DIR}/build/teensy41/firmware/teensy41/imcbf_teensy41.elf
             -P ${CMAKE_CURRENT_SOURCE_DIR}/teensy41/check_null_trap.cmake)
    set_tests_properties(teensy41_null_trap PROPERTIES LABELS "firmware" SKIP_REGULAR_EXPRESSION "teensy41_null_trap: SKIPPED")
  endif()
else()
  find_program(IMCBF_SIZE arm-none-eabi-size REQUIRED)
  find_program(IMCBF_OBJCOPY arm-none-eabi-objcopy REQUIRED)
endif()
if(CMAKE_CROSSCOMPILING AND IMCBF_FIRMWARE MATCHES "^qemu-(m7|m4f)$")
  add_subdirectory(qemu-m7)
elseif(CMAKE_CROSSCOMPILING AND IMCBF_FIRMWARE STREQUAL "teensy41")
  add_subdirectory(teensy41)
endif()
