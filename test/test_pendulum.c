/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_pendulum.c
 * @brief The pendulum (lib/imcbf_pendulum.c) flown by the generic engine: its callbacks, defaults and
 *        validation.
 */
#include "test_util.h"

/* ------------------------------------------------------------ generic engine and pendulum */

static void test_pendulum_and_generic(void **state)
{
    (void)state;
    imcbf_pendulum_params_t p;
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_generic_filter_t f;
    static imcbf_real_t gplan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, 1U)];
    imcbf_pendulum_default_params(&p);
    imcbf_pendulum_default_params(NULL);
    assert_int_equal(imcbf_pendulum_model(&m, &p), IMCBF_OK);
    assert_int_equal(imcbf_pendulum_model(NULL, &p), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_pendulum_model(&m, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_pendulum_params_t bad = p;
    bad.gain[0] = (imcbf_real_t)0.5; /* does not stabilise sin(theta) */
    assert_int_equal(imcbf_pendulum_model(&m, &bad), IMCBF_ERR_INVALID_MODEL);
    bad = p;
    bad.delta = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_pendulum_model(&m, &bad), IMCBF_ERR_INVALID_MODEL);
    assert_int_equal(imcbf_pendulum_model(&m, &p), IMCBF_OK);
    imcbf_generic_default_settings(&s);
    imcbf_generic_default_settings(NULL);
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, IMCBF_PLAN_BUFFER_LEN(s.steps, 1U)), IMCBF_OK);
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, 3U), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_generic_init(NULL, &m, &s, gplan, 400U), IMCBF_ERR_NULL_POINTER);
    imcbf_settings_t s2 = s;
    s2.integrator = IMCBF_INTEGRATOR_LAG_EXACT;
    assert_int_equal(imcbf_generic_init(&f, &m, &s2, gplan, 400U), IMCBF_ERR_INVALID_SETTINGS);
    s2 = s;
    s2.regulation = IMCBF_REGULATION_EXP_VPERP;
    assert_int_equal(imcbf_generic_init(&f, &m, &s2, gplan, 400U), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_generic_model_t m2 = m;
    m2.dynamics = NULL;
    assert_int_equal(imcbf_generic_init(&f, &m2, &s, gplan, 400U), IMCBF_ERR_INVALID_MODEL);
    m2 = m;
    m2.u_min[0] = (imcbf_real_t)5.0;
    assert_int_equal(imcbf_generic_init(&f, &m2, &s, gplan, 400U), IMCBF_ERR_INVALID_MODEL);
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, 400U), IMCBF_OK);

    /* integrate: RK4 far more accurate than Euler on the small-angle solution */
    const imcbf_real_t x0[2] = {(imcbf_real_t)0.01, 0};
    const imcbf_real_t u0[1] = {0};
    imcbf_real_t xe[2], xr[2];
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_EULER, x0, u0, (imcbf_real_t)0.1, xe), IMCBF_OK);
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_RK4, x0, u0, (imcbf_real_t)0.1, xr), IMCBF_OK);
    const double exact = 0.01 * cosh(0.1);
    assert_true(fabs((double)xr[0] - exact) < 1e-7);
    assert_true(fabs((double)xe[0] - exact) > 1e-5);
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_LAG_EXACT, x0, u0, (imcbf_real_t)0.1, xr),
                     IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(imcbf_generic_integrate(NULL, IMCBF_INTEGRATOR_RK4, x0, u0, (imcbf_real_t)0.1, xr),
                     IMCBF_ERR_NULL_POINTER);

    /* steps */
    imcbf_real_t x[2] = {0, 0};
    imcbf_real_t ud[1] = {2};
    imcbf_real_t uo[1];
    imcbf_diagnostics_t d;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_OK);
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_OK);
    assert_int_equal(d.status, IMCBF_STATUS_PASSIVE);
    assert_true(uo[0] == ud[0]);
    imcbf_real_t hI;
    assert_int_equal(imcbf_generic_evaluate(&f, x, &hI, NULL), IMCBF_OK);
    assert_true(hI > (imcbf_real_t)0.0);
    x[1] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_NONFINITE_STATE);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
    assert_true(isfinite((double)uo[0]) && fabs((double)uo[0]) <= 4.0);
    assert_int_equal(imcbf_generic_evaluate(&f, x, &hI, NULL), IMCBF_ERR_NONFINITE_STATE);
    x[1] = (imcbf_real_t)50.0;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_STATE_OUT_OF_RANGE);
    x[1] = 0;
    ud[0] = (imcbf_real_t)INFINITY;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_NONFINITE_INPUT);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_BACKUP);
    assert_true(isfinite((double)uo[0]));
    ud[0] = (imcbf_real_t)9.0;
    assert_int_equal(imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_OK);
    assert_int_equal(d.pilot_clamped, 1U);
    assert_true(fabs((double)uo[0]) <= 4.0);
    assert_int_equal(imcbf_generic_step(NULL, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_NULL_POINTER);
    imcbf_generic_filter_t raw;
    memset(&raw, 0, sizeof raw);
    assert_int_equal(imcbf_generic_step(&raw, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_generic_evaluate(&raw, x, &hI, NULL), IMCBF_ERR_NOT_INITIALISED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pendulum_and_generic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
