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
    if ((mon != NULL) && (cfg != NULL)) {
        err = imcbf_monitor_validate_config(cfg, NULL);
        if (err == IMCBF_OK) {
            const imcbf_settings_t *s = &cfg->settings;
            const imcbf_real_t dt = s->control_period;
            (void)memset(mon, 0, sizeof(*mon));
            mon->model = cfg->model;
            mon->period_s = dt;
            mon->position_bound_m = (IMCBF_REAL(2.0) * s->position_uncertainty) + (s->velocity_uncertainty * dt) +
                                    (IMCBF_REAL(0.5) * s->model_error_accel * dt * dt) + IMCBF_MONITOR_POSITION_TOL_M;
            mon->velocity_bound_mps = (IMCBF_REAL(2.0) * s->velocity_uncertainty) + (s->model_error_accel * dt) +
                                      IMCBF_MONITOR_VELOCITY_TOL_MPS;
            mon->accel_bound_mps2 = s->model_error_accel +
                                    ((IMCBF_REAL(2.0) * IMCBF_REAL(1.41421356) * s->velocity_uncertainty) /
                                     IMCBF_MONITOR_TIME_CONSTANT_S) +
                                    IMCBF_MONITOR_ACCEL_TOL_MPS2;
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

/** Compare x with the pending prediction and update the running figures and flags. */
static void monitor_compare(imcbf_monitor_t *mon, const imcbf_quad_state_t *x)
{
    imcbf_real_t dp[3];
    imcbf_real_t dv[3];
    uint32_t i;
    uint32_t flags = 0U;
    for (i = 0U; i < 3U; i++) {
        dp[i] = x->p[i] - mon->predicted.p[i];
        dv[i] = x->v[i] - mon->predicted.v[i];
        mon->accel_residual[i] = ema(mon->accel_residual[i], dv[i] / mon->period_s, mon->alpha);
    }
    mon->position_error_m = IMCBF_SQRT(imcbf_dot3(dp, dp));
    mon->velocity_error_mps = IMCBF_SQRT(imcbf_dot3(dv, dv));
    mon->accel_residual_mps2 = IMCBF_SQRT(imcbf_dot3(mon->accel_residual, mon->accel_residual));
    mon->position_error_max_m = imcbf_max(mon->position_error_max_m, mon->position_error_m);
    mon->velocity_error_max_mps = imcbf_max(mon->velocity_error_max_mps, mon->velocity_error_mps);
    mon->position_error_avg_m = ema(mon->position_error_avg_m, mon->position_error_m, mon->alpha);
    mon->velocity_error_avg_mps = ema(mon->velocity_error_avg_mps, mon->velocity_error_mps, mon->alpha);
    flags |= (mon->position_error_m > mon->position_bound_m) ? IMCBF_MONITOR_POSITION : 0U;
    flags |= (mon->velocity_error_mps > mon->velocity_bound_mps) ? IMCBF_MONITOR_VELOCITY : 0U;
    flags |= (mon->accel_residual_mps2 > mon->accel_bound_mps2) ? IMCBF_MONITOR_ACCELERATION : 0U;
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
            }
            mon->has_prediction = (err == IMCBF_OK) ? 1U : 0U;
        }
    }
    return err;
}

imcbf_real_t imcbf_robust_margin(const imcbf_settings_t *s, const imcbf_fence_t *fence, imcbf_real_t t_s)
{
    imcbf_real_t m = IMCBF_REAL(0.0);
    if ((s != NULL) && (fence != NULL)) {
        const imcbf_real_t t = ((imcbf_is_finite(t_s) != 0U) && (t_s > IMCBF_REAL(0.0))) ? imcbf_min(t_s, IMCBF_REAL(1.0e6)) : IMCBF_REAL(0.0);
        m = imcbf_robust_tube(s, fence, t);
    }
    return m;
}
