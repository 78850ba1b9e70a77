/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_validation.c
 * @brief Unit tests of validation: the reports (part, field, rule, numbers, message) of every
 *        validator, and the configurations that cannot work (an empty safe set, a fence outside
 *        the model's domain, a fence too small to hold the backup set).
 */
#include <stdio.h>
#include "test_util.h"
#include "imcbf_check.h" /* internal: the validators' rule recorder */

static imcbf_real_t plan[TEST_PLAN_LEN];

/** The message of a report, in a static buffer. */
static const char *message(const imcbf_validation_t *r)
{
    static char buf[160];
    (void)imcbf_validation_message(r, buf, (uint32_t)sizeof buf);
    return buf;
}

static void set_box(imcbf_fence_t *f, double x0, double y0, double z0, double x1, double y1, double z1)
{
    const imcbf_real_t lo[3] = {(imcbf_real_t)x0, (imcbf_real_t)y0, (imcbf_real_t)z0};
    const imcbf_real_t hi[3] = {(imcbf_real_t)x1, (imcbf_real_t)y1, (imcbf_real_t)z1};
    assert_int_equal(imcbf_fence_set_box(f, lo, hi), IMCBF_OK);
}

/* ------------------------------------------------------------ reports and messages */

static void test_settings_reports(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_validation_t r;
    imcbf_default_settings(&s);
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_OK);
    assert_int_equal(r.error, IMCBF_OK);
    assert_int_equal(r.part, IMCBF_PART_NONE);
    assert_string_equal(message(&r), "ok");

    s.step_dt = (imcbf_real_t)0.031;
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.error, IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.part, IMCBF_PART_SETTINGS);
    assert_string_equal(r.field, "step_dt");
    assert_int_equal(r.rule, IMCBF_RULE_NOT_MULTIPLE);
    assert_int_equal(r.limits, IMCBF_LIMITS_BOUND);
    assert_true(r.limit_lo == s.control_period);
    assert_true(r.value == s.step_dt);
    assert_string_equal(r.unit, "s");
    assert_string_equal(message(&r), "settings.step_dt: must be an integer multiple of settings.control_period");
    /* no whole number of periods: a step below half a control period, and one of more than
     * 10000 periods (both step_dt and control_period inside their ranges) */
    imcbf_default_settings(&s);
    s.step_dt = (imcbf_real_t)0.4 * s.control_period;
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(r.field, "step_dt");
    assert_int_equal(r.rule, IMCBF_RULE_NOT_MULTIPLE);
    imcbf_default_settings(&s);
    s.control_period = (imcbf_real_t)1.0e-5;
    s.step_dt = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(r.field, "step_dt");
    assert_int_equal(r.rule, IMCBF_RULE_NOT_MULTIPLE);

    imcbf_default_settings(&s);
    s.beta = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.rule, IMCBF_RULE_OUT_OF_RANGE);
    assert_int_equal(r.limits, IMCBF_LIMITS_RANGE);
    assert_true(r.limit_lo == (imcbf_real_t)1.0e-6 && r.limit_hi == (imcbf_real_t)1.0e6 && r.value == (imcbf_real_t)0.0);
    assert_string_equal(message(&r), "settings.beta: is outside its documented range");

    s.beta = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.beta: must be finite");
    assert_true(r.value == (imcbf_real_t)0.0); /* never a NaN in a report */

    /* the first failure in field order is reported */
    imcbf_default_settings(&s);
    s.steps = 0U;
    s.beta = (imcbf_real_t)-1.0;
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.steps: is outside its documented range");
    assert_true(r.limit_lo == (imcbf_real_t)1.0 && r.limit_hi == (imcbf_real_t)IMCBF_MAX_STEPS);

    imcbf_default_settings(&s);
    s.mode = (imcbf_mode_t)7;
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.mode: is not one of the documented values");
    assert_int_equal(r.limits, IMCBF_LIMITS_NONE);

    imcbf_default_settings(&s);
    s.v_perp_min = (imcbf_real_t)70.0;
    assert_int_equal(imcbf_validate_settings(&s, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.v_perp_min: must not exceed settings.v_perp_max");
    assert_true(r.limit_lo == s.v_perp_max);

    assert_int_equal(imcbf_validate_settings(NULL, &r), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(r.error, IMCBF_ERR_NULL_POINTER);
    assert_string_equal(message(&r), "settings: must not be NULL");
    /* the report is optional */
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
}

static void test_model_backup_reports(void **state)
{
    (void)state;
    imcbf_quad_model_t m;
    imcbf_backup_config_t b;
    imcbf_validation_t r;
    imcbf_quad_default_model(&m);
    m.rate_max[1] = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_quad_validate_model(&m, &r), IMCBF_ERR_INVALID_MODEL);
    assert_int_equal(r.index, 1U);
    assert_string_equal(message(&r), "model.rate_max[1]: is outside its documented range");
    assert_true(r.limit_hi == m.body_rate_limit);

    imcbf_quad_default_model(&m);
    m.throttle_min = (imcbf_real_t)0.5;
    m.throttle_max = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_quad_validate_model(&m, &r), IMCBF_ERR_INVALID_MODEL);
    assert_string_equal(message(&r), "model.throttle_max: must be greater than model.throttle_min");

    imcbf_quad_default_model(&m);
    m.gravity = (imcbf_real_t)90.0; /* more than full thrust */
    assert_int_equal(imcbf_quad_validate_model(&m, &r), IMCBF_ERR_INVALID_MODEL);
    assert_string_equal(message(&r), "model.thrust_coeff: must be greater than model.gravity (thrust at throttle_max)");
    assert_true(r.limit_lo == m.gravity && r.value < m.gravity);

    assert_int_equal(imcbf_quad_validate_model(NULL, &r), IMCBF_ERR_NULL_POINTER);
    assert_string_equal(message(&r), "model: must not be NULL");

    imcbf_backup_default_config(&b);
    b.push_gain = (imcbf_real_t)0.05; /* push_gain * push_distance <= eps */
    assert_int_equal(imcbf_backup_validate_config(&b, &r), IMCBF_ERR_INVALID_BACKUP);
    assert_string_equal(message(&r), "backup.push_gain: must be greater than backup.eps / backup.push_distance");
    assert_true(fabs((double)r.limit_lo - 0.1) < TEST_TOL);
    imcbf_backup_default_config(&b);
    b.tilt_max = (imcbf_real_t)1.6;
    assert_int_equal(imcbf_backup_validate_config(&b, &r), IMCBF_ERR_INVALID_BACKUP);
    assert_string_equal(message(&r), "backup.tilt_max: is outside its documented range");
    assert_string_equal(r.unit, "rad");
}

