/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_backup.c
 * @brief The backup controller and the backup set (lib/imcbf_backup.c): configuration, control,
 *        sliding along a face, the backup-set term.
 */
#include "test_util.h"

/* ------------------------------------------------------------ backup */

static void test_backup_config(void **state)
{
    (void)state;
    imcbf_backup_config_t b;
    imcbf_backup_default_config(&b);
    imcbf_backup_default_config(NULL);
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_OK);
    assert_int_equal(imcbf_backup_validate_config(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    b.push_gain = (imcbf_real_t)0.05; /* push_gain * delta <= eps: S_B not invariant */
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
    imcbf_backup_default_config(&b);
    b.tilt_max = (imcbf_real_t)1.6;
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
    imcbf_backup_default_config(&b);
    b.eps = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
    imcbf_backup_default_config(&b);
    b.min_vertical_accel = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
    imcbf_backup_default_config(&b);
    b.push_speed_max = (imcbf_real_t)0.05;
    assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
}

static void test_backup_control(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t u;
    imcbf_exact_model_config(&cfg);
    /* at rest, level, mid-fence: hover throttle, zero rates */
    cl_level_state(&x, 0, 0, 50);
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
    assert_true(fabs((double)imcbf_quad_thrust_accel(&cfg.model, u.throttle) - 9.81) < 1e-3);
    assert_true(fabs((double)u.rate[0]) < TEST_TOL && fabs((double)u.rate[1]) < TEST_TOL);
    /* flying +x: braking tilts the thrust axis toward -x, i.e. a negative pitch rate */
    x.v[0] = (imcbf_real_t)20.0;
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
    assert_true(u.rate[1] < (imcbf_real_t)0.0);
    assert_true(input_in_bounds(&cfg.model, &u));
    /* near the +x face at rest: push-off velocity points inward (-x): again tilt toward -x */
    cl_level_state(&x, 49.7, 0, 50);
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
    assert_true(u.rate[1] < (imcbf_real_t)0.0);
    /* upside down: full-rate recovery, inside U */
    cl_level_state(&x, 0, 0, 50);
    x.q[0] = (imcbf_real_t)0.0;
    x.q[1] = (imcbf_real_t)1.0;
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
    assert_true(input_in_bounds(&cfg.model, &u));
    assert_true(fabs((double)u.rate[0]) > 1.0);
    /* random states: always inside U */
    uint64_t rng = 0x1234567ULL;
    for (int k = 0; k < 2000; k++) {
        cl_level_state(&x, 100.0 * cl_uniform(&rng) - 50.0, 100.0 * cl_uniform(&rng) - 50.0,
                       100.0 * cl_uniform(&rng));
        cl_random_attitude(&rng, M_PI, x.q);
        for (int i = 0; i < 3; i++) {
            x.v[i] = (imcbf_real_t)(100.0 * cl_uniform(&rng) - 50.0);
            x.w[i] = (imcbf_real_t)(60.0 * cl_uniform(&rng) - 30.0);
        }
        assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_OK);
        assert_true(input_in_bounds(&cfg.model, &u));
    }
    /* unhappy paths: hover output */
    x.p[0] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_ERR_NONFINITE_STATE);
    assert_true(fabs((double)imcbf_quad_thrust_accel(&cfg.model, u.throttle) - 9.81) < 1e-3);
    assert_true(u.rate[0] == (imcbf_real_t)0.0);
    cl_level_state(&x, 0, 0, 50);
    cfg.backup.eps = (imcbf_real_t)-1.0;
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u), IMCBF_ERR_INVALID_BACKUP);
    assert_int_equal(imcbf_backup_control(NULL, &cfg.fence, &cfg.backup, &x, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, NULL), IMCBF_ERR_NULL_POINTER);
}

