/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_robust.c
 * @brief The robust tube (lib/imcbf_robust.c): its settings, its derivation and their unhappy paths, the
 *        bound against the measured errors of a plant with bounded extra acceleration, the tube in the
 *        filter and where the backup saturates.
 */
#include "test_util.h"
#include "test_plant.h"

#ifdef IMCBF_USE_FLOAT
#define TUBE_ABS_TOL (0.03) /* float rounding of the two 60,000-step reference integrations */
#else
#define TUBE_ABS_TOL (1e-9)
#endif

static imcbf_real_t plan[TEST_PLAN_LEN];

/* ------------------------------------------------------------ robust tube */

static void test_tube_settings(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_default_settings(&s);
    /* default: the latency may be off by one control period, nothing else is assumed */
    assert_true(s.model_error_accel == 0 && s.position_uncertainty == 0 && s.velocity_uncertainty == 0);
    assert_true(s.latency_uncertainty_s == s.control_period && s.latency_s == 0);
    assert_true(s.attitude_uncertainty == 0 && s.rate_uncertainty == 0 && s.thrust_uncertainty == 0);
    assert_true(s.rate_lag_min == 0 && s.rate_lag_max == 0 && s.speed_bound == 0);
    assert_true(s.drag_linear_max == 0 && s.drag_quadratic_max == 0 && s.wind_speed_max == 0);
    /* every bound: negative, NaN, Inf and above its range are rejected, a value inside accepted */
    struct {
        imcbf_real_t *field;
        double above;
        double inside;
    } fields[] = {
        {&s.model_error_accel, 101, 0.5},   {&s.position_uncertainty, 101, 0.5}, {&s.velocity_uncertainty, 101, 0.5},
        {&s.latency_s, 0.11, 0.02},         {&s.latency_uncertainty_s, 0.11, 0.01}, {&s.speed_bound, 1001, 40},
        {&s.attitude_uncertainty, 0.51, 0.01}, {&s.rate_uncertainty, 21, 0.1},  {&s.thrust_uncertainty, 0.51, 0.05},
        {&s.rate_lag_min, 1001, 40},        {&s.rate_lag_max, 1001, 60},        {&s.drag_linear_max, 11, 0.1},
        {&s.drag_quadratic_max, 1.1, 0.02}, {&s.wind_speed_max, 51, 5},
    };
    const imcbf_settings_t s0 = s;
    for (size_t f = 0; f < sizeof(fields) / sizeof(fields[0]); f++) {
        const double bad[] = {-0.1, (double)NAN, (double)INFINITY, fields[f].above};
        for (int b = 0; b < 4; b++) {
            *fields[f].field = (imcbf_real_t)bad[b];
            assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
            *fields[f].field = (imcbf_real_t)fields[f].inside;
            assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_OK);
        }
        s = s0;
    }
    /* the generic engine has no position and velocity: it rejects the tube */
    imcbf_pendulum_params_t pp;
    imcbf_generic_model_t gm;
    imcbf_generic_filter_t gf;
    static imcbf_real_t gplan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, 1U)];
    imcbf_pendulum_default_params(&pp);
    assert_int_equal(imcbf_pendulum_model(&gm, &pp), IMCBF_OK);
    imcbf_generic_default_settings(&s);
    assert_int_equal(imcbf_generic_init(&gf, &gm, &s, gplan, IMCBF_PLAN_BUFFER_LEN(s.steps, 1U)), IMCBF_OK);
    s.velocity_uncertainty = (imcbf_real_t)0.1;
    assert_int_equal(imcbf_generic_init(&gf, &gm, &s, gplan, IMCBF_PLAN_BUFFER_LEN(s.steps, 1U)), IMCBF_ERR_INVALID_SETTINGS);
    /* the margin: distance form and paper box (latency known exactly, so only e_p, e_v, d) */
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    cfg.settings.latency_uncertainty_s = 0;
    cfg.settings.position_uncertainty = (imcbf_real_t)0.1;
    cfg.settings.velocity_uncertainty = (imcbf_real_t)0.2;
    cfg.settings.model_error_accel = (imcbf_real_t)0.5;
    {
        /* the tracked fallback (default): e_v decays at k = 1 / (1/kv + 1/k_att + 1/C), so
         * e(t) = e_p + e_v (1 - e^{-kt}) / k + d (t - (1 - e^{-kt}) / k) / k */
        const double k = 1.0 / (1.0 / (double)cfg.backup.velocity_gain + 1.0 / (double)cfg.backup.attitude_gain +
                                1.0 / (double)cfg.model.rate_lag);
        const double g1 = (1.0 - exp(-2.0 * k)) / k;
        const double want = 0.1 + 0.2 * g1 + 0.5 * (2.0 - g1) / k;
        assert_int_equal(cfg.settings.fallback, IMCBF_FALLBACK_TRACK);
        assert_true(fabs((double)imcbf_robust_margin(&cfg, 2) - want) < 1e2 * TEST_TOL);
        assert_true(want < 0.1 + 0.4 + 1.0); /* tighter than the open-loop tube */
    }
    cfg.settings.fallback = IMCBF_FALLBACK_PLAN; /* the open-loop plan: e_p + e_v t + d t^2 / 2 */
    assert_true(fabs((double)imcbf_robust_margin(&cfg, 2) - (0.1 + 0.4 + 1.0)) < TEST_TOL);
    assert_true(fabs((double)imcbf_robust_margin(&cfg, -1) - 0.1) < TEST_TOL);
    assert_true(fabs((double)imcbf_robust_margin(&cfg, (imcbf_real_t)NAN) - 0.1) < TEST_TOL);
    assert_true(isfinite((double)imcbf_robust_margin(&cfg, (imcbf_real_t)INFINITY)));
    assert_true(imcbf_robust_margin(NULL, 1) == 0);
    {
        imcbf_config_t bad = cfg; /* a configuration whose tube cannot be derived: margin 0 */
        bad.settings.model_error_accel = (imcbf_real_t)NAN;
        assert_true(imcbf_robust_margin(&bad, 2) == 0);
    }
    const imcbf_real_t c[3] = {0, 0, 20};
    const imcbf_real_t r[3] = {10, 20, 15};
    assert_int_equal(imcbf_fence_set_paper_box(&cfg.fence, c, r), IMCBF_OK);
    assert_true(fabs((double)imcbf_robust_margin(&cfg, 2) - (2 * 20 * 1.5 + 1.5 * 1.5)) < 1e3 * TEST_TOL);
}

