/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_properties.c
 * @brief Property tests that cannot pass by accident: lambda in [0, 1]; bit-exact pass-through
 *        far from the fence; exactly the backup input when h_I < 0; every output inside U.
 */
#include "test_util.h"

static imcbf_real_t plan[TEST_PLAN_LEN];

static double special(uint64_t *rng)
{
    const double r = cl_uniform(rng);
    const double vals[] = {(double)NAN, (double)INFINITY, -(double)INFINITY, 0.0, -0.0, 1e-310, 1e300, -1e300};
    return (r < 0.2) ? vals[(size_t)(cl_uniform(rng) * 8.0) % 8U] : (cl_uniform(rng) - 0.5) * 1e3 * cl_uniform(rng);
}

static void test_lambda_in_unit_interval(void **state)
{
    (void)state;
    imcbf_settings_t s;
    uint64_t rng = 42U;
    int saw_mid = 0;
    imcbf_default_settings(&s);
    for (int reg = 0; reg < 2; reg++) {
        s.regulation = (imcbf_regulation_t)reg;
        for (int k = 0; k < 200000; k++) {
            const imcbf_real_t h = (imcbf_real_t)special(&rng);
            const imcbf_real_t v = (imcbf_real_t)special(&rng);
            const imcbf_real_t l = imcbf_regulation(&s, h, v);
            assert_true(isfinite((double)l));
            assert_true(l >= (imcbf_real_t)0.0 && l <= (imcbf_real_t)1.0);
            if (!(h > (imcbf_real_t)0.0) || !isfinite((double)h)) {
                assert_true(l == (imcbf_real_t)0.0);
            }
            if (l > (imcbf_real_t)0.1 && l < (imcbf_real_t)0.9) {
                saw_mid = 1;
            }
        }
    }
    assert_true(saw_mid); /* the test did exercise the blending range */
}

/** Random state in the middle of a 1 km box at modest speed: far from every face. */
static void far_state(uint64_t *rng, imcbf_quad_state_t *x)
{
    cl_level_state(x, 200.0 * cl_uniform(rng) - 100.0, 200.0 * cl_uniform(rng) - 100.0, 400.0 + 200.0 * cl_uniform(rng));
    cl_random_attitude(rng, 1.0, x->q);
    for (int i = 0; i < 3; i++) {
        x->v[i] = (imcbf_real_t)(10.0 * cl_uniform(rng) - 5.0);
        x->w[i] = (imcbf_real_t)(6.0 * cl_uniform(rng) - 3.0);
    }
}

static void random_pilot(uint64_t *rng, const imcbf_quad_model_t *m, imcbf_quad_input_t *u)
{
    u->throttle = (imcbf_real_t)cl_uniform(rng);
    for (int i = 0; i < 3; i++) {
        u->rate[i] = (imcbf_real_t)((2.0 * cl_uniform(rng) - 1.0) * (double)m->rate_max[i]);
    }
}

static void test_passthrough_far_from_fence(void **state)
{
    (void)state;
    uint64_t rng = 7U;
    for (int mode = 0; mode < 2; mode++) {
        imcbf_config_t cfg;
        imcbf_filter_t f;
        const imcbf_real_t lo[3] = {-500, -500, 0.5};
        const imcbf_real_t hi[3] = {500, 500, 1000};
        imcbf_exact_model_config(&cfg);
        cfg.settings.mode = (imcbf_mode_t)mode;
        assert_int_equal(imcbf_fence_set_box(&cfg.fence, lo, hi), IMCBF_OK);
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        for (int k = 0; k < 3000; k++) {
            imcbf_quad_state_t x;
            imcbf_quad_input_t u, out;
            imcbf_diagnostics_t d;
            far_state(&rng, &x);
            random_pilot(&rng, &cfg.model, &u);
            assert_int_equal(imcbf_filter_step(&f, &x, &u, &out, &d), IMCBF_OK);
            if (k == 0 && mode == (int)IMCBF_MODE_CERTIFIED) {
                continue; /* the first certified step has no lambda yet */
            }
            assert_int_equal(d.status, IMCBF_STATUS_PASSIVE);
            assert_true(d.lambda == (imcbf_real_t)1.0);
            assert_memory_equal(&out, &u, sizeof out);
        }
    }
}