/** The slide of a backup flow: kept along the binding face, braked across it, zero by slide_time. */
static void test_backup_slide(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t u;
    imcbf_quad_input_t u_fresh;
    imcbf_backup_slide_t sl;
    imcbf_exact_model_config(&cfg);
    /* 0.5 m from the +x face, moving along it at 14 m/s and into it at 1 m/s, high above the floor */
    cl_level_state(&x, 49.5, 0, 60);
    x.v[0] = (imcbf_real_t)1.0;
    x.v[1] = (imcbf_real_t)14.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_OK);
    assert_true(fabs((double)sl.velocity_mps[0]) < 1e-9);        /* the normal speed is removed */
    assert_true(fabs((double)sl.velocity_mps[1] - 14.0) < 1e-9); /* the tangential speed is kept */
    /* coast, then ramp: the slide ends by slide_time, 14 m/s at 30 m/s^2 ramps over 0.467 s */
    assert_true(fabs((double)sl.coast_s - (1.0 - 14.0 / 30.0)) < 1e-6);
    /* pi at the start of the flow is pi with that slide */
    assert_int_equal(imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &x, &u_fresh), IMCBF_OK);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &x, &sl, &u), IMCBF_OK);
    assert_true(u.throttle == u_fresh.throttle && u.rate[0] == u_fresh.rate[0] && u.rate[1] == u_fresh.rate[1]);
    /* the backup keeps the slide: no roll toward -y (braking y would roll the thrust axis to -y) */
    assert_true(fabs((double)u.rate[0]) < 1e-6);
    for (int k = 0; k < 40; k++) {
        assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)0.025, &sl), IMCBF_OK);
    }
    assert_true(sl.coast_s == (imcbf_real_t)0.0 && sl.velocity_mps[0] == (imcbf_real_t)0.0 &&
                sl.velocity_mps[1] == (imcbf_real_t)0.0);
    /* another face ahead cuts the coast: 10 m from the +y face, whose room may shrink to the
     * binding +x face's 0.5 m: 14 (coast + ramp / 2) = 10 - 0.5 */
    cl_level_state(&x, 49.5, 40, 60);
    x.v[1] = (imcbf_real_t)14.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_OK);
    assert_true(fabs((double)sl.coast_s - ((9.5 / 14.0) - (0.5 * 14.0 / 30.0))) < 1e-6);
    /* a slide faster than slide_decel * slide_time is scaled down to it */
    cfg.backup.slide_time = (imcbf_real_t)0.2;
    cl_level_state(&x, 49.5, -40, 60);
    x.v[1] = (imcbf_real_t)14.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_OK);
    assert_true(fabs((double)sl.velocity_mps[1] - 6.0) < 1e-6 && sl.coast_s == (imcbf_real_t)0.0);
    cfg.backup.slide_time = (imcbf_real_t)1.0;
    /* the paper's backup: no slide */
    cfg.backup.slide_decel = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_OK);
    assert_true(sl.velocity_mps[0] == (imcbf_real_t)0.0 && sl.velocity_mps[1] == (imcbf_real_t)0.0 &&
                sl.coast_s == (imcbf_real_t)0.0);
    /* unhappy paths: a zero slide, the hover input, the slide left unchanged */
    cfg.backup.slide_decel = (imcbf_real_t)-1.0;
    sl.velocity_mps[0] = (imcbf_real_t)3.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_ERR_INVALID_BACKUP);
    assert_true(sl.velocity_mps[0] == (imcbf_real_t)0.0);
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)0.01, &sl), IMCBF_ERR_INVALID_BACKUP);
    cfg.backup.slide_decel = (imcbf_real_t)30.0;
    assert_int_equal(imcbf_backup_slide_start(NULL, &cfg.backup, &x, &sl), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, NULL), IMCBF_ERR_NULL_POINTER);
    x.v[0] = (imcbf_real_t)INFINITY;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x, &sl), IMCBF_ERR_NONFINITE_STATE);
    x.v[0] = (imcbf_real_t)0.0;
    sl.velocity_mps[0] = (imcbf_real_t)2.0;
    sl.velocity_mps[1] = (imcbf_real_t)0.0;
    sl.coast_s = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)NAN, &sl), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)-0.1, &sl), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)11.0, &sl), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_backup_slide_advance(NULL, (imcbf_real_t)0.1, &sl), IMCBF_ERR_NULL_POINTER);
    assert_true(sl.velocity_mps[0] == (imcbf_real_t)2.0 && sl.coast_s == (imcbf_real_t)0.5);
    sl.coast_s = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)0.1, &sl), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    sl.coast_s = (imcbf_real_t)0.0;
    sl.velocity_mps[1] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &x, &sl, &u),
                     IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_true(fabs((double)imcbf_quad_thrust_accel(&cfg.model, u.throttle) - 9.81) < 1e-3);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &x, NULL, &u),
                     IMCBF_ERR_NULL_POINTER);
    /* every NULL argument on its own */
    sl.velocity_mps[1] = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, NULL, &x, &sl), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_slide_start(&cfg.fence, &cfg.backup, NULL, &sl), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_slide_advance(&cfg.backup, (imcbf_real_t)0.1, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(NULL, &cfg.fence, &cfg.backup, &x, &sl, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, NULL, &cfg.backup, &x, &sl, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, NULL, &x, &sl, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, NULL, &sl, &u),
                     IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &x, &sl, NULL),
                     IMCBF_ERR_NULL_POINTER);
    /* an invalid model: the idle input */
    {
        imcbf_quad_model_t bad = cfg.model;
        bad.rate_lag = (imcbf_real_t)-1.0;
        assert_int_equal(imcbf_backup_control_slide(&bad, &cfg.fence, &cfg.backup, &x, &sl, &u), IMCBF_ERR_INVALID_MODEL);
        assert_true(u.throttle == (imcbf_real_t)0.0 && u.rate[0] == (imcbf_real_t)0.0);
    }
    /* a slide that starts over keep-out cylinders (the distance form's other faces) */
    {
        imcbf_fence_t fc = cfg.fence;
        imcbf_quad_state_t xc;
        fc.n_cylinders = 1U;
        fc.cylinders[0].center[0] = (imcbf_real_t)10.0;
        fc.cylinders[0].center[1] = (imcbf_real_t)0.0;
        fc.cylinders[0].radius = (imcbf_real_t)2.0;
        cl_level_state(&xc, 7.5, 0, 60); /* 0.5 m from the pole, passing it along y at 14 m/s */
        xc.v[1] = (imcbf_real_t)14.0;
        assert_int_equal(imcbf_backup_slide_start(&fc, &cfg.backup, &xc, &sl), IMCBF_OK);
        assert_true(fabs((double)sl.velocity_mps[1] - 14.0) < 1e-6 && fabs((double)sl.velocity_mps[0]) < 1e-6);
    }
}

static void test_backup_set(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_exact_model_config(&cfg);
    cl_level_state(&x, 0, 0, 50);
    /* at rest far from faces: weight * eps */
    assert_true(fabs((double)imcbf_backup_set_h(&cfg.fence, &cfg.backup, &x) - 5.0) < TEST_TOL);
    x.v[2] = (imcbf_real_t)1.1;
    assert_true(fabs((double)imcbf_backup_set_h(&cfg.fence, &cfg.backup, &x) + 50.0) < 1e-6);
    assert_true(imcbf_backup_set_h(NULL, &cfg.backup, &x) < (imcbf_real_t)-1e29);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_backup_config),
        cmocka_unit_test(test_backup_control),
        cmocka_unit_test(test_backup_slide),
        cmocka_unit_test(test_backup_set),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
