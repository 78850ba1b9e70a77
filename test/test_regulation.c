/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_regulation.c
 * @brief The regulation functions (lib/imcbf_regulation.c).
 */
#include "test_util.h"

/* ------------------------------------------------------------ settings, regulation */

static void test_regulation(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_default_settings(&s);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)0.0, (imcbf_real_t)10.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)-3.0, (imcbf_real_t)10.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)NAN, (imcbf_real_t)10.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)INFINITY, (imcbf_real_t)10.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(NULL, (imcbf_real_t)1.0, (imcbf_real_t)1.0) == (imcbf_real_t)0.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)1e6, (imcbf_real_t)10.0) == (imcbf_real_t)1.0);
    /* (19): 1 - exp(-beta h / v), with the paper-like beta = 2 1/s */
    s.regulation = IMCBF_REGULATION_EXP_VPERP;
    s.beta = (imcbf_real_t)2.0;
    const double l = (double)imcbf_regulation(&s, (imcbf_real_t)2.0, (imcbf_real_t)20.0);
    assert_true(fabs(l - (1.0 - exp(-(double)s.beta * 2.0 / 20.0))) < 1e-6);
    /* v_perp clamped to [1, 60] */
    assert_true(imcbf_regulation(&s, (imcbf_real_t)0.1, (imcbf_real_t)0.0) ==
                imcbf_regulation(&s, (imcbf_real_t)0.1, (imcbf_real_t)1.0));
    assert_true(imcbf_regulation(&s, (imcbf_real_t)1.0, (imcbf_real_t)500.0) ==
                imcbf_regulation(&s, (imcbf_real_t)1.0, (imcbf_real_t)60.0));
    assert_true(imcbf_regulation(&s, (imcbf_real_t)1.0, (imcbf_real_t)NAN) ==
                imcbf_regulation(&s, (imcbf_real_t)1.0, (imcbf_real_t)60.0));
    /* (10), the default, ignores v_perp */
    imcbf_default_settings(&s);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)0.2, (imcbf_real_t)33.0) ==
                imcbf_regulation(&s, (imcbf_real_t)0.2, (imcbf_real_t)3.0));
    assert_true(fabs((double)imcbf_regulation(&s, (imcbf_real_t)0.2, (imcbf_real_t)33.0) - (1.0 - exp(-0.2 * (double)s.beta))) < 1e-6);
    /* pass-through: exactly 1 once exp(-x) < tol */
    s.passthrough_tol = (imcbf_real_t)1e-3;
    const double h_star = log(1000.0) / (double)s.beta; /* exp(-beta h*) = 1e-3 */
    assert_true(imcbf_regulation(&s, (imcbf_real_t)(1.01 * h_star), (imcbf_real_t)1.0) == (imcbf_real_t)1.0);
    assert_true(imcbf_regulation(&s, (imcbf_real_t)(0.99 * h_star), (imcbf_real_t)1.0) < (imcbf_real_t)1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_regulation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
