# SPDX-License-Identifier: Apache-2.0
# testkit/: what the tests, the fuzz targets, the firmware replay, the benchmarks and the proofs
# link besides the library, host only and never part of a firmware build:
#   closedloop.c    the C closed loop on the library's own model (RK4 plant, pilots, envelope)
#   bench_states.c  the benchmark's configurations and state set (the Cortex-M7 benchmark image
#                   compiles it too)
#   imcbf_vn_encode.c  the VectorNav common-group encoder (the decoder's counterpart)
add_library(imcbf_testkit STATIC imcbf_vn_encode.c)
target_include_directories(imcbf_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(imcbf_testkit PUBLIC imcbf::protocol)
target_compile_options(imcbf_testkit PRIVATE -Wall -Wextra -Wdouble-promotion -Wconversion)

add_library(imcbf_closedloop STATIC closedloop.c)
target_include_directories(imcbf_closedloop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(imcbf_closedloop PUBLIC imcbf::imcbf imcbf_testkit)
target_compile_options(imcbf_closedloop PRIVATE -Wall -Wextra -Wdouble-promotion)

add_library(imcbf_bench_states STATIC bench_states.c)
target_include_directories(imcbf_bench_states PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(imcbf_bench_states PUBLIC imcbf::imcbf)
target_compile_options(imcbf_bench_states PRIVATE ${IMCBF_WARNINGS})
