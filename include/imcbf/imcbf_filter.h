/**
 * @file imcbf_filter.h
 * @brief The quadrotor geofence safety filter: ImCBF (7) by forward simulation of the backup
 *        controller, blended with the pilot's input by the regulation function (9), (10), (19).
 *
 * Typical use at 400 Hz (see README.md):
 * @code
 *   static imcbf_filter_t filter;
 *   static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
 *   imcbf_config_t cfg;
 *   imcbf_default_config(&cfg);   // the default airframe: 25 ms of latency, drag, estimator errors
 *   if (imcbf_filter_init(&filter, &cfg, plan, sizeof plan / sizeof plan[0]) != IMCBF_OK) { ... }
 *   each control period: imcbf_filter_step_timed(&filter, &state, t_state_us, t_now_us, &pilot, &out, &diag);
 * @endcode
 */
#ifndef IMCBF_FILTER_H
#define IMCBF_FILTER_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_quad.h"
#include "imcbf/imcbf_fence.h"
#include "imcbf/imcbf_backup.h"
#include "imcbf/imcbf_settings.h"
#include "imcbf/imcbf_robust.h"
#include "imcbf/imcbf_latency.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Everything that parameterises the quadrotor filter (immutable after init). */
typedef struct {
    imcbf_quad_model_t model;      /**< Model and input bounds U. */
    imcbf_fence_t fence;           /**< Safe set S. */
    imcbf_backup_config_t backup;  /**< Backup controller pi and backup set S_B. */
    imcbf_settings_t settings;     /**< Horizon, integrator, modes, regulation. */
} imcbf_config_t;

/**
 * @brief Constants of one integrator step of length dt, precomputed at init so that the
 *        prediction loop has no exp() (private to the library).
 */
typedef struct {
    imcbf_real_t dt;         /**< Step length, s. */
    imcbf_real_t decay;      /**< exp(-C dt), 1. */
    imcbf_real_t span_short; /**< Length of the first and last rotation span, tau_1 dt (tau_1 = (5 - sqrt 5) / 10), s. */
    imcbf_real_t span_mid;   /**< Length of the middle rotation span, (tau_2 - tau_1) dt = dt / sqrt 5, s. */
    imcbf_real_t lag_span[3];    /**< Per span k: e^{-C t_k} (1 - e^{-C h_k}) / C, t_k its start, h_k its length, s. */
    imcbf_real_t magnus_span[3]; /**< Per span k: e^{-C t_k} [(2 - (2 + C h_k) e^{-C h_k}) / C^2 - h_k / C] / 2, s^2. */
    imcbf_real_t dip;        /**< Between-samples margin accel_bound dt^2 / 8, m (distance form). */
    imcbf_real_t tube_rho;   /**< Robust tube over dt: e^{-k dt} (k the tube's feedback rate), 1. */
    imcbf_real_t tube_g1;    /**< Robust tube over dt: (1 - e^{-k dt}) / k (dt when k = 0), s. */
    imcbf_real_t tube_g2;    /**< Robust tube over dt: (dt - g1) / k (dt^2 / 2 when k = 0), s^2. */
    imcbf_real_t tube_tilt_decay; /**< Robust tube over dt: e^{-k_a dt}, the decay of the transient tilt, 1. */
} imcbf_step_coeffs_t;

/** @brief Entries of the filter's own history of the inputs it put out (imcbf_filter_step_timed):
 *  41 = IMCBF_LATENCY_MAX_DELAY_S (0.1 s) at the default 400 Hz control period, plus the input
 *  that was in effect when the oldest state the filter accepts was measured. */
#define IMCBF_FILTER_HISTORY_LEN (41U)

/** @brief The inputs the filter put out through imcbf_filter_step_timed, with their times (ring;
 *  private to the library). */
typedef struct {
    imcbf_quad_input_t input[IMCBF_FILTER_HISTORY_LEN]; /**< Private: outputs, oldest overwritten first. */
    uint32_t time_us[IMCBF_FILTER_HISTORY_LEN];         /**< Private: the time of each output, us (caller's clock). */
    uint32_t head;  /**< Private: index the next output is written to. */
    uint32_t count; /**< Private: entries held, 0..IMCBF_FILTER_HISTORY_LEN. */
    uint32_t max_age_us; /**< Private: the oldest state accepted, us (latency_s + latency_uncertainty_s, capped). */
} imcbf_input_history_t;

/**
 * @brief Filter instance. Caller-allocated; all members are private to the library.
 */
