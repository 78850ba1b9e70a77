/**
 * @file imcbf_pendulum.h
 * @brief The paper's Example 1 (eqs. (11)-(14)): an inverted pendulum for the generic engine.
 *
 * State x = [theta (rad), theta' (rad/s)], input u = angular acceleration (rad/s^2):
 *   theta'' = sin(theta) + u                                   (11)
 *   pi(x)   = -F x, clamped to [-u_max, u_max]                  (12)
 *   h_B(x)  = w_B min( (pi/12)^2 - x1^2, delta^2 - x2^2 )        (13), weighted as for the drone
 *   h(x)    = min( 1 - x1^2, 2 - x2^2 )                          (14)
 * The desired input of the paper's Fig. 4 is the constant 2 rad/s^2.
 */
#ifndef IMCBF_PENDULUM_H
#define IMCBF_PENDULUM_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_generic.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Pendulum parameters (the generic model's ctx points to one of these). */
typedef struct {
    imcbf_real_t gain[2];    /**< F of (12): [rad/s^2 per rad, rad/s^2 per rad/s]. Default [3, 3]. */
    imcbf_real_t u_max;      /**< |u| <= u_max, rad/s^2. Default 4. */
    imcbf_real_t delta;      /**< delta of (13), rad/s. Default 0.1. */
    imcbf_real_t backup_set_weight; /**< w_B, 1: scales h_B (at most delta^2 unweighted) into the
                                         range of h so that lambda can reach 1. Default 50. */
} imcbf_pendulum_params_t;

/**
 * @brief Default parameters.
 * @param[out] params written in full; ignored if NULL.
 */
void imcbf_pendulum_default_params(imcbf_pendulum_params_t *params);

/**
 * @brief Fill a generic model with the pendulum's callbacks and bounds.
 * @param[out] model written in full.
 * @param[in] params kept by pointer as the callbacks' context (must outlive the model).
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_MODEL (non-finite or
 *         non-positive parameters; model untouched).
 */
imcbf_error_t imcbf_pendulum_model(imcbf_generic_model_t *model, imcbf_pendulum_params_t *params);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_PENDULUM_H */
