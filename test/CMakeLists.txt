# SPDX-License-Identifier: Apache-2.0
# ctest suite. cmocka comes from Debian's libcmocka-dev (found through pkg-config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

set(IMCBF_TEST_WARNINGS -Wall -Wextra -Wdouble-promotion)

function(imcbf_test_exe name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE imcbf_closedloop PkgConfig::CMOCKA m)
  target_compile_options(${name} PRIVATE ${IMCBF_TEST_WARNINGS})
  target_compile_definitions(${name} PRIVATE _GNU_SOURCE)
endfunction()

# One test program per unit of the library, test_<unit>.c for lib/imcbf_<unit>.c (label "unit");
# test_math, test_engine and test_validation reach internal headers of lib/ (the helpers whose
# contracts the proofs assume, the models' step operations, the validators' rule recorder).
foreach(unit error quad fence backup regulation math engine filter generic pendulum latency robust monitor
        airframe validation protocol)
  imcbf_test_exe(test_${unit})
  add_test(NAME ${unit} COMMAND test_${unit})
  set_tests_properties(${unit} PROPERTIES LABELS "unit")
endforeach()
target_include_directories(test_math PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_include_directories(test_engine PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_include_directories(test_validation PRIVATE ${PROJECT_SOURCE_DIR}/lib)

imcbf_test_exe(test_properties)
add_test(NAME properties COMMAND test_properties)
set_tests_properties(properties PROPERTIES LABELS "property")

imcbf_test_exe(test_invariance)
# 3,000 seeded runs per case; the sanitizer and coverage builds run 1,000 (they are ~10x slower).
# The quadrotor's scale evidence is the campaign (test/campaign: 10^5 runs on the model plant in
# CI), so these keep the two modes and the pendulum covered in every precision at a lower cost.
set(IMCBF_INVARIANCE_ENV "")
if(IMCBF_SANITIZE OR IMCBF_COVERAGE)
  set(IMCBF_INVARIANCE_ENV "IMCBF_INVARIANCE_RUNS=1000")
endif()
foreach(model quad pendulum)
  foreach(mode certified paper)
    add_test(NAME invariance_${model}_${mode} COMMAND test_invariance ${model} ${mode} 3000 1)
    set_tests_properties(invariance_${model}_${mode} PROPERTIES LABELS "invariance" TIMEOUT 1500
                         ENVIRONMENT "${IMCBF_INVARIANCE_ENV}")
  endforeach()
endforeach()

# the gates' self-tests and the evidence file (IMCBF_PYTHON3 is used by the campaign tests too)
include(${CMAKE_CURRENT_SOURCE_DIR}/gates.cmake)

if(IMCBF_BUILD_SIM AND IMCBF_BUILD_TOOLS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/truth/truth_tests.cmake)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)

# golden outputs of the filter step, compared field by field (test/golden; uses IMCBF_PYTHON3)
add_subdirectory(golden)

# Build guards (test/build_guard): mixing the real types fails at link time on a type-named
# symbol, and the test-only sabotage switches do not compile in a firmware build.
if(IMCBF_USE_FLOAT)
  set(IMCBF_WRONG_REAL "-UIMCBF_USE_FLOAT")
  set(IMCBF_RIGHT_REAL "-DIMCBF_USE_FLOAT")
  set(IMCBF_WRONG_SUFFIX "f64")
else()
  set(IMCBF_WRONG_REAL "-DIMCBF_USE_FLOAT")
  set(IMCBF_RIGHT_REAL "-UIMCBF_USE_FLOAT")
  set(IMCBF_WRONG_SUFFIX "f32")
endif()
set(IMCBF_GUARD_DIR ${CMAKE_CURRENT_SOURCE_DIR}/build_guard)
# the library's own instrumentation (sanitizers, coverage) must be linked into the user program too
set(IMCBF_GUARD_INSTRUMENT "")
if(IMCBF_SANITIZE)
  string(APPEND IMCBF_GUARD_INSTRUMENT "|-fsanitize=address,undefined")
endif()
if(IMCBF_COVERAGE)
  string(APPEND IMCBF_GUARD_INSTRUMENT "|--coverage")
endif()
set(IMCBF_GUARD_LINK "${CMAKE_C_COMPILER}${IMCBF_GUARD_INSTRUMENT}|-std=c11|-I${PROJECT_SOURCE_DIR}/include|${IMCBF_GUARD_DIR}/real_type_user.c|$<TARGET_FILE:imcbf>|-lm")
add_test(NAME build_guard_real_type
  COMMAND ${CMAKE_COMMAND}
    "-DFAIL_CMD=${IMCBF_GUARD_LINK}|${IMCBF_WRONG_REAL}|-o|${CMAKE_CURRENT_BINARY_DIR}/real_type_wrong"
    "-DCONTROL_CMD=${IMCBF_GUARD_LINK}|${IMCBF_RIGHT_REAL}|-o|${CMAKE_CURRENT_BINARY_DIR}/real_type_right"
    "-DEXPECT=undefined reference to .imcbf_filter_init_${IMCBF_WRONG_SUFFIX}"
    -P ${IMCBF_GUARD_DIR}/expect_failure.cmake)
set_tests_properties(build_guard_real_type PROPERTIES LABELS "unit")
set(IMCBF_GUARD_FW "${CMAKE_C_COMPILER}|-std=c11|-fsyntax-only|-I${PROJECT_SOURCE_DIR}/include|-I${PROJECT_SOURCE_DIR}/lib|${PROJECT_SOURCE_DIR}/lib/imcbf_filter.c")
foreach(sabotage IMCBF_PLANTED_BUG IMCBF_PROOF_BROKEN_REBOUND IMCBF_PROOF_BROKEN_WP)
  add_test(NAME build_guard_firmware_${sabotage}
    COMMAND ${CMAKE_COMMAND}
      "-DFAIL_CMD=${IMCBF_GUARD_FW}|-DIMCBF_FIRMWARE_BUILD|-D${sabotage}"
      "-DCONTROL_CMD=${IMCBF_GUARD_FW}|-D${sabotage}"
      "-DEXPECT=error: (#error )?\"test-only sabotage"
      -P ${IMCBF_GUARD_DIR}/expect_failure.cmake)
  set_tests_properties(build_guard_firmware_${sabotage} PROPERTIES LABELS "unit")
endforeach()