/* Each bound of the uncertainty model alone, against its rule (imcbf_robust.h) recomputed here
 * from the model's numbers; then all together (the rules add up). */
/* Settings that are not validated (a NaN bound, a zero rate lag) give an error and an all-zero tube. */
static void test_tube_derive_unhappy(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_robust_tube_t t;
    imcbf_exact_model_config(&cfg);
    cfg.settings.position_uncertainty = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_INVALID_SETTINGS);
    assert_true(t.position_m == 0 && t.accel_mps2 == 0 && t.feedback_rate_per_s == 0);
    imcbf_exact_model_config(&cfg);
    cfg.settings.velocity_uncertainty = (imcbf_real_t)INFINITY;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_exact_model_config(&cfg);
    cfg.settings.drag_quadratic_max = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_exact_model_config(&cfg);
    cfg.model.rate_lag = 0;
    cfg.settings.rate_lag_min = 0;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(imcbf_robust_tube_derive(NULL, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_NULL_POINTER);
}

static void test_tube_derive(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_robust_tube_t t;
    imcbf_exact_model_config(&cfg);
    const imcbf_quad_model_t *m = &cfg.model;
    const double a_max = (double)imcbf_quad_thrust_accel(m, m->throttle_max);
    const double a_p = a_max + (double)m->gravity;
    const double w_r = fmax((double)m->rate_max[0], (double)m->rate_max[1]);
    const double c = (double)m->rate_lag;
    const double tol = 1e3 * TEST_TOL;
    imcbf_settings_t zero = cfg.settings;
    zero.latency_uncertainty_s = 0;
    /* nothing assumed: no tube */
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &zero, &t), IMCBF_OK);
    assert_true(t.position_m == 0 && t.velocity_mps == 0 && t.accel_mps2 == 0 && t.attitude_rad == 0);
    assert_true(t.rate_lag_lo == m->rate_lag && t.rate_lag_hi == m->rate_lag && t.speed_bound_mps == m->speed_limit);
    /* latency: one control period by default; position v_b dL + a dL^2 / 2, velocity a dL, tilt sqrt 2 w_r dL */
    const double dl = 0.0025;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &cfg.settings, &t), IMCBF_OK);
    const double th_l = sqrt(2.0) * w_r * dl;
    print_message("  default tube: e_p %.4f m, e_v %.4f m/s, d %.3f m/s^2 (tilt %.4f rad)\n", (double)t.position_m,
                  (double)t.velocity_mps, (double)t.accel_mps2, (double)t.attitude_rad);
    assert_true(fabs((double)t.position_m - ((double)m->speed_limit * dl + 0.5 * a_p * dl * dl)) < tol);
    assert_true(fabs((double)t.velocity_mps - a_p * dl) < tol);
    assert_true(fabs((double)t.attitude_rad - th_l) < tol);
    assert_true(fabs((double)t.accel_mps2 - a_max * th_l) < tol);
    imcbf_settings_t s = cfg.settings;
    s.speed_bound = 40;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.position_m - (40 * dl + 0.5 * a_p * dl * dl)) < tol);
    /* attitude error: a_max theta */
    s = zero;
    s.attitude_uncertainty = (imcbf_real_t)0.01;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.accel_mps2 - a_max * 0.01) < tol && t.position_m == 0 && t.velocity_mps == 0);
    /* the tracked tube: an attitude estimate error is a bias the feedback flies, persistent, not removed */
    assert_true(fabs((double)t.attitude_persistent_rad - 0.01) < tol && t.attitude_transient_rad == 0 &&
                fabs((double)t.track_accel_per_thrust - 0.01) < tol && t.attitude_static_rad == 0);
    /* the chord bound saturates: a tilt error beyond 2 rad costs at most 2 a_max */
    s.attitude_uncertainty = (imcbf_real_t)0.5;
    s.rate_uncertainty = 20;
    s.rate_lag_min = (imcbf_real_t)1.0;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(t.attitude_rad > 2 && fabs((double)t.accel_mps2 - 2 * a_max) < tol);
    /* body-rate error: rate_uncertainty / C_lo of tilt */
    s = zero;
    s.rate_uncertainty = (imcbf_real_t)0.2;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.attitude_rad - 0.2 / c) < tol);
    /* rate-lag range: sqrt 2 2 w_r max |1/C - 1/C'|, the range widened to contain C */
    s = zero;
    s.rate_lag_min = 40;
    s.rate_lag_max = 45; /* below C = 50: the range used is [40, 50] */
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(t.rate_lag_lo == 40 && t.rate_lag_hi == m->rate_lag);
    assert_true(fabs((double)t.attitude_rad - sqrt(2.0) * 2 * w_r * (1.0 / 40 - 1.0 / c)) < tol);
    s.rate_lag_max = 70;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.attitude_rad - sqrt(2.0) * 2 * w_r * fmax(1.0 / 40 - 1.0 / c, 1.0 / c - 1.0 / 70)) < tol);
    /* thrust curve: f a_max */
    s = zero;
    s.thrust_uncertainty = (imcbf_real_t)0.05;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.accel_mps2 - 0.05 * a_max) < tol);
    /* drag and wind: k1 (W + v_push) + k2 (W + v_push)^2 */
    s = zero;
    s.drag_linear_max = (imcbf_real_t)0.05;
    s.drag_quadratic_max = (imcbf_real_t)0.01;
    s.wind_speed_max = 4;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    const double air = 4 + (double)cfg.backup.push_speed_max;
    assert_true(fabs((double)t.accel_mps2 - (0.05 * air + 0.01 * air * air)) < tol);
    /* all together: the terms add (tilt scaled by 1 + f) */
    s = cfg.settings;
    s.position_uncertainty = (imcbf_real_t)0.06;
    s.velocity_uncertainty = (imcbf_real_t)0.15;
    s.attitude_uncertainty = (imcbf_real_t)0.01;
    s.thrust_uncertainty = (imcbf_real_t)0.05;
    s.drag_linear_max = (imcbf_real_t)0.05;
    s.model_error_accel = (imcbf_real_t)0.3;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    const double th = 0.01 + th_l;
    const double d_all = 0.3 + 0.05 * (double)cfg.backup.push_speed_max + 0.05 * a_max + 1.05 * a_max * th;
    assert_true(fabs((double)t.accel_mps2 - d_all) < tol);
    assert_true(fabs((double)t.accel_const_mps2 - (0.3 + 0.05 * (double)cfg.backup.push_speed_max)) < tol);
    assert_true(fabs((double)t.accel_per_thrust - (0.05 + 1.05 * th)) < tol);
    assert_true(fabs((double)t.position_m - (0.06 + (double)m->speed_limit * dl + 0.5 * a_p * dl * dl)) < tol);
    assert_true(fabs((double)t.velocity_mps - (0.15 + a_p * dl)) < tol);
    /* unhappy paths: NULL arguments zero the tube */
    t.position_m = 1;
    assert_int_equal(imcbf_robust_tube_derive(NULL, &cfg.backup, &s, &t), IMCBF_ERR_NULL_POINTER);
    assert_true(t.position_m == 0);
    assert_int_equal(imcbf_robust_tube_derive(m, NULL, &s, &t), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, NULL, &t), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_default_uncertainty(NULL);
}

