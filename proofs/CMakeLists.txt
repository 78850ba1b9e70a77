# SPDX-License-Identifier: Apache-2.0
# Proof gates (label "proofs"): Frama-C Eva and WP over the C library, the validated enclosure.
# On a machine without frama-c, why3 and its provers, or Arb, each test is skipped with a message
# (exit 77, or the "SKIPPED" message); under CI=true (run-tests.sh sets it) it fails instead.
# CI installs the tools (install-deps.sh test).
# The proofs analyse the sources themselves (run_eva.sh --float compiles them for the
# single-precision build), so they are added to the plain host build only (not to the float,
# sanitizer or coverage builds, which would rerun the same analysis).
set(IMCBF_EVA ${CMAKE_CURRENT_SOURCE_DIR}/eva/run_eva.sh)
add_test(NAME eva_filter COMMAND bash ${IMCBF_EVA} filter filter_misuse)
add_test(NAME eva_codecs COMMAND bash ${IMCBF_EVA} codecs)
# a loop of filter steps past the first plan segment, the latency predictor, the monitor and the
# generic engine (proofs/eva/README.md)
add_test(NAME eva_entries COMMAND bash ${IMCBF_EVA} filter_loop latency monitor generic)
# The gate can close: with the re-bounding clamps removed (-DIMCBF_PROOF_BROKEN_REBOUND) Eva
# must report alarms (run_eva.sh --broken succeeds only then).
add_test(NAME eva_broken_variant COMMAND bash ${IMCBF_EVA} --broken filter)
# The float build (IMCBF_USE_FLOAT, binary32): the entries that have 0 alarms there (latency and
# monitor do not: proofs/eva/README.md), and its broken variant, which must report alarms.
add_test(NAME eva_float COMMAND bash ${IMCBF_EVA} --float filter filter_misuse filter_loop generic codecs)
add_test(NAME eva_float_broken_variant COMMAND bash ${IMCBF_EVA} --float --broken filter)
set_tests_properties(eva_filter eva_codecs eva_entries eva_broken_variant eva_float eva_float_broken_variant PROPERTIES
  LABELS "proofs" SKIP_RETURN_CODE 77 TIMEOUT 2400
  ENVIRONMENT "EVA_OUT=${CMAKE_BINARY_DIR}/proofs/eva")
# WP: the ACSL contracts of include/imcbf/*.h; gated goals must prove, and no goal that
# proofs/wp/results.txt lists as Valid may stop proving.
add_test(NAME wp_contracts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/wp/run_wp.sh)
set_tests_properties(wp_contracts PROPERTIES LABELS "proofs" SKIP_RETURN_CODE 77 TIMEOUT 1800
  ENVIRONMENT "WP_OUT=${CMAKE_BINARY_DIR}/proofs/wp")
