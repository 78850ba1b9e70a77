/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_filter.c
 * @brief The quadrotor filter (lib/imcbf_filter.c and the prediction of lib/imcbf_quad_predict.c):
 *        init and validation, the step on its happy and unhappy paths (non-finite bits, every NULL
 *        argument), the timed step against the latency compensator, the Euler and RK4 integrators,
 *        the paper box and keep-out cylinder fences through the filter, the speed sharpening of the
 *        regulation, the domain-limit path of the prediction and the validation tables.
 */
#include <errno.h>
#include <fenv.h>
#include "test_util.h"
#include "imcbf_vn_encode.h"
#include "test_toy_model.h"

static imcbf_real_t plan[TEST_PLAN_LEN];
static imcbf_real_t gplan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_GENERIC_MAX_INPUTS)];

/** The testkit's level state at rest (cl_level_state) moving at vx along x. */
static void level_state(imcbf_quad_state_t *x, double px, double py, double pz, double vx)
{
    cl_level_state(x, px, py, pz);
    x->v[0] = (imcbf_real_t)vx;
}

static void hover_pilot(const imcbf_filter_t *f, imcbf_quad_input_t *u)
{
    memset(u, 0, sizeof *u);
    u->throttle = imcbf_quad_thrust_accel(&f->cfg.model, (imcbf_real_t)0.0) > (imcbf_real_t)9.81
                      ? (imcbf_real_t)0.0 : (imcbf_real_t)0.3156;
}

/* ------------------------------------------------------------ plan following */

/** A fine-then-coarse schedule (not the default since the 100 x 30 ms schedule): when the
 *  check fails right after a passed one, the stored plan is followed from its fine part. */
static void test_plan_follow_fine_schedule(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot;
    imcbf_quad_input_t out;
    imcbf_diagnostics_t d;
    imcbf_exact_model_config(&cfg);
    cfg.settings.steps = 110U;
    cfg.settings.fine_steps = 40U;
    cfg.settings.fine_step_dt = (imcbf_real_t)0.005;
    cfg.settings.step_dt = (imcbf_real_t)0.04;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    level_state(&x, 0.0, 0.0, 50.0, 0.0);
    hover_pilot(&f, &pilot);
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
    assert_int_equal(d.certified, 1U);
    /* the measurement jumps to 1 m from the +x wall at 40 m/s: no candidate can pass */
    level_state(&x, 49.0, 0.0, 50.0, 40.0);
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
    assert_true(d.h_implicit < (imcbf_real_t)0.0);
    assert_int_equal(d.certified, 1U); /* the plan of the first step, its second control period */
    assert_true(d.lambda == (imcbf_real_t)0.0);
    assert_true((out.throttle >= cfg.model.throttle_min) && (out.throttle <= cfg.model.throttle_max));
}

/* ------------------------------------------------------------ integrators */

/** Euler, RK4 and LAG_EXACT predictions of the same backup flow agree over a short horizon,
 *  and every step of a filter on each integrator gives an input in U with lambda in [0, 1]. */
static void test_integrators(void **state)
{
    (void)state;
    static imcbf_filter_t f[3];
    static imcbf_quad_state_t traj[3][IMCBF_MAX_STEPS + 1U];
    const imcbf_integrator_t integ[3] = {IMCBF_INTEGRATOR_LAG_EXACT, IMCBF_INTEGRATOR_RK4, IMCBF_INTEGRATOR_EULER};
    imcbf_quad_state_t x;
    level_state(&x, 20.0, 0.0, 10.0, 8.0);
    x.w[0] = (imcbf_real_t)2.0;
    for (int k = 0; k < 3; k++) {
        imcbf_config_t cfg;
        imcbf_exact_model_config(&cfg);
        cfg.backup.slide_decel = (imcbf_real_t)0.0; /* the paper's backup: it brakes every component */
        cfg.settings.integrator = integ[k];
        cfg.settings.steps = 40U;
        cfg.settings.fine_steps = 40U; /* 40 x 5 ms = 0.2 s */
        cfg.settings.fine_step_dt = (imcbf_real_t)0.005;
        assert_int_equal(imcbf_filter_init(&f[k], &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        assert_int_equal(imcbf_filter_predict(&f[k], &x, traj[k], IMCBF_MAX_STEPS + 1U), IMCBF_OK);
    }
    /* after 0.2 s the three agree to centimetres (Euler: first order, 5 ms steps) */
    for (int i = 0; i < 3; i++) {
        assert_true(fabs((double)traj[1][40].p[i] - (double)traj[0][40].p[i]) < 1e-3);
        assert_true(fabs((double)traj[2][40].p[i] - (double)traj[0][40].p[i]) < 0.05);
        assert_true(fabs((double)traj[1][40].v[i] - (double)traj[0][40].v[i]) < 1e-2);
    }
    /* and the backup brakes: the speed along x falls */
    assert_true(traj[1][40].v[0] < x.v[0]);
    for (int k = 1; k < 3; k++) {
        for (int mode = 0; mode < 2; mode++) {
            imcbf_config_t cfg;
            imcbf_exact_model_config(&cfg);
            cfg.settings.integrator = integ[k];
            cfg.settings.mode = (mode == 0) ? IMCBF_MODE_CERTIFIED : IMCBF_MODE_PAPER;
            assert_int_equal(imcbf_filter_init(&f[k], &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
            imcbf_quad_input_t pilot;
            imcbf_quad_input_t out;
            imcbf_diagnostics_t d;
            imcbf_quad_state_t s = x;
            hover_pilot(&f[k], &pilot);
            pilot.rate[1] = (imcbf_real_t)3.0;
            for (int n = 0; n < 5; n++) {
                assert_int_equal(imcbf_filter_step(&f[k], &s, &pilot, &out, &d), IMCBF_OK);
                assert_true(input_in_bounds(&cfg.model, &out));
                assert_true(d.lambda >= (imcbf_real_t)0.0 && d.lambda <= (imcbf_real_t)1.0);
                assert_true(isfinite((double)d.h_implicit));
            }
            /* far inside the fence, slow: the pilot passes through unchanged */
            assert_int_equal(d.status, IMCBF_STATUS_PASSIVE);
            assert_true(out.rate[1] == pilot.rate[1]);
        }
    }
}

/* ------------------------------------------------------------ fences */

/** Paper box (eq. (16), m^2): h at the state is min r^2 - d^2; heading for the +x wall fast
 *  lambda is smaller than at the centre and the filter intervenes. */
static void test_paper_box_filter(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t c[3] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0, (imcbf_real_t)20.0};
    const imcbf_real_t r[3] = {(imcbf_real_t)30.0, (imcbf_real_t)30.0, (imcbf_real_t)19.0};
    assert_int_equal(imcbf_fence_set_paper_box(&cfg.fence, c, r), IMCBF_OK);
    cfg.settings.regulation = IMCBF_REGULATION_EXP;
    cfg.settings.beta = (imcbf_real_t)0.05;
    for (int mode = 0; mode < 2; mode++) {
        cfg.settings.mode = (mode == 0) ? IMCBF_MODE_CERTIFIED : IMCBF_MODE_PAPER;
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        imcbf_quad_state_t x;
        level_state(&x, 0.0, 0.0, 20.0, 0.0);
        imcbf_real_t h;
        imcbf_diagnostics_t d;
        assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, &d), IMCBF_OK);
        assert_true(fabs((double)d.h - 361.0) < 1e-6); /* z axis: 19^2 - 0 */
        assert_true(h > (imcbf_real_t)0.0);
        const imcbf_real_t lambda_centre = d.lambda;
        level_state(&x, 24.0, 0.0, 20.0, 20.0);
        assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, &d), IMCBF_OK);
        assert_true(fabs((double)d.h - (900.0 - 576.0)) < 1e-6);
        assert_true(d.lambda < lambda_centre);
        imcbf_quad_input_t pilot;
        imcbf_quad_input_t out;
        hover_pilot(&f, &pilot);
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        assert_true(input_in_bounds(&cfg.model, &out));
        assert_true(d.status != IMCBF_STATUS_PASSIVE);
    }
}

