# SPDX-License-Identifier: Apache-2.0
# Golden outputs of the filter step (label "golden"): imcbf_golden_step prints the step's output,
# h_I, lambda and status for the benchmark's states under each configuration, and
# tools/scripts/golden.py compares a fresh run with the file committed for this build's
# precision, field by field within that precision's tolerance. Regenerate the files with
# `python3 tools/scripts/golden.py generate` (CONTRIBUTING.md).
add_executable(imcbf_golden_step golden_step.c)
target_link_libraries(imcbf_golden_step PRIVATE imcbf_bench_states)
target_compile_options(imcbf_golden_step PRIVATE ${IMCBF_WARNINGS})

if(IMCBF_USE_FLOAT)
  set(IMCBF_GOLDEN_PRECISION float)
else()
  set(IMCBF_GOLDEN_PRECISION double)
endif()
set(IMCBF_GOLDEN_FILE ${CMAKE_CURRENT_SOURCE_DIR}/data/step_${IMCBF_GOLDEN_PRECISION}.txt)
set(IMCBF_GOLDEN_PY ${PROJECT_SOURCE_DIR}/tools/scripts/golden.py)

if(IMCBF_PYTHON3)
  # exit code 0 and the summary line: a run that compared nothing cannot pass
  imcbf_add_checked_test(golden_step "golden: [1-9][0-9]* lines of ${IMCBF_GOLDEN_PRECISION} match"
                         ${IMCBF_PYTHON3} ${IMCBF_GOLDEN_PY} compare --exe $<TARGET_FILE:imcbf_golden_step>
                         --golden ${IMCBF_GOLDEN_FILE})
  # The comparator's negative self-test: the golden file with one value changed (h_I of one
  # nominal state's second step, by far more than the tolerance) must fail the comparison with
  # exit code 1, the message that names the state, the configuration, the field, the expected
  # and the got, and that one mismatch only.
  set(IMCBF_GOLDEN_DOCTORED ${CMAKE_CURRENT_BINARY_DIR}/step_${IMCBF_GOLDEN_PRECISION}_doctored.txt)
  add_test(NAME golden_step_doctor COMMAND ${IMCBF_PYTHON3} ${IMCBF_GOLDEN_PY} doctor
           --golden ${IMCBF_GOLDEN_FILE} --out ${IMCBF_GOLDEN_DOCTORED}
           --config default --index 3 --step 2 --field h_I)
  add_test(NAME golden_step_refuses_doctored COMMAND ${CMAKE_COMMAND} -DRC=1
           "-DREGEX=golden: MISMATCH state 3 config default field h_I: expected [^ ]+ got [^ ]+.*golden: 1 mismatches against"
           -P ${IMCBF_CHECK_RUN} -- ${IMCBF_PYTHON3} ${IMCBF_GOLDEN_PY} compare
           --exe $<TARGET_FILE:imcbf_golden_step> --golden ${IMCBF_GOLDEN_DOCTORED})
  set_tests_properties(golden_step_doctor PROPERTIES FIXTURES_SETUP golden_doctored)
  set_tests_properties(golden_step_refuses_doctored PROPERTIES FIXTURES_REQUIRED golden_doctored)
  set_tests_properties(golden_step golden_step_doctor golden_step_refuses_doctored
                       PROPERTIES LABELS "golden" TIMEOUT 120)
else()
  imcbf_add_missing_tool_test(golden_step "golden" "python3 not found (Debian: python3)")
endif()
