/**
 * @file imcbf_monitor.h
 * @brief Online model monitor: compares the state predicted one control period ahead (from the
 *        state given to the filter and the input applied) with the next state given to the
 *        filter, and flags when the error exceeds what the robust margins assume.
 *
 * Every bound of the uncertainty model of imcbf_settings_t is checked against a residual the
 * monitor can measure. With (e_p, e_v, d, theta, C_lo, C_hi, v_b) the tube of
 * imcbf_robust_tube_derive (imcbf_robust.h), dt the control period, w_r the roll/pitch rate bound
 * of U and dL the latency uncertainty (both states carry their own error, hence the factors 2):
 *
 *   POSITION      |p - p_pred|  > 2 e_p + e_v dt + d dt^2 / 2 + IMCBF_MONITOR_POSITION_TOL_M
 *   VELOCITY      |v - v_pred|  > 2 e_v + d dt + IMCBF_MONITOR_VELOCITY_TOL_MPS
 *   ACCELERATION  |a_res|       > d + 2 sqrt(2) e_v / tau + IMCBF_MONITOR_ACCEL_TOL_MPS2, a_res the
 *                 low-passed (v - v_pred) / dt (time constant tau = IMCBF_MONITOR_TIME_CONSTANT_S;
 *                 the measurement noise telescopes in the sum): drag, wind, thrust and tilt together
 *   THRUST        |a_res . b3|  > f a_T_avg + d_aero + model_error_accel + a_max theta^2 / 2
 *                 + 2 sqrt(2) e_v / tau + IMCBF_MONITOR_ACCEL_TOL_MPS2 (b3 the body z axis, a_T_avg
 *                 the low-passed a_T of the applied throttle): the thrust-curve error f
 *   ATTITUDE      |b3 - b3_pred| > 2 (attitude_uncertainty + sqrt(2) w_r dL)
 *                 + 2 (rate_uncertainty + 2 w_r (C_hi - C_lo)) dt + IMCBF_MONITOR_ATTITUDE_TOL_RAD
 *   RATE          |w - w_pred|  > 2 (rate_uncertainty + 2 C_hi w_r dL) + 2 w_r (C_hi - C_lo) dt
 *                 + IMCBF_MONITOR_RATE_TOL_RADPS
 *   RATE_LAG      the rate lag fitted to the rate residuals (least squares of (w - w_pred) against
 *                 (w_des - w) dt, low-passed) lies outside [C_lo, C_hi] by more than
 *                 IMCBF_MONITOR_RATE_LAG_TOL (relative), once the fit has enough excitation
 *   SPEED         |v| > v_b (the speed the latency term is sized for)
 *   LATENCY       imcbf_monitor_latency: a measured latency outside latency_s +- latency_uncertainty_s
 *
 * The acceleration bound is isotropic: drag that opposes the motion (and so only helps braking)
 * is flagged at speed like any other mismatch.
 *
 * The prediction uses the applied input (the candidate, the certified plan's input or the backup,
 * whichever the filter put out), so it is independent of the filter's internals.
 */
#ifndef IMCBF_MONITOR_H
#define IMCBF_MONITOR_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_quad.h"
#include "imcbf/imcbf_settings.h"
#include "imcbf/imcbf_filter.h"
#include "imcbf/imcbf_robust.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Tolerance added to the one-period position bound (integration, rounding), m. */
#define IMCBF_MONITOR_POSITION_TOL_M IMCBF_REAL(0.001)
/** @brief Tolerance added to the one-period velocity bound, m/s. */
#define IMCBF_MONITOR_VELOCITY_TOL_MPS IMCBF_REAL(0.01)
/** @brief Tolerance added to the acceleration bound, m/s^2. */
#define IMCBF_MONITOR_ACCEL_TOL_MPS2 IMCBF_REAL(0.1)
/** @brief Tolerance added to the one-period tilt bound, rad. */
#define IMCBF_MONITOR_ATTITUDE_TOL_RAD IMCBF_REAL(0.001)
/** @brief Tolerance added to the one-period body-rate bound, rad/s. */
#define IMCBF_MONITOR_RATE_TOL_RADPS IMCBF_REAL(0.01)
/** @brief Relative tolerance of the fitted rate lag against [C_lo, C_hi], 1. */
#define IMCBF_MONITOR_RATE_LAG_TOL IMCBF_REAL(0.2)
/** @brief Excitation the rate-lag fit needs before it can flag: low-passed |(w_des - w) dt|^2, rad^2. */
#define IMCBF_MONITOR_RATE_LAG_EXCITATION IMCBF_REAL(1.0e-6)
/** @brief Time constant of the running (exponential) averages, s. */
#define IMCBF_MONITOR_TIME_CONSTANT_S IMCBF_REAL(0.25)