typedef struct {
    imcbf_core_t core;              /**< Private: the step's state (plan, lambda_next, last output). */
    imcbf_config_t cfg;             /**< Private: copy of the validated configuration. */
    imcbf_step_coeffs_t coeff_step; /**< Private: constants of one integrator step (step_dt). */
    imcbf_step_coeffs_t coeff_fine; /**< Private: constants of one fine integrator step (fine_step_dt). */
    imcbf_step_coeffs_t coeff_ctrl; /**< Private: constants of one control period (certified mode). */
    imcbf_real_t accel_bound;       /**< Private: a_T(throttle_max) + g, bound on |p''|, m/s^2. */
    imcbf_real_t tan_tilt;          /**< Private: tan(tilt_max). */
    imcbf_real_t hover_throttle;    /**< Private: a_T^-1(g). */
    imcbf_robust_tube_t robust;     /**< Private: the robust tube derived from the settings' uncertainty model. */
    imcbf_input_history_t sent;     /**< Private: the outputs of imcbf_filter_step_timed, for its latency compensation. */
} imcbf_filter_t;

/**
 * @brief Fill the whole configuration with the safe default: the configuration that
 *        imcbf_airframe_config derives from imcbf_default_airframe (imcbf_airframe.h). It declares
 *        the paper's racing drone as flown: a navigation latency of 25 ms known to within one
 *        control period (settings.latency_s, settings.latency_uncertainty_s; compensate it with
 *        imcbf_filter_step_timed), the truth plant's drag, wind, thrust-curve and rate-lag errors
 *        and estimator errors, and the robust tube derived from them. The fence is the default
 *        box (imcbf_fence_default): set the field's fence afterwards. For the filter without
 *        any of these margins, on a drone that is exactly the model, see imcbf_exact_model_config.
 * @param[out] cfg written in full; ignored if NULL.
 */
void imcbf_default_config(imcbf_config_t *cfg);

/**
 * @brief Fill the whole configuration with the exact-model settings: the model, fence, backup
 *        and settings defaults of each part (imcbf_quad_default_model, imcbf_fence_default,
 *        imcbf_backup_default_config, imcbf_default_settings): no latency, no drag, no
 *        estimator error, thrust curve and rate lag exact. The paper's guarantee holds for a
 *        drone that is the model; a real drone needs the margins of imcbf_default_config.
 * @param[out] cfg written in full; ignored if NULL.
 */
void imcbf_exact_model_config(imcbf_config_t *cfg);

/**
 * @brief Validate every part of a configuration (model, fence, backup, settings, in that
 *        order), then the rules that tie them together, in this order:
 *        - body_rate_limit times the longer of step_dt and fine_step_dt must not exceed 2 rad
 *          (the range of the rotation series used by the prediction): IMCBF_ERR_INVALID_SETTINGS;
 *        - every position the fence allows lies in the model's domain, |p_i| <= position_limit
 *          (so a fence reaching outside it, or bounded by cylinders or a floor only, is refused):
 *          IMCBF_ERR_FENCE_OUTSIDE_DOMAIN;
 *        - the fence holds the backup set: some position is at least the stopping margin from
 *          every constraint, the least h at which a drone hovering at rest is certified
 *          (integration_margin + the between-samples margin of the last step at rest + the
 *          robust tube at the end of the horizon; docs/user-guide.md, "Configurations that
 *          cannot work"): IMCBF_ERR_FENCE_TOO_SMALL.
 *
 * imcbf_filter_init runs this check: after a failed init, call it with a report to learn
 * which field failed.
 * @param[in] cfg configuration to check.
 * @param[out] report the first failed check; may be NULL.
 * @return IMCBF_OK or the first failing check's error code.
 */
imcbf_error_t imcbf_validate_config(const imcbf_config_t *cfg, imcbf_validation_t *report);

/**
 * @brief Every check of imcbf_filter_init on its configuration and buffer length: those of
 *        imcbf_validate_config, then the length, reported as part IMCBF_PART_INIT, field
 *        "plan_buffer_len", IMCBF_RULE_TOO_SHORT, value the length given and limit_lo the length
 *        needed, IMCBF_PLAN_BUFFER_LEN(cfg->settings.steps, IMCBF_QUAD_INPUTS) reals
 *        ("init.plan_buffer_len: is shorter than required").
 * @param[in] cfg configuration to check.
 * @param[in] plan_buffer_len length of the plan buffer the caller owns, reals.
 * @param[out] report first failure, or error IMCBF_OK; may be NULL.
 * @return IMCBF_OK, the error of imcbf_validate_config, or IMCBF_ERR_BUFFER_TOO_SMALL.
 */
