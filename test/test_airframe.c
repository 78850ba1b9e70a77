/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_airframe.c
 * @brief The airframe description and imcbf_airframe_config: the default airframe gives a valid
 *        configuration whose uncertainty model is the airframe's, every field is range-checked,
 *        and a rejected airframe leaves the library defaults.
 */
#include "test_util.h"

static imcbf_real_t plan[TEST_PLAN_LEN];

/* 1 if the uncertainty model and the model's rate lag are the library defaults */
static int is_default(const imcbf_config_t *c, const imcbf_config_t *d)
{
    const imcbf_settings_t *s = &c->settings, *t = &d->settings;
    return s->latency_s == t->latency_s && s->latency_uncertainty_s == t->latency_uncertainty_s &&
           s->position_uncertainty == t->position_uncertainty && s->velocity_uncertainty == t->velocity_uncertainty &&
           s->attitude_uncertainty == t->attitude_uncertainty && s->rate_uncertainty == t->rate_uncertainty &&
           s->thrust_uncertainty == t->thrust_uncertainty && s->rate_lag_min == t->rate_lag_min &&
           s->rate_lag_max == t->rate_lag_max && s->drag_linear_max == t->drag_linear_max &&
           s->drag_quadratic_max == t->drag_quadratic_max && s->wind_speed_max == t->wind_speed_max &&
           s->speed_bound == t->speed_bound && s->model_error_accel == t->model_error_accel &&
           c->model.rate_lag == d->model.rate_lag;
}

static void test_default_airframe(void **state)
{
    (void)state;
    imcbf_airframe_t af;
    imcbf_config_t cfg;
    imcbf_real_t delay = -1;
    imcbf_default_airframe(&af);
    assert_int_equal(imcbf_airframe_validate(&af), IMCBF_OK);
    assert_int_equal(imcbf_airframe_config(&af, &cfg, &delay), IMCBF_OK);
    assert_int_equal(imcbf_validate_config(&cfg, NULL), IMCBF_OK);
    /* the latency compensation's delay is the nominal latency; the filter knows its bound */
    assert_true(delay == af.latency_s);
    assert_true(cfg.settings.latency_s == af.latency_s && cfg.settings.latency_uncertainty_s == af.latency_bound_s);
    /* one control period of latency error, with no user setting */
    assert_true(cfg.settings.latency_uncertainty_s >= cfg.settings.control_period);
    assert_true(cfg.settings.position_uncertainty == af.position_3sigma_m);
    assert_true(cfg.settings.velocity_uncertainty == af.velocity_3sigma_mps);
    assert_true(cfg.settings.attitude_uncertainty == af.attitude_3sigma_rad);
    assert_true(cfg.settings.rate_uncertainty == af.rate_3sigma_radps);
    assert_true(cfg.settings.thrust_uncertainty == af.thrust_error);
    assert_true(cfg.settings.rate_lag_min == af.rate_lag_min && cfg.settings.rate_lag_max == af.rate_lag_max);
    assert_true(cfg.settings.drag_linear_max == af.drag_linear_max && cfg.settings.drag_quadratic_max == af.drag_quadratic_max);
    assert_true(cfg.settings.wind_speed_max == af.wind_max_mps && cfg.settings.speed_bound == af.speed_max_mps);
    assert_true(cfg.settings.model_error_accel == 0);
    /* the model's rate lag: 1/C midway between 1/C_min and 1/C_max */
    const double c = (double)cfg.model.rate_lag;
    assert_true(fabs(1.0 / c - 0.5 * (1.0 / (double)af.rate_lag_min + 1.0 / (double)af.rate_lag_max)) < 1e-6);
    /* everything else is the library default: the backup, the horizon, the model's thrust curve */
    imcbf_config_t def;
    imcbf_exact_model_config(&def);
    assert_true(cfg.backup.velocity_gain == def.backup.velocity_gain && cfg.backup.attitude_gain == def.backup.attitude_gain &&
                cfg.backup.push_speed_max == def.backup.push_speed_max);
    assert_true(cfg.fence.form == def.fence.form && cfg.fence.n_halfspaces == def.fence.n_halfspaces);
    assert_true(cfg.settings.steps == def.settings.steps && cfg.settings.step_dt == def.settings.step_dt);
    assert_memory_equal(cfg.model.thrust_coeff, def.model.thrust_coeff, sizeof(def.model.thrust_coeff));
    /* a filter runs on it, and its tube is the airframe's: larger than the default's */
    imcbf_filter_t f;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    imcbf_robust_tube_t ta, td;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &ta), IMCBF_OK);
    assert_int_equal(imcbf_robust_tube_derive(&def.model, &def.backup, &def.settings, &td), IMCBF_OK);
    print_message("  default airframe tube: e_p %.3f m, e_v %.3f m/s, d %.2f m/s^2, tilt %.4f rad; at 1.8 s %.2f m\n",
                  (double)ta.position_m, (double)ta.velocity_mps, (double)ta.accel_mps2, (double)ta.attitude_rad,
                  (double)imcbf_robust_margin(&cfg, (imcbf_real_t)1.8));
    assert_true(ta.accel_mps2 > td.accel_mps2 && ta.velocity_mps > td.velocity_mps);
    /* the nav-delay output is optional */
    assert_int_equal(imcbf_airframe_config(&af, &cfg, NULL), IMCBF_OK);
}

