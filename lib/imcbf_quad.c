/**
 * @file imcbf_quad.c
 * @brief Quadrotor model: defaults, validation and the public wrappers of imcbf_quad_core.h.
 */
#include "imcbf/imcbf_quad.h"
#include "imcbf_quad_core.h"

/* The paper's SBUS thrust fit a_T(s) = K2 s^2 + K1 s (m/s^2), s = S0 + S1 t. */
#define PAPER_K2 (2.7508e-5)
#define PAPER_K1 (-4.7314e-3)
#define PAPER_S0 (172.0)
#define PAPER_S1 (1639.0)

/** Domain tolerance on the quaternion norm: | |q| - 1 | <= this. */
#define QUAT_NORM_TOL IMCBF_REAL(0.1)

void imcbf_quad_default_model(imcbf_quad_model_t *model)
{
    if (model != NULL) {
        model->rate_lag = IMCBF_REAL(50.0);
        /* Re-express the SBUS polynomial in normalised throttle t (computed in double). */
        model->thrust_coeff[0] = (imcbf_real_t)((PAPER_K2 * PAPER_S0 * PAPER_S0) + (PAPER_K1 * PAPER_S0));
        model->thrust_coeff[1] = (imcbf_real_t)((2.0 * PAPER_K2 * PAPER_S0 * PAPER_S1) + (PAPER_K1 * PAPER_S1));
        model->thrust_coeff[2] = (imcbf_real_t)(PAPER_K2 * PAPER_S1 * PAPER_S1);
        model->gravity = IMCBF_REAL(9.81);
        model->throttle_min = IMCBF_REAL(0.0);
        model->throttle_max = IMCBF_REAL(1.0);
        model->rate_max[0] = IMCBF_REAL(10.0);
        model->rate_max[1] = IMCBF_REAL(10.0);
        model->rate_max[2] = IMCBF_REAL(6.0);
        model->position_limit = IMCBF_REAL(10000.0);
        model->speed_limit = IMCBF_REAL(100.0);
        model->body_rate_limit = IMCBF_REAL(40.0);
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

imcbf_error_t imcbf_quad_validate_model(const imcbf_quad_model_t *model)
{
    imcbf_error_t err = IMCBF_OK;
    if (model == NULL) {
        err = IMCBF_ERR_NULL_POINTER;
    } else {
        const imcbf_real_t vals[12] = {model->rate_lag, model->thrust_coeff[0], model->thrust_coeff[1],
                                       model->thrust_coeff[2], model->gravity, model->throttle_min,
                                       model->throttle_max, model->rate_max[0], model->rate_max[1],
                                       model->rate_max[2], model->position_limit, model->speed_limit};
        uint32_t ok = all_finite(vals, 12U) & imcbf_is_finite(model->body_rate_limit);
        if (ok != 0U) {
            /* Rate lag in [0.1, 1000] 1/s (its square divides: a tiny C would underflow to a
             * division by zero, found by fuzz_api); increasing thrust (c1 >= 1e-3, c2 >= 0);
             * 0 <= tmin < tmax <= 1;
             * full throttle must beat gravity; positive rate bounds within the body-rate domain. */
            ok = ((model->rate_lag >= IMCBF_REAL(0.1)) && (model->rate_lag <= IMCBF_REAL(1000.0)) &&
                  (model->thrust_coeff[1] >= IMCBF_REAL(1.0e-3)) && (model->thrust_coeff[2] >= IMCBF_REAL(0.0)) &&
                  (model->gravity > IMCBF_REAL(0.0)) && (model->gravity < IMCBF_REAL(100.0)) &&
                  (model->throttle_min >= IMCBF_REAL(0.0)) && (model->throttle_max <= IMCBF_REAL(1.0)) &&
                  (model->throttle_min < model->throttle_max) &&
                  (quad_thrust(model, model->throttle_max) > model->gravity) &&
                  (quad_thrust(model, model->throttle_max) < IMCBF_REAL(1000.0)) &&
                  (model->position_limit > IMCBF_REAL(0.0)) && (model->position_limit <= IMCBF_REAL(1.0e6)) &&
                  (model->speed_limit > IMCBF_REAL(0.0)) && (model->speed_limit <= IMCBF_REAL(1000.0)) &&
                  (model->body_rate_limit > IMCBF_REAL(0.0)) && (model->body_rate_limit <= IMCBF_REAL(200.0)))
                     ? 1U : 0U;
        }
        if (ok != 0U) {
            uint32_t i;
            for (i = 0U; i < 3U; i++) {
                ok &= ((model->rate_max[i] > IMCBF_REAL(0.0)) && (model->rate_max[i] <= model->body_rate_limit))
                          ? 1U : 0U;
            }
        }
        err = (ok != 0U) ? IMCBF_OK : IMCBF_ERR_INVALID_MODEL;
    }
    return err;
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
