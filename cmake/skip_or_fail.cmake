# include()d by the test scripts run with cmake -P that need a tool or a cross-built image.
# imcbf_skip_or_fail(<test> <what is missing>) ends the calling script: outside CI the test is
# skipped with "<test>: SKIPPED: <what>" (the tests' SKIP_REGULAR_EXPRESSION matches it); under
# CI=true a missing tool or image fails the test.
macro(imcbf_skip_or_fail test missing)
  if("$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "${test}: ${missing} (CI=true: a missing tool or image fails the test)")
  endif()
  message("${test}: SKIPPED: ${missing}")
  return()
endmacro()