static void test_airframe_ranges(void **state)
{
    (void)state;
    imcbf_airframe_t af;
    imcbf_default_airframe(&af);
    struct {
        imcbf_real_t *field;
        double below;
        double above;
    } fields[] = {
        {&af.latency_s, -0.001, 0.11},           {&af.latency_bound_s, -0.001, 0.11},
        {&af.drag_linear_max, -0.1, 11},          {&af.drag_quadratic_max, -0.1, 1.1},
        {&af.wind_max_mps, -1, 51},               {&af.position_3sigma_m, -0.1, 11},
        {&af.velocity_3sigma_mps, -0.1, 11},      {&af.attitude_3sigma_rad, -0.1, 0.6},
        {&af.rate_3sigma_radps, -0.1, 21},        {&af.thrust_error, -0.1, 0.6},
        {&af.rate_lag_min, 0.05, 1001},           {&af.rate_lag_max, 0.05, 1001},
        {&af.speed_max_mps, 0, 101},
    };
    const imcbf_airframe_t good = af;
    imcbf_config_t def;
    imcbf_exact_model_config(&def);
    for (size_t i = 0; i < sizeof(fields) / sizeof(fields[0]); i++) {
        const double bad[] = {fields[i].below, fields[i].above, (double)NAN, (double)INFINITY};
        for (int b = 0; b < 4; b++) {
            imcbf_config_t cfg;
            imcbf_real_t delay = 1;
            af = good;
            *fields[i].field = (imcbf_real_t)bad[b];
            assert_int_equal(imcbf_airframe_validate(&af), IMCBF_ERR_INVALID_SETTINGS);
            assert_int_equal(imcbf_airframe_config(&af, &cfg, &delay), IMCBF_ERR_INVALID_SETTINGS);
            /* defined output: the library defaults, no compensation */
            assert_true(is_default(&cfg, &def));
            assert_true(delay == 0);
        }
    }
    af = good;
    af.rate_lag_min = 60;
    af.rate_lag_max = 40;
    assert_int_equal(imcbf_airframe_validate(&af), IMCBF_ERR_INVALID_SETTINGS);
    /* a latency bound of zero is allowed (a drone with a measured, fixed latency) */
    af = good;
    af.latency_bound_s = 0;
    imcbf_config_t cfg;
    assert_int_equal(imcbf_airframe_config(&af, &cfg, NULL), IMCBF_OK);
    assert_true(cfg.settings.latency_uncertainty_s == 0);
    /* NULL arguments */
    imcbf_default_airframe(NULL);
    assert_int_equal(imcbf_airframe_validate(NULL), IMCBF_ERR_NULL_POINTER);
    /* an airframe whose bounds are valid one by one but whose tube no position of the fence can
     * hold (the strongest drag in the widest wind): refused, and cfg is the library defaults */
    imcbf_default_airframe(&af);
    af.drag_linear_max = (imcbf_real_t)10.0;
    af.drag_quadratic_max = (imcbf_real_t)1.0;
    af.wind_max_mps = (imcbf_real_t)50.0;
    assert_int_equal(imcbf_airframe_validate(&af), IMCBF_OK);
    imcbf_real_t delay_big = -1;
    assert_int_equal(imcbf_airframe_config(&af, &cfg, &delay_big), IMCBF_ERR_FENCE_TOO_SMALL);
    {
        imcbf_config_t def;
        imcbf_exact_model_config(&def);
        assert_int_equal(imcbf_validate_config(&cfg, NULL), IMCBF_OK);
        assert_true(cfg.settings.drag_linear_max == def.settings.drag_linear_max &&
                    cfg.settings.latency_uncertainty_s == def.settings.latency_uncertainty_s &&
                    cfg.model.rate_lag == def.model.rate_lag);
        assert_true(delay_big == 0); /* no compensation on an error */
    }
    imcbf_real_t delay = 1;
    assert_int_equal(imcbf_airframe_config(NULL, &cfg, &delay), IMCBF_ERR_NULL_POINTER);
    assert_true(delay == 0);
    assert_true(is_default(&cfg, &def));
    assert_int_equal(imcbf_airframe_config(&good, NULL, &delay), IMCBF_ERR_NULL_POINTER);
}

