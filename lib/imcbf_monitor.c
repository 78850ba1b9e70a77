/**
 * @file imcbf_monitor.c
 * @brief Online model monitor and the public form of the robust tube.
 */
#include <string.h>
#include "imcbf/imcbf_monitor.h"
#include "imcbf/imcbf_latency.h"
#include "imcbf_robust.h"
#include "imcbf_quad_core.h"
#include "imcbf_check.h"

/** Value of imcbf_monitor_t.magic after a successful init. */
#define MONITOR_MAGIC (0x4D4F4E49UL)

/** sqrt(2), as in the tube's derivation. */
#define MONITOR_SQRT2 IMCBF_REAL(1.41421356237)
imcbf_error_t imcbf_monitor_validate_config(const imcbf_config_t *cfg, imcbf_validation_t *report)
{
    imcbf_error_t err = imcbf_validate_config(cfg, report);
    if (err == IMCBF_OK) {
        /* the one-period prediction holds the input over the control period */
        imcbf_check_t c;
        imcbf_check_begin(&c, IMCBF_PART_SETTINGS, IMCBF_ERR_INVALID_SETTINGS);
        imcbf_check_rule(&c, (cfg->settings.control_period <= IMCBF_LATENCY_MAX_DELAY_S) ? 1U : 0U, "control_period",
                         IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_ABOVE_LIMIT, "IMCBF_LATENCY_MAX_DELAY_S (monitor)", "s",
                         cfg->settings.control_period, IMCBF_LATENCY_MAX_DELAY_S);
        err = imcbf_check_end(&c, report);
    }
    return err;
}

imcbf_error_t imcbf_monitor_init(imcbf_monitor_t *mon, const imcbf_config_t *cfg)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    imcbf_robust_tube_t tube;
    if ((mon != NULL) && (cfg != NULL)) {
        err = imcbf_monitor_validate_config(cfg, NULL);
        if (err == IMCBF_OK) {
            err = imcbf_robust_tube_derive(&cfg->model, &cfg->backup, &cfg->settings, &tube);
        }
        if (err == IMCBF_OK) {
            const imcbf_settings_t *s = &cfg->settings;
            const imcbf_real_t dt = s->control_period;
            const imcbf_real_t a_max = imcbf_max(quad_thrust(&cfg->model, cfg->model.throttle_max), IMCBF_REAL(0.0));
            const imcbf_real_t w_r = imcbf_max(cfg->model.rate_max[0], cfg->model.rate_max[1]);
            const imcbf_real_t dl = s->latency_uncertainty_s;
            const imcbf_real_t dc = tube.rate_lag_hi - tube.rate_lag_lo;
            const imcbf_real_t noise_accel = (IMCBF_REAL(2.0) * MONITOR_SQRT2 * tube.velocity_mps) / IMCBF_MONITOR_TIME_CONSTANT_S;
            const imcbf_real_t air = s->wind_speed_max + cfg->backup.push_speed_max;
            (void)memset(mon, 0, sizeof(*mon));
            mon->model = cfg->model;
            mon->period_s = dt;
            mon->tube = tube;
            mon->position_bound_m = (IMCBF_REAL(2.0) * tube.position_m) + (tube.velocity_mps * dt) +
                                    (IMCBF_REAL(0.5) * tube.accel_mps2 * dt * dt) + IMCBF_MONITOR_POSITION_TOL_M;
            mon->velocity_bound_mps = (IMCBF_REAL(2.0) * tube.velocity_mps) + (tube.accel_mps2 * dt) +
                                      IMCBF_MONITOR_VELOCITY_TOL_MPS;
            mon->accel_bound_mps2 = tube.accel_mps2 + noise_accel + IMCBF_MONITOR_ACCEL_TOL_MPS2;
            mon->thrust_fraction = s->thrust_uncertainty;
            mon->thrust_bound_mps2 = (s->drag_linear_max * air) +
                                     (s->drag_quadratic_max * air * air) + s->model_error_accel +
                                     (IMCBF_REAL(0.5) * a_max * tube.attitude_rad * tube.attitude_rad) + noise_accel +
                                     IMCBF_MONITOR_ACCEL_TOL_MPS2;
            mon->attitude_bound_rad = (IMCBF_REAL(2.0) * (s->attitude_uncertainty + (MONITOR_SQRT2 * w_r * dl))) +
                                      (IMCBF_REAL(2.0) * (s->rate_uncertainty + (IMCBF_REAL(2.0) * w_r * dc)) * dt) +
                                      IMCBF_MONITOR_ATTITUDE_TOL_RAD;
            mon->rate_bound_radps = (IMCBF_REAL(2.0) * (s->rate_uncertainty + (IMCBF_REAL(2.0) * tube.rate_lag_hi * w_r * dl))) +
                                    (IMCBF_REAL(2.0) * w_r * dc * dt) + IMCBF_MONITOR_RATE_TOL_RADPS;
            mon->latency_s = s->latency_s;
            mon->latency_uncertainty_s = dl;
            mon->rate_lag_fit = cfg->model.rate_lag;
            /* d(1 - exp(-C dt)) / dC = dt exp(-C dt): the rate residual per unit of lag error */
            mon->lag_sensitivity_s = dt * IMCBF_EXP(-(cfg->model.rate_lag * dt));
            mon->alpha = imcbf_min(dt / IMCBF_MONITOR_TIME_CONSTANT_S, IMCBF_REAL(1.0));
            mon->magic = MONITOR_MAGIC;
        }
    }
    return err;
}

