/**
 * @file imcbf_backup.c
 * @brief Backup controller configuration and the public wrappers of quad_backup().
 */
#include "imcbf/imcbf_backup.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_quad_core.h"
#include "imcbf_check.h"

/** Largest accepted tilt limit, rad (just under pi/2 so that tan stays finite). */
#define TILT_MAX_LIMIT IMCBF_REAL(1.5533430342749532) /* 89 deg */
/** Largest accepted gain or weight. */
#define GAIN_LIMIT IMCBF_REAL(1.0e4)
/** Smallest value accepted where a parameter must be > 0. */
#define BACKUP_POSITIVE IMCBF_REAL(1.0e-9)

void imcbf_backup_default_config(imcbf_backup_config_t *cfg)
{
    if (cfg != NULL) {
        cfg->push_distance = IMCBF_DEFAULT_PUSH_DISTANCE_M;
        cfg->push_gain = IMCBF_DEFAULT_PUSH_GAIN_PER_S;
        cfg->push_speed_max = IMCBF_DEFAULT_PUSH_SPEED_MAX_MPS;
        cfg->velocity_gain = IMCBF_DEFAULT_VELOCITY_GAIN_PER_S;
        cfg->attitude_gain = IMCBF_DEFAULT_ATTITUDE_GAIN;
        cfg->tilt_max = IMCBF_DEFAULT_TILT_MAX_RAD;
        cfg->min_vertical_accel = IMCBF_DEFAULT_MIN_VERTICAL_ACCEL_MPS2;
        cfg->eps = IMCBF_DEFAULT_BACKUP_EPS_MPS;
        cfg->backup_set_weight = IMCBF_DEFAULT_BACKUP_SET_WEIGHT_S;
    }
}

imcbf_error_t imcbf_backup_validate_config(const imcbf_backup_config_t *cfg, imcbf_validation_t *report)
{
    imcbf_check_t c;
    imcbf_check_begin(&c, IMCBF_PART_BACKUP, IMCBF_ERR_INVALID_BACKUP);
    if (cfg == NULL) {
        imcbf_check_null(&c, "");
    } else {
        imcbf_check_range(&c, "push_distance", "", cfg->push_distance, BACKUP_POSITIVE, GAIN_LIMIT);
        imcbf_check_range(&c, "push_gain", "1/s", cfg->push_gain, BACKUP_POSITIVE, GAIN_LIMIT);
        imcbf_check_range(&c, "push_speed_max", "m/s", cfg->push_speed_max, BACKUP_POSITIVE, GAIN_LIMIT);
        imcbf_check_range(&c, "velocity_gain", "1/s", cfg->velocity_gain, BACKUP_POSITIVE, GAIN_LIMIT);
        imcbf_check_range(&c, "attitude_gain", "", cfg->attitude_gain, BACKUP_POSITIVE, GAIN_LIMIT);
        imcbf_check_range(&c, "tilt_max", "rad", cfg->tilt_max, BACKUP_POSITIVE, TILT_MAX_LIMIT);
        imcbf_check_range(&c, "min_vertical_accel", "m/s^2", cfg->min_vertical_accel, BACKUP_POSITIVE, GAIN_LIMIT);
        imcbf_check_range(&c, "eps", "m/s", cfg->eps, BACKUP_POSITIVE, GAIN_LIMIT);
        imcbf_check_range(&c, "backup_set_weight", "s", cfg->backup_set_weight, BACKUP_POSITIVE, GAIN_LIMIT);
        if (imcbf_check_ok(&c) != 0U) {
            /* S_B invariance near a face: the push-off must beat the allowed speed error eps. */
            imcbf_check_rule(&c, ((cfg->push_gain * cfg->push_distance) > cfg->eps) ? 1U : 0U, "push_gain",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_NOT_ABOVE, "backup.eps / backup.push_distance",
                             "1/s", cfg->push_gain, cfg->eps / cfg->push_distance);
            imcbf_check_rule(&c, (cfg->push_speed_max > cfg->eps) ? 1U : 0U, "push_speed_max", IMCBF_VALIDATION_NO_INDEX,
                             IMCBF_RULE_NOT_ABOVE, "backup.eps", "m/s", cfg->push_speed_max, cfg->eps);
        }
    }
    return imcbf_check_end(&c, report);
}

imcbf_error_t imcbf_backup_control(const imcbf_quad_model_t *model, const imcbf_fence_t *fence,
                                   const imcbf_backup_config_t *cfg, const imcbf_quad_state_t *x,
                                   imcbf_quad_input_t *u)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (fence != NULL) && (cfg != NULL) && (x != NULL) && (u != NULL)) {
        err = imcbf_quad_validate_model(model, NULL);
        if (err == IMCBF_OK) {
            err = imcbf_fence_validate(fence, NULL);
        }
        if (err == IMCBF_OK) {
            err = imcbf_backup_validate_config(cfg, NULL);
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
            u->throttle = (imcbf_quad_validate_model(model, NULL) == IMCBF_OK) ? quad_throttle_for(model, model->gravity)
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