/** The speed sharpening of the regulation (10): with beta_speed_ref > 0 the fence part enters
 *  as h_I (1 + v_perp / v_ref), so flying at a face raises lambda; beta_speed_ref = 0 turns it
 *  off (lambda of h_I alone), and the EXP_VPERP regulation never sharpens. */
static void test_speed_sharpening(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    cfg.settings.regulation = IMCBF_REGULATION_EXP;
    cfg.settings.beta = (imcbf_real_t)0.05;
    cfg.settings.mode = IMCBF_MODE_PAPER;
    /* 5 m from the face x = 50 at 10 m/s: the fence part attains h_I */
    imcbf_quad_state_t x;
    level_state(&x, 45.0, 0.0, 20.0, 10.0);
    const double ref[3] = {0.0, 20.0, 2.0};
    double lambda[3];
    double h_i = 0.0;
    for (int k = 0; k < 3; k++) {
        cfg.settings.beta_speed_ref = (imcbf_real_t)ref[k];
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        imcbf_real_t h;
        imcbf_diagnostics_t d;
        assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, &d), IMCBF_OK);
        assert_true(fabs((double)d.v_perp - 10.0) < 1e-3);
        lambda[k] = (double)d.lambda;
        h_i = (double)h;
        print_message("  beta_speed_ref %.0f m/s: h_I %.4f, lambda %.6f\n", ref[k], (double)h, lambda[k]);
    }
    assert_true(h_i > 1.0 && h_i < 5.0);
    /* off: 1 - exp(-beta h_I) */
    assert_true(fabs(lambda[0] - (1.0 - exp(-0.05 * h_i))) < 1e2 * TEST_TOL);
    /* v_ref = 20 m/s: 1 - exp(-beta h_I (1 + 10 / 20)) */
    assert_true(fabs(lambda[1] - (1.0 - exp(-0.05 * h_i * 1.5))) < 1e2 * TEST_TOL);
    /* v_ref = 2 m/s sharpens more (up to the backup-set part's lambda) */
    assert_true(lambda[2] > lambda[1] && lambda[1] > lambda[0]);
}

/** A keep-out cylinder: h is the distance to its surface, the active constraint is the
 *  cylinder, and flying at it the filter brakes (lambda < 1, then backup). */
static void test_cylinder_filter(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t axis[2] = {(imcbf_real_t)10.0, (imcbf_real_t)0.0};
    assert_int_equal(imcbf_fence_add_cylinder(&cfg.fence, axis, (imcbf_real_t)2.0), IMCBF_OK);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    imcbf_quad_state_t x;
    level_state(&x, 4.0, 0.0, 10.0, 15.0); /* 4 m out at 15 m/s: the stop takes ~4.4 m */
    imcbf_real_t h;
    imcbf_diagnostics_t d;
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, &d), IMCBF_OK);
    assert_true(fabs((double)d.h - 4.0) < 1e-9);
    assert_int_equal(d.active.kind, IMCBF_CONSTRAINT_CYLINDER);
    assert_true(d.lambda < (imcbf_real_t)1.0);
    assert_true(d.v_perp > (imcbf_real_t)9.0); /* speed toward the cylinder's surface */
    /* on the axis the outward direction is undefined: still finite, push along +x */
    level_state(&x, 10.0, 0.0, 10.0, 0.0);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, &d), IMCBF_OK);
    assert_true(h < (imcbf_real_t)0.0);
    assert_true(isfinite((double)d.v_perp));
    imcbf_quad_input_t pilot;
    imcbf_quad_input_t out;
    hover_pilot(&f, &pilot);
    level_state(&x, 6.5, 0.0, 10.0, 12.0);
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
    assert_true(input_in_bounds(&cfg.model, &out));
    assert_true(d.status == IMCBF_STATUS_BACKUP || d.status == IMCBF_STATUS_BLENDED);
}

/** A prediction that reaches the model's position limit is not trusted: h_I <= -1. */
static void test_domain_limit(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t lo[3] = {(imcbf_real_t)-50.0, (imcbf_real_t)-50.0, (imcbf_real_t)0.5};
    const imcbf_real_t hi[3] = {(imcbf_real_t)50.0, (imcbf_real_t)50.0, (imcbf_real_t)50.0};
    assert_int_equal(imcbf_fence_set_box(&cfg.fence, lo, hi), IMCBF_OK);
    cfg.model.position_limit = (imcbf_real_t)51.0; /* just outside the fence */
    cfg.settings.mode = IMCBF_MODE_PAPER;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    imcbf_quad_state_t x;
    level_state(&x, 46.0, 0.0, 10.0, 40.0); /* the backup's stop overshoots x = 51 m */
    imcbf_real_t h;
    imcbf_diagnostics_t d;
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, &d), IMCBF_OK);
    assert_int_equal(d.limit_hit, 1U);
    assert_true(h <= (imcbf_real_t)-1.0);
    assert_true(d.lambda == (imcbf_real_t)0.0);
}

/** An explicit Euler step whose rate lag overshoots (rate_lag x step_dt > 2: the body rate
 *  oscillates with growing amplitude about the command) drives the body rate past
 *  body_rate_limit while the position stays inside position_limit: the prediction marks the
 *  limit and is not trusted (h_I <= -1), as at the position limit. The same state on the
 *  lag-exact integrator is inside every limit. */
static void test_body_rate_limit(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    for (int k = 0; k < 2; k++) {
        imcbf_config_t cfg;
        imcbf_exact_model_config(&cfg);
        cfg.settings.mode = IMCBF_MODE_PAPER;
        cfg.model.rate_lag = (imcbf_real_t)100.0; /* x 30 ms = 3 */
        cfg.settings.integrator = (k == 0) ? IMCBF_INTEGRATOR_EULER : IMCBF_INTEGRATOR_LAG_EXACT;
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        imcbf_quad_state_t x;
        level_state(&x, 0.0, 0.0, 10.0, 8.0);
        x.w[0] = (imcbf_real_t)2.0; /* the backup's attitude loop commands a rate against it */
        imcbf_real_t h;
        imcbf_diagnostics_t d;
        assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, &d), IMCBF_OK);
        if (k == 0) {
            assert_int_equal(d.limit_hit, 1U);
            assert_true(h <= (imcbf_real_t)-1.0);
        } else {
            assert_int_equal(d.limit_hit, 0U);
            assert_true(h > (imcbf_real_t)0.0);
        }
    }
}

/* ------------------------------------------------------------ validation, one field at a time */

/** Every condition of each validation chain rejects on its own: each row breaks one field of a
 *  valid object (NaN, too small, too large) and the validator must refuse exactly that. */