/** @brief Flag of imcbf_monitor_t.flags: this period's position residual exceeds its bound. */
#define IMCBF_MONITOR_POSITION (1U)
/** @brief Flag of imcbf_monitor_t.flags: this period's velocity residual exceeds its bound. */
#define IMCBF_MONITOR_VELOCITY (2U)
/** @brief Flag of imcbf_monitor_t.flags: the averaged unmodelled acceleration exceeds its bound. */
#define IMCBF_MONITOR_ACCELERATION (4U)
/** @brief Flag: its component along the body z axis exceeds the thrust-curve bound. */
#define IMCBF_MONITOR_THRUST (8U)
/** @brief Flag: this period's tilt residual exceeds its bound. */
#define IMCBF_MONITOR_ATTITUDE (16U)
/** @brief Flag: this period's body-rate residual exceeds its bound. */
#define IMCBF_MONITOR_RATE (32U)
/** @brief Flag: the fitted rate lag is outside the rate-lag range. */
#define IMCBF_MONITOR_RATE_LAG (64U)
/** @brief Flag: the speed exceeds the speed bound of the latency term. */
#define IMCBF_MONITOR_SPEED (128U)
/** @brief Flag (imcbf_monitor_latency): a measured latency is outside its bounds. */
#define IMCBF_MONITOR_LATENCY (256U)

/** @brief Caller-owned monitor state and its running figures (read them after each update). */
typedef struct {
    imcbf_quad_model_t model;      /**< The filter's model. */
    imcbf_real_t period_s;         /**< Control period, s. */
    imcbf_real_t position_bound_m; /**< One-period position bound (formula above), m. */
    imcbf_real_t velocity_bound_mps; /**< One-period velocity bound, m/s. */
    imcbf_real_t accel_bound_mps2; /**< Bound of the averaged acceleration residual, m/s^2. */
    imcbf_real_t thrust_bound_mps2; /**< Bound of the averaged residual along the body z axis, m/s^2,
                                         without its thrust part thrust_fraction thrust_avg_mps2. */
    imcbf_real_t thrust_fraction;  /**< The thrust-curve bound f, 1. */
    imcbf_real_t attitude_bound_rad; /**< One-period tilt bound (chord of the body z axes), 1. */
    imcbf_real_t rate_bound_radps; /**< One-period body-rate bound, rad/s. */
    imcbf_real_t latency_s;        /**< Nominal latency, s. */
    imcbf_real_t latency_uncertainty_s; /**< Its bound, s. */
    imcbf_robust_tube_t tube;      /**< The tube the bounds come from. */
    imcbf_real_t alpha;            /**< Weight of a new sample in the averages, period / tau. */
    imcbf_quad_state_t predicted;  /**< Prediction for the next update. */
    uint32_t has_prediction;       /**< 1 if predicted is valid. */
    imcbf_real_t position_error_m;      /**< |p - p_pred| of the last update, m. */
    imcbf_real_t velocity_error_mps;    /**< |v - v_pred| of the last update, m/s. */
    imcbf_real_t position_error_max_m;  /**< Running maximum, m. */
    imcbf_real_t velocity_error_max_mps; /**< Running maximum, m/s. */
    imcbf_real_t position_error_avg_m;  /**< Exponential average, m. */
    imcbf_real_t velocity_error_avg_mps; /**< Exponential average, m/s. */
    imcbf_real_t accel_residual[3];     /**< Exponential average of (v - v_pred) / dt, world, m/s^2. */
    imcbf_real_t accel_residual_mps2;   /**< Its norm, m/s^2. */
    imcbf_real_t thrust_residual_mps2;  /**< Exponential average of (v - v_pred) / dt . b3, m/s^2. */
    imcbf_real_t thrust_avg_mps2;       /**< Exponential average of the applied a_T, m/s^2. */
    imcbf_real_t thrust_pred_mps2;      /**< a_T of the pending prediction's input, m/s^2. */
    imcbf_real_t attitude_error_rad;    /**< |b3 - b3_pred| of the last update (tilt chord), 1. */
    imcbf_real_t rate_error_radps;      /**< |w - w_pred| of the last update, rad/s. */
    imcbf_real_t lag_num;               /**< Rate-lag fit: average of (w - w_pred) . (w_des - w) dt, rad^2/s. */
    imcbf_real_t lag_den;               /**< Rate-lag fit: average of |(w_des - w) dt|^2, rad^2. */
    imcbf_real_t rate_lag_fit;          /**< Fitted rate lag C + lag_num / lag_den, 1/s (the model's C
                                             until the fit has IMCBF_MONITOR_RATE_LAG_EXCITATION). */
    imcbf_real_t lag_sensitivity_s;     /**< dt exp(-C dt): rate residual per unit of rate-lag error, s. */
    imcbf_real_t lag_drive[3];          /**< (w_des - w) dt of the pending prediction, rad. */
    imcbf_real_t b3_pred[3];            /**< Body z axis of the pending prediction, world, 1. */
    uint32_t comparisons;          /**< Updates that compared a prediction. */
    uint32_t exceedances;          /**< Of those, how many raised a flag. */
    uint32_t flags;                /**< IMCBF_MONITOR_* bits of the last update; 0 = within the bounds. */
    uint32_t magic;                /**< Set by a successful init. */
} imcbf_monitor_t;

