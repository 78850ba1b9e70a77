/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_quad.c
 * @brief The quadrotor model (lib/imcbf_quad.c): defaults and thrust, validation, the derivative and
 *        the state check.
 */
#include "test_util.h"

/* ------------------------------------------------------------ model */

static void test_model_defaults_and_thrust(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    imcbf_quad_default_model(&m);
    imcbf_quad_default_model(NULL);
    assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_OK);
    /* The paper's fit: hover near throttle 0.315, about 8.3 g at full throttle. */
    const double a_full = (double)imcbf_quad_thrust_accel(&m, (imcbf_real_t)1.0);
    assert_true(a_full > 8.2 * 9.81 && a_full < 8.4 * 9.81);
    const double a_hover = (double)imcbf_quad_thrust_accel(&m, (imcbf_real_t)0.315644);
    assert_true(fabs(a_hover - 9.81) < 0.05);
    /* SBUS form at s = 172 + 1639 t for t = 0.6 */
    const double s = 172.0 + 1639.0 * 0.6;
    const double sbus = 2.7508e-5 * s * s - 4.7314e-3 * s;
    assert_true(fabs((double)imcbf_quad_thrust_accel(&m, (imcbf_real_t)0.6) - sbus) < 1e-3);
    /* clamped to U, NaN and NULL give 0 */
    assert_true(imcbf_quad_thrust_accel(&m, (imcbf_real_t)7.0) == imcbf_quad_thrust_accel(&m, (imcbf_real_t)1.0));
    assert_true(imcbf_quad_thrust_accel(&m, (imcbf_real_t)NAN) == (imcbf_real_t)0.0);
    assert_true(imcbf_quad_thrust_accel(NULL, (imcbf_real_t)0.5) == (imcbf_real_t)0.0);
}

static void test_model_validation(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    assert_int_equal(imcbf_quad_validate_model(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_real_t *fields[] = {&m.rate_lag, &m.thrust_coeff[1], &m.gravity, &m.throttle_max, &m.rate_max[0],
                              &m.rate_max[2], &m.position_limit, &m.speed_limit, &m.body_rate_limit};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        const imcbf_real_t bad[] = {(imcbf_real_t)NAN, (imcbf_real_t)INFINITY, (imcbf_real_t)-1.0, (imcbf_real_t)0.0};
        for (size_t j = 0; j < 4; j++) {
            imcbf_quad_default_model(&m);
            *fields[i] = bad[j];
            assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
        }
    }
    imcbf_quad_default_model(&m);
    m.throttle_min = (imcbf_real_t)0.9;
    m.throttle_max = (imcbf_real_t)0.2;
    assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
    imcbf_quad_default_model(&m);
    m.throttle_max = (imcbf_real_t)0.2; /* cannot lift off */
    assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
    imcbf_quad_default_model(&m);
    m.rate_max[1] = m.body_rate_limit * (imcbf_real_t)2.0;
    assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
}

static void test_model_derivative(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    imcbf_quad_state_t x, d;
    imcbf_quad_input_t u = {0};
    imcbf_quad_default_model(&m);
    cl_level_state(&x, 1.0, 2.0, 3.0);
    x.v[0] = (imcbf_real_t)4.0;
    x.w[2] = (imcbf_real_t)2.0;
    u.throttle = (imcbf_real_t)0.315644;
    u.rate[0] = (imcbf_real_t)1.0;
    assert_int_equal(imcbf_quad_derivative(&m, &x, &u, &d), IMCBF_OK);
    assert_true(fabs((double)d.p[0] - 4.0) < TEST_TOL);
    assert_true(fabs((double)d.v[2]) < 0.05);       /* hover thrust balances gravity */
    assert_true(fabs((double)d.w[0] - 50.0) < 1e-4); /* C (w_des - w) */
    assert_true(fabs((double)d.w[2] + 100.0) < 1e-4);
    /* q' = 1/2 q (x) [0, w] with q = 1: [0, w/2] */
    assert_true(fabs((double)d.q[3] - 1.0) < TEST_TOL);
    assert_true(fabs((double)d.q[0]) < TEST_TOL);
    assert_int_equal(imcbf_quad_derivative(NULL, &x, &u, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_derivative(&m, NULL, &u, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_derivative(&m, &x, NULL, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_derivative(&m, &x, &u, NULL), IMCBF_ERR_NULL_POINTER);
}

static void test_state_validation(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    imcbf_quad_state_t x;
    imcbf_quad_default_model(&m);
    cl_level_state(&x, 0, 0, 10);
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_OK);
    assert_int_equal(imcbf_quad_validate_state(NULL, &x), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_validate_state(&m, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_real_t *vals = &x.p[0];
    for (int i = 0; i < 13; i++) {
        cl_level_state(&x, 0, 0, 10);
        vals[i] = (imcbf_real_t)NAN;
        assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_NONFINITE_STATE);
        vals[i] = (imcbf_real_t)-INFINITY;
        assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_NONFINITE_STATE);
    }
    cl_level_state(&x, 0, 0, 10);
    x.q[0] = (imcbf_real_t)1.5;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
    x.q[0] = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
    cl_level_state(&x, 0, 0, 10);
    x.v[1] = m.speed_limit * (imcbf_real_t)1.01;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
    cl_level_state(&x, 0, 0, 10);
    x.w[0] = m.body_rate_limit * (imcbf_real_t)1.01;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
    cl_level_state(&x, 0, 0, 10);
    x.p[2] = m.position_limit * (imcbf_real_t)2.0;
    assert_int_equal(imcbf_quad_validate_state(&m, &x), IMCBF_ERR_STATE_OUT_OF_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_defaults_and_thrust),
        cmocka_unit_test(test_model_validation),
        cmocka_unit_test(test_model_derivative),
        cmocka_unit_test(test_state_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
