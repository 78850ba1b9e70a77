# Host-only programs and support code (never part of the firmware build).
add_library(imcbf_closedloop STATIC closedloop/closedloop.c)
target_include_directories(imcbf_closedloop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/closedloop)
target_link_libraries(imcbf_closedloop PUBLIC imcbf::imcbf)
target_compile_options(imcbf_closedloop PRIVATE -Wall -Wextra -Werror -Wdouble-promotion)

add_executable(imcbf_demo imcbf_demo.c)
target_link_libraries(imcbf_demo PRIVATE imcbf_closedloop)
target_compile_options(imcbf_demo PRIVATE -Wall -Wextra -Werror -Wdouble-promotion)
