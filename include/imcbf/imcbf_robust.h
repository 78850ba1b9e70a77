/**
 * @file imcbf_robust.h
 * @brief The robust tube: from the uncertainty model of imcbf_settings_t to the margin the
 *        quadrotor filter subtracts from h (proofs/theory.md section 7, "uncertainty model").
 *
 * One function, imcbf_robust_tube_derive, maps every bound of the uncertainty model to the three
 * coefficients of the tube e(t) = e_p + e_v t + d t^2 / 2 (m). The rules, with a_max the model's
 * thrust acceleration at throttle_max, g gravity, w_r the larger roll/pitch rate bound of U,
 * C the model's rate lag, [C_lo, C_hi] the rate-lag range (widened to contain C), dL the latency
 * uncertainty and v_b the speed bound:
 *
 *   e_p = position_uncertainty + v_b dL + (a_max + g) dL^2 / 2          (m)
 *   e_v = velocity_uncertainty + (a_max + g) dL                          (m/s)
 *   theta = attitude_uncertainty                                         (rad, tilt of the thrust axis)
 *         + sqrt(2) w_r dL                                               (latency: attitude and rate lag)
 *         + rate_uncertainty / C_lo                                      (rate error, decays at C)
 *         + sqrt(2) 2 w_r max(1/C_lo - 1/C, 1/C - 1/C_hi)                (rate-lag range)
 *   d   = model_error_accel
 *         + k1 (W + v_push) + k2 (W + v_push)^2                          (drag and wind)
 *         + thrust_uncertainty a_max                                     (thrust curve)
 *         + (1 + thrust_uncertainty) a_max min(theta, 2)                 (tilt of the thrust vector)
 *
 * (k1, k2 the drag bounds, W the wind bound, v_push the backup's push_speed_max). The thrust
 * and tilt terms are a_max times a factor: the open-loop plan may hold full thrust over the whole
 * horizon, so a bound that depends on t alone must take a_max. The attitude
 * error theta is a bound over the whole horizon, not a rate: every source above settles to a
 * constant (the rate-lag state carries it), so it enters d as a constant acceleration error.
 */
#ifndef IMCBF_ROBUST_PUBLIC_H
#define IMCBF_ROBUST_PUBLIC_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_quad.h"
#include "imcbf/imcbf_backup.h"
#include "imcbf/imcbf_settings.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Coefficients of the robust tube, derived from the uncertainty model. All >= 0, finite. */
typedef struct {
    imcbf_real_t position_m;       /**< e_p: position error at the measured state, m. */
    imcbf_real_t velocity_mps;     /**< e_v: velocity error at the measured state, m/s. */
    imcbf_real_t accel_mps2;       /**< d: bound of the acceleration error along the horizon, m/s^2:
                                        accel_const_mps2 + accel_per_thrust a_max. */
    imcbf_real_t accel_const_mps2; /**< The part of d that does not scale with thrust (model error,
                                        drag and wind), m/s^2. */
    imcbf_real_t accel_per_thrust; /**< The part per unit of thrust acceleration a_T (thrust curve and
                                        tilt: f + (1 + f) min(theta, 2)), 1. A tube along a prediction
                                        may use accel_const + accel_per_thrust a_T(throttle(t)). */
    imcbf_real_t attitude_rad;     /**< theta: bound of the thrust-axis tilt error (part of d), rad. */
    imcbf_real_t rate_lag_lo;      /**< C_lo: lower end of the rate-lag range used, 1/s. */
    imcbf_real_t rate_lag_hi;      /**< C_hi: upper end of the rate-lag range used, 1/s. */
    imcbf_real_t speed_bound_mps;  /**< v_b: the speed the latency term is sized for, m/s. */
    /* The tube of the tracked fallback (IMCBF_FALLBACK_TRACK), proofs/theory.md section 7.2. */
    imcbf_real_t attitude_transient_rad;  /**< theta_0: the part of theta present at the measured state
                                               (latency, rate error), which the backup's attitude loop
                                               removes, rad. */
    imcbf_real_t attitude_persistent_rad; /**< theta_p: the part that lasts, rad: the rate-lag range's tilt,
                                               which the commanded rates' changes keep regenerating, plus the
                                               attitude estimate error, a bias that the feedback flies. */
    imcbf_real_t feedback_rate_per_s;     /**< k: the rate at which the tracked fallback removes a velocity
                                               error, 1 / (1/kv + 1/k_att + 1/C), 1/s; 0 for the open-loop
                                               fallback (then the tube is e_p + e_v t + d t^2 / 2). */
    imcbf_real_t track_accel_per_thrust;  /**< The per-thrust acceleration error of the tracked tube:
                                               f + (1 + f) min(theta_p, 2), 1. */
    imcbf_real_t thrust_accel_max_mps2;   /**< a_max, the thrust acceleration at throttle_max, m/s^2. */
    imcbf_real_t latency_bound_s;         /**< dL, the latency uncertainty the position term is sized for, s:
                                               the prediction replaces v_b dL of e_p by
                                               min(|v| + (a_max + g) dL, v_b) dL, |v| the speed of the state
                                               it starts from (the speed over the uncertain latency window). */
    imcbf_real_t accel_bound_mps2;        /**< a_max + g, the bound of |p''|, m/s^2. */
    imcbf_real_t attitude_static_rad;     /**< The part of theta_0 that does not depend on the state: the rate
                                               error's tilt, rate_uncertainty / C_lo, rad. */
    imcbf_real_t rate_bound_radps;        /**< w_r, the larger roll/pitch rate bound of U, rad/s. */
    imcbf_real_t latency_lag_s;           /**< dL - (1 - e^{-C_lo dL}) / C_lo, s: with |w_des| <= w_r the body
                                               rate moves from w_0 by at most (w_r + |w_0|)(1 - e^{-C t}), so
                                               the tilt flown in a window of dL is at most
                                               sqrt(2) (|w_0| dL + (w_r + |w_0|) latency_lag_s). */
    imcbf_real_t attitude_rate_per_s;     /**< k_a = 1 / (1/k_att + 1/C_lo), 1/s. */
    imcbf_real_t thrust_error;            /**< f, the thrust-curve error fraction, 1. */
} imcbf_robust_tube_t;

/**
 * @brief The mapping from the uncertainty model to the tube (the rules in the file comment).
 * @param[in] model validated model (a_max, g, rate bounds, rate lag, speed limit).
 * @param[in] backup validated backup configuration (push_speed_max).
 * @param[in] s validated settings (the uncertainty model).
 * @param[out] tube written in full; all zero on an error.
 * @return IMCBF_OK; IMCBF_ERR_NULL_POINTER; IMCBF_ERR_INVALID_SETTINGS if a result is not finite.
 */
imcbf_error_t imcbf_robust_tube_derive(const imcbf_quad_model_t *model, const imcbf_backup_config_t *backup,
                                       const imcbf_settings_t *s, imcbf_robust_tube_t *tube);

/**
 * @brief Fill the uncertainty-model fields of s with their documented defaults (the other
 *        fields are left as they are). Called by imcbf_default_settings.
 * @param[out] s settings; ignored if NULL.
 */
void imcbf_default_uncertainty(imcbf_settings_t *s);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_ROBUST_PUBLIC_H */
