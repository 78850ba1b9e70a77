# SPDX-License-Identifier: Apache-2.0
# Self-tests of the gates' own machinery (label "gates"), and the evidence file of the long runs.
# Included from test/CMakeLists.txt.
include(${PROJECT_SOURCE_DIR}/cmake/skip_or_fail.cmake)

# cmake/check_run.cmake, the wrapper of every test that matches output: a program whose output
# matches but whose exit code is not the expected one fails it (ctest's PASS_REGULAR_EXPRESSION
# alone would pass it), and so does the right exit code with the wrong output.
set(IMCBF_MATCHING_EXIT_3 sh -c "echo gate-marker: ok && exit 3")  # no ";": CMake would split the argument there
add_test(NAME check_run_nonzero_exit_fails COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=exit code 3, expected 0"
         -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -DRC=0 "-DREGEX=gate-marker: ok" -P ${IMCBF_CHECK_RUN} -- ${IMCBF_MATCHING_EXIT_3})
add_test(NAME check_run_mismatch_fails COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=the output does not match 'gate-marker: other'"
         -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -DRC=0 "-DREGEX=gate-marker: other" -P ${IMCBF_CHECK_RUN} -- sh -c "echo gate-marker: ok")
imcbf_add_checked_test(check_run_exit_0_and_match_passes "gate-marker: ok" sh -c "echo gate-marker: ok")
# FORBID: a forbidden match fails; ABSENT_FILE: a file left behind fails
add_test(NAME check_run_forbid_fails COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=matches 'gate-marker: bad', which it must not"
         -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -DRC=0 "-DREGEX=gate-marker: ok" "-DFORBID=gate-marker: bad" -P ${IMCBF_CHECK_RUN}
         -- sh -c "echo gate-marker: ok && echo gate-marker: bad")
add_test(NAME check_run_absent_file_fails COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=gate-left.txt was left behind"
         -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -DRC=0 "-DREGEX=gate-marker: ok" -DABSENT_FILE=${CMAKE_CURRENT_BINARY_DIR}/gate-left.txt
         -P ${IMCBF_CHECK_RUN} -- sh -c "echo gate-marker: ok > ${CMAKE_CURRENT_BINARY_DIR}/gate-left.txt && echo gate-marker: ok")
set_tests_properties(check_run_nonzero_exit_fails check_run_mismatch_fails check_run_exit_0_and_match_passes
                     check_run_forbid_fails check_run_absent_file_fails PROPERTIES LABELS "gates")

