# SPDX-License-Identifier: Apache-2.0
# Fuzz targets. With gcc (the default build) each target is linked to a replay driver so that
# ctest re-runs every committed corpus and crash input; fuzz/build.sh builds the libFuzzer
# binaries with clang (-fsanitize=fuzzer,address,undefined) and fuzz/run.sh runs them. A target
# written in C++ (fuzz_<name>.cpp) flies the truth plant of tools/: its replay driver is built
# with the simulator (IMCBF_BUILD_SIM), its libFuzzer binary by a clang build with IMCBF_LIBFUZZER.
# The one list of the targets: fuzz/build.sh, fuzz/run.sh and tools/scripts/evidence.py read it here.
set(IMCBF_FUZZ_TARGETS fuzz_protocol fuzz_api fuzz_invariance fuzz_invariance_bounds fuzz_invariance_truth)
foreach(t ${IMCBF_FUZZ_TARGETS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    # a C++ target: the truth plant and the campaign's parameter space (tools/, IMCBF_BUILD_SIM)
    if(NOT IMCBF_BUILD_SIM)
      continue()
    endif()
    if(IMCBF_LIBFUZZER)
      # the libFuzzer binary (fuzz/build.sh configures a clang build with -fsanitize=fuzzer-no-link)
      add_executable(${t} ${t}.cpp)
      target_link_libraries(${t} PRIVATE imcbf_campaign)
      target_link_options(${t} PRIVATE -fsanitize=fuzzer)
      continue()
    endif()
    add_executable(${t}_replay ${t}.cpp replay_main.c)
    target_link_libraries(${t}_replay PRIVATE imcbf_campaign)
  else()
    add_executable(${t}_replay ${t}.c replay_main.c)
    target_link_libraries(${t}_replay PRIVATE imcbf_closedloop m)
    target_compile_definitions(${t}_replay PRIVATE _GNU_SOURCE)
  endif()
  target_compile_options(${t}_replay PRIVATE -Wall -Wextra)
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t})  # inputs that once failed
  endif()
  imcbf_add_checked_test(replay_${t} "replayed [1-9][0-9]* inputs" $<TARGET_FILE:${t}_replay> ${inputs})
  set_tests_properties(replay_${t} PROPERTIES LABELS "fuzz")
endforeach()
