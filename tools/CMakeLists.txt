# SPDX-License-Identifier: Apache-2.0
# Host-only programs (never part of the firmware build); their support code is in testkit/.

# The truth simulator and the imcbf program (C++17, SUNDIALS, Eigen, NLopt, CLI11, nlohmann-json).
if(IMCBF_BUILD_SIM)
  set(IMCBF_CXX_WARNINGS -Wall -Wextra -Wno-deprecated-declarations)

  add_library(imcbf_truth STATIC truth/truth_plant.cpp truth/truth_sim.cpp truth/braking.cpp truth/accuracy.cpp)
  target_include_directories(imcbf_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/truth)
  target_link_libraries(imcbf_truth PUBLIC imcbf::imcbf imcbf_closedloop Eigen3::Eigen
    imcbf_bench_states SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
    ${NLOPT_LIBRARIES})
  target_compile_options(imcbf_truth PRIVATE ${IMCBF_CXX_WARNINGS})

  # The backup-set CBF QP baseline (host only).
  add_library(imcbf_qp STATIC qp/backup_qp.cpp)
  target_include_directories(imcbf_qp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/qp)
  target_link_libraries(imcbf_qp PUBLIC imcbf::imcbf Eigen3::Eigen ${NLOPT_LIBRARIES})
  target_compile_options(imcbf_qp PRIVATE ${IMCBF_CXX_WARNINGS})

  # Invariance campaigns and NLopt falsification (tools/campaign); MPI scale-out when OpenMPI is found.
  add_library(imcbf_campaign STATIC campaign/campaign.cpp campaign/campaign_mpi.cpp campaign/falsify.cpp)
  target_include_directories(imcbf_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/campaign)
  target_link_libraries(imcbf_campaign PUBLIC imcbf_truth nlohmann_json::nlohmann_json)
  target_compile_options(imcbf_campaign PRIVATE ${IMCBF_CXX_WARNINGS})
  if(MPI_C_FOUND)
    # the C API from C++: keep mpi.h from pulling in the removed C++ bindings
    target_compile_definitions(imcbf_campaign PRIVATE IMCBF_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
    target_link_libraries(imcbf_campaign PRIVATE MPI::MPI_C)
    message(STATUS "imcbf campaign: MPI found (${MPI_C_LIBRARIES}): mpirun -np N imcbf campaign shards the runs")
  else()
    message(STATUS "imcbf campaign: MPI not found (Debian: libopenmpi-dev openmpi-bin): campaigns run on one rank, the 2-rank test skips (fails under CI=true)")
  endif()

  # Files, folders, child processes and strict JSON input of the imcbf program (no shell).
  add_library(imcbf_cli_io STATIC cli/cli_io.cpp)
  target_include_directories(imcbf_cli_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(imcbf_cli_io PUBLIC nlohmann_json::nlohmann_json)
  target_compile_options(imcbf_cli_io PRIVATE ${IMCBF_CXX_WARNINGS})

  # The identity of the sources (commit, clean tree, tree ids of lib/ and include/), regenerated
  # at every build: the campaign and falsify summaries name it (evidence records).
  set(IMCBF_BUILD_ID_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_id/build_id.cpp)
  add_custom_target(imcbf_build_id
    COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${IMCBF_BUILD_ID_CPP}
            -DINDEX=${CMAKE_CURRENT_BINARY_DIR}/build_id/scratch.index -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
    BYPRODUCTS ${IMCBF_BUILD_ID_CPP}
    COMMENT "imcbf: identity of the sources")
  add_library(imcbf_build_id_lib STATIC ${IMCBF_BUILD_ID_CPP})
  add_dependencies(imcbf_build_id_lib imcbf_build_id)
  target_include_directories(imcbf_build_id_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/build_id)
  target_link_libraries(imcbf_build_id_lib PUBLIC nlohmann_json::nlohmann_json)
  target_compile_options(imcbf_build_id_lib PRIVATE ${IMCBF_CXX_WARNINGS})

  add_executable(imcbf_cli cli/imcbf_main.cpp cli/scenario_file.cpp cli/compare.cpp cli/campaign_cmd.cpp)
  set_target_properties(imcbf_cli PROPERTIES OUTPUT_NAME imcbf)
  target_include_directories(imcbf_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(imcbf_cli PRIVATE imcbf_truth imcbf_qp imcbf_campaign imcbf_cli_io imcbf_build_id_lib CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(imcbf_cli PRIVATE ${IMCBF_CXX_WARNINGS})
  # The plot scripts: next to an installed program (bin/../share/imcbf/plot), else in the source tree.
  set(IMCBF_PLOT_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/imcbf/plot)
  file(RELATIVE_PATH IMCBF_PLOT_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${IMCBF_PLOT_INSTALL_DIR}")
  target_compile_definitions(imcbf_cli_io PRIVATE IMCBF_PLOT_DIR_INSTALLED="${IMCBF_PLOT_FROM_BIN}"
                                               IMCBF_PLOT_DIR_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/plot")
  install(TARGETS imcbf_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(PROGRAMS plot/plot_sim.py plot/plot_compare.py DESTINATION ${IMCBF_PLOT_INSTALL_DIR})
  install(FILES plot/plot_save.py DESTINATION ${IMCBF_PLOT_INSTALL_DIR})
endif()

# bench/: the host half of the benchmark (BENCHMARKS.md); the state set (testkit/bench_states.c)
# is shared with the Cortex-M7 benchmark image.
add_executable(imcbf_bench_host bench/bench_host.c)
target_link_libraries(imcbf_bench_host PRIVATE imcbf_bench_states)
target_compile_options(imcbf_bench_host PRIVATE -Wall -Wextra -Wdouble-promotion)