# No registered test of this build uses PASS_REGULAR_EXPRESSION (ctest's listing, json-v1); the
# self-test: a listing with one such test is refused and names it.
find_program(IMCBF_PYTHON3 python3 DOC "Python 3 interpreter of the gate and evidence tests")
if(IMCBF_PYTHON3)
  add_test(NAME test_properties COMMAND ${IMCBF_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/gates/check_test_properties.py
           ${CMAKE_CTEST_COMMAND} ${CMAKE_BINARY_DIR})
  add_test(NAME test_properties_refuses_pass_regex COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=PASS_REGULAR_EXPRESSION.*: regex_only"
           -P ${IMCBF_CHECK_RUN} -- ${IMCBF_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/gates/check_test_properties.py
           --json ${CMAKE_CURRENT_LIST_DIR}/gates/pass_regex_listing.json)
  set_tests_properties(test_properties test_properties_refuses_pass_regex PROPERTIES LABELS "gates")
  # The figures the documents quote (tools/scripts/figures.py): each agrees with docs/figures.json,
  # the file one command generates; a wrong figure and a figure of no key are refused, and so is
  # each quoted figure changed in its last digit.
  set(IMCBF_FIGURES_DOCS ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/user-guide.md)
  add_test(NAME docs_figures COMMAND ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/scripts/figures.py check ${IMCBF_FIGURES_DOCS})
  add_test(NAME docs_figures_refuses_wrong COMMAND ${CMAKE_COMMAND} -DRC=1
           "-DREGEX=figure 'library.filter_sizeof_bytes' is quoted as -1.*figure 'no.such.figure' is not in"
           -P ${IMCBF_CHECK_RUN} -- ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/scripts/figures.py check
           ${CMAKE_CURRENT_LIST_DIR}/gates/figures_wrong.md)
  add_test(NAME docs_figures_catches_changes COMMAND ${IMCBF_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/gates/check_figures_mutation.py
           ${PROJECT_SOURCE_DIR}/tools/scripts/figures.py ${CMAKE_CURRENT_BINARY_DIR}/figures_mutation ${IMCBF_FIGURES_DOCS})
  set_tests_properties(docs_figures docs_figures_refuses_wrong docs_figures_catches_changes PROPERTIES LABELS "gates;docs")
  # The MC/DC gate (tools/scripts/mcdc.sh --min): passes at its minimum with every uncovered
  # condition justified; fails below it, on an unjustified condition and on a stale justification.
  add_test(NAME mcdc_gate COMMAND ${IMCBF_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/gates/check_mcdc_report.py
           ${PROJECT_SOURCE_DIR}/tools/scripts/mcdc_report.py)
  set_tests_properties(mcdc_gate PROPERTIES LABELS "gates")
  # The license: an SPDX identifier line in every source file git tracks (tools/scripts/spdx.py,
  # whose EXCLUDED list names the folders left out); the self-test: a missing line fails check.
  imcbf_add_checked_test(spdx "spdx: [0-9]+ of [0-9]+ source files carry the line"
                         ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/scripts/spdx.py check)
  imcbf_add_checked_test(spdx_refuses_missing "check fails on a missing line and passes after apply"
                         ${IMCBF_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/gates/check_spdx.py
                         ${PROJECT_SOURCE_DIR}/tools/scripts/spdx.py ${CMAKE_CURRENT_BINARY_DIR}/spdx_scratch)
  set_tests_properties(spdx spdx_refuses_missing PROPERTIES LABELS "gates")
  # Function length (tools/scripts/function_length.py, pmccabe's count): every function of the
  # folders it lists within their limit; the self-test: a fixture's 86-line function over 80 fails.
  find_program(IMCBF_PMCCABE pmccabe DOC "pmccabe, for the function length gate")
  if(IMCBF_PMCCABE)
    imcbf_add_checked_test(function_length "function_length: tools/cli: [1-9][0-9]* functions"
                           ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/scripts/function_length.py check)
    add_test(NAME function_length_refuses_long COMMAND ${CMAKE_COMMAND} -DRC=1
             "-DREGEX=FAIL: [^ ]*long_function.c:5: long_function is 86 lines, over the limit 80"
             -P ${IMCBF_CHECK_RUN} -- ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/scripts/function_length.py
             check --limit 80 ${CMAKE_CURRENT_LIST_DIR}/gates/long_function.c)
    set_tests_properties(function_length function_length_refuses_long PROPERTIES LABELS "gates")
  else()
    imcbf_add_missing_tool_test(function_length "gates" "pmccabe not found (Debian: pmccabe)")
  endif()
else()
  imcbf_add_missing_tool_test(test_properties "gates" "python3 not found (Debian: python3)")
endif()

# A tool that CMake did not find (imcbf_add_missing_tool_test): skipped with its message outside
# CI, a failure under CI=true.
set(IMCBF_MISSING_TOOL -DTEST=gate_probe "-DMISSING=frobnicator not found" -P ${PROJECT_SOURCE_DIR}/cmake/missing_tool.cmake)
add_test(NAME missing_tool_skips_outside_ci COMMAND ${CMAKE_COMMAND} -DRC=0 "-DREGEX=gate_probe: SKIPPED: frobnicator not found"
         -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -E env --unset=CI ${CMAKE_COMMAND} ${IMCBF_MISSING_TOOL})
add_test(NAME missing_tool_fails_in_ci COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=gate_probe: frobnicator not found \\(CI=true"
         -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -E env CI=true ${CMAKE_COMMAND} ${IMCBF_MISSING_TOOL})
set_tests_properties(missing_tool_skips_outside_ci missing_tool_fails_in_ci PROPERTIES LABELS "gates")

# The Frama-C scripts on a PATH without frama-c, why3 or the provers (only dirname, which they
# call before looking): exit 77 (ctest SKIP) outside CI, exit 1 under CI=true.
find_program(IMCBF_BASH bash DOC "bash, for the gate self-tests" REQUIRED)
find_program(IMCBF_DIRNAME dirname DOC "dirname, for the gate self-tests" REQUIRED)
set(IMCBF_NO_TOOLS_PATH ${CMAKE_CURRENT_BINARY_DIR}/no-tools-path)
file(MAKE_DIRECTORY ${IMCBF_NO_TOOLS_PATH})
file(CREATE_LINK ${IMCBF_DIRNAME} ${IMCBF_NO_TOOLS_PATH}/dirname SYMBOLIC)
foreach(gate "wp;proofs/wp/run_wp.sh;" "eva;proofs/eva/run_eva.sh;filter" "eva_float;proofs/eva/run_eva.sh;--float;filter")
  list(GET gate 0 name)
  list(GET gate 1 script)
  list(SUBLIST gate 2 -1 args)
  set(run ${IMCBF_BASH} ${PROJECT_SOURCE_DIR}/${script} ${args})
  add_test(NAME ${name}_missing_tools_skip_outside_ci COMMAND ${CMAKE_COMMAND} -DRC=77 "-DREGEX=SKIPPED: frama-c"
           -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -E env --unset=CI PATH=${IMCBF_NO_TOOLS_PATH} ${run})
  add_test(NAME ${name}_missing_tools_fail_in_ci COMMAND ${CMAKE_COMMAND} -DRC=1 "-DREGEX=FAIL: frama-c.*CI=true"
           -P ${IMCBF_CHECK_RUN} -- ${CMAKE_COMMAND} -E env CI=true PATH=${IMCBF_NO_TOOLS_PATH} ${run})
  set_tests_properties(${name}_missing_tools_skip_outside_ci ${name}_missing_tools_fail_in_ci PROPERTIES LABELS "gates;proofs")
endforeach()

# docs/evidence.json (tools/scripts/evidence.py): every record's commit is an ancestor of HEAD, its
# figures parse and agree, ranges of one campaign do not overlap, docs/EVIDENCE.md is its current
# view. Outside a git checkout the ancestry cannot be checked: skipped (77), a failure under CI=true.
if(IMCBF_PYTHON3)
  add_test(NAME evidence_file COMMAND ${IMCBF_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/scripts/evidence.py check
           --md ${PROJECT_SOURCE_DIR}/docs/EVIDENCE.md)
  set_tests_properties(evidence_file PROPERTIES LABELS "gates;evidence" SKIP_RETURN_CODE 77)
  # append / merge / check on scratch files, their unhappy paths included
  add_test(NAME evidence_script COMMAND ${IMCBF_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/evidence/test_evidence.py)
  set_tests_properties(evidence_script PROPERTIES LABELS "gates;evidence")
else()
  imcbf_add_missing_tool_test(evidence_file "gates;evidence" "python3 not found (Debian: python3)")
  imcbf_add_missing_tool_test(evidence_script "gates;evidence" "python3 not found (Debian: python3)")
endif()
