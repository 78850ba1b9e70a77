# SPDX-License-Identifier: Apache-2.0
# Doxygen.cmake: API documentation of include/imcbf/ and the zero-warning gate.
#
# Include from the top-level CMakeLists.txt, after enable_testing():
#
#     include(cmake/Doxygen.cmake)
#
# When doxygen is found this defines
#   - the ctest test `doxygen_zero_warnings` (label `docs`): runs doxygen on docs/Doxyfile
#     from the source directory, with the output redirected to <build>/doxygen, and fails
#     if doxygen reports any warning (the Doxyfile also sets WARN_AS_ERROR = FAIL_ON_WARNINGS);
#   - the target `imcbf_docs` (not part of `all`) that does the same run on demand.
# When doxygen is not found imcbf_docs is not defined and doxygen_zero_warnings is skipped with a
# message (a failure under CI=true).
#
# The source tree is never written: the generated Doxyfile and the HTML stay in the build tree.

find_package(Doxygen QUIET)

if(DOXYGEN_FOUND)
  get_filename_component(IMCBF_DOCS_SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
  set(IMCBF_DOCS_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/doxygen")
  set(IMCBF_DOCS_COMMAND
    "${CMAKE_COMMAND}"
      "-DDOXYGEN_EXECUTABLE=${DOXYGEN_EXECUTABLE}"
      "-DSOURCE_DIR=${IMCBF_DOCS_SOURCE_DIR}"
      "-DDOXYFILE=${IMCBF_DOCS_SOURCE_DIR}/docs/Doxyfile"
      "-DOUTPUT_DIR=${IMCBF_DOCS_OUTPUT_DIR}"
      -P "${IMCBF_DOCS_SOURCE_DIR}/cmake/run_doxygen.cmake")

  add_test(NAME doxygen_zero_warnings COMMAND ${IMCBF_DOCS_COMMAND})
  set_tests_properties(doxygen_zero_warnings PROPERTIES LABELS docs TIMEOUT 300)

  if(NOT TARGET imcbf_docs)
    add_custom_target(imcbf_docs
      COMMAND ${IMCBF_DOCS_COMMAND}
      WORKING_DIRECTORY "${IMCBF_DOCS_SOURCE_DIR}"
      COMMENT "Doxygen: include/imcbf -> ${IMCBF_DOCS_OUTPUT_DIR}/html"
      VERBATIM)
  endif()
else()
  # the test is still defined: skipped with a message outside CI, failed under CI=true
  include(${CMAKE_CURRENT_LIST_DIR}/skip_or_fail.cmake)
  imcbf_add_missing_tool_test(doxygen_zero_warnings docs "doxygen not found (Debian: doxygen)")
  message(STATUS "imcbf: doxygen not found; target imcbf_docs not defined, test doxygen_zero_warnings skips (fails under CI=true)")
endif()