imcbf_error_t imcbf_validate_init(const imcbf_config_t *cfg, uint32_t plan_buffer_len, imcbf_validation_t *report);

/**
 * @brief Initialise a filter: validate, copy the config, precompute constants, clear the plan.
 * @param[out] filter instance to initialise (not written on error: an instance that was
 *             never initialised stays uninitialised, one that was keeps its old configuration).
 * @param[in] cfg configuration (copied; the caller may discard it).
 * @param[in] plan_buffer caller-owned storage for the certified plan, kept by the filter.
 * @param[in] plan_buffer_len length in reals, >= IMCBF_PLAN_BUFFER_LEN(cfg->settings.steps, IMCBF_QUAD_INPUTS).
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, the errors of imcbf_validate_config or
 *         IMCBF_ERR_BUFFER_TOO_SMALL (imcbf_validate_init tells the field that failed and, for the
 *         buffer, the length needed).
 */
imcbf_error_t imcbf_filter_init(imcbf_filter_t *filter, const imcbf_config_t *cfg,
                                imcbf_real_t *plan_buffer, uint32_t plan_buffer_len);

/**
 * @brief Forget the certified plan and the blending state (as after init).
 * @param[in,out] filter initialised instance.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_NOT_INITIALISED.
 */
imcbf_error_t imcbf_filter_reset(imcbf_filter_t *filter);

/**
 * @brief One filter step: call once per control period with the latest state estimate.
 *
 * Outputs on the unhappy paths (out is always written when non-NULL, always inside U):
 * - NULL filter/state/pilot, or filter not initialised: level-hover input (hover throttle
 *   when the filter is initialised, else throttle 0), zero rates; error returned.
 * - Non-finite or out-of-domain state: the stored certified plan is followed if there is one,
 *   otherwise the last output is held; status IMCBF_STATUS_REJECTED_HOLD.
 * - Non-finite pilot input: the backup is applied (certified plan or fresh pi);
 *   status IMCBF_STATUS_REJECTED_BACKUP.
 * - Pilot input outside U: clamped into U, diag->pilot_clamped = 1, no error.
 * Any bit pattern of the state and the pilot input is accepted: each value is classified by its
 * bits before it is read as a real, so a signalling NaN raises no floating-point exception.
 * The same instructions run whatever the values (fixed time) for a given configuration.
 *
 * @param[in,out] filter initialised instance.
 * @param[in] state measured state.
 * @param[in] pilot desired input from the pilot.
 * @param[out] out input to send to the flight controller (required).
 * @param[out] diag diagnostics; may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_NOT_INITIALISED,
 *         IMCBF_ERR_NONFINITE_STATE, IMCBF_ERR_STATE_OUT_OF_RANGE or IMCBF_ERR_NONFINITE_INPUT.
 */
imcbf_error_t imcbf_filter_step(imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                const imcbf_quad_input_t *pilot, imcbf_quad_input_t *out,
                                imcbf_diagnostics_t *diag);