static void test_fence_reports(void **state)
{
    (void)state;
    imcbf_fence_t f;
    imcbf_validation_t r;
    imcbf_fence_default(&f);
    f.halfspaces[2].normal[1] = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_fence_validate(&f, &r), IMCBF_ERR_INVALID_FENCE);
    assert_string_equal(message(&r), "fence.halfspaces[2].normal: must be a unit vector");

    imcbf_fence_default(&f);
    f.halfspaces[4].offset = (imcbf_real_t)2.0e6; /* beyond the coordinate range */
    assert_int_equal(imcbf_fence_validate(&f, &r), IMCBF_ERR_INVALID_FENCE);
    assert_string_equal(message(&r), "fence.halfspaces[4].offset: is outside its documented range");
    assert_true(r.limit_hi == IMCBF_FENCE_COORD_MAX);

    imcbf_fence_default(&f);
    f.n_halfspaces = 0U;
    assert_int_equal(imcbf_fence_validate(&f, &r), IMCBF_ERR_INVALID_FENCE);
    assert_string_equal(message(&r), "fence: must hold at least one constraint");

    imcbf_fence_default(&f);
    const imcbf_real_t axis[2] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0};
    assert_int_equal(imcbf_fence_add_cylinder(&f, axis, (imcbf_real_t)1.0), IMCBF_OK);
    f.cylinders[0].radius = (imcbf_real_t)-1.0;
    assert_int_equal(imcbf_fence_validate(&f, &r), IMCBF_ERR_INVALID_FENCE);
    assert_string_equal(message(&r), "fence.cylinders[0].radius: is outside its documented range");

    const imcbf_real_t c[3] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0, (imcbf_real_t)10.0};
    const imcbf_real_t h[3] = {(imcbf_real_t)5.0, (imcbf_real_t)5.0, (imcbf_real_t)5.0};
    assert_int_equal(imcbf_fence_set_paper_box(&f, c, h), IMCBF_OK);
    f.n_cylinders = 1U;
    assert_int_equal(imcbf_fence_validate(&f, &r), IMCBF_ERR_INVALID_FENCE);
    assert_string_equal(message(&r), "fence.n_cylinders: is not allowed in this fence form");

    f.form = (imcbf_fence_form_t)5;
    assert_int_equal(imcbf_fence_validate(&f, &r), IMCBF_ERR_INVALID_FENCE);
    assert_string_equal(message(&r), "fence.form: is not one of the documented values");
}

