/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_generic.c
 * @brief The generic engine over callbacks (lib/imcbf_generic.c): failing callbacks and rejected states.
 */
#include "test_util.h"
#include "test_toy_model.h"

static imcbf_real_t gplan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_GENERIC_MAX_INPUTS)];

/* ------------------------------------------------------------ generic engine */

static void test_generic_failures(void **state)
{
    (void)state;
    static imcbf_generic_filter_t f;
    toy_ctx_t c = {0, 0};
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    toy_model(&m, &c);
    imcbf_generic_default_settings(&s);
    s.integrator = IMCBF_INTEGRATOR_RK4;
    const uint32_t len = IMCBF_PLAN_BUFFER_LEN(s.steps, 1U);
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, len), IMCBF_OK);
    const imcbf_real_t x_ok[2] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0};
    const imcbf_real_t x_far[2] = {(imcbf_real_t)500.0, (imcbf_real_t)0.0};
    const imcbf_real_t u_des[1] = {(imcbf_real_t)1.0};
    imcbf_real_t u[1];
    imcbf_real_t h;
    imcbf_diagnostics_t d;
    /* a failing dynamics callback: integrate reports it and keeps x; the prediction fails */
    c.fail_dynamics = 1;
    imcbf_real_t xn[2];
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_RK4, x_ok, u_des, (imcbf_real_t)0.01, xn),
                     IMCBF_ERR_INVALID_MODEL);
    assert_true(xn[0] == x_ok[0] && xn[1] == x_ok[1]);
    assert_int_equal(imcbf_generic_evaluate(&f, x_ok, &h, NULL), IMCBF_OK);
    assert_true(h <= (imcbf_real_t)-1.0);
    c.fail_dynamics = 0;
    /* a failing backup callback: the middle of U is used instead */
    c.fail_backup = 1;
    assert_int_equal(imcbf_generic_evaluate(&f, x_ok, &h, NULL), IMCBF_OK);
    assert_true(isfinite((double)h));
    assert_int_equal(imcbf_generic_step(&f, x_ok, u_des, u, (uint32_t)(sizeof u / sizeof u[0]), &d), IMCBF_OK);
    assert_true(u[0] >= (imcbf_real_t)-5.0 && u[0] <= (imcbf_real_t)5.0);
    c.fail_backup = 0;
    /* out-of-domain state: evaluate reports it; certified step with no plan holds the last output */
    assert_int_equal(imcbf_generic_evaluate(&f, x_far, &h, NULL), IMCBF_ERR_STATE_OUT_OF_RANGE);
    assert_true(h == (imcbf_real_t)-1.0e30);
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, len), IMCBF_OK);
    assert_int_equal(imcbf_generic_step(&f, x_far, u_des, u, (uint32_t)(sizeof u / sizeof u[0]), &d), IMCBF_ERR_STATE_OUT_OF_RANGE);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
    assert_true(u[0] == f.core.last_output[0]);
    /* paper mode: a rejected state holds the last output too */
    s.mode = IMCBF_MODE_PAPER;
    assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, len), IMCBF_OK);
    assert_int_equal(imcbf_generic_step(&f, x_ok, u_des, u, (uint32_t)(sizeof u / sizeof u[0]), &d), IMCBF_OK);
    const imcbf_real_t held = u[0];
    assert_int_equal(imcbf_generic_step(&f, x_far, u_des, u, (uint32_t)(sizeof u / sizeof u[0]), &d), IMCBF_ERR_STATE_OUT_OF_RANGE);
    assert_true(u[0] == held);
    assert_true(d.lambda == (imcbf_real_t)0.0);
    /* initialised filter, NULL state: the middle of U is written */
    u[0] = (imcbf_real_t)3.0;
    assert_int_equal(imcbf_generic_step(&f, NULL, u_des, u, (uint32_t)(sizeof u / sizeof u[0]), &d), IMCBF_ERR_NULL_POINTER);
    assert_true(u[0] == (imcbf_real_t)0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_generic_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