/**
 * @brief One filter step with the latency compensation inside: the navigation state measured at
 *        t_state_us is predicted forward to t_now_us (imcbf_latency.h's prediction, on the
 *        filter's model) with the inputs this filter put out over that interval, then filtered
 *        as by imcbf_filter_step, and the output is recorded at t_now_us in the filter's history.
 *
 * Times are the caller's microsecond clock (uint32_t, wrapping; differences modulo 2^32 below
 * 2^31 us). t_state_us is the time at which the drone was in `state` (for a VectorNav solution:
 * its time stamp in the caller's clock, or the arrival time minus the measured navigation
 * latency); t_now_us is the time the output is sent, after which it is held (zero-order hold)
 * until the next call's output. Every output must reach the flight controller: the prediction
 * assumes it did. Call this entry point, not imcbf_filter_step, for every step of a flight
 * (imcbf_filter_step does not record its outputs).
 *
 * The state's age a = t_now_us - t_state_us is accepted in
 * [0, min(settings.latency_s + settings.latency_uncertainty_s, IMCBF_LATENCY_MAX_DELAY_S)]: the
 * robust tube is sized for the declared latency, not for an older state.
 *
 * Outputs on the unhappy paths are those of imcbf_filter_step for a rejected state (status
 * IMCBF_STATUS_REJECTED_HOLD: the stored certified plan is followed if there is one, otherwise
 * the last output is held); the output is recorded all the same, so that the history stays the
 * inputs the drone received:
 * - t_now_us not after the previous call's (the clock stood still or went backwards):
 *   IMCBF_ERR_ARGUMENT_OUT_OF_RANGE; the history is cleared and restarts with this output.
 * - t_state_us after t_now_us, or a older than the accepted age: IMCBF_ERR_ARGUMENT_OUT_OF_RANGE.
 * - The history does not reach back to t_state_us (empty after init or reset, or a filled
 *   from fewer outputs than a / control period): IMCBF_ERR_BUFFER_TOO_SMALL. After init the
 *   filter holds the level-hover input until its history covers the latency (latency_s /
 *   control_period steps, 10 for the default).
 * - Non-finite or out-of-domain state: IMCBF_ERR_NONFINITE_STATE or IMCBF_ERR_STATE_OUT_OF_RANGE.
 * The first of these in this order is returned. The prediction's work is bounded by
 * IMCBF_FILTER_HISTORY_LEN held segments; the filter step after it runs the same instructions
 * whatever the values, as imcbf_filter_step does.
 *
 * @param[in,out] filter initialised instance.
 * @param[in] state navigation state measured at t_state_us (world frame, as for imcbf_filter_step).
 * @param[in] t_state_us time of the state, us.
 * @param[in] t_now_us current time, us, after the previous call's.
 * @param[in] pilot desired input from the pilot.
 * @param[out] out input to send to the flight controller now (required; always written, inside U).
 * @param[out] diag diagnostics; may be NULL.
 * @return IMCBF_OK or an error as listed above, or as for imcbf_filter_step (NULL arguments,
 *         not initialised, non-finite pilot input).
 */
imcbf_error_t imcbf_filter_step_timed(imcbf_filter_t *filter, const imcbf_quad_state_t *state, uint32_t t_state_us,
                                      uint32_t t_now_us, const imcbf_quad_input_t *pilot, imcbf_quad_input_t *out,
                                      imcbf_diagnostics_t *diag);

/**
 * @brief Evaluate the tightened implicit CBF at a state without changing the filter: the
 *        membership test of the filter's invariant set.
 *
 * Paper mode: h_I(x) of eq. (7), the backup flow from x. Certified mode: the value of the
 * check that a step with the backup as candidate would run (pi(x) held for one control period,
 * then the backup flow), so that h_implicit >= 0 exactly when a certified plan exists from x.
 * @param[in] filter initialised instance (not modified).
 * @param[in] state state to evaluate.
 * @param[out] h_implicit h_I (units of h); -1e30 on error.
 * @param[out] diag diagnostics of the evaluation (lambda = lambda(h_I)); may be NULL.
 * @return IMCBF_OK or an error as for imcbf_filter_step.
 */
imcbf_error_t imcbf_filter_evaluate(const imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                    imcbf_real_t *h_implicit, imcbf_diagnostics_t *diag);

/**
 * @brief Simulate the backup flow from a state and write the trajectory (for tools and tests).
 * @param[in] filter initialised instance (not modified).
 * @param[in] state initial state.
 * @param[out] traj states x_0..x_steps, caller-owned, length >= steps + 1.
 * @param[in] traj_len length of traj in states.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_NOT_INITIALISED, IMCBF_ERR_BUFFER_TOO_SMALL
 *         or a state error.
 */
imcbf_error_t imcbf_filter_predict(const imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                   imcbf_quad_state_t *traj, uint32_t traj_len);

/**
 * @brief Simulate the backup flow from a state and write the trajectory and the robust tube the
 *        check subtracts along it (for tools and tests that hold a plant to the tube).
 *
 * tube_h[i] bounds the h-lowering error of the plant at traj[i] against the prediction (units of
 * h, the integration margin and the between-samples dip not included): the tube of the
 * uncertainty model advanced interval by interval, contracting through the tracked fallback's
 * feedback where the backup keeps authority and growing open loop where its command is at a
 * limit (proofs/theory.md section 7.2).
 * @param[in] filter initialised instance (not modified).
 * @param[in] state initial state.
 * @param[out] traj states x_0..x_steps, caller-owned, length >= steps + 1.
 * @param[out] tube_h tube at those states, units of h, caller-owned, length >= steps + 1; may be NULL.
 * @param[in] len length of traj in states and of tube_h in reals.
 * @return as imcbf_filter_predict.
 */
imcbf_error_t imcbf_filter_predict_tube(const imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                        imcbf_quad_state_t *traj, imcbf_real_t *tube_h, uint32_t len);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_FILTER_H */