# Validated enclosure of the backup flow (proofs/enclosure/README.md): Arb ball arithmetic
# (Debian libflint-arb-dev). Without Arb the tests are skipped with a message, failed under CI=true.
find_path(IMCBF_ARB_INCLUDE_DIR arb.h DOC "Folder of arb.h (Debian: libflint-arb-dev), for the enclosure proof")
find_library(IMCBF_ARB_LIBRARY NAMES flint-arb arb DOC "The Arb library (Debian: libflint-arb-dev), for the enclosure proof")
find_library(IMCBF_FLINT_LIBRARY NAMES flint DOC "The FLINT library (Debian: libflint-dev), for the enclosure proof")
if(IMCBF_ARB_INCLUDE_DIR AND IMCBF_ARB_LIBRARY AND IMCBF_FLINT_LIBRARY AND TARGET imcbf_bench_states)
  if(NOT CMAKE_CXX_COMPILER_LOADED)
    enable_language(CXX)
  endif()
  add_executable(imcbf_enclosure enclosure/enclosure.cpp)
  set_target_properties(imcbf_enclosure PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_include_directories(imcbf_enclosure PRIVATE ${IMCBF_ARB_INCLUDE_DIR})
  target_link_libraries(imcbf_enclosure PRIVATE imcbf_bench_states ${IMCBF_ARB_LIBRARY} ${IMCBF_FLINT_LIBRARY})
  target_compile_options(imcbf_enclosure PRIVATE -Wall -Wextra)
  add_test(NAME enclosure_sample COMMAND imcbf_enclosure --states 20)
  # the other constraint kinds: keep-out cylinder, the paper's squared box
  add_test(NAME enclosure_sample_fences COMMAND sh -c "\"$0\" --states 4 --fence box+cylinder && \"$0\" --states 4 --fence paper-box" $<TARGET_FILE:imcbf_enclosure>)
  # The gate can close: with both margins dropped the checker must report "claim violated"
  # (exit 1); a crash or an enclosure failure (exit 3) does not pass.
  add_test(NAME enclosure_broken_variant
           COMMAND sh -c "\"$0\" --states 5 --broken; test $? -eq 1" $<TARGET_FILE:imcbf_enclosure>)
  # unhappy paths: an unknown option is a usage error (2); a run that checks no box is a failure (3)
  add_test(NAME enclosure_usage COMMAND sh -c "\"$0\" --fence nope; test $? -eq 2 || exit 1; \"$0\" --first 9 --states 1; test $? -eq 3" $<TARGET_FILE:imcbf_enclosure>)
  # the checker's own model is cross-checked against the library's (fine RK4 of
  # imcbf_quad_derivative): with its gravity off by 1e-3 m/s^2 it must stop with exit 3
  add_test(NAME enclosure_model_check COMMAND sh -c "\"$0\" --states 1 --broken-model; test $? -eq 3" $<TARGET_FILE:imcbf_enclosure>)
  # states outside the domain (every velocity rescaled to 150 m/s, above speed_limit; state 9 also
  # non-finite) must be rejected and certify nothing; then no box is left to enclose (exit 3, not 1)
  add_test(NAME enclosure_rejected_states COMMAND sh -c "\"$0\" --states 10 --speed 150; test $? -eq 3" $<TARGET_FILE:imcbf_enclosure>)
  # The committed certificate is reproduced: 40 states of it (440..479: every sample kind, a
  # rejected state every tenth, state 457 whose prediction leaves the domain) are regenerated and
  # compared row by row (exit 4 on a difference beyond the printed precision or a missing row).
  set(IMCBF_CERTIFICATE ${CMAKE_CURRENT_SOURCE_DIR}/enclosure/certificate.csv)
  add_test(NAME enclosure_certificate_sample
           COMMAND imcbf_enclosure --first 440 --states 40 --compare ${IMCBF_CERTIFICATE})
  # ... and the comparison can fail: a committed slack changed by 1e-6 m, and a row it lacks
  add_test(NAME enclosure_certificate_mismatch
           COMMAND sh -c "awk -F, -v OFS=, '$1 == 443 { $10 = sprintf(\"%.9f\", $10 + 1e-6) } 1' \"$1\" > \"$2\" || exit 1; \"$0\" --first 443 --states 1 --compare \"$2\"; test $? -eq 4 || exit 1; \"$0\" --first 1000 --states 1 --compare \"$1\"; test $? -eq 4"
                   $<TARGET_FILE:imcbf_enclosure> ${IMCBF_CERTIFICATE} ${CMAKE_CURRENT_BINARY_DIR}/certificate-altered.csv)
  set_tests_properties(enclosure_sample enclosure_sample_fences enclosure_broken_variant enclosure_usage
    enclosure_model_check enclosure_rejected_states enclosure_certificate_mismatch PROPERTIES LABELS "proofs" TIMEOUT 300)
  set_tests_properties(enclosure_certificate_sample PROPERTIES LABELS "proofs;slow" TIMEOUT 600)
else()
  include(${PROJECT_SOURCE_DIR}/cmake/skip_or_fail.cmake)
  foreach(t enclosure_sample enclosure_sample_fences enclosure_broken_variant enclosure_usage enclosure_model_check
            enclosure_rejected_states enclosure_certificate_sample enclosure_certificate_mismatch)
    if(TARGET imcbf_bench_states)
      imcbf_add_missing_tool_test(${t} "proofs" "Arb not found (Debian: libflint-arb-dev)")
    else()
      imcbf_add_missing_tool_test(${t} "proofs" "the checker needs imcbf_bench_states (IMCBF_BUILD_TOOLS)")
    endif()
  endforeach()
  set_tests_properties(enclosure_certificate_sample PROPERTIES LABELS "proofs;slow")
endif()
# The WP gate can close: with -DIMCBF_PROOF_BROKEN_WP (the CRC-8 byte loop reads one byte past
# the buffer) run_wp.sh --broken succeeds only if that goal is reported not proved (exit 3 on a
# frama-c failure, 77 skip without the tools, a failure then under CI=true).
add_test(NAME wp_broken_variant COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/wp/run_wp.sh --broken)
set_tests_properties(wp_broken_variant PROPERTIES LABELS "proofs" SKIP_RETURN_CODE 77 TIMEOUT 300
  ENVIRONMENT "WP_OUT=${CMAKE_BINARY_DIR}/proofs/wp")