/**
 * @brief Check a configuration for the monitor (the check imcbf_monitor_init runs):
 *        imcbf_validate_config, and a control period of at most IMCBF_LATENCY_MAX_DELAY_S.
 * @param[in] cfg configuration the filter was initialised with.
 * @param[out] report the first failed check; may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or the error of the failed check.
 */
imcbf_error_t imcbf_monitor_validate_config(const imcbf_config_t *cfg, imcbf_validation_t *report);

/**
 * @brief Initialise from the filter's configuration (model, control period and the tube of its
 *        uncertainty model).
 * @param[out] mon caller-owned monitor.
 * @param[in] cfg configuration the filter was initialised with.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, or the error of imcbf_monitor_validate_config.
 */
imcbf_error_t imcbf_monitor_init(imcbf_monitor_t *mon, const imcbf_config_t *cfg);

/**
 * @brief One update per control period, after the filter step.
 * @param[in,out] mon initialised monitor.
 * @param[in] x the state given to the filter this period.
 * @param[in] applied the input the filter put out this period.
 * @return IMCBF_OK; IMCBF_ERR_NULL_POINTER; IMCBF_ERR_NOT_INITIALISED; the error of
 *         imcbf_quad_validate_state for x or IMCBF_ERR_NONFINITE_INPUT for applied (then nothing is
 *         compared, the pending prediction is dropped and flags = 0).
 */
imcbf_error_t imcbf_monitor_update(imcbf_monitor_t *mon, const imcbf_quad_state_t *x,
                                   const imcbf_quad_input_t *applied);

/**
 * @brief Check a measured latency of the state given to the filter (for example the age of the
 *        navigation solution from its timestamp) against latency_s +- latency_uncertainty_s.
 *        Call after imcbf_monitor_update: raises IMCBF_MONITOR_LATENCY in flags (and counts an
 *        exceedance if no other flag of this update did).
 * @param[in,out] mon initialised monitor.
 * @param[in] measured_latency_s measured latency, s; non-finite is flagged.
 * @return IMCBF_OK; IMCBF_ERR_NULL_POINTER; IMCBF_ERR_NOT_INITIALISED.
 */
imcbf_error_t imcbf_monitor_latency(imcbf_monitor_t *mon, imcbf_real_t measured_latency_s);

/**
 * @brief The robust margin the quadrotor filter subtracts from h at time t after the measured
 *        state, on top of integration_margin (distance form: e_p + e_v t + d t^2 / 2, m;
 *        paper box form: 2 r e + e^2), with the tube of imcbf_robust_tube_derive.
 * @param[in] cfg validated configuration.
 * @param[in] t_s time, s, >= 0 (a negative or non-finite t gives the margin at 0; t is capped at 1e6 s).
 * @return margin in units of h; 0 if cfg is NULL or its tube cannot be derived.
 */
imcbf_real_t imcbf_robust_margin(const imcbf_config_t *cfg, imcbf_real_t t_s);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_MONITOR_H */
