# SPDX-License-Identifier: Apache-2.0
# Fuzz targets. With gcc (the default build) each target is linked to a replay driver so that
# ctest re-runs every committed corpus and crash input; fuzz/build.sh builds the libFuzzer
# binaries with clang (-fsanitize=fuzzer,address,undefined) and fuzz/run.sh runs them.
# The one list of the targets: fuzz/build.sh, fuzz/run.sh and tools/scripts/evidence.py read it here.
set(IMCBF_FUZZ_TARGETS fuzz_protocol fuzz_api fuzz_invariance fuzz_invariance_bounds)
foreach(t ${IMCBF_FUZZ_TARGETS})
  add_executable(${t}_replay ${t}.c replay_main.c)
  target_link_libraries(${t}_replay PRIVATE imcbf_closedloop m)
  target_compile_options(${t}_replay PRIVATE -Wall -Wextra)
  target_compile_definitions(${t}_replay PRIVATE _GNU_SOURCE)
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t})  # inputs that once failed
  endif()
  imcbf_add_checked_test(replay_${t} "replayed [1-9][0-9]* inputs" $<TARGET_FILE:${t}_replay> ${inputs})
  set_tests_properties(replay_${t} PROPERTIES LABELS "fuzz")
endforeach()