static void test_validation_tables(void **state)
{
    (void)state;
    const imcbf_real_t nan = (imcbf_real_t)NAN;
    /* model */
    {
        imcbf_quad_model_t ok;
        imcbf_quad_default_model(&ok);
        imcbf_real_t *field[] = {&ok.rate_lag, &ok.rate_lag, &ok.rate_lag, &ok.thrust_coeff[1], &ok.thrust_coeff[2],
                                 &ok.gravity, &ok.gravity, &ok.throttle_min, &ok.throttle_max, &ok.throttle_min,
                                 &ok.thrust_coeff[2], &ok.thrust_coeff[2], &ok.position_limit, &ok.position_limit,
                                 &ok.speed_limit, &ok.speed_limit, &ok.body_rate_limit, &ok.body_rate_limit,
                                 &ok.rate_max[0], &ok.rate_max[1], &ok.rate_max[2], &ok.body_rate_limit};
        const double bad[] = {0.01, 2000.0, (double)NAN, 1e-4, -1.0, 0.0, 200.0, -0.1, 1.5, 1.0, -45.0, 1000.0, 0.0, 2e6,
                              0.0, 5000.0, 0.0, 500.0, 0.0, 50.0, -1.0, (double)NAN};
        for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            imcbf_quad_model_t m = ok;
            const ptrdiff_t off = (const char *)field[k] - (const char *)&ok;
            *(imcbf_real_t *)((char *)&m + off) = (imcbf_real_t)bad[k];
            assert_int_equal(imcbf_quad_validate_model(&m, NULL), IMCBF_ERR_INVALID_MODEL);
        }
        assert_int_equal(imcbf_quad_validate_model(&ok, NULL), IMCBF_OK);
    }
    /* backup */
    {
        imcbf_backup_config_t ok;
        imcbf_backup_default_config(&ok);
        imcbf_real_t *field[] = {&ok.push_distance, &ok.push_gain, &ok.push_speed_max, &ok.velocity_gain,
                                 &ok.attitude_gain, &ok.tilt_max, &ok.min_vertical_accel, &ok.eps,
                                 &ok.backup_set_weight, &ok.tilt_max, &ok.eps, &ok.push_speed_max, &ok.eps};
        const double bad[] = {0.0, -1.0, (double)NAN, 2e4, 0.0, -0.1, 0.0, 0.0, (double)NAN, 1.56, 1.5, 0.05, 1.0};
        for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            imcbf_backup_config_t b = ok;
            const ptrdiff_t off = (const char *)field[k] - (const char *)&ok;
            *(imcbf_real_t *)((char *)&b + off) = (imcbf_real_t)bad[k];
            assert_int_equal(imcbf_backup_validate_config(&b, NULL), IMCBF_ERR_INVALID_BACKUP);
        }
        assert_int_equal(imcbf_backup_validate_config(&ok, NULL), IMCBF_OK);
    }
    /* settings */
    {
        imcbf_settings_t ok;
        imcbf_default_settings(&ok);
        imcbf_real_t *field[] = {&ok.control_period, &ok.step_dt, &ok.beta, &ok.v_perp_min, &ok.v_perp_max,
                                 &ok.passthrough_tol, &ok.integration_margin, &ok.fine_step_dt, &ok.v_perp_min,
                                 &ok.step_dt, &ok.fine_step_dt, &ok.step_dt, &ok.control_period};
        const double bad[] = {2.0, (double)NAN, 0.0, 1e-4, 2000.0, 0.5, -1.0, 0.0, 100.0, 0.0413, 0.0061, 50.0, 1e-6};
        for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            imcbf_settings_t t = ok;
            const ptrdiff_t off = (const char *)field[k] - (const char *)&ok;
            *(imcbf_real_t *)((char *)&t + off) = (imcbf_real_t)bad[k];
            assert_int_equal(imcbf_validate_settings(&t, NULL), IMCBF_ERR_INVALID_SETTINGS);
        }
        imcbf_settings_t t = ok;
        t.steps = 0U;
        assert_int_equal(imcbf_validate_settings(&t, NULL), IMCBF_ERR_INVALID_SETTINGS);
        t = ok;
        t.steps = IMCBF_MAX_STEPS + 1U;
        assert_int_equal(imcbf_validate_settings(&t, NULL), IMCBF_ERR_INVALID_SETTINGS);
        t = ok;
        t.fine_steps = t.steps + 1U;
        assert_int_equal(imcbf_validate_settings(&t, NULL), IMCBF_ERR_INVALID_SETTINGS);
        t = ok;
        t.integrator = (imcbf_integrator_t)7;
        assert_int_equal(imcbf_validate_settings(&t, NULL), IMCBF_ERR_INVALID_SETTINGS);
        t = ok;
        t.mode = (imcbf_mode_t)7;
        assert_int_equal(imcbf_validate_settings(&t, NULL), IMCBF_ERR_INVALID_SETTINGS);
        t = ok;
        t.regulation = (imcbf_regulation_t)7;
        assert_int_equal(imcbf_validate_settings(&t, NULL), IMCBF_ERR_INVALID_SETTINGS);
        /* the other regulation and integrators are valid */
        t = ok;
        t.regulation = IMCBF_REGULATION_EXP;
        t.integrator = IMCBF_INTEGRATOR_EULER;
        assert_int_equal(imcbf_validate_settings(&t, NULL), IMCBF_OK);
        assert_int_equal(imcbf_validate_settings(&ok, NULL), IMCBF_OK);
    }
    /* fence: each form's rules */
    {
        imcbf_fence_t ok;
        imcbf_fence_default(&ok);
        imcbf_fence_t f = ok;
        f.halfspaces[2].normal[1] = nan;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        f = ok;
        f.halfspaces[1].offset = (imcbf_real_t)2e6;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        f = ok;
        f.halfspaces[0].normal[0] = (imcbf_real_t)0.9;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        f = ok;
        f.n_halfspaces = IMCBF_MAX_HALFSPACES + 1U;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        f = ok;
        f.n_cylinders = IMCBF_MAX_CYLINDERS + 1U;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        f = ok;
        f.n_halfspaces = 0U;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        f = ok;
        const imcbf_real_t axis[2] = {(imcbf_real_t)1.0, (imcbf_real_t)1.0};
        assert_int_equal(imcbf_fence_add_cylinder(&f, axis, (imcbf_real_t)1.0), IMCBF_OK);
        f.cylinders[0].radius = (imcbf_real_t)-1.0;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        f.cylinders[0].radius = (imcbf_real_t)1.0;
        f.cylinders[0].center[1] = nan;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        f = ok;
        f.form = (imcbf_fence_form_t)9;
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_ERR_INVALID_FENCE);
        const imcbf_real_t c[3] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0, (imcbf_real_t)0.0};
        const imcbf_real_t r[3] = {(imcbf_real_t)1.0, (imcbf_real_t)1.0, (imcbf_real_t)1.0};
        assert_int_equal(imcbf_fence_set_paper_box(&f, c, r), IMCBF_OK);
        assert_int_equal(imcbf_fence_validate(&f, NULL), IMCBF_OK);
        imcbf_fence_t g = f;
        g.box_half_size[1] = (imcbf_real_t)0.0;
        assert_int_equal(imcbf_fence_validate(&g, NULL), IMCBF_ERR_INVALID_FENCE);
        g = f;
        g.box_center[2] = nan;
        assert_int_equal(imcbf_fence_validate(&g, NULL), IMCBF_ERR_INVALID_FENCE);
        g = f;
        g.n_halfspaces = 1U;
        assert_int_equal(imcbf_fence_validate(&g, NULL), IMCBF_ERR_INVALID_FENCE);
        g = f;
        g.n_cylinders = 1U;
        assert_int_equal(imcbf_fence_validate(&g, NULL), IMCBF_ERR_INVALID_FENCE);
        /* a cylinder cannot be added to the paper form, nor past the capacity */
        assert_int_equal(imcbf_fence_add_cylinder(&f, axis, (imcbf_real_t)1.0), IMCBF_ERR_INVALID_FENCE);
        g = ok;
        for (uint32_t k = 0; k < IMCBF_MAX_CYLINDERS; k++) {
            assert_int_equal(imcbf_fence_add_cylinder(&g, axis, (imcbf_real_t)1.0), IMCBF_OK);
        }
        assert_int_equal(imcbf_fence_add_cylinder(&g, axis, (imcbf_real_t)1.0), IMCBF_ERR_INVALID_FENCE);
        const imcbf_real_t badc[2] = {nan, (imcbf_real_t)0.0};
        g = ok;
        assert_int_equal(imcbf_fence_add_cylinder(&g, badc, (imcbf_real_t)1.0), IMCBF_ERR_INVALID_FENCE);
        assert_int_equal(imcbf_fence_add_cylinder(&g, axis, nan), IMCBF_ERR_INVALID_FENCE);
        const imcbf_real_t lo[3] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0, (imcbf_real_t)0.0};
        const imcbf_real_t hi_bad[3] = {(imcbf_real_t)1.0, (imcbf_real_t)0.0, (imcbf_real_t)1.0};
        assert_int_equal(imcbf_fence_set_box(&g, lo, hi_bad), IMCBF_ERR_INVALID_FENCE);
        const imcbf_real_t r_bad[3] = {(imcbf_real_t)1.0, (imcbf_real_t)-1.0, (imcbf_real_t)1.0};
        assert_int_equal(imcbf_fence_set_paper_box(&g, c, r_bad), IMCBF_ERR_INVALID_FENCE);
        const imcbf_real_t c_bad[3] = {(imcbf_real_t)0.0, nan, (imcbf_real_t)0.0};
        assert_int_equal(imcbf_fence_set_paper_box(&g, c_bad, r), IMCBF_ERR_INVALID_FENCE);
    }
    /* pendulum parameters */
    {
        imcbf_pendulum_params_t ok;
        imcbf_pendulum_default_params(&ok);
        imcbf_real_t *field[] = {&ok.gain[0], &ok.gain[1], &ok.u_max, &ok.u_max, &ok.delta, &ok.delta,
                                 &ok.backup_set_weight, &ok.backup_set_weight, &ok.gain[1], &ok.delta};
        const double bad[] = {0.5, 0.0, 0.0, 200.0, 0.0, 1.5, 0.0, 2e4, (double)NAN, (double)NAN};
        imcbf_generic_model_t m;
        for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            imcbf_pendulum_params_t p = ok;
            const ptrdiff_t off = (const char *)field[k] - (const char *)&ok;
            *(imcbf_real_t *)((char *)&p + off) = (imcbf_real_t)bad[k];
            assert_int_equal(imcbf_pendulum_model(&m, &p), IMCBF_ERR_INVALID_MODEL);
        }
        assert_int_equal(imcbf_pendulum_model(&m, &ok), IMCBF_OK);
    }
    /* generic model */
    {
        static imcbf_generic_filter_t f;
        toy_ctx_t c = {0, 0};
        imcbf_generic_model_t ok;
        imcbf_settings_t s;
        toy_model(&ok, &c);
        imcbf_generic_default_settings(&s);
        for (int k = 0; k < 16; k++) {
            imcbf_generic_model_t m = ok;
            switch (k) {
            case 0: m.n_states = 0U; break;
            case 1: m.n_states = IMCBF_GENERIC_MAX_STATES + 1U; break;
            case 2: m.n_inputs = 0U; break;
            case 3: m.n_inputs = IMCBF_GENERIC_MAX_INPUTS + 1U; break;
            case 4: m.dynamics = NULL; break;
            case 5: m.backup = NULL; break;
            case 6: m.safe_set = NULL; break;
            case 7: m.backup_set = NULL; break;
            case 8: m.h_accel_bound = nan; break;
            case 9: m.h_accel_bound = (imcbf_real_t)-1.0; break;
            case 10: m.state_bound = nan; break;
            case 11: m.state_bound = (imcbf_real_t)0.0; break;
            case 12: m.u_min[0] = nan; break;
            case 13: m.u_max[0] = nan; break;
            case 14: m.u_min[0] = (imcbf_real_t)6.0; break;
            default: m.u_max[0] = (imcbf_real_t)-6.0; break;
            }
            assert_int_equal(imcbf_generic_init(&f, &m, &s, gplan, 400U), IMCBF_ERR_INVALID_MODEL);
        }
        assert_int_equal(imcbf_generic_init(&f, &ok, &s, gplan, 400U), IMCBF_OK);
    }
}

