# SPDX-License-Identifier: Apache-2.0
# The Python bindings (python/imcbf): the C library as a shared library with the layout facts of
# imcbf_abi.c, and their pytest suite and example under ctest (label "python"). Host builds
# without sanitizers or coverage only (an instrumented .so cannot be loaded by /usr/bin/python3).
get_target_property(IMCBF_LIB_SOURCES imcbf SOURCES)
list(TRANSFORM IMCBF_LIB_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
add_library(imcbf_shared SHARED ${IMCBF_LIB_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/imcbf_abi.c)
# the flight library's warnings and real type (imcbf_flight_library's include paths are the root's)
target_include_directories(imcbf_shared PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/lib ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(imcbf_shared PRIVATE ${IMCBF_WARNINGS})
if(IMCBF_USE_FLOAT)
  target_compile_definitions(imcbf_shared PRIVATE IMCBF_USE_FLOAT)
endif()
target_link_libraries(imcbf_shared PRIVATE m)
set_target_properties(imcbf_shared PROPERTIES C_VISIBILITY_PRESET default POSITION_INDEPENDENT_CODE ON)

if(IMCBF_BUILD_TESTS)
  set(IMCBF_PY_ENV "IMCBF_LIBRARY=$<TARGET_FILE:imcbf_shared>" "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}"
                   "PYTHONDONTWRITEBYTECODE=1")
  execute_process(COMMAND /usr/bin/python3 -c "import numpy, pytest" RESULT_VARIABLE IMCBF_PY_MISSING
                  OUTPUT_QUIET ERROR_QUIET)
  if(IMCBF_PY_MISSING EQUAL 0)
    # pytest's exit code 5 (no test collected) fails the test like any other non-zero code
    add_test(NAME python_bindings COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    # the example: the paper's horizontal case on the library's own model, inside the fence
    imcbf_add_checked_test(python_example_horizontal "paper-horizontal on the library's model: top speed 1[0-9][0-9][.][0-9] km/h, closest approach 0[.][0-9]+ m, 0 steps outside the fence"
                           /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/examples/paper_horizontal.py)
    set_tests_properties(python_bindings python_example_horizontal PROPERTIES LABELS "python" TIMEOUT 300
                         ENVIRONMENT "${IMCBF_PY_ENV}")
  else()
    imcbf_add_missing_tool_test(python_bindings "python" "numpy or pytest not found for /usr/bin/python3 (Debian: python3-numpy python3-pytest)")
  endif()
endif()
