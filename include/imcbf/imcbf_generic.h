/**
 * @file imcbf_generic.h
 * @brief Generic ImCBF engine for any model given by callbacks (n <= IMCBF_GENERIC_MAX_STATES,
 *        m <= IMCBF_GENERIC_MAX_INPUTS), with the same modes and regulation as the quadrotor
 *        filter: both run the same step (lib/imcbf_engine.c); only the prediction differs (here
 *        over the callbacks, for the quadrotor specialised and inlined).
 *
 * Callbacks return 0 on success; any other value makes the step treat the prediction as
 * unsafe (and the output falls back as documented for imcbf_generic_step).
 */
#ifndef IMCBF_GENERIC_H
#define IMCBF_GENERIC_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_settings.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief x' = f(x, u): writes n_states derivatives. */
typedef int32_t (*imcbf_generic_dynamics_fn)(void *ctx, const imcbf_real_t *x, const imcbf_real_t *u,
                                             imcbf_real_t *xdot);
/** @brief u = pi(x): writes n_inputs values (clamped to [u_min, u_max] by the engine). */
typedef int32_t (*imcbf_generic_policy_fn)(void *ctx, const imcbf_real_t *x, imcbf_real_t *u);
/** @brief A scalar function of the state (h or h_B). */
typedef imcbf_real_t (*imcbf_generic_scalar_fn)(void *ctx, const imcbf_real_t *x);

/** @brief A model for the generic engine. */
typedef struct {
    uint32_t n_states;                  /**< n, 1..IMCBF_GENERIC_MAX_STATES. */
    uint32_t n_inputs;                  /**< m, 1..IMCBF_GENERIC_MAX_INPUTS. */
    imcbf_generic_dynamics_fn dynamics; /**< f(x, u). */
    imcbf_generic_policy_fn backup;     /**< pi(x). */
    imcbf_generic_scalar_fn safe_set;   /**< h(x), safe when >= 0. */
    imcbf_generic_scalar_fn backup_set; /**< h_B(x), in the backup set when >= 0. */
    imcbf_real_t u_min[IMCBF_GENERIC_MAX_INPUTS]; /**< Lower bounds of U. */
    imcbf_real_t u_max[IMCBF_GENERIC_MAX_INPUTS]; /**< Upper bounds of U. */
    imcbf_real_t h_accel_bound;         /**< Bound on |d^2 h / dt^2| along any trajectory in the
                                             domain (units of h per s^2), >= 0: sets the
                                             between-samples margin bound * dt^2 / 8. */
    imcbf_real_t state_bound;           /**< Domain: |x_i| <= this (re-bounding limit). */
    void *ctx;                          /**< Passed to every callback. */
} imcbf_generic_model_t;

/** @brief Generic filter instance; caller-allocated; members private. */
typedef struct {
    imcbf_core_t core;            /**< Private: the step's state (plan, lambda_next, last output). */
    imcbf_generic_model_t model;  /**< Private. */
    imcbf_settings_t settings;    /**< Private. */
} imcbf_generic_filter_t;

/**
 * @brief Default settings for the generic engine: RK4, 100 steps of 0.02 s, control period
 *        0.01 s, certified mode, regulation (10) with beta = 20, margin 1e-3 (imcbf_defaults.h).
 * @param[out] s written in full; ignored if NULL.
 */
void imcbf_generic_default_settings(imcbf_settings_t *s);

/**
 * @brief Check a model and settings for the generic engine (the check imcbf_generic_init runs):
 *        counts in range, callbacks non-NULL, bounds finite with u_min <= u_max, valid settings
 *        (imcbf_validate_settings), integrator EULER or RK4, regulation (10), robust margins 0.
 * @param[in] model model to check.
 * @param[in] settings settings to check (checked once the model passes).
 * @param[out] report the first failed check (part IMCBF_PART_GENERIC_MODEL or IMCBF_PART_SETTINGS); may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_INVALID_MODEL or IMCBF_ERR_INVALID_SETTINGS.
 */