static void test_message_writer(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_validation_t r;
    char buf[160];
    imcbf_default_settings(&s);
    s.step_dt = (imcbf_real_t)0.031;
    (void)imcbf_validate_settings(&s, &r);
    const uint32_t n = imcbf_validation_message(&r, buf, (uint32_t)sizeof buf);
    assert_int_equal(n, strlen(buf));
    /* cut to fit, always terminated */
    char small[9];
    memset(small, 'x', sizeof small);
    assert_int_equal(imcbf_validation_message(&r, small, (uint32_t)sizeof small), 8U);
    assert_string_equal(small, "settings");
    assert_int_equal(imcbf_validation_message(&r, small, 1U), 0U);
    assert_string_equal(small, "");
    assert_int_equal(imcbf_validation_message(NULL, buf, (uint32_t)sizeof buf), 0U);
    assert_int_equal(imcbf_validation_message(&r, NULL, 10U), 0U);
    assert_int_equal(imcbf_validation_message(&r, buf, 0U), 0U);
    /* an index too large for any array still prints in full */
    r.index = 4294967294U;
    r.field = "halfspaces[].normal";
    r.part = IMCBF_PART_FENCE;
    (void)imcbf_validation_message(&r, buf, (uint32_t)sizeof buf);
    assert_non_null(strstr(buf, "fence.halfspaces[4294967294].normal: "));
    /* reports that no validator writes (a caller's own): NULL names, a '[' that opens no "[]",
     * names longer than the 128 characters the writer takes of a name */
    {
        imcbf_validation_t own = r;
        char name[201];
        char big[600];
        char want[600];
        memset(name, 'n', 200);
        name[200] = '\0';
        own.part = IMCBF_PART_SETTINGS;
        own.rule = IMCBF_RULE_OUT_OF_RANGE;
        own.field = NULL;
        own.related = NULL;
        own.index = IMCBF_VALIDATION_NO_INDEX;
        (void)imcbf_validation_message(&own, big, (uint32_t)sizeof big);
        assert_string_equal(big, "settings: is outside its documented range");
        own.field = "a[b";
        own.index = 3U;
        (void)imcbf_validation_message(&own, big, (uint32_t)sizeof big);
        assert_string_equal(big, "settings.a[b[3]: is outside its documented range");
        own.field = name;
        own.index = IMCBF_VALIDATION_NO_INDEX;
        (void)snprintf(want, sizeof want, "settings.%.128s: is outside its documented range", name);
        assert_int_equal(imcbf_validation_message(&own, big, (uint32_t)sizeof big), strlen(want));
        assert_string_equal(big, want);
        own.field = "step_dt";
        own.related = name;
        (void)snprintf(want, sizeof want, "settings.step_dt: is outside its documented range %.128s", name);
        assert_int_equal(imcbf_validation_message(&own, big, (uint32_t)sizeof big), strlen(want));
        assert_string_equal(big, want);
    }
    /* names and texts of every value, and of values outside the enums */
    for (int p = 1; p < (int)IMCBF_PART_COUNT; p++) {
        assert_true(strlen(imcbf_part_name((imcbf_part_t)p)) > 0U);
    }
    for (int k = 0; k < (int)IMCBF_RULE_COUNT; k++) {
        assert_true(strlen(imcbf_rule_text((imcbf_rule_t)k)) > 0U);
    }
    assert_string_equal(imcbf_part_name(IMCBF_PART_COUNT), "unknown part");
    assert_string_equal(imcbf_rule_text(IMCBF_RULE_COUNT), "unknown rule");
    assert_string_not_equal(imcbf_error_message(IMCBF_ERR_EMPTY_SAFE_SET), "unknown error code");
    assert_string_not_equal(imcbf_error_message(IMCBF_ERR_FENCE_OUTSIDE_DOMAIN), "unknown error code");
    assert_string_not_equal(imcbf_error_message(IMCBF_ERR_FENCE_TOO_SMALL), "unknown error code");
}

/* ------------------------------------------------------------ configurations that cannot work */

/** Half-spaces with an empty intersection, and a keep-out cylinder covering the whole box. */
static void test_empty_safe_set(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    imcbf_config_t cfg;
    imcbf_validation_t r;
    /* x <= -1 and x >= 1 */
    imcbf_exact_model_config(&cfg);
    cfg.fence.halfspaces[0].offset = (imcbf_real_t)-1.0; /* +x face: x <= -1 */
    cfg.fence.halfspaces[1].offset = (imcbf_real_t)-1.0; /* -x face: x >= 1 */
    assert_int_equal(imcbf_fence_validate(&cfg.fence, &r), IMCBF_ERR_EMPTY_SAFE_SET);
    assert_int_equal(r.rule, IMCBF_RULE_EMPTY_SAFE_SET);
    assert_string_equal(message(&r), "fence: leaves no safe position (the safe set is empty)");
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_EMPTY_SAFE_SET);
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_EMPTY_SAFE_SET);
    /* the two faces touching (x = 1 exactly) leave a plane: not empty */
    cfg.fence.halfspaces[0].offset = (imcbf_real_t)1.0;
    assert_int_equal(imcbf_fence_validate(&cfg.fence, &r), IMCBF_OK);

    /* a slanted face with the box faces: x <= 50 and x >= 49.5 - 0.6 z with z in [0.5, 100] is
     * fine; tilt it so that it excludes the whole box */
    imcbf_exact_model_config(&cfg);
    cfg.fence.halfspaces[0].normal[0] = (imcbf_real_t)0.6;
    cfg.fence.halfspaces[0].normal[2] = (imcbf_real_t)0.8;
    cfg.fence.halfspaces[0].offset = (imcbf_real_t)-40.0; /* 0.6 x + 0.8 z <= -40: x <= -67 at z = 0.5 */
    assert_int_equal(imcbf_fence_validate(&cfg.fence, &r), IMCBF_ERR_EMPTY_SAFE_SET);
    cfg.fence.halfspaces[0].offset = (imcbf_real_t)-20.0; /* x <= -34 at z = 0.5: a wedge remains */
    assert_int_equal(imcbf_fence_validate(&cfg.fence, &r), IMCBF_OK);

    /* a keep-out cylinder covering the whole 100 m x 100 m box (corners at 70.7 m) */
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t axis[2] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0};
    assert_int_equal(imcbf_fence_add_cylinder(&cfg.fence, axis, (imcbf_real_t)71.0), IMCBF_OK);
    assert_int_equal(imcbf_fence_validate(&cfg.fence, &r), IMCBF_ERR_EMPTY_SAFE_SET);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_EMPTY_SAFE_SET);
    /* one that leaves the corners free is accepted */
    cfg.fence.cylinders[0].radius = (imcbf_real_t)70.0;
    assert_int_equal(imcbf_fence_validate(&cfg.fence, &r), IMCBF_OK);

    /* a safe set that exists only beyond the coordinate range |p_i| <= 1e6 m: x <= 0 and
     * x >= 1 + 1e-7 y (unit normal), i.e. y <= -1e7 */
    imcbf_fence_t g;
    imcbf_fence_default(&g);
    g.n_halfspaces = 2U;
    g.halfspaces[0].normal[0] = (imcbf_real_t)1.0;
    g.halfspaces[0].normal[1] = (imcbf_real_t)0.0;
    g.halfspaces[0].normal[2] = (imcbf_real_t)0.0;
    g.halfspaces[0].offset = (imcbf_real_t)0.0;
    const double k = 1.0 / sqrt(1.0 + 1.0e-14);
    g.halfspaces[1].normal[0] = (imcbf_real_t)-k;
    g.halfspaces[1].normal[1] = (imcbf_real_t)(1.0e-7 * k);
    g.halfspaces[1].normal[2] = (imcbf_real_t)0.0;
    g.halfspaces[1].offset = (imcbf_real_t)-k;
    assert_int_equal(imcbf_fence_validate(&g, &r), IMCBF_ERR_EMPTY_SAFE_SET);
}

