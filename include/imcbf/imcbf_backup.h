/**
 * @file imcbf_backup.h
 * @brief Backup controller pi(x) (paper eq. (17)) and backup set h_B (eq. (18)).
 *
 * Desired velocity (17), distance form: for every constraint k with distance d_k < delta the
 * drone is pushed *inward* (away from the face, the sign the paper's (17) leaves implicit):
 *   v_d = sum_k push_gain (delta - d_k) n_k,  n_k the unit inward normal,
 * saturated to |v_d| <= push_speed_max. In paper form the same rule acts per axis in m^2
 * units: v_d,i = -push_gain (delta - h_i) sign(p_i - c_i).
 *
 * Tracking: an SE(3) geometric velocity controller after Lee et al. The desired thrust
 * acceleration a_d = -kv (v - v_d) + g e3 has its vertical part a_z kept >= min_vertical_accel,
 * its horizontal part limited to max(a_z, g) tan(tilt_max) (so the tilt from e3 is <= tilt_max
 * unless the vertical loop asks for less than g, i.e. is braking a climb) and its norm to
 * a_T(throttle_max). The body rate rotates
 * the thrust axis b3 = R e3 toward b3_d = a_d / |a_d|: w_world = k_att (b3 x b3_d), saturated
 * to the unit vector beyond 90 degrees of error; w_des = R^T w_world (zero yaw rate), clamped to U.
 * Throttle: a_T^-1(a_d . b3), clamped to U. No trigonometry, every division guarded.
 *
 * Backup set (18), with the push-off velocity included so that S_B is invariant near a face:
 *   h_B = weight (eps - |v - v_d(p)|)    [weight in s, so h_B is in the units of h per m/s]
 */
#ifndef IMCBF_BACKUP_H
#define IMCBF_BACKUP_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_quad.h"
#include "imcbf/imcbf_fence.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Backup controller and backup-set parameters. */
typedef struct {
    imcbf_real_t push_distance;     /**< delta of (17): m (distance form) or m^2 (paper form). Default 1. */
    imcbf_real_t push_gain;         /**< Push-off gain, 1/s. Default 1. Must satisfy
                                         push_gain * push_distance > eps (S_B invariance). */
    imcbf_real_t push_speed_max;    /**< |v_d| <= this, m/s. Default 1. */
    imcbf_real_t velocity_gain;     /**< kv, 1/s. Default 8. */
    imcbf_real_t attitude_gain;     /**< k_att, rad/s per unit of |b3 x b3_d|. Default 18. */
    imcbf_real_t tilt_max;          /**< Tilt limit of a_d from e3 while a_z >= g, rad, in (0, pi/2). Default 85 deg. */
    imcbf_real_t min_vertical_accel; /**< Lower bound on the vertical part of a_d, m/s^2 (> 0). Default 2. */
    imcbf_real_t eps;               /**< eps of (18), m/s. Default 0.1. */
    imcbf_real_t backup_set_weight; /**< Weight of h_B, s (units of h per m/s). Default 50. */
} imcbf_backup_config_t;

/**
 * @brief Fill with the documented defaults (imcbf_defaults.h).
 * @param[out] cfg written in full; ignored if NULL.
 */
void imcbf_backup_default_config(imcbf_backup_config_t *cfg);

/**
 * @brief Check the backup parameters (finite, positive, tilt in (0, pi/2), the S_B condition).
 * @param[in] cfg parameters to check.
 * @param[out] report the first failed check (part IMCBF_PART_BACKUP); may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_BACKUP.
 */
imcbf_error_t imcbf_backup_validate_config(const imcbf_backup_config_t *cfg, imcbf_validation_t *report);

/**
 * @brief Evaluate the backup controller pi(x).
 * @param[in] model validated model.
 * @param[in] fence validated fence.
 * @param[in] cfg validated backup configuration.
 * @param[in] x state (finite, within the model domain).
 * @param[out] u backup input, always inside U.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_INVALID_* (from validation),
 *         IMCBF_ERR_NONFINITE_STATE or IMCBF_ERR_STATE_OUT_OF_RANGE; on any error u is
 *         set to the level-hover input (hover throttle, zero rates) if u is not NULL.
 */
imcbf_error_t imcbf_backup_control(const imcbf_quad_model_t *model, const imcbf_fence_t *fence,
                                   const imcbf_backup_config_t *cfg, const imcbf_quad_state_t *x,
                                   imcbf_quad_input_t *u);

/**
 * @brief Evaluate the backup-set function h_B of (18) (with the push-off velocity).
 * @param[in] fence validated fence (gives the push-off velocity v_d at x->p).
 * @param[in] cfg validated backup configuration (eps, weight, push-off).
 * @param[in] x state (position and velocity are used).
 * @return h_B in the units of h (m or m^2); -1e30 on a NULL argument or a non-finite p or v.
 */
imcbf_real_t imcbf_backup_set_h(const imcbf_fence_t *fence, const imcbf_backup_config_t *cfg,
                                const imcbf_quad_state_t *x);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_BACKUP_H */
