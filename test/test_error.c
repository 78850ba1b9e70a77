/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_error.c
 * @brief The error and status message tables (lib/imcbf_error.c): every value has its message, an
 *        unknown value a defined one.
 */
#include "test_util.h"

/* ------------------------------------------------------------ messages */

static void test_messages(void **state)
{
    (void)state;
    for (int e = 0; e < (int)IMCBF_ERR_COUNT; e++) {
        const char *m = imcbf_error_message((imcbf_error_t)e);
        assert_non_null(m);
        assert_true(strlen(m) > 1U);
        assert_string_not_equal(m, "unknown error code");
    }
    for (int s = 0; s < (int)IMCBF_STATUS_COUNT; s++) {
        const char *m = imcbf_status_message((imcbf_status_t)s);
        assert_non_null(m);
        assert_string_not_equal(m, "unknown status");
    }
    assert_string_equal(imcbf_error_message(IMCBF_ERR_COUNT), "unknown error code");
    assert_string_equal(imcbf_error_message((imcbf_error_t)-1), "unknown error code");
    assert_string_equal(imcbf_status_message(IMCBF_STATUS_COUNT), "unknown status");
    /* distinct messages */
    assert_string_not_equal(imcbf_error_message(IMCBF_ERR_NONFINITE_STATE),
                            imcbf_error_message(IMCBF_ERR_NONFINITE_INPUT));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_messages),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