/** Fences that allow positions the model's domain rejects. */
static void test_fence_outside_domain(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    imcbf_config_t cfg;
    imcbf_validation_t r;
    /* wholly outside: the default position_limit is 10 km */
    imcbf_exact_model_config(&cfg);
    set_box(&cfg.fence, 20000.0, -50.0, 0.5, 20100.0, 50.0, 100.0);
    assert_int_equal(imcbf_fence_validate(&cfg.fence, &r), IMCBF_OK);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_FENCE_OUTSIDE_DOMAIN);
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_FENCE_OUTSIDE_DOMAIN);
    assert_int_equal(r.part, IMCBF_PART_FENCE);
    assert_string_equal(message(&r), "fence: allows positions beyond model.position_limit");
    assert_true(r.limit_lo == cfg.model.position_limit);
    assert_true(fabs((double)r.value - 20100.0) < 1e-3);
    /* partly outside */
    set_box(&cfg.fence, -50.0, -50.0, 0.5, 10001.0, 50.0, 100.0);
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_FENCE_OUTSIDE_DOMAIN);
    /* up to the limit is inside */
    set_box(&cfg.fence, -50.0, -50.0, 0.5, 10000.0, 50.0, 100.0);
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_OK);
    /* unbounded: a floor and a keep-out cylinder only */
    imcbf_exact_model_config(&cfg);
    cfg.fence.halfspaces[0] = cfg.fence.halfspaces[5];
    cfg.fence.n_halfspaces = 1U;
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_FENCE_OUTSIDE_DOMAIN);
    /* the paper box */
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t c[3] = {(imcbf_real_t)9995.0, (imcbf_real_t)0.0, (imcbf_real_t)50.0};
    const imcbf_real_t h[3] = {(imcbf_real_t)10.0, (imcbf_real_t)10.0, (imcbf_real_t)10.0};
    assert_int_equal(imcbf_fence_set_paper_box(&cfg.fence, c, h), IMCBF_OK);
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_FENCE_OUTSIDE_DOMAIN);
    assert_true(fabs((double)r.value - 10005.0) < 1e-3);
}

/** The stopping margin the rule asks for, computed from the documented formula. */
static double stopping_margin_fb(const imcbf_config_t *cfg, int feedback)
{
    const imcbf_settings_t *s = &cfg->settings;
    const double a = (double)imcbf_quad_thrust_accel(&cfg->model, cfg->model.throttle_max) + (double)cfg->model.gravity;
    const double dt = (double)s->step_dt;
    const double t = (double)s->steps * dt + (double)s->control_period; /* certified mode */
    double tube = (double)s->position_uncertainty + (double)s->velocity_uncertainty * t +
                  0.5 * (double)s->model_error_accel * t * t;
    if (s->fallback == IMCBF_FALLBACK_TRACK) {
        /* feedback 0: the tube grows open loop over the whole flow (no authority), an upper bound */
        /* the tracked tube at rest and hovering (proofs/theory.md 7.2), latency bound dL the only
         * other term: e_p0 = a dL^2 + a dL^2 / 2, e_v0 = e_v + a dL, and the transient tilt
         * theta_0 = sqrt(2) w_r (dL - (1 - e^{-C dL}) / C) as an acceleration error g theta_0, held
         * over the horizon (the validator's upper bound) */
        const double dl = (double)s->latency_uncertainty_s;
        const double c = (double)cfg->model.rate_lag;
        const double k = 1.0 / (1.0 / (double)cfg->backup.velocity_gain + 1.0 / (double)cfg->backup.attitude_gain + 1.0 / c);
        const double w_r = fmax((double)cfg->model.rate_max[0], (double)cfg->model.rate_max[1]);
        const double theta0 = sqrt(2.0) * w_r * (dl - (1.0 - exp(-c * dl)) / c);
        const double e_p0 = (double)s->position_uncertainty + a * dl * dl + 0.5 * a * dl * dl;
        const double e_v0 = (double)s->velocity_uncertainty + a * dl;
        const double acc = (double)s->model_error_accel + (double)cfg->model.gravity * theta0;
        const double g1 = (feedback != 0) ? (1.0 - exp(-k * t)) / k : t;
        const double g2 = (feedback != 0) ? (t - g1) / k : 0.5 * t * t;
        tube = e_p0 + e_v0 * g1 + acc * g2;
    }
    return (double)s->integration_margin + a * dt * dt / 8.0 + tube;
}