/* The tube e_p + e_v t + d t^2 / 2 against the measured position error of a plant whose extra
 * acceleration is bounded by d (constant, and quadratic drag capped by d on the run), under
 * the same open-loop inputs, from a start state off by e_p and e_v. */
static void test_tube_bound_vs_measured(void **state)
{
    (void)state;
    const double ep = 0.05, ev = 0.2, d = 1.5;
    double worst_ratio = 0, final_ratio = 0, worst_excess = -1e30;
    for (int trial = 0; trial < 40; trial++) {
        test_plant_t model_pl, plant;
        memset(&model_pl, 0, sizeof(model_pl));
        imcbf_quad_default_model(&model_pl.model);
        plant = model_pl;
        /* random direction; half the trials constant, half drag (capped speed keeps |a| <= d) */
        double dir[3] = {urand() - 0.5, urand() - 0.5, urand() - 0.5};
        const double n = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        imcbf_quad_state_t xm, xp;
        start_state(&xm);
        xm.v[0] = (imcbf_real_t)(trial % 2 == 0 ? 12.0 : 3.0);
        if (trial % 2 == 0) {
            for (int i = 0; i < 3; i++) plant.a_const[i] = d * dir[i] / n;
        } else {
            plant.drag_q = d / (6.0 * 6.0); /* |drag| <= d while |v| <= 6 m/s (checked below) */
        }
        xp = xm;
        for (int i = 0; i < 3; i++) {
            xp.p[i] += (imcbf_real_t)(ep * dir[i] / n);
            xp.v[i] += (imcbf_real_t)(ev * dir[i] / n);
        }
        double t = 0;
        for (int k = 0; k < 60; k++) { /* 3 s in 50 ms segments of random inputs, near hover */
            imcbf_quad_input_t u;
            u.throttle = (imcbf_real_t)(0.28 + 0.07 * urand());
            for (int i = 0; i < 3; i++) u.rate[i] = (imcbf_real_t)((urand() - 0.5) * 0.4);
            plant_hold(&model_pl, &xm, &u, 0.05);
            plant_hold(&plant, &xp, &u, 0.05);
            t += 0.05;
            if (trial % 2 == 1) assert_true(dist3(xp.v, (imcbf_real_t[3]){0, 0, 0}) <= 6.0);
            const double err = dist3(xm.p, xp.p);
            const double tube = ep + ev * t + 0.5 * d * t * t;
            worst_ratio = fmax(worst_ratio, err / tube);
            worst_excess = fmax(worst_excess, err - tube);
            if (k == 59 && trial % 2 == 0) final_ratio = fmax(final_ratio, err / tube);
        }
    }
    print_message("  tube vs measured: worst error / tube %.4f (error - tube at most %.2g m), constant-acceleration trials at 3 s up to %.4f\n",
                  worst_ratio, worst_excess, final_ratio);
    assert_true(worst_excess <= TUBE_ABS_TOL);
    assert_true(final_ratio > 0.99); /* tight for the aligned constant case */
}