/* ------------------------------------------------------------ NULL arguments, one at a time */

static void test_null_arguments(void **state)
{
    (void)state;
    imcbf_sbus_decoder_t sd;
    imcbf_crsf_decoder_t cd;
    imcbf_vn_decoder_t vd;
    imcbf_rc_frame_t rc;
    imcbf_crsf_link_statistics_t ls;
    imcbf_vn_common_t pk;
    uint8_t buf[IMCBF_VN_MAX_PACKET];
    uint32_t ready;
    uint32_t n;
    imcbf_sbus_decoder_init(&sd);
    imcbf_crsf_decoder_init(&cd);
    imcbf_vn_decoder_init(&vd);
    imcbf_sbus_decoder_init(NULL);
    imcbf_crsf_decoder_init(NULL);
    imcbf_vn_decoder_init(NULL);
    imcbf_sbus_idle(NULL);
    memset(&rc, 0, sizeof rc);
    memset(&pk, 0, sizeof pk);
    assert_int_equal(imcbf_sbus_push(&sd, 0U, NULL, &ready), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_sbus_push(&sd, 0U, &rc, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_crsf_push(NULL, 0U, &rc, &ls, &ready), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_crsf_push(&cd, 0U, NULL, &ls, &ready), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_crsf_push(&cd, 0U, &rc, NULL, &ready), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_crsf_push(&cd, 0U, &rc, &ls, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_vn_push(NULL, 0U, &pk, &ready), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_vn_push(&vd, 0U, NULL, &ready), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_sbus_encode(&rc, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_crsf_encode_rc(NULL, buf), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_crsf_encode_rc(&rc, NULL), IMCBF_ERR_NULL_POINTER);
    pk.present = 1U;
    assert_int_equal(imcbf_vn_encode_common(&pk, NULL, sizeof buf, &n), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_vn_encode_common(&pk, buf, sizeof buf, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_crc8_dvb_s2(NULL, 3U), 0U);
    assert_int_equal(imcbf_crc16_xmodem(NULL, 3U), 0U);
    /* SBUS encoder: every flag must be 0 or 1 */
    uint8_t sb[IMCBF_SBUS_FRAME_LEN];
    assert_int_equal(imcbf_sbus_encode(&rc, sb), IMCBF_OK);
    for (int k = 0; k < 4; k++) {
        imcbf_rc_frame_t bad = rc;
        if (k == 0) bad.digital17 = 2U;
        if (k == 1) bad.digital18 = 2U;
        if (k == 2) bad.frame_lost = 2U;
        if (k == 3) bad.failsafe = 2U;
        assert_int_equal(imcbf_sbus_encode(&bad, sb), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    }
    /* CRSF: a valid frame of another type is counted as another frame, an RC-type frame of the
     * wrong length as a length error; neither gives channels */
    {
        uint8_t fr[8] = {0xC8, 4U, 0x08, 0x11, 0x22, 0U};
        fr[5] = imcbf_crc8_dvb_s2(&fr[2], 3U);
        imcbf_crsf_decoder_init(&cd);
        for (uint32_t i = 0; i < 6U; i++) {
            assert_int_equal(imcbf_crsf_push(&cd, fr[i], &rc, &ls, &ready), IMCBF_OK);
            assert_int_equal(ready, 0U);
        }
        fr[2] = IMCBF_CRSF_TYPE_RC_CHANNELS;
        fr[5] = imcbf_crc8_dvb_s2(&fr[2], 3U);
        for (uint32_t i = 0; i < 6U; i++) {
            assert_int_equal(imcbf_crsf_push(&cd, fr[i], &rc, &ls, &ready), IMCBF_OK);
            assert_int_equal(ready, 0U);
        }
        assert_int_equal(cd.other_frames, 1U);
        assert_int_equal(cd.length_errors, 1U);
    }
    /* VectorNav: a mask with bit 15 or an over-long payload is unsupported; a packet with only
     * the time field round-trips (no float field to check) */
    {
        const uint8_t hdr15[4] = {0xFA, 0x01, 0x00, 0x80};
        const uint8_t hdr_long[4] = {0xFA, 0x01, 0xFF, 0x7F};
        imcbf_vn_decoder_init(&vd);
        for (uint32_t i = 0; i < 4U; i++) {
            (void)imcbf_vn_push(&vd, hdr15[i], &pk, &ready);
        }
        for (uint32_t i = 0; i < 4U; i++) {
            (void)imcbf_vn_push(&vd, hdr_long[i], &pk, &ready);
        }
        assert_int_equal(vd.unsupported, 2U);
        imcbf_vn_common_t t;
        memset(&t, 0, sizeof t);
        t.present = (uint16_t)(1U << IMCBF_VN_TIME_STARTUP);
        t.time_startup_ns = 42U;
        assert_int_equal(imcbf_vn_encode_common(&t, buf, sizeof buf, &n), IMCBF_OK);
        uint32_t got = 0U;
        for (uint32_t i = 0; i < n; i++) {
            assert_int_equal(imcbf_vn_push(&vd, buf[i], &pk, &ready), IMCBF_OK);
            got += ready;
        }
        assert_int_equal(got, 1U);
        assert_true(pk.time_startup_ns == 42U);
        /* every field: a packet larger than IMCBF_VN_MAX_PACKET cannot be encoded */
        t.present = 0x7FFFU;
        assert_int_equal(imcbf_vn_encode_common(&t, buf, 100000U, &n), IMCBF_ERR_BUFFER_TOO_SMALL);
    }
    /* backup controller wrappers */
    {
        imcbf_quad_model_t m;
        imcbf_fence_t f;
        imcbf_backup_config_t b;
        imcbf_quad_state_t x;
        imcbf_quad_input_t u;
        imcbf_quad_default_model(&m);
        imcbf_fence_default(&f);
        imcbf_backup_default_config(&b);
        level_state(&x, 0.0, 0.0, 10.0, 1.0);
        assert_int_equal(imcbf_backup_control(&m, &f, &b, &x, &u), IMCBF_OK);
        assert_int_equal(imcbf_backup_control(NULL, &f, &b, &x, &u), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(imcbf_backup_control(&m, NULL, &b, &x, &u), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(imcbf_backup_control(&m, &f, NULL, &x, &u), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(imcbf_backup_control(&m, &f, &b, NULL, &u), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(imcbf_backup_control(&m, &f, &b, &x, NULL), IMCBF_ERR_NULL_POINTER);
        imcbf_fence_t fb = f;
        fb.n_halfspaces = 0U;
        assert_int_equal(imcbf_backup_control(&m, &fb, &b, &x, &u), IMCBF_ERR_INVALID_FENCE);
        assert_true(u.throttle > (imcbf_real_t)0.0 && u.rate[0] == (imcbf_real_t)0.0); /* level hover */
        imcbf_backup_config_t bb = b;
        bb.eps = (imcbf_real_t)-1.0;
        assert_int_equal(imcbf_backup_control(&m, &f, &bb, &x, &u), IMCBF_ERR_INVALID_BACKUP);
        imcbf_quad_state_t xb = x;
        xb.v[2] = (imcbf_real_t)NAN;
        assert_int_equal(imcbf_backup_control(&m, &f, &b, &xb, &u), IMCBF_ERR_NONFINITE_STATE);
        imcbf_quad_model_t mb = m;
        mb.gravity = (imcbf_real_t)-1.0;
        assert_int_equal(imcbf_backup_control(&mb, &f, &b, &x, &u), IMCBF_ERR_INVALID_MODEL);
        assert_true(u.throttle == (imcbf_real_t)0.0); /* idle: the model is unusable */
        assert_true(imcbf_backup_set_h(NULL, &b, &x) == (imcbf_real_t)-1.0e30);
        assert_true(imcbf_backup_set_h(&f, NULL, &x) == (imcbf_real_t)-1.0e30);
        assert_true(imcbf_backup_set_h(&f, &b, NULL) == (imcbf_real_t)-1.0e30);
        for (int k = 0; k < 6; k++) {
            imcbf_quad_state_t xn = x;
            if (k < 3) xn.p[k] = (imcbf_real_t)INFINITY; else xn.v[k - 3] = (imcbf_real_t)NAN;
            assert_true(imcbf_backup_set_h(&f, &b, &xn) == (imcbf_real_t)-1.0e30);
        }
        assert_true(isfinite((double)imcbf_backup_set_h(&f, &b, &x)));
    }
}

/** NULL arguments of the filter, fence and generic-engine entry points, one at a time, and the
 *  generic step and evaluate on an instance that was never initialised. */
static void test_null_arguments_engines(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    static imcbf_generic_filter_t g;
    static imcbf_generic_filter_t blank;
    static imcbf_quad_state_t traj[IMCBF_MAX_STEPS + 1U];
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    imcbf_quad_state_t x;
    level_state(&x, 0.0, 0.0, 10.0, 0.0);
    imcbf_real_t h;
    assert_int_equal(imcbf_filter_evaluate(&f, NULL, &h, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, NULL, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_predict(&f, NULL, traj, 4U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_predict(&f, &x, NULL, 4U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_predict(&f, &x, traj, 4U), IMCBF_ERR_BUFFER_TOO_SMALL);
    x.v[0] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, NULL), IMCBF_ERR_NONFINITE_STATE);
    assert_true(h == (imcbf_real_t)-1.0e30);
    /* fence builders */
    const imcbf_real_t v3[3] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0, (imcbf_real_t)1.0};
    const imcbf_real_t v2[2] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0};
    imcbf_fence_t fe;
    imcbf_fence_default(&fe);
    assert_int_equal(imcbf_fence_set_box(NULL, v3, v3), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_fence_set_box(&fe, NULL, v3), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_fence_set_box(&fe, v3, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_fence_set_paper_box(NULL, v3, v3), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_fence_set_paper_box(&fe, NULL, v3), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_fence_set_paper_box(&fe, v3, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_fence_add_cylinder(NULL, v2, (imcbf_real_t)1.0), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_fence_add_cylinder(&fe, NULL, (imcbf_real_t)1.0), IMCBF_ERR_NULL_POINTER);
    for (int k = 0; k < 3; k++) {
        imcbf_real_t p[3] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0, (imcbf_real_t)10.0};
        p[k] = (imcbf_real_t)NAN;
        assert_true(imcbf_fence_h(&fe, p, NULL) == (imcbf_real_t)-1.0e30);
    }
    assert_true(imcbf_fence_h(&fe, NULL, NULL) == (imcbf_real_t)-1.0e30);
    /* generic engine */
    toy_ctx_t c = {0, 0};
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    toy_model(&m, &c);
    imcbf_generic_default_settings(&s);
    assert_int_equal(imcbf_generic_init(&g, NULL, &s, gplan, 400U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_init(&g, &m, NULL, gplan, 400U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_init(&g, &m, &s, NULL, 400U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_init(&g, &m, &s, gplan, 400U), IMCBF_OK);
    const imcbf_real_t xg[2] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0};
    const imcbf_real_t ud[1] = {(imcbf_real_t)0.0};
    imcbf_real_t u[1];
    imcbf_diagnostics_t d;
    assert_int_equal(imcbf_generic_step(&g, xg, NULL, u, (uint32_t)(sizeof u / sizeof u[0]), NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_step(&g, xg, ud, NULL, 0U, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_step(NULL, xg, ud, u, (uint32_t)(sizeof u / sizeof u[0]), &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_step(&blank, xg, ud, u, (uint32_t)(sizeof u / sizeof u[0]), &d), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_generic_evaluate(&blank, xg, &h, NULL), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_generic_evaluate(NULL, xg, &h, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_evaluate(&g, NULL, &h, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_evaluate(&g, xg, NULL, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_real_t xn[2];
    assert_int_equal(imcbf_generic_integrate(NULL, IMCBF_INTEGRATOR_RK4, xg, ud, (imcbf_real_t)0.01, xn),
                     IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_RK4, NULL, ud, (imcbf_real_t)0.01, xn),
                     IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_RK4, xg, NULL, (imcbf_real_t)0.01, xn),
                     IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_RK4, xg, ud, (imcbf_real_t)0.01, NULL),
                     IMCBF_ERR_NULL_POINTER);
    imcbf_generic_model_t mnull = m;
    mnull.dynamics = NULL;
    assert_int_equal(imcbf_generic_integrate(&mnull, IMCBF_INTEGRATOR_RK4, xg, ud, (imcbf_real_t)0.01, xn),
                     IMCBF_ERR_NULL_POINTER);
}

/* ------------------------------------------------------------ filter */

/* Every state component and every pilot input component in turn a signalling NaN (and a
 * quiet NaN, +Inf): the step rejects it with its error, puts out a finite input in U and
 * raises no FE_INVALID (the values are classified by their bits before any is read). */
static void test_filter_step_nonfinite_bits(void **state)
{
    (void)state;
    static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_DEFAULT_STEPS, IMCBF_QUAD_INPUTS)];
    static imcbf_filter_t f;
    imcbf_config_t cfg;
#ifdef IMCBF_USE_FLOAT
    const uint32_t patterns[3] = {0x7F800001U, 0x7FC00000U, 0x7F800000U};
#else
    const uint64_t patterns[3] = {0x7FF0000000000001ULL, 0x7FF8000000000000ULL, 0x7FF0000000000000ULL};
#endif
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])), IMCBF_OK);
    for (uint32_t k = 0U; k < 3U; k++) {
        for (uint32_t c = 0U; c < 17U; c++) {
            imcbf_quad_state_t x = {{0.0, 0.0, 10.0}, {1.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
            imcbf_quad_input_t pilot = {0.5, {0.0, 0.0, 0.0}};
            imcbf_quad_input_t out;
            imcbf_diagnostics_t d;
            imcbf_real_t *target = (c < 3U) ? &x.p[c] : (c < 7U) ? &x.q[c - 3U] : (c < 10U) ? &x.v[c - 7U]
                                 : (c < 13U) ? &x.w[c - 10U] : (c == 13U) ? &pilot.throttle : &pilot.rate[c - 14U];
            (void)memcpy(target, &patterns[k], sizeof(*target));
            (void)feclearexcept(FE_ALL_EXCEPT);
            const imcbf_error_t err = imcbf_filter_step(&f, &x, &pilot, &out, &d);
            assert_int_equal(fetestexcept(FE_INVALID), 0);
            assert_int_equal(err, (c < 13U) ? IMCBF_ERR_NONFINITE_STATE : IMCBF_ERR_NONFINITE_INPUT);
            assert_int_equal(d.error, err);
            assert_int_equal(d.status, (c < 13U) ? IMCBF_STATUS_REJECTED_HOLD : IMCBF_STATUS_REJECTED_BACKUP);
            assert_true((out.throttle >= cfg.model.throttle_min) && (out.throttle <= cfg.model.throttle_max));
            for (uint32_t i = 0U; i < 3U; i++) {
                assert_true((out.rate[i] >= -cfg.model.rate_max[i]) && (out.rate[i] <= cfg.model.rate_max[i]));
            }
        }
    }
}

static void test_filter_init(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_exact_model_config(&cfg);
    imcbf_exact_model_config(NULL);
    assert_int_equal(imcbf_validate_config(&cfg, NULL), IMCBF_OK);
    assert_int_equal(imcbf_validate_config(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_init(NULL, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_init(&f, NULL, plan, TEST_PLAN_LEN), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_init(&f, &cfg, NULL, TEST_PLAN_LEN), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, IMCBF_PLAN_BUFFER_LEN(cfg.settings.steps, 4U) - 1U),
                     IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, IMCBF_PLAN_BUFFER_LEN(cfg.settings.steps, 4U)), IMCBF_OK);
    cfg.model.gravity = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_INVALID_MODEL);
    imcbf_exact_model_config(&cfg);
    cfg.fence.n_halfspaces = 0U;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_INVALID_FENCE);
    imcbf_exact_model_config(&cfg);
    cfg.backup.velocity_gain = (imcbf_real_t)-1.0;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_INVALID_BACKUP);
    imcbf_exact_model_config(&cfg);
    cfg.settings.steps = 0U;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_exact_model_config(&cfg);
    cfg.settings.step_dt = (imcbf_real_t)0.1; /* 40 rad/s x 0.1 s > 2 rad per step */
    assert_int_equal(imcbf_validate_config(&cfg, NULL), IMCBF_ERR_INVALID_SETTINGS);
    /* reset */
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_reset(&f), IMCBF_OK);
    assert_int_equal(imcbf_filter_reset(NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_filter_t raw;
    memset(&raw, 0, sizeof raw);
    assert_int_equal(imcbf_filter_reset(&raw), IMCBF_ERR_NOT_INITIALISED);
}

static void test_filter_step_happy(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot = {(imcbf_real_t)0.4, {(imcbf_real_t)1.0, (imcbf_real_t)-2.0, (imcbf_real_t)0.5}};
    imcbf_quad_input_t out;
    imcbf_diagnostics_t d;
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    cl_level_state(&x, 0, 0, 50);
    /* first step in certified mode: the candidate is the backup (no lambda certified yet) */
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
    assert_int_equal(d.status, IMCBF_STATUS_BACKUP);
    assert_int_equal(d.certified, 1U);
    assert_true(d.lambda == (imcbf_real_t)0.0);
    assert_true(d.lambda_next == (imcbf_real_t)1.0);
    assert_true(fabs((double)d.h - 49.5) < 1e-6);
    assert_true(d.h_implicit > (imcbf_real_t)4.0);
    assert_true(d.time_to_violation_s == (imcbf_real_t)-1.0);
    /* second step: passive, bit for bit */
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
    assert_int_equal(d.status, IMCBF_STATUS_PASSIVE);
    assert_memory_equal(&out, &pilot, sizeof out);
    assert_int_equal(d.pilot_clamped, 0U);
    /* diag may be NULL */
    assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, NULL), IMCBF_OK);
    /* clamped pilot */
    imcbf_quad_input_t wild = {(imcbf_real_t)3.0, {(imcbf_real_t)100.0, 0, 0}};
    assert_int_equal(imcbf_filter_step(&f, &x, &wild, &out, &d), IMCBF_OK);
    assert_int_equal(d.pilot_clamped, 1U);
    assert_true(out.throttle == cfg.model.throttle_max && out.rate[0] == cfg.model.rate_max[0]);
    /* evaluate and predict */
    imcbf_real_t hi;
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &hi, &d), IMCBF_OK);
    assert_true(hi > (imcbf_real_t)4.0 && d.lambda == (imcbf_real_t)1.0);
    static imcbf_quad_state_t traj[IMCBF_MAX_STEPS + 1U];
    assert_int_equal(imcbf_filter_predict(&f, &x, traj, IMCBF_MAX_STEPS + 1U), IMCBF_OK);
    assert_true(fabs((double)traj[cfg.settings.steps].p[2] - 50.0) < 1e-3); /* hover stays put */
    assert_int_equal(imcbf_filter_predict(&f, &x, traj, cfg.settings.steps), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_filter_predict(NULL, &x, traj, 10U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_evaluate(&f, NULL, &hi, &d), IMCBF_ERR_NULL_POINTER);
    hi = (imcbf_real_t)7.0;
    assert_int_equal(imcbf_filter_evaluate(NULL, &x, &hi, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(d.error, IMCBF_ERR_NULL_POINTER);
    assert_true(hi == (imcbf_real_t)7.0); /* nothing written through the other arguments */
    assert_int_equal(imcbf_filter_evaluate(&f, &x, NULL, &d), IMCBF_ERR_NULL_POINTER);
}

static void test_filter_step_unhappy(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot = {(imcbf_real_t)0.4, {0, 0, 0}};
    imcbf_quad_input_t out;
    imcbf_diagnostics_t d;
    for (int mode = 0; mode < 2; mode++) {
        imcbf_exact_model_config(&cfg);
        cfg.settings.mode = (imcbf_mode_t)mode;
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        cl_level_state(&x, 0, 0, 50);
        /* NULLs */
        assert_int_equal(imcbf_filter_step(NULL, &x, &pilot, &out, &d), IMCBF_ERR_NULL_POINTER);
        assert_true(out.throttle == (imcbf_real_t)0.0);
        assert_int_equal(imcbf_filter_step(&f, NULL, &pilot, &out, &d), IMCBF_ERR_NULL_POINTER);
        assert_true(input_in_bounds(&cfg.model, &out) && out.throttle > (imcbf_real_t)0.3);
        assert_int_equal(imcbf_filter_step(&f, &x, NULL, &out, &d), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, NULL, &d), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(d.error, IMCBF_ERR_NULL_POINTER);
        /* not initialised */
        imcbf_filter_t raw;
        memset(&raw, 0, sizeof raw);
        assert_int_equal(imcbf_filter_step(&raw, &x, &pilot, &out, &d), IMCBF_ERR_NOT_INITIALISED);
        assert_true(input_in_bounds(&cfg.model, &out));
        /* two good steps so that a plan exists */
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        const imcbf_quad_input_t last = out;
        /* NaN / Inf state: hold or follow the plan, finite output in U */
        imcbf_real_t *vals = &x.p[0];
        for (int i = 0; i < 13; i++) {
            const imcbf_real_t bad[] = {(imcbf_real_t)NAN, (imcbf_real_t)INFINITY, (imcbf_real_t)-INFINITY};
            for (int j = 0; j < 3; j++) {
                cl_level_state(&x, 0, 0, 50);
                vals[i] = bad[j];
                assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_ERR_NONFINITE_STATE);
                assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
                assert_true(input_in_bounds(&cfg.model, &out));
                assert_true(d.lambda == (imcbf_real_t)0.0);
                assert_true(isfinite((double)d.h) && isfinite((double)d.h_implicit));
            }
        }
        if (mode == (int)IMCBF_MODE_PAPER) {
            assert_memory_equal(&out, &last, sizeof out); /* hold */
        }
        /* quaternion far from unit norm */
        cl_level_state(&x, 0, 0, 50);
        x.q[0] = (imcbf_real_t)3.0;
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_ERR_STATE_OUT_OF_RANGE);
        assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
        assert_true(input_in_bounds(&cfg.model, &out));
        /* NaN pilot: backup */
        cl_level_state(&x, 0, 0, 50);
        imcbf_quad_input_t badp = {(imcbf_real_t)NAN, {0, 0, 0}};
        assert_int_equal(imcbf_filter_step(&f, &x, &badp, &out, &d), IMCBF_ERR_NONFINITE_INPUT);
        assert_int_equal(d.status, IMCBF_STATUS_REJECTED_BACKUP);
        assert_true(input_in_bounds(&cfg.model, &out));
        assert_true(fabs((double)imcbf_quad_thrust_accel(&cfg.model, out.throttle) - 9.81) < 0.1);
        badp.throttle = (imcbf_real_t)0.5;
        badp.rate[2] = (imcbf_real_t)-INFINITY;
        assert_int_equal(imcbf_filter_step(&f, &x, &badp, &out, &d), IMCBF_ERR_NONFINITE_INPUT);
        assert_true(input_in_bounds(&cfg.model, &out));
        /* recovery after bad input */
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        assert_int_equal(imcbf_filter_step(&f, &x, &pilot, &out, &d), IMCBF_OK);
        assert_int_equal(d.status, IMCBF_STATUS_PASSIVE);
    }
}

static imcbf_real_t plan_a[TEST_PLAN_LEN];
static imcbf_real_t plan_b[TEST_PLAN_LEN];
static imcbf_filter_t fa;
static imcbf_filter_t fb;

#define PERIOD_US (2500U)
#define AGE_US (25000U)

/* a state inside the default fence moving at 12 m/s along x, climbing slowly, at tick k */
static void flight_state(int k, imcbf_quad_state_t *x)
{
    memset(x, 0, sizeof(*x));
    x->q[0] = 1;
    x->p[0] = (imcbf_real_t)(-20.0 + 0.03 * k);
    x->p[1] = (imcbf_real_t)(2.0 * sin(0.01 * k));
    x->p[2] = (imcbf_real_t)(20.0 + 0.002 * k);
    x->v[0] = (imcbf_real_t)12.0;
    x->v[1] = (imcbf_real_t)(0.02 * cos(0.01 * k));
    x->v[2] = (imcbf_real_t)0.8;
    x->w[1] = (imcbf_real_t)(0.3 * sin(0.05 * k));
}

static void pilot_at(int k, imcbf_quad_input_t *u)
{
    u->throttle = (imcbf_real_t)(0.45 + 0.1 * sin(0.02 * k));
    u->rate[0] = (imcbf_real_t)(0.5 * sin(0.03 * k));
    u->rate[1] = (imcbf_real_t)(1.5 * cos(0.04 * k));
    u->rate[2] = (imcbf_real_t)0.1;
}

static void test_default_is_the_airframe(void **state)
{
    (void)state;
    imcbf_config_t def, af_cfg, exact;
    imcbf_airframe_t af;
    imcbf_real_t delay = 0;
    memset(&def, 0x5A, sizeof def);
    memset(&af_cfg, 0x5A, sizeof af_cfg);
    imcbf_default_config(&def);
    imcbf_default_airframe(&af);
    assert_int_equal(imcbf_airframe_config(&af, &af_cfg, &delay), IMCBF_OK);
    assert_memory_equal(&def, &af_cfg, sizeof def);
    assert_int_equal(imcbf_validate_config(&def, NULL), IMCBF_OK);
    /* the declared latency: 25 ms known to one control period either way */
    assert_true(fabs((double)def.settings.latency_s - 0.025) < 1e-9);
    assert_true(def.settings.latency_uncertainty_s >= def.settings.control_period);
    assert_true(def.settings.thrust_uncertainty > 0 && def.settings.drag_quadratic_max > 0);
    /* the exact-model settings have none of these margins */
    imcbf_exact_model_config(&exact);
    assert_int_equal(imcbf_validate_config(&exact, NULL), IMCBF_OK);
    assert_true(exact.settings.latency_s == 0 && exact.settings.thrust_uncertainty == 0 &&
                exact.settings.drag_quadratic_max == 0 && exact.settings.position_uncertainty == 0);
    assert_true(memcmp(&def, &exact, sizeof def) != 0);
    imcbf_default_config(NULL);
    imcbf_exact_model_config(NULL);
    print_message("  sizeof(imcbf_filter_t) %zu B (history %zu B)\n", sizeof(imcbf_filter_t),
                  sizeof(imcbf_input_history_t));
    /* filter RAM budget 4 KiB (the Cortex-M7 figure is in BENCHMARKS.md; host pointers are wider) */
    assert_true(sizeof(imcbf_filter_t) <= 4096U);
}

/* The timed step is imcbf_latency_predict + imcbf_filter_step + imcbf_latency_push, bit for bit. */
static void run_against_compensator(uint32_t t0_us, uint32_t age_us)
{
    imcbf_config_t cfg;
    imcbf_latency_t lat;
    imcbf_default_config(&cfg);
    assert_int_equal(imcbf_filter_init(&fa, &cfg, plan_a, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_init(&fb, &cfg, plan_b, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)((double)age_us * 1e-6), 0), IMCBF_OK);
    int ok_steps = 0, compensated = 0;
    for (int k = 0; k < 400; k++) {
        const uint32_t now = t0_us + (uint32_t)k * PERIOD_US;
        imcbf_quad_state_t x, xc;
        imcbf_quad_input_t pilot, out_a, out_b;
        imcbf_diagnostics_t da, db;
        flight_state(k, &x);
        pilot_at(k, &pilot);
        const imcbf_error_t ea = imcbf_filter_step_timed(&fa, &x, now - age_us, now, &pilot, &out_a, &da);
        const imcbf_error_t el = imcbf_latency_predict(&lat, &cfg.model, &x, now, &xc);
        imcbf_error_t eb;
        if (el == IMCBF_OK) {
            eb = imcbf_filter_step(&fb, &xc, &pilot, &out_b, &db);
            compensated += (memcmp(&xc, &x, sizeof x) != 0) ? 1 : 0;
        } else {
            /* the documented answer while the history is short: the rejected state's output */
            assert_int_equal(ea, el);
            assert_int_equal(da.status, IMCBF_STATUS_REJECTED_HOLD);
            imcbf_quad_state_t nan_state = x;
            nan_state.p[0] = (imcbf_real_t)NAN;
            eb = imcbf_filter_step(&fb, &nan_state, &pilot, &out_b, &db);
            eb = (eb == IMCBF_ERR_NONFINITE_STATE) ? el : eb;
        }
        assert_int_equal(ea, eb);
        assert_memory_equal(&out_a, &out_b, sizeof out_a);
        assert_true(da.status == db.status && da.lambda == db.lambda);
        assert_true(input_in_bounds(&cfg.model, &out_a));
        assert_int_equal(imcbf_latency_push(&lat, now, &out_b), IMCBF_OK);
        ok_steps += (ea == IMCBF_OK) ? 1 : 0;
    }
    /* the first age / period steps have no history that reaches back; every later one is compensated */
    const int short_steps = (age_us == 0U) ? 0 : (int)(age_us / PERIOD_US);
    assert_int_equal(ok_steps, 400 - short_steps);
    if (age_us > 0U) {
        assert_true(compensated == ok_steps);
    }
}

static void test_timed_matches_the_compensator(void **state)
{
    (void)state;
    run_against_compensator(1000000U, AGE_US);
    run_against_compensator(1000000U, 10000U);
    /* age 0: no compensation, the plain step */
    run_against_compensator(1000000U, 0U);
    /* the microsecond clock wraps during the run */
    run_against_compensator(0xFFFFFFFFU - 300000U, AGE_US);
}

/* Fill the filter's history with n steps from t0; returns the time of the last step. */
static uint32_t fly(imcbf_filter_t *f, uint32_t t0, int n, imcbf_error_t expect_last)
{
    imcbf_error_t e = IMCBF_OK;
    uint32_t now = t0;
    for (int k = 0; k < n; k++) {
        imcbf_quad_state_t x;
        imcbf_quad_input_t pilot, out;
        now = t0 + (uint32_t)k * PERIOD_US;
        flight_state(k, &x);
        pilot_at(k, &pilot);
        e = imcbf_filter_step_timed(f, &x, now - AGE_US, now, &pilot, &out, NULL);
    }
    assert_int_equal(e, expect_last);
    return now;
}

static void expect_rejected(imcbf_filter_t *f, const imcbf_quad_state_t *x, uint32_t t_state, uint32_t t_now,
                            imcbf_error_t expect)
{
    const imcbf_config_t *cfg = &f->cfg;
    imcbf_quad_input_t pilot, out;
    imcbf_diagnostics_t d;
    pilot_at(3, &pilot);
    memset(&out, 0x7F, sizeof out);
    assert_int_equal(imcbf_filter_step_timed(f, x, t_state, t_now, &pilot, &out, &d), expect);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
    assert_int_equal(d.error, expect);
    assert_true(input_in_bounds(&cfg->model, &out));
}

static void test_timed_unhappy(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot, out;
    imcbf_diagnostics_t d;
    imcbf_default_config(&cfg);
    flight_state(0, &x);
    pilot_at(0, &pilot);
    /* NULL and not initialised: the plain step's answers */
    memset(&fa, 0, sizeof fa);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, 0U, AGE_US, &pilot, &out, &d), IMCBF_ERR_NOT_INITIALISED);
    assert_true(out.throttle == 0 && out.rate[0] == 0 && out.rate[1] == 0 && out.rate[2] == 0);
    assert_int_equal(imcbf_filter_init(&fa, &cfg, plan_a, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_step_timed(NULL, &x, 0U, AGE_US, &pilot, &out, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_step_timed(&fa, NULL, 0U, AGE_US, &pilot, &out, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, 0U, AGE_US, NULL, &out, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, 0U, AGE_US, &pilot, NULL, &d), IMCBF_ERR_NULL_POINTER);
    /* history empty: the first step after init cannot compensate 25 ms; the level-hover input */
    assert_int_equal(imcbf_filter_reset(&fa), IMCBF_OK);
    memset(&out, 0x7F, sizeof out);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, 1000000U - AGE_US, 1000000U, &pilot, &out, &d),
                     IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
    assert_true(out.throttle > 0 && out.rate[0] == 0 && out.rate[1] == 0 && out.rate[2] == 0);
    /* a corrupted history index: the history is forgotten and restarts */
    uint32_t now = fly(&fa, 1002500U, 40, IMCBF_OK);
    fa.sent.head = IMCBF_FILTER_HISTORY_LEN;
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(fa.sent.count, 1U);
    fa.sent.count = IMCBF_FILTER_HISTORY_LEN + 1U;
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(fa.sent.count, 1U);
    /* a full history again: steps accepted */
    now = fly(&fa, now + PERIOD_US, 40, IMCBF_OK);
    /* a state from the future */
    now += PERIOD_US;
    expect_rejected(&fa, &x, now + 1U, now, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    /* too old: one microsecond beyond latency_s + latency_uncertainty_s (27.5 ms), and far beyond */
    const uint32_t max_age = (uint32_t)lround(1e6 * ((double)cfg.settings.latency_s + (double)cfg.settings.latency_uncertainty_s));
    assert_int_equal(fa.sent.max_age_us, max_age);
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - max_age - 1U, now, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - 2000000U, now, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    /* exactly the oldest accepted age */
    now += PERIOD_US;
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, now - max_age, now, &pilot, &out, &d), IMCBF_OK);
    /* non-finite and out-of-domain states */
    imcbf_quad_state_t bad = x;
    bad.v[1] = (imcbf_real_t)NAN;
    now += PERIOD_US;
    expect_rejected(&fa, &bad, now - AGE_US, now, IMCBF_ERR_NONFINITE_STATE);
    bad = x;
    bad.q[0] = (imcbf_real_t)INFINITY;
    now += PERIOD_US;
    expect_rejected(&fa, &bad, now - AGE_US, now, IMCBF_ERR_NONFINITE_STATE);
    bad = x;
    bad.q[0] = (imcbf_real_t)3.0;
    now += PERIOD_US;
    expect_rejected(&fa, &bad, now - AGE_US, now, IMCBF_ERR_STATE_OUT_OF_RANGE);
    /* every rejected step's output was recorded: the history is still contiguous */
    now += PERIOD_US;
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, now - AGE_US, now, &pilot, &out, &d), IMCBF_OK);
    /* the clock stands still, then goes backwards: rejected, the history restarts with that output */
    expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(fa.sent.count, 1U);
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(fa.sent.count, 2U);
    expect_rejected(&fa, &x, now - 5000U - AGE_US, now - 5000U, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(fa.sent.count, 1U);
    now -= 5000U;
    /* until the restarted history covers the age: too short, then accepted again */
    for (int k = 1; k < (int)(AGE_US / PERIOD_US); k++) {
        now += PERIOD_US;
        expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_BUFFER_TOO_SMALL);
    }
    now += PERIOD_US;
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, now - AGE_US, now, &pilot, &out, &d), IMCBF_OK);
    /* a state of age 0 needs no history */
    assert_int_equal(imcbf_filter_reset(&fa), IMCBF_OK);
    assert_int_equal(fa.sent.count, 0U);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, now, now, &pilot, &out, &d), IMCBF_OK);
    /* the exact-model settings declare 0 +- 2.5 ms: a 25 ms old state is beyond their bound */
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&fb, &cfg, plan_b, TEST_PLAN_LEN), IMCBF_OK);
    fly(&fb, 1000000U, 40, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_filter_step_nonfinite_bits),
        cmocka_unit_test(test_filter_init),
        cmocka_unit_test(test_filter_step_happy),
        cmocka_unit_test(test_filter_step_unhappy),
        cmocka_unit_test(test_plan_follow_fine_schedule),
        cmocka_unit_test(test_integrators),
        cmocka_unit_test(test_paper_box_filter),
        cmocka_unit_test(test_speed_sharpening),
        cmocka_unit_test(test_cylinder_filter),
        cmocka_unit_test(test_domain_limit),
        cmocka_unit_test(test_body_rate_limit),
        cmocka_unit_test(test_validation_tables),
        cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_null_arguments_engines),
        cmocka_unit_test(test_default_is_the_airframe),
        cmocka_unit_test(test_timed_matches_the_compensator),
        cmocka_unit_test(test_timed_unhappy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
