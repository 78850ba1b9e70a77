/**
 * @file imcbf_airframe.c
 * @brief The airframe description and the one function that derives the configuration from it.
 */
#include "imcbf/imcbf_airframe.h"
#include "imcbf_check.h"
#include "imcbf_math.h"

void imcbf_default_airframe(imcbf_airframe_t *af)
{
    if (af != NULL) {
        af->latency_s = IMCBF_REAL(0.025);
        af->latency_bound_s = IMCBF_REAL(0.0025);
        af->drag_linear_max = IMCBF_REAL(0.06);
        af->drag_quadratic_max = IMCBF_REAL(0.012);
        af->wind_max_mps = IMCBF_REAL(5.0);
        af->position_3sigma_m = IMCBF_REAL(0.06);
        af->velocity_3sigma_mps = IMCBF_REAL(0.15);
        af->attitude_3sigma_rad = IMCBF_REAL(0.015);
        af->rate_3sigma_radps = IMCBF_REAL(0.06);
        af->thrust_error = IMCBF_REAL(0.05);
        af->rate_lag_min = IMCBF_REAL(45.0);
        af->rate_lag_max = IMCBF_REAL(55.0);
        af->speed_max_mps = IMCBF_REAL(45.0);
    }
}

imcbf_error_t imcbf_airframe_validate_report(const imcbf_airframe_t *af, imcbf_validation_t *report)
{
    imcbf_check_t c;
    imcbf_check_begin(&c, IMCBF_PART_AIRFRAME, IMCBF_ERR_INVALID_SETTINGS);
    if (af == NULL) {
        imcbf_check_null(&c, "");
    } else {
        imcbf_check_range(&c, "latency_s", "s", af->latency_s, IMCBF_REAL(0.0), IMCBF_REAL(0.1));
        imcbf_check_range(&c, "latency_bound_s", "s", af->latency_bound_s, IMCBF_REAL(0.0), IMCBF_REAL(0.1));
        imcbf_check_range(&c, "drag_linear_max", "1/s", af->drag_linear_max, IMCBF_REAL(0.0), IMCBF_REAL(10.0));
        imcbf_check_range(&c, "drag_quadratic_max", "1/m", af->drag_quadratic_max, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
        imcbf_check_range(&c, "wind_max_mps", "m/s", af->wind_max_mps, IMCBF_REAL(0.0), IMCBF_REAL(50.0));
        imcbf_check_range(&c, "position_3sigma_m", "m", af->position_3sigma_m, IMCBF_REAL(0.0), IMCBF_REAL(10.0));
        imcbf_check_range(&c, "velocity_3sigma_mps", "m/s", af->velocity_3sigma_mps, IMCBF_REAL(0.0), IMCBF_REAL(10.0));
        imcbf_check_range(&c, "attitude_3sigma_rad", "rad", af->attitude_3sigma_rad, IMCBF_REAL(0.0), IMCBF_REAL(0.5));
        imcbf_check_range(&c, "rate_3sigma_radps", "rad/s", af->rate_3sigma_radps, IMCBF_REAL(0.0), IMCBF_REAL(20.0));
        imcbf_check_range(&c, "thrust_error", "", af->thrust_error, IMCBF_REAL(0.0), IMCBF_REAL(0.5));
        imcbf_check_range(&c, "rate_lag_min", "1/s", af->rate_lag_min, IMCBF_REAL(0.1), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "rate_lag_max", "1/s", af->rate_lag_max, IMCBF_REAL(0.1), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "speed_max_mps", "m/s", af->speed_max_mps, IMCBF_REAL(0.001), IMCBF_REAL(100.0));
        if (imcbf_check_ok(&c) != 0U) {
            /* both finite here: the comparison is defined */
            imcbf_check_rule(&c, (af->rate_lag_min <= af->rate_lag_max) ? 1U : 0U, "rate_lag_min", IMCBF_VALIDATION_NO_INDEX,
                             IMCBF_RULE_ABOVE_LIMIT, "airframe.rate_lag_max", "1/s", af->rate_lag_min, af->rate_lag_max);
        }
    }
    return imcbf_check_end(&c, report);
}

imcbf_error_t imcbf_airframe_validate(const imcbf_airframe_t *af)
{
    return imcbf_airframe_validate_report(af, NULL);
}

imcbf_error_t imcbf_airframe_config(const imcbf_airframe_t *af, imcbf_config_t *cfg, imcbf_real_t *nav_delay_s)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (cfg != NULL) {
        imcbf_exact_model_config(cfg);
        err = imcbf_airframe_validate(af);
    }
    if (nav_delay_s != NULL) {
        *nav_delay_s = IMCBF_REAL(0.0);
    }
    if (err == IMCBF_OK) {
        imcbf_settings_t *s = &cfg->settings;
        /* 1/C midway between 1/C_min and 1/C_max: the tube's rate-lag term is 2 w_r |1/C - 1/C'| */
        cfg->model.rate_lag = (IMCBF_REAL(2.0) * af->rate_lag_min * af->rate_lag_max) /
                              (af->rate_lag_min + af->rate_lag_max);
        s->latency_s = af->latency_s;
        s->latency_uncertainty_s = af->latency_bound_s;
        s->speed_bound = af->speed_max_mps;
        s->position_uncertainty = af->position_3sigma_m;
        s->velocity_uncertainty = af->velocity_3sigma_mps;
        s->attitude_uncertainty = af->attitude_3sigma_rad;
        s->rate_uncertainty = af->rate_3sigma_radps;
        s->thrust_uncertainty = af->thrust_error;
        s->rate_lag_min = af->rate_lag_min;
        s->rate_lag_max = af->rate_lag_max;
        s->drag_linear_max = af->drag_linear_max;
        s->drag_quadratic_max = af->drag_quadratic_max;
        s->wind_speed_max = af->wind_max_mps;
        s->model_error_accel = IMCBF_REAL(0.0);
        err = imcbf_validate_config(cfg, NULL);
        if ((err == IMCBF_OK) && (nav_delay_s != NULL)) {
            *nav_delay_s = af->latency_s;
        }
        if (err != IMCBF_OK) {
            imcbf_exact_model_config(cfg);
        }
    }
    return err;
}
