# QEMU mps2-an500 image (Cortex-M7, FPv5-D16): the application core replaying a recorded stream
# over semihosting. Built by `cmake --preset qemu-m7`; run by the ctest test `qemu` of the host
# build (qemu_test.cmake).
add_executable(imcbf_qemu startup.c semihost.c icount.c main.c)
set_target_properties(imcbf_qemu PROPERTIES SUFFIX ".elf")
target_link_libraries(imcbf_qemu PRIVATE imcbf_replay)
target_compile_options(imcbf_qemu PRIVATE ${IMCBF_WARNINGS})
target_link_options(imcbf_qemu PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld -nostartfiles
                    --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -Wl,-Map=imcbf_qemu.map)
set_target_properties(imcbf_qemu PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
add_custom_command(TARGET imcbf_qemu POST_BUILD COMMAND ${IMCBF_SIZE} imcbf_qemu.elf VERBATIM)