/** Heading at the +x face fast: h_I < 0 from the first step. */
static void doomed_state(uint64_t *rng, imcbf_quad_state_t *x)
{
    cl_level_state(x, 45.0 + 3.0 * cl_uniform(rng), 20.0 * cl_uniform(rng) - 10.0, 30.0 + 20.0 * cl_uniform(rng));
    cl_random_attitude(rng, 0.5, x->q);
    x->v[0] = (imcbf_real_t)(25.0 + 10.0 * cl_uniform(rng));
}

static void test_negative_hi_gives_backup(void **state)
{
    (void)state;
    uint64_t rng = 99U;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    int checked = 0;
    for (int mode = 0; mode < 2; mode++) {
        for (int k = 0; k < 500; k++) {
            imcbf_quad_state_t x;
            imcbf_quad_input_t u, out, pi;
            imcbf_diagnostics_t d;
            imcbf_real_t hi;
            imcbf_exact_model_config(&cfg);
            cfg.settings.mode = (imcbf_mode_t)mode;
            assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
            doomed_state(&rng, &x);
            random_pilot(&rng, &cfg.model, &u);
            assert_int_equal(imcbf_filter_evaluate(&f, &x, &hi, NULL), IMCBF_OK);
            assert_true(hi < (imcbf_real_t)0.0);
            assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &pi), IMCBF_OK);
            assert_int_equal(imcbf_filter_step(&f, &x, &u, &out, &d), IMCBF_OK);
            assert_int_equal(d.status, IMCBF_STATUS_BACKUP);
            assert_true(d.lambda == (imcbf_real_t)0.0);
            assert_true(d.h_implicit < (imcbf_real_t)0.0);
            assert_true(d.time_to_violation_s >= (imcbf_real_t)0.0);
            /* exactly the backup input, bit for bit (fresh filter: no stored plan) */
            assert_memory_equal(&out, &pi, sizeof out);
            checked++;
        }
    }
    assert_int_equal(checked, 1000);
}

static void test_outputs_always_in_bounds(void **state)
{
    (void)state;
    uint64_t rng = 2024U;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    for (int mode = 0; mode < 2; mode++) {
        imcbf_exact_model_config(&cfg);
        cfg.settings.mode = (imcbf_mode_t)mode;
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        for (int k = 0; k < 3000; k++) {
            imcbf_quad_state_t x;
            imcbf_quad_input_t u, out;
            imcbf_diagnostics_t d;
            imcbf_real_t *xv = &x.p[0];
            cl_level_state(&x, 0, 0, 20);
            for (int i = 0; i < 13; i++) {
                xv[i] = (cl_uniform(&rng) < 0.1) ? (imcbf_real_t)special(&rng) : (imcbf_real_t)(60.0 * cl_uniform(&rng) - 30.0);
            }
            if (cl_uniform(&rng) < 0.5) {
                cl_random_attitude(&rng, M_PI, x.q);
            }
            u.throttle = (imcbf_real_t)special(&rng);
            for (int i = 0; i < 3; i++) {
                u.rate[i] = (imcbf_real_t)special(&rng);
            }
            const imcbf_error_t e = imcbf_filter_step(&f, &x, &u, &out, &d);
            assert_true(e == IMCBF_OK || e == IMCBF_ERR_NONFINITE_STATE || e == IMCBF_ERR_STATE_OUT_OF_RANGE ||
                        e == IMCBF_ERR_NONFINITE_INPUT);
            assert_true(input_in_bounds(&cfg.model, &out));
            assert_true(isfinite((double)d.lambda) && d.lambda >= (imcbf_real_t)0.0 && d.lambda <= (imcbf_real_t)1.0);
            assert_true(isfinite((double)d.h) && isfinite((double)d.h_implicit) && isfinite((double)d.v_perp));
            assert_true(isfinite((double)d.time_of_min_s) && isfinite((double)d.time_to_violation_s));
            assert_true((uint32_t)d.status < (uint32_t)IMCBF_STATUS_COUNT);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lambda_in_unit_interval),
        cmocka_unit_test(test_passthrough_far_from_fence),
        cmocka_unit_test(test_negative_hi_gives_backup),
        cmocka_unit_test(test_outputs_always_in_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