/* the report names the field, the rule and the limits of the first failed check */
static void test_airframe_report(void **state)
{
    (void)state;
    imcbf_airframe_t af;
    imcbf_validation_t r;
    char msg[128];
    imcbf_default_airframe(&af);
    assert_int_equal(imcbf_airframe_validate_report(&af, &r), IMCBF_OK);
    assert_int_equal(r.error, IMCBF_OK);
    (void)imcbf_validation_message(&r, msg, (uint32_t)sizeof msg);
    assert_string_equal(msg, "ok");
    /* a NaN latency: the field and "must be finite" */
    af.latency_s = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_airframe_validate_report(&af, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.part, IMCBF_PART_AIRFRAME);
    assert_int_equal(r.rule, IMCBF_RULE_NOT_FINITE);
    assert_string_equal(r.unit, "s");
    (void)imcbf_validation_message(&r, msg, (uint32_t)sizeof msg);
    assert_string_equal(msg, "airframe.latency_s: must be finite");
    /* out of range: the documented range and the value */
    imcbf_default_airframe(&af);
    af.thrust_error = (imcbf_real_t)0.7;
    assert_int_equal(imcbf_airframe_validate_report(&af, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(r.field, "thrust_error");
    assert_int_equal(r.rule, IMCBF_RULE_OUT_OF_RANGE);
    assert_int_equal(r.limits, IMCBF_LIMITS_RANGE);
    assert_true(r.limit_lo == 0 && r.limit_hi == (imcbf_real_t)0.5 && r.value == (imcbf_real_t)0.7);
    /* the first failure in the order of the fields is kept */
    af.latency_s = (imcbf_real_t)-1;
    assert_int_equal(imcbf_airframe_validate_report(&af, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_string_equal(r.field, "latency_s");
    /* the rate-lag range upside down: the relation and the other bound */
    imcbf_default_airframe(&af);
    af.rate_lag_min = 60;
    af.rate_lag_max = 40;
    assert_int_equal(imcbf_airframe_validate_report(&af, &r), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(r.rule, IMCBF_RULE_ABOVE_LIMIT);
    assert_int_equal(r.limits, IMCBF_LIMITS_BOUND);
    assert_true(r.value == 60 && r.limit_lo == 40);
    (void)imcbf_validation_message(&r, msg, (uint32_t)sizeof msg);
    assert_string_equal(msg, "airframe.rate_lag_min: must not exceed airframe.rate_lag_max");
    /* every field of the range table is named by its own report */
    static const char *const names[] = {"latency_s", "latency_bound_s", "drag_linear_max", "drag_quadratic_max",
                                        "wind_max_mps", "position_3sigma_m", "velocity_3sigma_mps",
                                        "attitude_3sigma_rad", "rate_3sigma_radps", "thrust_error",
                                        "rate_lag_min", "rate_lag_max", "speed_max_mps"};
    imcbf_real_t *fields[] = {&af.latency_s, &af.latency_bound_s, &af.drag_linear_max, &af.drag_quadratic_max,
                              &af.wind_max_mps, &af.position_3sigma_m, &af.velocity_3sigma_mps,
                              &af.attitude_3sigma_rad, &af.rate_3sigma_radps, &af.thrust_error,
                              &af.rate_lag_min, &af.rate_lag_max, &af.speed_max_mps};
    for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); i++) {
        imcbf_default_airframe(&af);
        *fields[i] = (imcbf_real_t)INFINITY;
        assert_int_equal(imcbf_airframe_validate_report(&af, &r), IMCBF_ERR_INVALID_SETTINGS);
        assert_string_equal(r.field, names[i]);
        /* the report-less validator agrees */
        assert_int_equal(imcbf_airframe_validate(&af), IMCBF_ERR_INVALID_SETTINGS);
    }
    /* NULL airframe; a NULL report is allowed */
    assert_int_equal(imcbf_airframe_validate_report(NULL, &r), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(r.part, IMCBF_PART_AIRFRAME);
    assert_int_equal(r.rule, IMCBF_RULE_NULL_POINTER);
    imcbf_default_airframe(&af);
    assert_int_equal(imcbf_airframe_validate_report(&af, NULL), IMCBF_OK);
    assert_string_equal(imcbf_part_name(IMCBF_PART_AIRFRAME), "airframe");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_airframe),
        cmocka_unit_test(test_airframe_ranges),
        cmocka_unit_test(test_airframe_report),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