/* The filter subtracts the tube: h_I falls by e_p exactly for a position uncertainty alone, and
 * by the tube at the time of the minimum for d_max. */
static void test_tube_in_filter(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_diagnostics_t d0, d1, d2;
    imcbf_real_t h0, h1, h2;
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t lo[3] = {-200, -50, (imcbf_real_t)0.5};
    const imcbf_real_t hi[3] = {100, 50, 150};
    assert_int_equal(imcbf_fence_set_box(&cfg.fence, lo, hi), IMCBF_OK);
    imcbf_quad_state_t x;
    memset(&x, 0, sizeof(x));
    x.q[0] = 1;
    x.p[2] = 20;
    x.p[0] = 97;
    x.v[0] = 6; /* 3 m from the wall at 6 m/s: the face attains h_I, not the backup set */
    cfg.settings.latency_uncertainty_s = 0; /* one bound at a time */
    cfg.settings.fallback = IMCBF_FALLBACK_PLAN; /* the open-loop tube; the tracked one below */
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h0, &d0), IMCBF_OK);
    cfg.settings.position_uncertainty = (imcbf_real_t)0.3;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h1, &d1), IMCBF_OK);
    assert_int_equal(d0.active.kind, IMCBF_CONSTRAINT_HALFSPACE);
    assert_true(fabs((double)(h0 - h1) - 0.3) < 1e3 * TEST_TOL);
    cfg.settings.position_uncertainty = 0;
    cfg.settings.model_error_accel = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h2, &d2), IMCBF_OK);
    const double tm = (double)d2.time_of_min_s;
    const double lo_t = 0.25 * (tm - 0.04) * (tm - 0.04), hi_t = 0.25 * (tm + 0.04) * (tm + 0.04);
    print_message("  h_I %.4f, with e_p 0.3: %.4f, with d_max 0.5: %.4f (min at %.3f s)\n", (double)h0, (double)h1,
                  (double)h2, tm);
    assert_true(tm > 0.1);
    assert_int_equal(d2.active.kind, IMCBF_CONSTRAINT_HALFSPACE);
    assert_true((double)(h0 - h2) >= lo_t - 1e-3 && (double)(h0 - h2) <= hi_t + 1e-3);
    /* the tracked tube along the prediction: d (t - g1) / k at the time of the minimum (thrust-
     * independent here: model_error_accel is the only term) */
    cfg.settings.fallback = IMCBF_FALLBACK_TRACK;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h2, &d2), IMCBF_OK);
    {
        const double k = 1.0 / (1.0 / (double)cfg.backup.velocity_gain + 1.0 / (double)cfg.backup.attitude_gain +
                                1.0 / (double)cfg.model.rate_lag);
        const double t2 = (double)d2.time_of_min_s;
        /* the candidate's period (tc) grows the tube open loop, the backup flow after it contracts
         * it where the backup has the authority: at least the full feedback's tube, at most the
         * open loop's (this flow brakes at the tilt limit, where the feedback is clipped) */
        const double tc = (double)cfg.settings.control_period;
        const double d = 0.5;
        const double v1 = d * tc, p1 = 0.5 * d * tc * tc;
        const double tr = (t2 - 0.04) - tc;
        const double lo2 = p1 + v1 * (1.0 - exp(-k * tr)) / k + d * (tr - (1.0 - exp(-k * tr)) / k) / k;
        const double hi2 = 0.5 * d * (t2 + 0.04) * (t2 + 0.04);
        print_message("  tracked tube: h_I with d_max 0.5: %.4f (min at %.3f s), tube %.4f in [%.4f, %.4f]\n", (double)h2,
                      t2, (double)(h0 - h2), lo2, hi2);
        assert_true((double)(h0 - h2) >= lo2 - 1e-3 && (double)(h0 - h2) <= hi2 + 1e-3);
    }
}

