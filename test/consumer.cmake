# SPDX-License-Identifier: Apache-2.0
# Out-of-tree consumer test: install this build into a scratch prefix, then build and run
# test/consumer against it through find_package(imcbf) and through pkg-config.
# Included from test/CMakeLists.txt.
#
# Skipped for sanitizer and coverage builds: the installed static library would then need
# the consumer to link with the same -fsanitize / --coverage flags.
if(IMCBF_SANITIZE OR IMCBF_COVERAGE)
  message(STATUS "imcbf: consumer_out_of_tree test skipped (IMCBF_SANITIZE or IMCBF_COVERAGE is ON)")
else()
  add_test(NAME consumer_out_of_tree
    COMMAND ${CMAKE_COMMAND}
      -DIMCBF_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DIMCBF_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer_out_of_tree PROPERTIES
    LABELS packaging
    TIMEOUT 900
    FAIL_REGULAR_EXPRESSION "CMake Error|CMake Warning")
endif()

# A consumer that takes the source tree with add_subdirectory(): the library alone, no host-tool
# dependency searched (test/consumer/subdir).
add_test(NAME consumer_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DIMCBF_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DIMCBF_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_subdir_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_subdir_consumer_test.cmake)
set_tests_properties(consumer_subdirectory PROPERTIES
  LABELS packaging
  TIMEOUT 900
  FAIL_REGULAR_EXPRESSION "CMake Error|CMake Warning")

# The same against an installed Cortex-M7 package, cross-built with the toolchain file (a
# firmware project's find_package(imcbf) must link, libm included). Skipped with a message
# without arm-none-eabi-gcc, except under CI=true.
add_test(NAME consumer_arm_m7
  COMMAND ${CMAKE_COMMAND}
    -DIMCBF_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_arm_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_arm_consumer_test.cmake)
set_tests_properties(consumer_arm_m7 PROPERTIES LABELS packaging TIMEOUT 900
  SKIP_REGULAR_EXPRESSION "consumer_arm_m7: SKIPPED")
