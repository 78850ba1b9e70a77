# SPDX-License-Identifier: Apache-2.0
# Host test of the MPU region words shared by the Cortex-M7 images and of the Teensy 4.1 image's
# memory map (cmocka).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
add_executable(test_mpu test_mpu.c ../mpu.c ../../teensy41/mpu_map.c)
target_include_directories(test_mpu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_SOURCE_DIR}/../../teensy41)
target_link_libraries(test_mpu PRIVATE PkgConfig::CMOCKA)
target_compile_options(test_mpu PRIVATE ${IMCBF_WARNINGS})
add_test(NAME firmware_mpu COMMAND test_mpu)
set_tests_properties(firmware_mpu PROPERTIES LABELS "unit;firmware")
