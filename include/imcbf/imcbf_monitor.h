/**
 * @file imcbf_monitor.h
 * @brief Online model monitor: compares the state predicted one control period ahead (from the
 *        state given to the filter and the input applied) with the next state given to the
 *        filter, and flags when the error exceeds what the robust margins assume.
 *
 * The margins of imcbf_settings_t (proofs/theory.md section 7) assume that the state
 * given to the filter is within e_p (m) and e_v (m/s) of the plant's, and that the plant differs
 * from the model by an acceleration of at most d_max (m/s^2). Over one period dt those give
 *
 *   position residual  <= 2 e_p + e_v dt + d_max dt^2 / 2 + IMCBF_MONITOR_POSITION_TOL_M
 *   velocity residual  <= 2 e_v + d_max dt + IMCBF_MONITOR_VELOCITY_TOL_MPS
 *
 * (both states carry their own estimation error). The measurement noise hides d_max in a single
 * period, so the monitor also low-passes the velocity residual divided by dt (an estimate of the
 * unmodelled acceleration; the noise telescopes in the sum) with time constant
 * IMCBF_MONITOR_TIME_CONSTANT_S, and flags when its norm exceeds
 * d_max + 2 sqrt(2) e_v / tau + IMCBF_MONITOR_ACCEL_TOL_MPS2. The bound is isotropic: drag that
 * opposes the motion (and so only helps braking) is flagged at speed like any other mismatch.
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

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Tolerance added to the one-period position bound (integration, rounding), m. */
#define IMCBF_MONITOR_POSITION_TOL_M IMCBF_REAL(0.001)
/** @brief Tolerance added to the one-period velocity bound, m/s. */
#define IMCBF_MONITOR_VELOCITY_TOL_MPS IMCBF_REAL(0.01)
/** @brief Tolerance added to the acceleration bound, m/s^2. */
#define IMCBF_MONITOR_ACCEL_TOL_MPS2 IMCBF_REAL(0.1)
/** @brief Time constant of the running (exponential) averages, s. */
#define IMCBF_MONITOR_TIME_CONSTANT_S IMCBF_REAL(0.25)

/** @brief Flag of imcbf_monitor_t.flags: this period's position residual exceeds its bound. */
#define IMCBF_MONITOR_POSITION (1U)
/** @brief Flag of imcbf_monitor_t.flags: this period's velocity residual exceeds its bound. */
#define IMCBF_MONITOR_VELOCITY (2U)
/** @brief Flag of imcbf_monitor_t.flags: the averaged unmodelled acceleration exceeds its bound. */
#define IMCBF_MONITOR_ACCELERATION (4U)

/** @brief Caller-owned monitor state and its running figures (read them after each update). */
typedef struct {
    imcbf_quad_model_t model;      /**< The filter's model. */
    imcbf_real_t period_s;         /**< Control period, s. */
    imcbf_real_t position_bound_m; /**< One-period position bound (formula above), m. */
    imcbf_real_t velocity_bound_mps; /**< One-period velocity bound, m/s. */
    imcbf_real_t accel_bound_mps2; /**< Bound of the averaged acceleration residual, m/s^2. */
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
 * @brief Initialise from the filter's configuration (model, control period and the robust
 *        margins e_p, e_v, d_max of its settings).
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
 * @brief The robust margin the quadrotor filter subtracts from h at time t after the measured
 *        state, on top of integration_margin (distance form: e_p + e_v t + d_max t^2 / 2, m;
 *        paper box form: 2 r e + e^2).
 * @param[in] s validated settings.
 * @param[in] fence validated fence.
 * @param[in] t_s time, s, >= 0 (a negative or non-finite t gives the margin at 0; t is capped at 1e6 s).
 * @return margin in units of h; 0 if s or fence is NULL.
 */
imcbf_real_t imcbf_robust_margin(const imcbf_settings_t *s, const imcbf_fence_t *fence, imcbf_real_t t_s);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_MONITOR_H */
