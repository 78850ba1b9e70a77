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
/** Longest accepted slide time, s (the longest horizon the settings accept is shorter). */
#define SLIDE_TIME_LIMIT IMCBF_REAL(100.0)
/** Longest accepted step of imcbf_backup_slide_advance, s. */
#define SLIDE_STEP_LIMIT IMCBF_REAL(10.0)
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
        cfg->slide_decel = IMCBF_DEFAULT_SLIDE_DECEL_MPS2;
        cfg->slide_time = IMCBF_DEFAULT_SLIDE_TIME_S;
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
        imcbf_check_range(&c, "slide_decel", "m/s^2", cfg->slide_decel, IMCBF_REAL(0.0), GAIN_LIMIT);
        imcbf_check_range(&c, "slide_time", "s", cfg->slide_time, BACKUP_POSITIVE, SLIDE_TIME_LIMIT);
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

/** Validate what the public backup functions need (model NULL: not needed). */
static imcbf_error_t backup_args(const imcbf_quad_model_t *model, const imcbf_fence_t *fence,
                                 const imcbf_backup_config_t *cfg, const imcbf_quad_state_t *x)
{
    imcbf_error_t err = IMCBF_OK;
    if (model != NULL) {
        err = imcbf_quad_validate_model(model, NULL);
    }
    if (err == IMCBF_OK) {
        err = imcbf_fence_validate(fence, NULL);
    }
    if (err == IMCBF_OK) {
        err = imcbf_backup_validate_config(cfg, NULL);
    }
    if ((err == IMCBF_OK) && (model != NULL)) {
        err = imcbf_quad_validate_state(model, x);
    }
    return err;
}

/** 1 if position and velocity are finite. */
static uint32_t pv_finite(const imcbf_quad_state_t *x)
{
    return imcbf_is_finite(x->p[0]) & imcbf_is_finite(x->p[1]) & imcbf_is_finite(x->p[2]) & imcbf_is_finite(x->v[0]) &
           imcbf_is_finite(x->v[1]) & imcbf_is_finite(x->v[2]);
}

imcbf_error_t imcbf_backup_slide_start(const imcbf_fence_t *fence, const imcbf_backup_config_t *cfg,
                                       const imcbf_quad_state_t *x, imcbf_backup_slide_t *slide)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (slide != NULL) {
        slide->velocity_mps[0] = IMCBF_REAL(0.0);
        slide->velocity_mps[1] = IMCBF_REAL(0.0);
        slide->coast_s = IMCBF_REAL(0.0);
    }
    if ((fence != NULL) && (cfg != NULL) && (x != NULL) && (slide != NULL)) {
        err = backup_args(NULL, fence, cfg, x);
        if ((err == IMCBF_OK) && (pv_finite(x) == 0U)) {
            err = IMCBF_ERR_NONFINITE_STATE;
        }
        if (err == IMCBF_OK) {
            quad_slide_t s;
            quad_slide_start(fence, cfg, x->p, x->v, &s);
            slide->velocity_mps[0] = s.v[0];
            slide->velocity_mps[1] = s.v[1];
            slide->coast_s = s.coast_s;
        }
    }
    return err;
}

imcbf_error_t imcbf_backup_slide_advance(const imcbf_backup_config_t *cfg, imcbf_real_t dt_s,
                                         imcbf_backup_slide_t *slide)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((cfg != NULL) && (slide != NULL)) {
        err = imcbf_backup_validate_config(cfg, NULL);
        if ((err == IMCBF_OK) &&
            ((imcbf_is_finite(dt_s) == 0U) || (dt_s < IMCBF_REAL(0.0)) || (dt_s > SLIDE_STEP_LIMIT) ||
             ((imcbf_is_finite(slide->velocity_mps[0]) & imcbf_is_finite(slide->velocity_mps[1]) &
               imcbf_is_finite(slide->coast_s)) == 0U))) {
            err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        }
        if (err == IMCBF_OK) {
            quad_slide_t s;
            s.v[0] = slide->velocity_mps[0];
            s.v[1] = slide->velocity_mps[1];
            s.coast_s = imcbf_max(slide->coast_s, IMCBF_REAL(0.0));
            quad_slide_advance(cfg, dt_s, &s);
            slide->velocity_mps[0] = s.v[0];
            slide->velocity_mps[1] = s.v[1];
            slide->coast_s = s.coast_s;
        }
    }
    return err;
}

imcbf_error_t imcbf_backup_control_slide(const imcbf_quad_model_t *model, const imcbf_fence_t *fence,
                                         const imcbf_backup_config_t *cfg, const imcbf_quad_state_t *x,
                                         const imcbf_backup_slide_t *slide, imcbf_quad_input_t *u)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (fence != NULL) && (cfg != NULL) && (x != NULL) && (slide != NULL) && (u != NULL)) {
        err = backup_args(model, fence, cfg, x);
        if ((err == IMCBF_OK) &&
            ((imcbf_is_finite(slide->velocity_mps[0]) & imcbf_is_finite(slide->velocity_mps[1])) == 0U)) {
            err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        }
        if (err == IMCBF_OK) {
            quad_fence_scan_t s;
            quad_backup_consts_t k;
            quad_backup_reserve_t reserve;
            quad_slide_t sl;
            imcbf_real_t v_d[3];
            quad_backup_consts(model, quad_thrust(model, model->throttle_max), IMCBF_TAN(cfg->tilt_max), &k);
            quad_fence_scan(fence, cfg, x->p, &s);
            sl.v[0] = slide->velocity_mps[0];
            sl.v[1] = slide->velocity_mps[1];
            sl.coast_s = slide->coast_s;
            quad_desired_velocity(s.v_push, &sl, v_d);
            quad_backup(model, cfg, &k, x, v_d, u, &reserve);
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

imcbf_error_t imcbf_backup_control(const imcbf_quad_model_t *model, const imcbf_fence_t *fence,
                                   const imcbf_backup_config_t *cfg, const imcbf_quad_state_t *x,
                                   imcbf_quad_input_t *u)
{
    imcbf_backup_slide_t slide;
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (fence != NULL) && (cfg != NULL) && (x != NULL) && (u != NULL)) {
        /* a slide refused here (invalid fence or backup, non-finite state) is refused again, with the
         * same error and the hover input, by the control below */
        (void)imcbf_backup_slide_start(fence, cfg, x, &slide);
        err = imcbf_backup_control_slide(model, fence, cfg, x, &slide, u);
    }
    return err;
}

imcbf_real_t imcbf_backup_set_h(const imcbf_fence_t *fence, const imcbf_backup_config_t *cfg,
                                const imcbf_quad_state_t *x)
{
    imcbf_real_t h = IMCBF_H_INVALID;
    if ((fence != NULL) && (cfg != NULL) && (x != NULL) && (pv_finite(x) != 0U)) {
        quad_fence_scan_t s;
        quad_fence_scan(fence, cfg, x->p, &s);
        h = quad_backup_set(cfg, x->v, s.v_push);
    }
    return h;
}