/** The tube along a prediction, from imcbf_filter_predict_tube, in the two regimes of the tracked
 *  fallback (proofs/theory.md section 7.2, saturation). */
static void test_tube_saturation(void **state)
{
    (void)state;
    static imcbf_real_t plan[TEST_PLAN_LEN];
    static imcbf_filter_t f;
    static imcbf_quad_state_t traj[IMCBF_MAX_STEPS + 1U];
    static imcbf_real_t tube[IMCBF_MAX_STEPS + 1U];
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    const double d = 0.5, e_v0 = 0.2, e_p0 = 0.1;
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t lo[3] = {-100, -100, (imcbf_real_t)0.5};
    const imcbf_real_t hi[3] = {100, 100, 150};
    assert_int_equal(imcbf_fence_set_box(&cfg.fence, lo, hi), IMCBF_OK);
    cfg.settings.latency_uncertainty_s = 0; /* the three terms below alone */
    cfg.settings.position_uncertainty = (imcbf_real_t)e_p0;
    cfg.settings.velocity_uncertainty = (imcbf_real_t)e_v0;
    cfg.settings.model_error_accel = (imcbf_real_t)d;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    const double k = 1.0 / (1.0 / (double)cfg.backup.velocity_gain + 1.0 / (double)cfg.backup.attitude_gain +
                            1.0 / (double)cfg.model.rate_lag);
    const uint32_t n = cfg.settings.steps;
    /* unhappy paths: a short buffer, a NULL filter; the tube may be NULL */
    memset(&x, 0, sizeof(x));
    x.q[0] = 1;
    x.p[2] = 50;
    assert_int_equal(imcbf_filter_predict_tube(&f, &x, traj, tube, n), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_filter_predict_tube(NULL, &x, traj, tube, n + 1U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_predict_tube(&f, &x, traj, NULL, n + 1U), IMCBF_OK);
    /* hovering in the middle: the backup keeps its authority, the tube is the full feedback's
     * closed form e_p0 + e_v0 g1 + d (t - g1) / k at every sample */
    assert_int_equal(imcbf_filter_predict_tube(&f, &x, traj, tube, n + 1U), IMCBF_OK);
    {
        double t = 0.0, worst = 0.0;
        for (uint32_t i = 0; i <= n; i++) {
            const double g1 = (1.0 - exp(-k * t)) / k;
            worst = fmax(worst, fabs((double)tube[i] - (e_p0 + e_v0 * g1 + d * (t - g1) / k)));
            t += (double)((i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt);
        }
        print_message("  hover: tube at the horizon %.4f m, largest difference to the closed form %.2e m\n",
                      (double)tube[n], worst);
        assert_true(worst < 1e2 * TEST_TOL);
    }
    /* climbing at 25 m/s: the vertical demand g - kv 25 is below min_vertical_accel, the backup's
     * command is at a limit and the tube grows open loop, e_p0 + e_v0 t + d t^2 / 2, until the climb
     * is braked to where the feedback has room again */
    x.v[2] = 25;
    assert_int_equal(imcbf_filter_predict_tube(&f, &x, traj, tube, n + 1U), IMCBF_OK);
    {
        double t = 0.0, worst = 0.0, t_open = 0.0;
        for (uint32_t i = 0; i <= n && (double)traj[i].v[2] > 3.0; i++) {
            worst = fmax(worst, fabs((double)tube[i] - (e_p0 + e_v0 * t + 0.5 * d * t * t)));
            t_open = t;
            t += (double)((i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt);
        }
        const double g1 = (1.0 - exp(-k * t_open)) / k;
        const double closed = e_p0 + e_v0 * g1 + d * (t_open - g1) / k;
        const uint32_t i_open = (uint32_t)(t_open / (double)cfg.settings.step_dt + 0.5);
        print_message("  climb: open-loop growth for %.2f s, largest difference %.2e m; tube %.4f m there, the full "
                      "feedback's %.4f m\n",
                      t_open, worst, (double)tube[i_open], closed);
        assert_true(t_open > 1.0);
        assert_true(worst < 1e2 * TEST_TOL);
        assert_true((double)tube[n] > closed + 0.1); /* the contraction that the saturation forbids */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tube_settings),
        cmocka_unit_test(test_tube_derive),
        cmocka_unit_test(test_tube_derive_unhappy),
        cmocka_unit_test(test_tube_bound_vs_measured),
        cmocka_unit_test(test_tube_in_filter),
        cmocka_unit_test(test_tube_saturation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
