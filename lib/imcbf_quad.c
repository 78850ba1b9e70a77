/**
 * @file imcbf_quad.c
 * @brief Quadrotor model: defaults, validation and the public wrappers of imcbf_quad_core.h.
 */
#include "imcbf/imcbf_quad.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_quad_core.h"
#include "imcbf_check.h"

/** Bound on the magnitude of a model coefficient (a finiteness check that keeps the arithmetic finite). */
#define MODEL_BIG IMCBF_REAL(1.0e30)
/** Smallest value accepted where a parameter must be > 0. */
#define MODEL_POSITIVE IMCBF_REAL(1.0e-9)

/** Domain tolerance on the quaternion norm: | |q| - 1 | <= this. */
#define QUAT_NORM_TOL IMCBF_REAL(0.1)

void imcbf_quad_default_model(imcbf_quad_model_t *model)
{
    if (model != NULL) {
        model->rate_lag = IMCBF_DEFAULT_RATE_LAG_PER_S;
        /* The paper's SBUS polynomial re-expressed in normalised throttle t (computed in double). */
        model->thrust_coeff[0] = (imcbf_real_t)((IMCBF_DEFAULT_SBUS_K2 * IMCBF_DEFAULT_SBUS_S0 * IMCBF_DEFAULT_SBUS_S0) +
                                                (IMCBF_DEFAULT_SBUS_K1 * IMCBF_DEFAULT_SBUS_S0));
        model->thrust_coeff[1] = (imcbf_real_t)((2.0 * IMCBF_DEFAULT_SBUS_K2 * IMCBF_DEFAULT_SBUS_S0 * IMCBF_DEFAULT_SBUS_S1) +
                                                (IMCBF_DEFAULT_SBUS_K1 * IMCBF_DEFAULT_SBUS_S1));
        model->thrust_coeff[2] = (imcbf_real_t)(IMCBF_DEFAULT_SBUS_K2 * IMCBF_DEFAULT_SBUS_S1 * IMCBF_DEFAULT_SBUS_S1);
        model->gravity = IMCBF_DEFAULT_GRAVITY_MPS2;
        model->throttle_min = IMCBF_DEFAULT_THROTTLE_MIN;
        model->throttle_max = IMCBF_DEFAULT_THROTTLE_MAX;
        model->rate_max[0] = IMCBF_DEFAULT_RATE_MAX_ROLL_PITCH_RADPS;
        model->rate_max[1] = IMCBF_DEFAULT_RATE_MAX_ROLL_PITCH_RADPS;
        model->rate_max[2] = IMCBF_DEFAULT_RATE_MAX_YAW_RADPS;
        model->position_limit = IMCBF_DEFAULT_POSITION_LIMIT_M;
        model->speed_limit = IMCBF_DEFAULT_SPEED_LIMIT_MPS;
        model->body_rate_limit = IMCBF_DEFAULT_BODY_RATE_LIMIT_RADPS;
    }
}

static uint32_t all_finite(const imcbf_real_t *v, uint32_t n)
{
    uint32_t ok = 1U;
    uint32_t i;
    for (i = 0U; i < n; i++) {
        ok &= imcbf_is_finite(v[i]);
    }
    return ok;
}