/** The stopping margin with the full feedback of the tracked fallback (a lower bound of the
 *  validator's where the hover's reserves clip the feedback). */
static double stopping_margin(const imcbf_config_t *cfg)
{
    return stopping_margin_fb(cfg, 1);
}

/** A box cube of half width w around (0, 0, 10). */
static void cube(imcbf_fence_t *f, double w)
{
    set_box(f, -w, -w, 10.0 - w, w, w, 10.0 + w);
}

/**
 * Too small to hold the backup set: below the stopping margin no state can be certified and the
 * filter is refused; just above it, a drone hovering at the centre is certified (h_I >= 0).
 */
static void test_fence_too_small(void **state)
{
    (void)state;
    static imcbf_filter_t f;
    imcbf_config_t cfg;
    imcbf_validation_t r;
    imcbf_quad_state_t x;
    imcbf_real_t h;
    imcbf_diagnostics_t d;
    /* the last case: a tube of metres, whose hover the feedback cannot hold at the full rate */
    const double settings_margin[4][3] = {{0.0, 0.0, 0.0}, {0.3, 0.2, 0.5}, {0.3, 0.2, 0.5}, {2.5, 0.2, 0.5}};
    for (int k = 0; k < 4; k++) {
        imcbf_exact_model_config(&cfg);
        if (k < 2) { /* the open-loop tube with its three terms alone; the default tracked tube last */
            cfg.settings.fallback = IMCBF_FALLBACK_PLAN;
            cfg.settings.latency_uncertainty_s = 0;
        }
        cfg.settings.position_uncertainty = (imcbf_real_t)settings_margin[k][0];
        cfg.settings.velocity_uncertainty = (imcbf_real_t)settings_margin[k][1];
        cfg.settings.model_error_accel = (imcbf_real_t)settings_margin[k][2];
        const double m_ref = stopping_margin(&cfg);
        cube(&cfg.fence, 0.95 * m_ref);
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_ERR_FENCE_TOO_SMALL);
        assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_FENCE_TOO_SMALL);
        assert_int_equal(r.rule, IMCBF_RULE_TOO_SMALL);
        assert_int_equal(r.limits, IMCBF_LIMITS_BOUND);
        /* the validator's closed form: the full feedback over the candidate's period and the flow */
        print_message("  case %d: stopping margin %.6f m, closed form %.6f m\n", k, (double)r.limit_lo, m_ref);
        assert_true(fabs((double)r.limit_lo - m_ref) < 1e-6 * (1.0 + m_ref) + TEST_TOL);
        const double m = (double)r.limit_lo;
        cube(&cfg.fence, 0.95 * m);
        assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_FENCE_TOO_SMALL);
        assert_string_equal(message(&r), "fence: has no position as far from every constraint as the stopping margin");
        /* the margin is a necessary condition: where the hover's reserves clip the feedback (the
         * tracked cases: every face of a cube this small within reach of the push-off) the
         * prediction's tube is larger, at most the open loop's, and a cube beyond that certifies */
        cube(&cfg.fence, 1.05 * ((k < 2) ? m : stopping_margin_fb(&cfg, 0)));
        assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
        cl_level_state(&x, 0.0, 0.0, 10.0);
        assert_int_equal(imcbf_filter_evaluate(&f, &x, &h, &d), IMCBF_OK);
        assert_true(h >= (imcbf_real_t)0.0);
    }
    /* a keep-out cylinder that leaves less room than the margin around it in a long corridor */
    imcbf_exact_model_config(&cfg);
    set_box(&cfg.fence, -0.5, -0.5, 0.5, 0.5, 0.5, 100.0);
    const imcbf_real_t axis[2] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0};
    assert_int_equal(imcbf_fence_add_cylinder(&cfg.fence, axis, (imcbf_real_t)0.69), IMCBF_OK);
    assert_int_equal(imcbf_fence_validate(&cfg.fence, &r), IMCBF_OK); /* the corners are free */
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_FENCE_TOO_SMALL);
    /* the paper box, in m^2 */
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t c[3] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0, (imcbf_real_t)10.0};
    const imcbf_real_t hs[3] = {(imcbf_real_t)0.05, (imcbf_real_t)5.0, (imcbf_real_t)5.0};
    assert_int_equal(imcbf_fence_set_paper_box(&cfg.fence, c, hs), IMCBF_OK);
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_FENCE_TOO_SMALL);
    assert_string_equal(r.unit, "m^2");
}

