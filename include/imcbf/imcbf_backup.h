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
 * Slide (beyond the paper, whose backup brakes every component of the velocity): the desired
 * velocity of a backup flow is v_d = v_push(p) + v_s(t), with v_s a horizontal slide velocity
 * fixed by the state where the flow starts and ramped to zero by slide_time. At the start the
 * faces are ranked by their room after an immediate stop, r_k = d_k - c_k^2 / (2 slide_decel)
 * (d_k the distance in m, c_k >= 0 the horizontal speed toward the face). The normal velocity
 * (toward or away) of every face within push_distance of the smallest room r_min is removed
 * from the horizontal velocity (with a weight falling linearly to 0 at push_distance more room,
 * so that v_s is continuous in the state); what is left (the velocity along the binding faces,
 * the distance form reading push_distance in m and the paper form its value in m) is v_s(0),
 * scaled so that every component reaches zero by slide_time at slide_decel. v_s is held for a
 * coast time, then every component ramps to zero at slide_decel. The coast ends by
 * slide_time - max_i |v_s,i| / slide_decel, and early enough that no other face is brought
 * closer than r_min by the slide (first order, from the start state). A drone held at one face
 * therefore keeps its velocity along the face in the backup, and the blend keeps the pilot's
 * slide; another face ahead or the horizon's end brakes it. slide_decel = 0 gives the paper's
 * backup (v_s = 0). The flow is still the flow of one autonomous system, the state augmented
 * with (v_s, coast time), and the certified plan stores the augmented start. The paper mode
 * (IMCBF_MODE_PAPER) applies a fresh pi(x_k) every step, which restarts the slide, so its
 * continuous-time argument needs slide_decel = 0.
 *
 * Backup set (18), with the push-off velocity included so that S_B is invariant near a face:
 *   h_B = weight (eps - |v - v_d(p)|)    [weight in s, so h_B is in the units of h per m/s;
 *   v_d without the slide, which is zero by slide_time < the horizon]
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
    imcbf_real_t slide_decel;       /**< Ramp-down rate of each slide component and the deceleration of
                                         the faces' room estimate, m/s^2; 0 disables the slide (the
                                         paper's backup). Default 30. */
    imcbf_real_t slide_time;        /**< The slide is zero by this time after a backup flow starts, s.
                                         Keep it below the horizon by the velocity loop's settling time
                                         (about 0.8 s with the defaults): a flow still sliding at the
                                         horizon's end fails h_B, which is safe but holds the pilot
                                         back. Default 1. */
} imcbf_backup_config_t;

/**
 * @brief The slide part of a backup flow's desired velocity (see the file comment): the part of
 *        the backup's state that is not the drone's.
 */
typedef struct {
    imcbf_real_t velocity_mps[2]; /**< Slide velocity v_s now, world x and y, m/s. */
    imcbf_real_t coast_s;         /**< Time before the ramp to zero starts, s, >= 0. */
} imcbf_backup_slide_t;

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
 * @brief The slide of a backup flow that starts at x.
 * @param[in] fence validated fence.
 * @param[in] cfg validated backup configuration.
 * @param[in] x state where the flow starts (finite position and velocity).
 * @param[out] slide written in full (zero slide on any error) if not NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_INVALID_FENCE, IMCBF_ERR_INVALID_BACKUP or
 *         IMCBF_ERR_NONFINITE_STATE.
 */
imcbf_error_t imcbf_backup_slide_start(const imcbf_fence_t *fence, const imcbf_backup_config_t *cfg,
                                       const imcbf_quad_state_t *x, imcbf_backup_slide_t *slide);

/**
 * @brief Advance a slide by dt_s along its flow (coast, then every component ramps to zero).
 * @param[in] cfg validated backup configuration.
 * @param[in] dt_s time step, s, finite and in [0, 10].
 * @param[in,out] slide a slide from imcbf_backup_slide_start or this function.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_INVALID_BACKUP or
 *         IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (slide unchanged on any error).
 */
imcbf_error_t imcbf_backup_slide_advance(const imcbf_backup_config_t *cfg, imcbf_real_t dt_s,
                                         imcbf_backup_slide_t *slide);

/**
 * @brief Evaluate the backup controller along a flow: pi(x) with the desired velocity
 *        v_push(p) + the slide's velocity (the input the prediction holds at that point).
 * @param[in] model validated model.
 * @param[in] fence validated fence.
 * @param[in] cfg validated backup configuration.
 * @param[in] x state (finite, within the model domain).
 * @param[in] slide the flow's slide at this point (finite).
 * @param[out] u backup input, always inside U.
 * @return as imcbf_backup_control; a non-finite slide gives IMCBF_ERR_ARGUMENT_OUT_OF_RANGE and
 *         the level-hover input.
 */
imcbf_error_t imcbf_backup_control_slide(const imcbf_quad_model_t *model, const imcbf_fence_t *fence,
                                         const imcbf_backup_config_t *cfg, const imcbf_quad_state_t *x,
                                         const imcbf_backup_slide_t *slide, imcbf_quad_input_t *u);

/**
 * @brief Evaluate the backup controller pi(x) at the start of a backup flow (the slide of
 *        imcbf_backup_slide_start at x).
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
