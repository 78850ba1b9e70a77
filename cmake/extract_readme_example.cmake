# SPDX-License-Identifier: Apache-2.0
# Write the README's firmware example (the first ```c block of README.md) to OUT, as written:
# the ctest readme_example_* compiles and flies exactly that code, so a change of the README's
# example changes what the test flies, and an example that no longer compiles fails the build.
# Usage: cmake -DREADME=<README.md> -DOUT=<file.c> -P extract_readme_example.cmake
file(READ "${README}" text)
string(FIND "${text}" "```c\n" start)
if(start EQUAL -1)
  message(FATAL_ERROR "${README}: no ```c block (the firmware example) found")
endif()
math(EXPR start "${start} + 5")
string(SUBSTRING "${text}" ${start} -1 rest)
string(FIND "${rest}" "```" stop)
if(stop EQUAL -1)
  message(FATAL_ERROR "${README}: the ```c block is not closed")
endif()
string(SUBSTRING "${rest}" 0 ${stop} code)
file(WRITE "${OUT}.tmp" "/* Generated from README.md by cmake/extract_readme_example.cmake: do not edit. */\n${code}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