static imcbf_real_t ema(imcbf_real_t avg, imcbf_real_t sample, imcbf_real_t alpha)
{
    return avg + (alpha * (sample - avg));
}

/** The rate-lag fit: C_fit = C + avg(r . g) / avg(g . g), r the rate residual, g the pending drive. */
static uint32_t monitor_rate_lag(imcbf_monitor_t *mon, const imcbf_real_t dw[3])
{
    uint32_t flag = 0U;
    mon->lag_num = ema(mon->lag_num, imcbf_dot3(dw, mon->lag_drive), mon->alpha);
    mon->lag_den = ema(mon->lag_den, imcbf_dot3(mon->lag_drive, mon->lag_drive), mon->alpha);
    if (mon->lag_den > IMCBF_MONITOR_RATE_LAG_EXCITATION) {
        const imcbf_real_t lo = mon->tube.rate_lag_lo * (IMCBF_REAL(1.0) - IMCBF_MONITOR_RATE_LAG_TOL);
        const imcbf_real_t hi = mon->tube.rate_lag_hi * (IMCBF_REAL(1.0) + IMCBF_MONITOR_RATE_LAG_TOL);
        mon->rate_lag_fit = mon->model.rate_lag + (mon->lag_num / mon->lag_den);
        if ((mon->rate_lag_fit < lo) || (mon->rate_lag_fit > hi)) {
            flag = IMCBF_MONITOR_RATE_LAG;
        }
    }
    return flag;
}

/** Compare x with the pending prediction and update the running figures and flags. */
static void monitor_compare(imcbf_monitor_t *mon, const imcbf_quad_state_t *x)
{
    imcbf_real_t dp[3];
    imcbf_real_t dv[3];
    imcbf_real_t dw[3];
    imcbf_real_t db3[3];
    imcbf_real_t b3[3];
    imcbf_real_t thrust_sample;
    uint32_t i;
    uint32_t flags = 0U;
    quad_body_z(x->q, b3);
    for (i = 0U; i < 3U; i++) {
        dp[i] = x->p[i] - mon->predicted.p[i];
        dv[i] = x->v[i] - mon->predicted.v[i];
        dw[i] = x->w[i] - mon->predicted.w[i];
        db3[i] = b3[i] - mon->b3_pred[i];
        mon->accel_residual[i] = ema(mon->accel_residual[i], dv[i] / mon->period_s, mon->alpha);
    }
    thrust_sample = imcbf_dot3(dv, mon->b3_pred) / mon->period_s;
    mon->thrust_residual_mps2 = ema(mon->thrust_residual_mps2, thrust_sample, mon->alpha);
    mon->thrust_avg_mps2 = ema(mon->thrust_avg_mps2, mon->thrust_pred_mps2, mon->alpha);
    mon->position_error_m = IMCBF_SQRT(imcbf_dot3(dp, dp));
    mon->velocity_error_mps = IMCBF_SQRT(imcbf_dot3(dv, dv));
    mon->rate_error_radps = IMCBF_SQRT(imcbf_dot3(dw, dw));
    mon->attitude_error_rad = IMCBF_SQRT(imcbf_dot3(db3, db3));
    mon->accel_residual_mps2 = IMCBF_SQRT(imcbf_dot3(mon->accel_residual, mon->accel_residual));
    mon->position_error_max_m = imcbf_max(mon->position_error_max_m, mon->position_error_m);
    mon->velocity_error_max_mps = imcbf_max(mon->velocity_error_max_mps, mon->velocity_error_mps);
    mon->position_error_avg_m = ema(mon->position_error_avg_m, mon->position_error_m, mon->alpha);
    mon->velocity_error_avg_mps = ema(mon->velocity_error_avg_mps, mon->velocity_error_mps, mon->alpha);
    flags |= (mon->position_error_m > mon->position_bound_m) ? IMCBF_MONITOR_POSITION : 0U;
    flags |= (mon->velocity_error_mps > mon->velocity_bound_mps) ? IMCBF_MONITOR_VELOCITY : 0U;
    flags |= (mon->accel_residual_mps2 > mon->accel_bound_mps2) ? IMCBF_MONITOR_ACCELERATION : 0U;
    flags |= (IMCBF_FABS(mon->thrust_residual_mps2) >
              ((mon->thrust_fraction * mon->thrust_avg_mps2) + mon->thrust_bound_mps2)) ? IMCBF_MONITOR_THRUST : 0U;
    flags |= (mon->attitude_error_rad > mon->attitude_bound_rad) ? IMCBF_MONITOR_ATTITUDE : 0U;
    flags |= (mon->rate_error_radps > mon->rate_bound_radps) ? IMCBF_MONITOR_RATE : 0U;
    flags |= monitor_rate_lag(mon, dw);
    flags |= (IMCBF_SQRT(imcbf_dot3(x->v, x->v)) > mon->tube.speed_bound_mps) ? IMCBF_MONITOR_SPEED : 0U;
    mon->flags = flags;
    mon->comparisons += (mon->comparisons < UINT32_MAX) ? 1U : 0U;
    mon->exceedances += ((flags != 0U) && (mon->exceedances < UINT32_MAX)) ? 1U : 0U;
}

