/**
 * @file imcbf_backup.c
 * @brief Backup controller configuration and the public wrappers of quad_backup().
 */
#include "imcbf/imcbf_backup.h"
#include "imcbf_quad_core.h"

/** Largest accepted tilt limit, rad (just under pi/2 so that tan stays finite). */
#define TILT_MAX_LIMIT IMCBF_REAL(1.5533430342749532) /* 89 deg */
/** Largest accepted gain or weight. */
#define GAIN_LIMIT IMCBF_REAL(1.0e4)

void imcbf_backup_default_config(imcbf_backup_config_t *cfg)
{
    if (cfg != NULL) {
        cfg->push_distance = IMCBF_REAL(1.0);
        cfg->push_gain = IMCBF_REAL(1.0);
        cfg->push_speed_max = IMCBF_REAL(1.0);
        /* kv = 8 1/s, k_att = 18: the stop from 32 m/s takes ~0.5 s after the flip and ends
         * within the 1.8 s horizon; the paper-like kv = 4, k_att = 12 braked ~30% longer.
         * k_att above ~20 costs onboard accuracy (0.024 m at 25 against 0.012 m at 18, max
         * |h_I error| on the standard states) for no shorter stop. */
        cfg->velocity_gain = IMCBF_REAL(8.0);
        cfg->attitude_gain = IMCBF_REAL(18.0);
        cfg->tilt_max = IMCBF_REAL(1.4835298641951802); /* 85 deg */
        cfg->min_vertical_accel = IMCBF_REAL(2.0);
        cfg->eps = IMCBF_REAL(0.1);
        cfg->backup_set_weight = IMCBF_REAL(50.0);
    }
}

static uint32_t positive_finite(imcbf_real_t x)
{
    return ((imcbf_is_finite(x) != 0U) && (x > IMCBF_REAL(0.0)) && (x <= GAIN_LIMIT)) ? 1U : 0U;
}

imcbf_error_t imcbf_backup_validate_config(const imcbf_backup_config_t *cfg)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (cfg != NULL) {
        uint32_t ok = positive_finite(cfg->push_distance) & positive_finite(cfg->push_gain) &
                      positive_finite(cfg->push_speed_max) & positive_finite(cfg->velocity_gain) &
                      positive_finite(cfg->attitude_gain) & positive_finite(cfg->tilt_max) &
                      positive_finite(cfg->min_vertical_accel) & positive_finite(cfg->eps) &
                      positive_finite(cfg->backup_set_weight);
        if (ok != 0U) {
            /* S_B invariance near a face: the push-off must beat the allowed speed error eps. */
            ok = ((cfg->tilt_max <= TILT_MAX_LIMIT) && ((cfg->push_gain * cfg->push_distance) > cfg->eps) &&
                  (cfg->push_speed_max > cfg->eps)) ? 1U : 0U;
        }
        err = (ok != 0U) ? IMCBF_OK : IMCBF_ERR_INVALID_BACKUP;
    }
    return err;
}

imcbf_error_t imcbf_backup_control(const imcbf_quad_model_t *model, const imcbf_fence_t *fence,
                                   const imcbf_backup_config_t *cfg, const imcbf_quad_state_t *x,
                                   imcbf_quad_input_t *u)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (fence != NULL) && (cfg != NULL) && (x != NULL) && (u != NULL)) {
        err = imcbf_quad_validate_model(model);
        if (err == IMCBF_OK) {
            err = imcbf_fence_validate(fence);
        }
        if (err == IMCBF_OK) {
            err = imcbf_backup_validate_config(cfg);
        }
        if (err == IMCBF_OK) {
            err = imcbf_quad_validate_state(model, x);
        }
        if (err == IMCBF_OK) {
            quad_fence_scan_t s;
            quad_backup_consts_t k;
            k.accel_max = quad_thrust(model, model->throttle_max);
            k.tan_tilt = IMCBF_TAN(cfg->tilt_max);
            quad_fence_scan(fence, cfg, x->p, &s);
            quad_backup(model, cfg, &k, x, s.v_push, u);
        } else {
            /* Level hover when the model is usable, else idle throttle. */
            u->throttle = (imcbf_quad_validate_model(model) == IMCBF_OK) ? quad_throttle_for(model, model->gravity)
                                                                         : IMCBF_REAL(0.0);
            u->rate[0] = IMCBF_REAL(0.0);
            u->rate[1] = IMCBF_REAL(0.0);
            u->rate[2] = IMCBF_REAL(0.0);
        }
    }
    return err;
}

imcbf_real_t imcbf_backup_set_h(const imcbf_fence_t *fence, const imcbf_backup_config_t *cfg,
                                const imcbf_quad_state_t *x)
{
    imcbf_real_t h = IMCBF_H_INVALID;
    if ((fence != NULL) && (cfg != NULL) && (x != NULL) &&
        ((imcbf_is_finite(x->p[0]) & imcbf_is_finite(x->p[1]) & imcbf_is_finite(x->p[2]) & imcbf_is_finite(x->v[0]) &
          imcbf_is_finite(x->v[1]) & imcbf_is_finite(x->v[2])) != 0U)) {
        quad_fence_scan_t s;
        quad_fence_scan(fence, cfg, x->p, &s);
        h = quad_backup_set(cfg, x->v, s.v_push);
    }
    return h;
}
