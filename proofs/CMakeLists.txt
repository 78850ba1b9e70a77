# Proof gates (label "proofs"): Frama-C Eva over the C library. Each test exits 77 (skipped, with
# a message) on a machine without frama-c; CI installs frama-c-base (install-deps.sh test).
# The proofs analyse the double-precision sources, so they are added to the plain host build
# only (not to the float, sanitizer or coverage builds, which would rerun the same analysis).
set(IMCBF_EVA ${CMAKE_CURRENT_SOURCE_DIR}/eva/run_eva.sh)
add_test(NAME eva_filter COMMAND bash ${IMCBF_EVA} filter filter_misuse)
add_test(NAME eva_codecs COMMAND bash ${IMCBF_EVA} codecs)
# The gate can close: with the re-bounding clamps removed (-DIMCBF_PROOF_BROKEN_REBOUND) Eva
# must report alarms (run_eva.sh --broken succeeds only then).
add_test(NAME eva_broken_variant COMMAND bash ${IMCBF_EVA} --broken filter)
set_tests_properties(eva_filter eva_codecs eva_broken_variant PROPERTIES
  LABELS "proofs" SKIP_RETURN_CODE 77 TIMEOUT 900
  ENVIRONMENT "EVA_OUT=${CMAKE_BINARY_DIR}/proofs/eva")
# WP: the ACSL contracts of include/imcbf/*.h; gated goals must prove, and no goal that
# proofs/wp/results.txt lists as Valid may stop proving.
add_test(NAME wp_contracts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/wp/run_wp.sh)
set_tests_properties(wp_contracts PROPERTIES LABELS "proofs" SKIP_RETURN_CODE 77 TIMEOUT 900
  ENVIRONMENT "WP_OUT=${CMAKE_BINARY_DIR}/proofs/wp")
# The WP gate can close: with -DIMCBF_PROOF_BROKEN_WP (the CRC-8 byte loop reads one byte past
# the buffer) run_wp.sh --broken succeeds only if that goal is reported not proved (exit 3 on a
# frama-c failure, 77 skip without the tools).
add_test(NAME wp_broken_variant COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/wp/run_wp.sh --broken)
set_tests_properties(wp_broken_variant PROPERTIES LABELS "proofs" SKIP_RETURN_CODE 77 TIMEOUT 300
  ENVIRONMENT "WP_OUT=${CMAKE_BINARY_DIR}/proofs/wp")
