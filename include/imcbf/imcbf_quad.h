/**
 * @file imcbf_quad.h
 * @brief Quadrotor-with-rate-controller model of the paper, Sec. IV-A, eq. (15).
 *
 * The drone and its flight controller are modelled together: the input is a throttle and
 * a desired body rate that the flight controller tracks with a first-order lag.
 *
 *   p' = v
 *   q' = 1/2 q (x) [0, w]
 *   v' = a_T(throttle) R(q) e3 - g e3
 *   w' = C (w_des - w)
 */
#ifndef IMCBF_QUAD_H
#define IMCBF_QUAD_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_validation.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Quadrotor state x = [p, q, v, w] (13 numbers). */
typedef struct {
    imcbf_real_t p[3]; /**< Position of the body origin in the world frame W, m. */
    imcbf_real_t q[4]; /**< Attitude, unit quaternion body-to-world, scalar first [w, x, y, z]. */
    imcbf_real_t v[3]; /**< Velocity in the world frame W, m/s. */
    imcbf_real_t w[3]; /**< Body angular rate in the body frame B, rad/s. */
} imcbf_quad_state_t;

/** @brief Quadrotor input u = [throttle, w_des] as sent to the flight controller. */
typedef struct {
    imcbf_real_t throttle; /**< Normalised throttle, 1 (0 = idle, 1 = full). */
    imcbf_real_t rate[3];  /**< Desired body rate [roll, pitch, yaw] in the body frame B, rad/s. */
} imcbf_quad_input_t;

/**
 * @brief Model parameters and the admissible input set U (immutable after init).
 *
 * Thrust acceleration: a_T(t) = thrust_coeff[0] + thrust_coeff[1] t + thrust_coeff[2] t^2
 * (m/s^2, t the normalised throttle), which must be increasing on [0, 1]: c1 >= 1e-3, c2 >= 0.
 */
typedef struct {
    imcbf_real_t rate_lag;        /**< C of eq. (15): rate-tracking bandwidth, 1/s, in [0.1, 1000]. Default 50. */
    imcbf_real_t thrust_coeff[3]; /**< a_T polynomial coefficients, m/s^2. Default: the paper's SBUS
                                       fit a_T = 2.7508e-5 s^2 - 4.7314e-3 s, s = 172 + 1639 t,
                                       re-expressed in t (hover near t = 0.315, 8.3 g at t = 1). */
    imcbf_real_t gravity;         /**< g, m/s^2. Default 9.81. */
    imcbf_real_t throttle_min;    /**< Lower bound of throttle in U, 1. Default 0. */
    imcbf_real_t throttle_max;    /**< Upper bound of throttle in U, 1. Default 1. */
    imcbf_real_t rate_max[3];     /**< |w_des_i| <= rate_max[i] in U, rad/s. Default 10 (roll, pitch), 6 (yaw). */
    imcbf_real_t position_limit;  /**< Domain: |p_i| <= this, m. Default 10000. */
    imcbf_real_t speed_limit;     /**< Domain: |v| <= this, m/s. Default 100 (360 km/h). */
    imcbf_real_t body_rate_limit; /**< Domain: |w_i| <= this, rad/s. Default 40. */
} imcbf_quad_model_t;

/**
 * @brief Fill a model with the documented defaults.
 * @param[out] model written in full; ignored if NULL.
 */
void imcbf_quad_default_model(imcbf_quad_model_t *model);

/**
 * @brief Check every model parameter for finiteness and range.
 * @param[in] model parameters to check.
 * @param[out] report the first failed check (part IMCBF_PART_MODEL); may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_MODEL.
 */
imcbf_error_t imcbf_quad_validate_model(const imcbf_quad_model_t *model, imcbf_validation_t *report);

/**
 * @brief Thrust acceleration a_T(throttle) along the body z axis.
 * @param[in] model validated model.
 * @param[in] throttle normalised throttle, clamped to [throttle_min, throttle_max].
 * @return thrust acceleration, m/s^2 (0 if model is NULL).
 */
imcbf_real_t imcbf_quad_thrust_accel(const imcbf_quad_model_t *model, imcbf_real_t throttle);

/**
 * @brief Time derivative of the state, eq. (15) and Sec. IV-A.
 *
 * The input is used as given (not clamped) so that test plants can apply anything; the
 * filter itself only ever produces inputs inside U.
 * @param[in] model validated model.
 * @param[in] x state (quaternion need not be exactly unit; it is used as given).
 * @param[in] u input.
 * @param[out] xdot derivative: p' in m/s, q' in 1/s, v' in m/s^2 (world), w' in rad/s^2 (body).
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER (xdot untouched then).
 */
imcbf_error_t imcbf_quad_derivative(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x,
                                    const imcbf_quad_input_t *u, imcbf_quad_state_t *xdot);

