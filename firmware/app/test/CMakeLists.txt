# SPDX-License-Identifier: Apache-2.0
# Host tests of the application core (cmocka; the helpers of test/test_util.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
add_executable(test_app test_app.c)
target_include_directories(test_app PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(test_app PRIVATE imcbf_app imcbf_closedloop PkgConfig::CMOCKA m)
target_compile_options(test_app PRIVATE -Wall -Wextra -Wdouble-promotion)
target_compile_definitions(test_app PRIVATE _GNU_SOURCE)
add_test(NAME firmware_app COMMAND test_app)
set_tests_properties(firmware_app PROPERTIES LABELS "unit;firmware")

# The VN-200 bring-up against a scripted sensor (slow boot, saved at another baud, silent, refusing).
add_executable(test_vn_setup test_vn_setup.c)
target_include_directories(test_vn_setup PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(test_vn_setup PRIVATE imcbf_app PkgConfig::CMOCKA m)
target_compile_options(test_vn_setup PRIVATE -Wall -Wextra -Wdouble-promotion)
target_compile_definitions(test_vn_setup PRIVATE _GNU_SOURCE)
add_test(NAME firmware_vn_setup COMMAND test_vn_setup)
set_tests_properties(firmware_vn_setup PROPERTIES LABELS "unit;firmware")