imcbf_error_t imcbf_monitor_update(imcbf_monitor_t *mon, const imcbf_quad_state_t *x,
                                   const imcbf_quad_input_t *applied)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((mon != NULL) && (x != NULL) && (applied != NULL)) {
        err = IMCBF_ERR_NOT_INITIALISED;
        if (mon->magic == MONITOR_MAGIC) {
            err = imcbf_quad_validate_state(&mon->model, x);
            if ((err == IMCBF_OK) && (quad_input_finite(applied) == 0U)) {
                err = IMCBF_ERR_NONFINITE_INPUT;
            }
            mon->flags = 0U;
            if (err == IMCBF_OK) {
                if (mon->has_prediction != 0U) {
                    monitor_compare(mon, x);
                }
                err = imcbf_quad_predict_held(&mon->model, x, applied, mon->period_s, &mon->predicted);
                if (err == IMCBF_OK) {
                    uint32_t i;
                    quad_body_z(mon->predicted.q, mon->b3_pred);
                    mon->thrust_pred_mps2 = quad_thrust(&mon->model, applied->throttle);
                    for (i = 0U; i < 3U; i++) {
                        mon->lag_drive[i] = (applied->rate[i] - x->w[i]) * mon->lag_sensitivity_s;
                    }
                }
            }
            mon->has_prediction = (err == IMCBF_OK) ? 1U : 0U;
        }
    }
    return err;
}

imcbf_error_t imcbf_monitor_latency(imcbf_monitor_t *mon, imcbf_real_t measured_latency_s)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (mon != NULL) {
        err = IMCBF_ERR_NOT_INITIALISED;
        if (mon->magic == MONITOR_MAGIC) {
            const uint32_t bad = ((imcbf_is_finite(measured_latency_s) == 0U) ||
                                  (IMCBF_FABS(measured_latency_s - mon->latency_s) > mon->latency_uncertainty_s)) ? 1U : 0U;
            if (bad != 0U) {
                mon->exceedances += ((mon->flags == 0U) && (mon->exceedances < UINT32_MAX)) ? 1U : 0U;
                mon->flags |= IMCBF_MONITOR_LATENCY;
            }
            err = IMCBF_OK;
        }
    }
    return err;
}

imcbf_real_t imcbf_robust_margin(const imcbf_config_t *cfg, imcbf_real_t t_s)
{
    imcbf_real_t m = IMCBF_REAL(0.0);
    imcbf_robust_tube_t tube;
    if ((cfg != NULL) && (imcbf_robust_tube_derive(&cfg->model, &cfg->backup, &cfg->settings, &tube) == IMCBF_OK)) {
        const imcbf_real_t t = ((imcbf_is_finite(t_s) != 0U) && (t_s > IMCBF_REAL(0.0))) ? imcbf_min(t_s, IMCBF_REAL(1.0e6)) : IMCBF_REAL(0.0);
        m = imcbf_robust_tube(&tube, &cfg->fence, t);
    }
    return m;
}
