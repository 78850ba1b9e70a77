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

/** 1 if every value of the state is finite, classified by their bits (no real is read). */
/*@ requires valid: \valid_read(x);
    assigns \nothing;
    ensures flag: \result == 0 || \result == 1;
    ensures finite: \result != 0 <==> imcbf_quad_state_finite(x); */
static uint32_t state_finite(const imcbf_quad_state_t *x)
{
    return ((imcbf_is_finite_at(&x->p[0]) != 0U) && (imcbf_is_finite_at(&x->p[1]) != 0U) &&
            (imcbf_is_finite_at(&x->p[2]) != 0U) && (imcbf_is_finite_at(&x->q[0]) != 0U) &&
            (imcbf_is_finite_at(&x->q[1]) != 0U) && (imcbf_is_finite_at(&x->q[2]) != 0U) &&
            (imcbf_is_finite_at(&x->q[3]) != 0U) && (imcbf_is_finite_at(&x->v[0]) != 0U) &&
            (imcbf_is_finite_at(&x->v[1]) != 0U) && (imcbf_is_finite_at(&x->v[2]) != 0U) &&
            (imcbf_is_finite_at(&x->w[0]) != 0U) && (imcbf_is_finite_at(&x->w[1]) != 0U) &&
            (imcbf_is_finite_at(&x->w[2]) != 0U)) ? 1U : 0U;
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

/** 1 if -bound <= v <= bound (for a finite v: |v| <= bound). */
/*@ assigns \nothing;
    ensures within: \result != 0 <==> (-bound <= v <= bound); */
static uint32_t within(imcbf_real_t v, imcbf_real_t bound)
{
    return ((v >= -bound) && (v <= bound)) ? 1U : 0U;
}

/** 1 if each component of the finite state x is within its limit of the model m. */
/*@ requires valid: \valid_read(x) && \valid_read(m);
    assigns \nothing;
    ensures in_box: \result != 0 ==> imcbf_quad_state_in_box(m, x); */
static uint32_t state_in_box(const imcbf_quad_model_t *m, const imcbf_quad_state_t *x)
{
    return within(x->p[0], m->position_limit) & within(x->p[1], m->position_limit) &
           within(x->p[2], m->position_limit) & within(x->q[0], IMCBF_QUAD_Q_COMPONENT_MAX) &
           within(x->q[1], IMCBF_QUAD_Q_COMPONENT_MAX) & within(x->q[2], IMCBF_QUAD_Q_COMPONENT_MAX) &
           within(x->q[3], IMCBF_QUAD_Q_COMPONENT_MAX) & within(x->v[0], m->speed_limit) &
           within(x->v[1], m->speed_limit) & within(x->v[2], m->speed_limit) &
           within(x->w[0], m->body_rate_limit) & within(x->w[1], m->body_rate_limit) &
           within(x->w[2], m->body_rate_limit);
}

/** 1 if | |q| - 1 | <= QUAT_NORM_TOL and |v| <= speed_limit, for a state in its box. */
/*@ requires valid: \valid_read(x) && \valid_read(m);
    assigns \nothing;
    ensures flag: \result == 0 || \result == 1; */
static uint32_t norms_ok(const imcbf_quad_model_t *m, const imcbf_quad_state_t *x)
{
    const imcbf_real_t qn = IMCBF_SQRT((x->q[0] * x->q[0]) + (x->q[1] * x->q[1]) + (x->q[2] * x->q[2]) +
                                       (x->q[3] * x->q[3]));
    const imcbf_real_t speed = IMCBF_SQRT(imcbf_dot3(x->v, x->v));
    return ((IMCBF_FABS(qn - IMCBF_REAL(1.0)) <= QUAT_NORM_TOL) && (speed <= m->speed_limit)) ? 1U : 0U;
}

imcbf_error_t imcbf_quad_validate_state(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (x != NULL)) {
        if (state_finite(x) == 0U) {
            err = IMCBF_ERR_NONFINITE_STATE;
        } else {
            /* each component within its own limit (implied by the norms below, checked first so
             * that the norms are computed of values known to be in range) */
            /*@ assert state_finite: imcbf_quad_state_finite(x); */
            const uint32_t in_box = state_in_box(model, x);
            err = IMCBF_ERR_STATE_OUT_OF_RANGE;
            if (in_box != 0U) {
                /*@ assert in_box: imcbf_quad_state_in_box(model, x); */
                err = (norms_ok(model, x) != 0U) ? IMCBF_OK : IMCBF_ERR_STATE_OUT_OF_RANGE;
            }
        }
    }
    return err;
}