imcbf_error_t imcbf_generic_validate(const imcbf_generic_model_t *model, const imcbf_settings_t *settings,
                                     imcbf_validation_t *report);

/**
 * @brief Initialise (runs imcbf_generic_validate, which tells the field that failed). The
 *        integrator must be EULER or RK4; regulation must be (10).
 * @param[out] filter instance.
 * @param[in] model copied; callbacks non-NULL; bounds finite with u_min <= u_max.
 * @param[in] settings copied.
 * @param[in] plan_buffer caller-owned, kept.
 * @param[in] plan_buffer_len >= IMCBF_PLAN_BUFFER_LEN(settings->steps, model->n_inputs).
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_INVALID_MODEL, IMCBF_ERR_INVALID_SETTINGS
 *         or IMCBF_ERR_BUFFER_TOO_SMALL.
 */
imcbf_error_t imcbf_generic_init(imcbf_generic_filter_t *filter, const imcbf_generic_model_t *model,
                                 const imcbf_settings_t *settings, imcbf_real_t *plan_buffer,
                                 uint32_t plan_buffer_len);

/**
 * @brief One step, with exactly the semantics and unhappy-path outputs of imcbf_filter_step:
 *        non-finite or out-of-domain state -> certified plan or hold (REJECTED_HOLD); non-finite
 *        desired input -> backup (REJECTED_BACKUP); a finite desired input outside U (however
 *        large) is clamped (diag->pilot_clamped = 1, no error).
 * @param[in,out] filter initialised instance.
 * @param[in] x state, n_states values.
 * @param[in] u_des desired input, n_inputs values.
 * @param[out] u_out applied input, inside U (required). On an error before admission (NULL
 *             argument, instance not initialised, u_out too short) the first u_out_len values are
 *             written: the middle of U when the instance is initialised, else zeros.
 * @param[in] u_out_len capacity of u_out in reals, >= n_inputs.
 * @param[out] diag may be NULL.
 * @return as imcbf_filter_step, or IMCBF_ERR_BUFFER_TOO_SMALL if u_out_len < n_inputs.
 */
imcbf_error_t imcbf_generic_step(imcbf_generic_filter_t *filter, const imcbf_real_t *x,
                                 const imcbf_real_t *u_des, imcbf_real_t *u_out, uint32_t u_out_len,
                                 imcbf_diagnostics_t *diag);

/**
 * @brief The tightened implicit CBF at x without changing the filter, with the semantics of
 *        imcbf_filter_evaluate (certified mode: the check of a step whose candidate is the
 *        backup; paper mode: eq. (7)).
 * @param[in] filter initialised instance (not modified).
 * @param[in] x state, n_states values.
 * @param[out] h_implicit h_I (units of h); -1e30 on error.
 * @param[out] diag diagnostics of the evaluation (lambda = lambda(h_I)); may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_NOT_INITIALISED,
 *         IMCBF_ERR_NONFINITE_STATE or IMCBF_ERR_STATE_OUT_OF_RANGE.
 */
imcbf_error_t imcbf_generic_evaluate(const imcbf_generic_filter_t *filter, const imcbf_real_t *x,
                                     imcbf_real_t *h_implicit, imcbf_diagnostics_t *diag);

/**
 * @brief Integrate the model one step of length dt with input held, with the settings'
 *        integrator (EULER or RK4). Used by the engine and by test plants.
 * @param[in] model model.
 * @param[in] integrator EULER or RK4.
 * @param[in] x state (n_states).
 * @param[in] u held input (n_inputs).
 * @param[in] dt step, s.
 * @param[out] x_next n_states values (may alias x).
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER, IMCBF_ERR_INVALID_SETTINGS or IMCBF_ERR_INVALID_MODEL
 *         (a callback failed; x_next is then a copy of x).
 */
imcbf_error_t imcbf_generic_integrate(const imcbf_generic_model_t *model, imcbf_integrator_t integrator,
                                      const imcbf_real_t *x, const imcbf_real_t *u, imcbf_real_t dt,
                                      imcbf_real_t *x_next);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_GENERIC_H */