imcbf_error_t imcbf_quad_validate_model(const imcbf_quad_model_t *model, imcbf_validation_t *report)
{
    imcbf_check_t c;
    imcbf_check_begin(&c, IMCBF_PART_MODEL, IMCBF_ERR_INVALID_MODEL);
    if (model == NULL) {
        imcbf_check_null(&c, "");
    } else {
        uint32_t i;
        /* The rate lag's square divides: a tiny C would underflow to a division by zero. */
        imcbf_check_range(&c, "rate_lag", "1/s", model->rate_lag, IMCBF_REAL(0.1), IMCBF_REAL(1000.0));
        /* Increasing thrust on [0, 1]: c1 >= 1e-3, c2 >= 0. */
        imcbf_check_range_at(&c, "thrust_coeff", 0U, "m/s^2", model->thrust_coeff[0], -MODEL_BIG, MODEL_BIG);
        imcbf_check_range_at(&c, "thrust_coeff", 1U, "m/s^2", model->thrust_coeff[1], IMCBF_REAL(1.0e-3), MODEL_BIG);
        imcbf_check_range_at(&c, "thrust_coeff", 2U, "m/s^2", model->thrust_coeff[2], IMCBF_REAL(0.0), MODEL_BIG);
        imcbf_check_range(&c, "gravity", "m/s^2", model->gravity, MODEL_POSITIVE, IMCBF_REAL(100.0));
        imcbf_check_range(&c, "throttle_min", "", model->throttle_min, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
        imcbf_check_range(&c, "throttle_max", "", model->throttle_max, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
        imcbf_check_range(&c, "position_limit", "m", model->position_limit, MODEL_POSITIVE, IMCBF_REAL(1.0e6));
        imcbf_check_range(&c, "speed_limit", "m/s", model->speed_limit, MODEL_POSITIVE, IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "body_rate_limit", "rad/s", model->body_rate_limit, MODEL_POSITIVE, IMCBF_REAL(200.0));
        if (imcbf_check_ok(&c) != 0U) {
            const imcbf_real_t full = quad_thrust(model, model->throttle_max);
            imcbf_check_rule(&c, (model->throttle_max > model->throttle_min) ? 1U : 0U, "throttle_max",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_NOT_ABOVE, "model.throttle_min", "",
                             model->throttle_max, model->throttle_min);
            /* full throttle must beat gravity, within a bounded acceleration */
            imcbf_check_rule(&c, (full > model->gravity) ? 1U : 0U, "thrust_coeff", IMCBF_VALIDATION_NO_INDEX,
                             IMCBF_RULE_NOT_ABOVE, "model.gravity (thrust at throttle_max)", "m/s^2", full,
                             model->gravity);
            imcbf_check_rule(&c, (full < IMCBF_REAL(1000.0)) ? 1U : 0U, "thrust_coeff", IMCBF_VALIDATION_NO_INDEX,
                             IMCBF_RULE_ABOVE_LIMIT, "1000 m/s^2 (thrust at throttle_max)", "m/s^2", full,
                             IMCBF_REAL(1000.0));
            /* positive rate bounds of U within the body-rate domain */
            for (i = 0U; i < 3U; i++) {
                imcbf_check_range_at(&c, "rate_max", i, "rad/s", model->rate_max[i], MODEL_POSITIVE,
                                     model->body_rate_limit);
            }
        }
    }
    return imcbf_check_end(&c, report);
}

imcbf_real_t imcbf_quad_thrust_accel(const imcbf_quad_model_t *model, imcbf_real_t throttle)
{
    imcbf_real_t a = IMCBF_REAL(0.0);
    if ((model != NULL) && (imcbf_is_finite(throttle) != 0U)) {
        a = quad_thrust(model, imcbf_clamp(throttle, model->throttle_min, model->throttle_max));
    }
    return a;
}

imcbf_error_t imcbf_quad_derivative(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x,
                                    const imcbf_quad_input_t *u, imcbf_quad_state_t *xdot)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (x != NULL) && (u != NULL) && (xdot != NULL)) {
        quad_derivative(model, x, u, xdot);
        err = IMCBF_OK;
    }
    return err;
}

imcbf_error_t imcbf_quad_validate_state(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (x != NULL)) {
        const uint32_t finite = all_finite(x->p, 3U) & all_finite(x->q, 4U) & all_finite(x->v, 3U) &
                                all_finite(x->w, 3U);
        if (finite == 0U) {
            err = IMCBF_ERR_NONFINITE_STATE;
        } else {
            const imcbf_real_t qn = IMCBF_SQRT((x->q[0] * x->q[0]) + (x->q[1] * x->q[1]) +
                                               (x->q[2] * x->q[2]) + (x->q[3] * x->q[3]));
            const imcbf_real_t speed = IMCBF_SQRT(imcbf_dot3(x->v, x->v));
            uint32_t ok = ((IMCBF_FABS(qn - IMCBF_REAL(1.0)) <= QUAT_NORM_TOL) && (speed <= model->speed_limit))
                              ? 1U : 0U;
            uint32_t i;
            for (i = 0U; i < 3U; i++) {
                ok &= ((IMCBF_FABS(x->p[i]) <= model->position_limit) &&
                       (IMCBF_FABS(x->w[i]) <= model->body_rate_limit)) ? 1U : 0U;
            }
            err = (ok != 0U) ? IMCBF_OK : IMCBF_ERR_STATE_OUT_OF_RANGE;
        }
    }
    return err;
}
