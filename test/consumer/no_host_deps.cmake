# SPDX-License-Identifier: Apache-2.0
# consumer_host_deps(<build dir> <out var>): the names of the entries of <build dir>/CMakeCache.txt
# that show a host-tool dependency of this repository was searched: the truth simulator's
# (SUNDIALS, Eigen, NLopt), the imcbf program's (CLI11, nlohmann-json, MPI), the tests' (cmocka,
# Python, Arb, FLINT) or the documentation's (Doxygen). find_package(), find_program(),
# find_library() and pkg_check_modules() leave an entry whether they succeed or not. imcbf's own
# options (IMCBF_BUILD_*) are not searches and are left out.
set(CONSUMER_HOST_DEPS sundials eigen nlopt cli11 nlohmann mpi cmocka doxygen python arb flint)

function(consumer_host_deps build_dir out_var)
  set(cache "${build_dir}/CMakeCache.txt")
  if(NOT EXISTS "${cache}")
    message(FATAL_ERROR "consumer test: no ${cache}")
  endif()
  file(STRINGS "${cache}" entries REGEX "^[A-Za-z_][^:=]*[:=]")  # entries, not their // help lines
  if(entries STREQUAL "")
    message(FATAL_ERROR "consumer test: ${cache} has no entries")
  endif()
  set(found "")
  foreach(entry IN LISTS entries)
    string(REGEX REPLACE "[:=].*" "" name "${entry}")
    if(name MATCHES "^IMCBF_BUILD_")
      continue()
    endif()
    string(TOLOWER "${name}" lname)
    foreach(dep IN LISTS CONSUMER_HOST_DEPS)
      if(lname MATCHES "(^|_)${dep}")
        list(APPEND found "${name}")
      endif()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES found)
  set(${out_var} "${found}" PARENT_SCOPE)
endfunction()
