# SPDX-License-Identifier: Apache-2.0
# run_doxygen.cmake: run doxygen on docs/Doxyfile with the output redirected, and fail on
# any warning. Script mode (cmake -P); used by the ctest test doxygen_zero_warnings and the
# imcbf_docs target defined in cmake/Doxygen.cmake.
#
# Required variables (pass with -D before -P):
#   DOXYGEN_EXECUTABLE  path of the doxygen program
#   SOURCE_DIR          repository root (doxygen runs there: the Doxyfile's paths are relative to it)
#   DOXYFILE            the Doxyfile to use (normally ${SOURCE_DIR}/docs/Doxyfile)
#   OUTPUT_DIR          where the documentation goes (replaces the Doxyfile's OUTPUT_DIRECTORY)
#
# The Doxyfile itself is not modified: a copy with one extra line
#   OUTPUT_DIRECTORY = "<OUTPUT_DIR>"
# appended (the last assignment of a tag wins) is written next to OUTPUT_DIR and run.
# The run fails if doxygen exits non-zero or if its stderr mentions a warning or an error.

foreach(var DOXYGEN_EXECUTABLE SOURCE_DIR DOXYFILE OUTPUT_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_doxygen.cmake: ${var} is not set (pass -D${var}=... before -P)")
  endif()
endforeach()
if(NOT EXISTS "${DOXYFILE}")
  message(FATAL_ERROR "run_doxygen.cmake: Doxyfile not found: ${DOXYFILE}")
endif()

file(READ "${DOXYFILE}" doxyfile_text)
get_filename_component(generated_dir "${OUTPUT_DIR}" DIRECTORY)
set(generated "${generated_dir}/Doxyfile.generated")
file(MAKE_DIRECTORY "${OUTPUT_DIR}")
file(WRITE "${generated}"
  "${doxyfile_text}\n"
  "# ---- appended by cmake/run_doxygen.cmake ----\n"
  "OUTPUT_DIRECTORY = \"${OUTPUT_DIR}\"\n")

execute_process(
  COMMAND "${DOXYGEN_EXECUTABLE}" "${generated}"
  WORKING_DIRECTORY "${SOURCE_DIR}"
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err)

if(NOT "${out}" STREQUAL "")
  message(STATUS "doxygen stdout:\n${out}")
endif()
string(TOLOWER "${err}" err_lower)
if(NOT rc EQUAL 0 OR err_lower MATCHES "warning" OR err_lower MATCHES "error")
  message(FATAL_ERROR "doxygen failed (exit ${rc}) or reported problems:\n${err}")
endif()
if(NOT "${err}" STREQUAL "")
  message(STATUS "doxygen stderr (no warning):\n${err}")
endif()
message(STATUS "doxygen: zero warnings; HTML in ${OUTPUT_DIR}/html")