/* ------------------------------------------------------------ the other validators */

static void test_cross_generic_latency_monitor_reports(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_validation_t r;
    imcbf_exact_model_config(&cfg);
    cfg.settings.step_dt = (imcbf_real_t)0.1; /* 40 rad/s x 0.1 s > 2 rad */
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.step_dt: must not exceed 2 rad divided by model.body_rate_limit");
    assert_true(fabs((double)r.limit_lo - 0.05) < TEST_TOL);
    assert_int_equal(imcbf_validate_config(NULL, &r), IMCBF_ERR_NULL_POINTER);
    assert_string_equal(message(&r), "init.cfg: must not be NULL");
    /* a part's report comes through the whole configuration's */
    imcbf_exact_model_config(&cfg);
    cfg.backup.eps = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_ERR_INVALID_BACKUP);
    assert_string_equal(message(&r), "backup.eps: must be finite");

    /* generic engine */
    imcbf_pendulum_params_t pp;
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_pendulum_default_params(&pp);
    assert_int_equal(imcbf_pendulum_model(&m, &pp), IMCBF_OK);
    imcbf_generic_default_settings(&s);
    assert_int_equal(imcbf_generic_validate(&m, &s, &r), IMCBF_OK);
    imcbf_generic_model_t mb = m;
    mb.dynamics = NULL;
    assert_int_equal(imcbf_generic_validate(&mb, &s, &r), IMCBF_ERR_INVALID_MODEL);
    assert_string_equal(message(&r), "generic_model.dynamics: must not be NULL");
    mb = m;
    mb.u_min[0] = (imcbf_real_t)5.0;
    assert_int_equal(imcbf_generic_validate(&mb, &s, &r), IMCBF_ERR_INVALID_MODEL);
    assert_string_equal(message(&r), "generic_model.u_min[0]: must not exceed generic_model.u_max");
    imcbf_settings_t sb = s;
    sb.integrator = IMCBF_INTEGRATOR_LAG_EXACT;
    assert_int_equal(imcbf_generic_validate(&m, &sb, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.integrator: is not supported by this engine");
    sb = s;
    sb.position_uncertainty = (imcbf_real_t)0.1;
    assert_int_equal(imcbf_generic_validate(&m, &sb, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.position_uncertainty: is not supported by this engine");
    sb.steps = 0U;
    assert_int_equal(imcbf_generic_validate(&m, &sb, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.steps: is outside its documented range");
    assert_int_equal(imcbf_generic_validate(&m, NULL, &r), IMCBF_ERR_NULL_POINTER);
    assert_string_equal(message(&r), "settings: must not be NULL");
    assert_int_equal(imcbf_generic_validate(NULL, &s, &r), IMCBF_ERR_NULL_POINTER);
    assert_string_equal(message(&r), "generic_model: must not be NULL");

    /* latency */
    imcbf_latency_t lat;
    assert_int_equal(imcbf_latency_validate_delays((imcbf_real_t)0.08, (imcbf_real_t)0.05, &r),
                     IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_string_equal(message(&r), "latency.actuation_delay_s: must not exceed IMCBF_LATENCY_MAX_DELAY_S - latency.nav_delay_s");
    assert_true(fabs((double)r.limit_lo - 0.02) < TEST_TOL);
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)0.08, (imcbf_real_t)0.05), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_latency_validate_delays((imcbf_real_t)NAN, (imcbf_real_t)0.0, &r), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_string_equal(message(&r), "latency.nav_delay_s: must be finite");
    assert_int_equal(imcbf_latency_validate_delays(IMCBF_LATENCY_DEFAULT_NAV_DELAY_S,
                                                   IMCBF_LATENCY_DEFAULT_ACTUATION_DELAY_S, &r), IMCBF_OK);

    /* monitor: a control period longer than the one-period prediction allows */
    imcbf_monitor_t mon;
    imcbf_exact_model_config(&cfg);
    cfg.model.body_rate_limit = (imcbf_real_t)10.0;
    cfg.settings.control_period = (imcbf_real_t)0.15;
    cfg.settings.step_dt = (imcbf_real_t)0.15;
    cfg.settings.fine_step_dt = (imcbf_real_t)0.15;
    cfg.settings.steps = 12U;
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_OK);
    assert_int_equal(imcbf_monitor_validate_config(&cfg, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(message(&r), "settings.control_period: must not exceed IMCBF_LATENCY_MAX_DELAY_S (monitor)");
    assert_int_equal(imcbf_monitor_init(&mon, &cfg), IMCBF_ERR_INVALID_SETTINGS);
}

/** Every default comes from imcbf_defaults.h. */
static void test_defaults_are_the_constants(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    assert_int_equal(cfg.settings.steps, IMCBF_DEFAULT_STEPS);
    assert_true(cfg.settings.step_dt == IMCBF_DEFAULT_STEP_DT_S);
    assert_true(cfg.settings.control_period == IMCBF_DEFAULT_CONTROL_PERIOD_S);
    assert_true(cfg.settings.beta == IMCBF_DEFAULT_BETA);
    assert_true(cfg.model.position_limit == IMCBF_DEFAULT_POSITION_LIMIT_M);
    assert_true(cfg.model.rate_max[2] == IMCBF_DEFAULT_RATE_MAX_YAW_RADPS);
    assert_true(cfg.backup.velocity_gain == IMCBF_DEFAULT_VELOCITY_GAIN_PER_S);
    assert_true(cfg.backup.attitude_gain == IMCBF_DEFAULT_ATTITUDE_GAIN);
    assert_true(cfg.fence.halfspaces[4].offset == IMCBF_DEFAULT_FENCE_CEILING_M);
    imcbf_settings_t g;
    imcbf_generic_default_settings(&g);
    assert_int_equal(g.steps, IMCBF_GENERIC_DEFAULT_STEPS);
    assert_true(g.beta == IMCBF_GENERIC_DEFAULT_BETA);
    imcbf_pendulum_params_t p;
    imcbf_pendulum_default_params(&p);
    assert_true(p.u_max == IMCBF_PENDULUM_DEFAULT_U_MAX);
}

/* imcbf_fence_set_box: the corner and the axis that failed */
static void test_box_reports(void **state)
{
    (void)state;
    imcbf_validation_t r;
    char msg[128];
    imcbf_real_t lo[3] = {-10, -10, 0.5};
    imcbf_real_t hi[3] = {10, 10, 50};
    assert_int_equal(imcbf_fence_validate_box(lo, hi, &r), IMCBF_OK);
    assert_int_equal(r.error, IMCBF_OK);
    /* floor above the ceiling: axis 2, hi must be greater than lo, lo in limit_lo */
    lo[2] = 60;
    assert_int_equal(imcbf_fence_validate_box(lo, hi, &r), IMCBF_ERR_INVALID_FENCE);
    assert_int_equal(r.part, IMCBF_PART_FENCE);
    assert_int_equal(r.index, 2U);
    assert_int_equal(r.rule, IMCBF_RULE_NOT_ABOVE);
    assert_true(r.value == 50 && r.limit_lo == 60);
    (void)imcbf_validation_message(&r, msg, (uint32_t)sizeof msg);
    assert_string_equal(msg, "fence.hi[2]: must be greater than lo");
    /* set_box refuses the same corners and leaves the fence untouched */
    imcbf_fence_t f, before;
    imcbf_fence_default(&f);
    before = f;
    assert_int_equal(imcbf_fence_set_box(&f, lo, hi), IMCBF_ERR_INVALID_FENCE);
    assert_memory_equal(&f, &before, sizeof f);
    /* equal corners are refused too (an empty box) */
    lo[2] = 50;
    assert_int_equal(imcbf_fence_validate_box(lo, hi, &r), IMCBF_ERR_INVALID_FENCE);
    assert_int_equal(r.index, 2U);
    /* a NaN coordinate: its corner and axis, "must be finite" */
    lo[2] = 0.5;
    lo[1] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_fence_validate_box(lo, hi, &r), IMCBF_ERR_INVALID_FENCE);
    (void)imcbf_validation_message(&r, msg, (uint32_t)sizeof msg);
    assert_string_equal(msg, "fence.lo[1]: must be finite");
    /* beyond the coordinate range */
    lo[1] = -10;
    hi[0] = (imcbf_real_t)1e9;
    assert_int_equal(imcbf_fence_validate_box(lo, hi, &r), IMCBF_ERR_INVALID_FENCE);
    assert_int_equal(r.rule, IMCBF_RULE_OUT_OF_RANGE);
    assert_int_equal(r.index, 0U);
    assert_string_equal(r.field, "hi");
    /* NULL corners */
    assert_int_equal(imcbf_fence_validate_box(NULL, hi, &r), IMCBF_ERR_NULL_POINTER);
    assert_string_equal(r.field, "lo");
    assert_int_equal(imcbf_fence_validate_box(lo, NULL, &r), IMCBF_ERR_NULL_POINTER);
    assert_string_equal(r.field, "hi");
    assert_int_equal(imcbf_fence_validate_box(lo, NULL, NULL), IMCBF_ERR_NULL_POINTER);
}

/* imcbf_fence_set_paper_box and imcbf_fence_add_cylinder: a finite coordinate beyond the
 * coordinate range is refused as a non-finite one is, and the fence is left untouched */
static void test_fence_coordinate_range(void **state)
{
    (void)state;
    const imcbf_real_t far = (imcbf_real_t)(2.0 * (double)IMCBF_FENCE_COORD_MAX);
    const imcbf_real_t half[3] = {10, 10, 10};
    imcbf_real_t center[3] = {0, 0, 10};
    imcbf_fence_t f, before;
    assert_int_equal(imcbf_fence_set_paper_box(&f, center, half), IMCBF_OK);
    before = f;
    center[0] = far;
    assert_int_equal(imcbf_fence_set_paper_box(&f, center, half), IMCBF_ERR_INVALID_FENCE);
    assert_memory_equal(&f, &before, sizeof f);
    center[0] = IMCBF_FENCE_COORD_MAX; /* the range is closed */
    assert_int_equal(imcbf_fence_set_paper_box(&f, center, half), IMCBF_OK);

    imcbf_fence_default(&f);
    before = f;
    imcbf_real_t c2[2] = {far, 0};
    assert_int_equal(imcbf_fence_add_cylinder(&f, c2, (imcbf_real_t)2.0), IMCBF_ERR_INVALID_FENCE);
    assert_memory_equal(&f, &before, sizeof f);
    c2[0] = 0;
    c2[1] = -far;
    assert_int_equal(imcbf_fence_add_cylinder(&f, c2, (imcbf_real_t)2.0), IMCBF_ERR_INVALID_FENCE);
    assert_int_equal(imcbf_fence_add_cylinder(&f, c2, far), IMCBF_ERR_INVALID_FENCE);
    c2[1] = 0;
    assert_int_equal(imcbf_fence_add_cylinder(&f, c2, far), IMCBF_ERR_INVALID_FENCE); /* radius too */
    assert_memory_equal(&f, &before, sizeof f);
    assert_int_equal(imcbf_fence_add_cylinder(&f, c2, (imcbf_real_t)2.0), IMCBF_OK);
    assert_int_equal(f.n_cylinders, before.n_cylinders + 1U);
}

/* imcbf_validate_init: after IMCBF_ERR_BUFFER_TOO_SMALL, the length needed */
static void test_init_buffer_report(void **state)
{
    (void)state;
    static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
    imcbf_config_t cfg;
    imcbf_validation_t r;
    imcbf_filter_t f;
    char msg[128];
    imcbf_default_config(&cfg);
    const uint32_t needed = IMCBF_PLAN_BUFFER_LEN(cfg.settings.steps, IMCBF_QUAD_INPUTS);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, needed - 1U), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_validate_config(&cfg, &r), IMCBF_OK); /* the configuration itself is fine */
    assert_int_equal(imcbf_validate_init(&cfg, needed - 1U, &r), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(r.error, IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(r.part, IMCBF_PART_INIT);
    assert_string_equal(r.field, "plan_buffer_len");
    assert_int_equal(r.rule, IMCBF_RULE_TOO_SHORT);
    assert_int_equal(r.limits, IMCBF_LIMITS_BOUND);
    assert_true(r.limit_lo == (imcbf_real_t)needed && r.value == (imcbf_real_t)(needed - 1U));
    (void)imcbf_validation_message(&r, msg, (uint32_t)sizeof msg);
    assert_string_equal(msg, "init.plan_buffer_len: is shorter than required");
    /* exactly the length needed is enough, for validate_init and init alike */
    assert_int_equal(imcbf_validate_init(&cfg, needed, &r), IMCBF_OK);
    assert_int_equal(r.error, IMCBF_OK);
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, needed), IMCBF_OK);
    /* a bad configuration is reported before the length */
    cfg.settings.step_dt = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_validate_init(&cfg, 0U, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.part, IMCBF_PART_SETTINGS);
    assert_int_equal(imcbf_validate_init(NULL, needed, &r), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_validate_init(NULL, needed, NULL), IMCBF_ERR_NULL_POINTER);
}

/* ------------------------------------------------------------ proof assumptions */

/* A rule that names a bound reports it (IMCBF_LIMITS_BOUND, limit_lo); one that names none does not. */
static void test_check_rule_bound(void **state)
{
    (void)state;
    imcbf_check_t c;
    imcbf_validation_t r;
    imcbf_check_begin(&c, IMCBF_PART_SETTINGS, IMCBF_ERR_INVALID_SETTINGS);
    imcbf_check_rule(&c, 0U, "plan_buffer_len", IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_TOO_SHORT, "", "",
                     (imcbf_real_t)3.0, (imcbf_real_t)40.0);
    assert_int_equal(imcbf_check_end(&c, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.rule, IMCBF_RULE_TOO_SHORT);
    assert_int_equal(r.limits, IMCBF_LIMITS_BOUND);
    assert_true(r.value == (imcbf_real_t)3.0 && r.limit_lo == (imcbf_real_t)40.0);
    imcbf_check_begin(&c, IMCBF_PART_SETTINGS, IMCBF_ERR_INVALID_SETTINGS);
    imcbf_check_rule(&c, 0U, "mode", IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_UNSUPPORTED, "", "", (imcbf_real_t)1.0,
                     (imcbf_real_t)2.0);
    assert_int_equal(imcbf_check_end(&c, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.limits, IMCBF_LIMITS_NONE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_box_reports),
        cmocka_unit_test(test_fence_coordinate_range),
        cmocka_unit_test(test_init_buffer_report),
        cmocka_unit_test(test_settings_reports),
        cmocka_unit_test(test_model_backup_reports),
        cmocka_unit_test(test_fence_reports),
        cmocka_unit_test(test_message_writer),
        cmocka_unit_test(test_empty_safe_set),
        cmocka_unit_test(test_fence_outside_domain),
        cmocka_unit_test(test_fence_too_small),
        cmocka_unit_test(test_cross_generic_latency_monitor_reports),
        cmocka_unit_test(test_defaults_are_the_constants),
        cmocka_unit_test(test_check_rule_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