/*@ predicate imcbf_quad_state_finite(imcbf_quad_state_t *x) =
      \is_finite(x->p[0]) && \is_finite(x->p[1]) && \is_finite(x->p[2]) &&
      \is_finite(x->q[0]) && \is_finite(x->q[1]) && \is_finite(x->q[2]) && \is_finite(x->q[3]) &&
      \is_finite(x->v[0]) && \is_finite(x->v[1]) && \is_finite(x->v[2]) &&
      \is_finite(x->w[0]) && \is_finite(x->w[1]) && \is_finite(x->w[2]);
    predicate imcbf_quad_state_in_box(imcbf_quad_model_t *m, imcbf_quad_state_t *x) =
      -m->position_limit <= x->p[0] <= m->position_limit && -m->position_limit <= x->p[1] <= m->position_limit &&
      -m->position_limit <= x->p[2] <= m->position_limit && -1.125 <= x->q[0] <= 1.125 &&
      -1.125 <= x->q[1] <= 1.125 && -1.125 <= x->q[2] <= 1.125 &&
      -1.125 <= x->q[3] <= 1.125 && -m->speed_limit <= x->v[0] <= m->speed_limit &&
      -m->speed_limit <= x->v[1] <= m->speed_limit && -m->speed_limit <= x->v[2] <= m->speed_limit &&
      -m->body_rate_limit <= x->w[0] <= m->body_rate_limit && -m->body_rate_limit <= x->w[1] <= m->body_rate_limit &&
      -m->body_rate_limit <= x->w[2] <= m->body_rate_limit;
*/

/** @brief Bound of each quaternion component of an admitted state (implied by | |q| - 1 | <= 0.1). */
#define IMCBF_QUAD_Q_COMPONENT_MAX IMCBF_REAL(1.125)

/**
 * @brief Check a state against the documented domain of the model.
 *
 * The state is classified by the bits of its values before any of them is read as a real: any
 * bit pattern (signalling NaNs included) is checked without a floating-point exception.
 * Contract: WP (proofs/eva/run_eva.sh, after Eva): a state admitted is finite (float model) and
 * each of its components within its limit (IMCBF_QUAD_Q_COMPONENT_MAX for the quaternion; real
 * model, which is exact for comparisons of finite values).
 * @param[in] model validated model.
 * @param[in] x state to check.
 * @return IMCBF_OK; IMCBF_ERR_NONFINITE_STATE if any entry is NaN or Inf;
 *         IMCBF_ERR_STATE_OUT_OF_RANGE if | |q| - 1 | > 0.1 or a limit of the model is exceeded;
 *         IMCBF_ERR_NULL_POINTER.
 */
/*@ requires valid: model == \null || \valid_read(model);
    requires valid_state: x == \null || \valid_read(x);
    assigns \nothing;
    ensures admitted_finite: \result == IMCBF_OK ==> (x != \null && imcbf_quad_state_finite(x));
    ensures admitted_in_box: \result == IMCBF_OK ==>
                               (x != \null && model != \null && imcbf_quad_state_in_box(model, x)); */
imcbf_error_t imcbf_quad_validate_state(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x);

/** @brief Longest duration imcbf_quad_predict_held accepts, s. */
#define IMCBF_QUAD_HOLD_MAX_S IMCBF_REAL(0.1)
/** @brief Longest RK4 sub-step of imcbf_quad_predict_held, s (the duration is split into equal
 *  sub-steps; one per input of a 400 Hz history). RK4's error over one 2.5 ms step of the default
 *  model (rate lag 50 1/s, C dt = 0.125) is of the order of (C dt)^5 / 120 of the step's change. */
#define IMCBF_QUAD_HOLD_MAX_SUBSTEP_S IMCBF_REAL(0.0025)

/**
 * @brief State after holding u for a duration on the library's model (RK4, equal sub-steps of at
 *        most IMCBF_QUAD_HOLD_MAX_SUBSTEP_S, or up to 0.01 % longer when the duration is a hair
 *        above a whole number of them; quaternion renormalised). Used by the latency
 *        compensation (imcbf_latency.h) and the monitor (imcbf_monitor.h).
 * @param[in] model validated model.
 * @param[in] x start state (finite).
 * @param[in] u input held (used as given).
 * @param[in] duration_s in [0, IMCBF_QUAD_HOLD_MAX_S].
 * @param[out] x_out state at the end; x when the call fails; may be x itself.
 * @return IMCBF_OK; IMCBF_ERR_NULL_POINTER; IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (duration).
 */
imcbf_error_t imcbf_quad_predict_held(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x,
                                      const imcbf_quad_input_t *u, imcbf_real_t duration_s,
                                      imcbf_quad_state_t *x_out);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_QUAD_H */
