/**
 * @file imcbf_settings.h
 * @brief Settings, diagnostics and certified-plan storage shared by the quadrotor filter
 *        and the generic engine.
 *
 * The implicit CBF (paper eq. (7)) is evaluated by forward simulation of the backup policy
 * over the horizon T (a fine schedule first, then longer steps). The backup policy is pi sampled with zero-order hold
 * at the start of every integrator step (the same policy that the reference integration and
 * the certified plan use). Its tightened value is
 *
 *   h_I = min( min_i [ h(x_i) ] - dip_i - integration_margin ,  h_B(x_N) )
 *
 * where dip_i bounds how far h can fall below the samples between two grid points
 * (from a bound on d^2 h / dt^2; see docs/user-guide.md and proofs/theory.md).
 */
#ifndef IMCBF_SETTINGS_H
#define IMCBF_SETTINGS_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_fence.h"
#include "imcbf/imcbf_validation.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Integrator of the backup flow. */
typedef enum {
    IMCBF_INTEGRATOR_EULER = 0,     /**< Explicit Euler (the paper's: 100 x 30 ms). */
    IMCBF_INTEGRATOR_RK4 = 1,       /**< Classic Runge-Kutta 4. */
    IMCBF_INTEGRATOR_LAG_EXACT = 2  /**< Quadrotor only: rate lag solved exactly, rotation by the
                                         integrated rate over three spans, 4-point Gauss-Lobatto
                                         quadrature of the thrust. */
} imcbf_integrator_t;

/** @brief How the pilot input is blended with the backup. */
typedef enum {
    IMCBF_MODE_CERTIFIED = 0, /**< Default. Sampled-data: the candidate u_k (blend with the lambda
                                   from the previous check) is simulated for one control period,
                                   then the backup for the horizon; applied only if safe, else the
                                   stored certified plan is followed. */
    IMCBF_MODE_PAPER = 1      /**< The paper's (9): lambda from h_I(x_k), no sampled-data check. Its
                                   argument needs a backup that is a state feedback: set
                                   backup.slide_decel = 0 (imcbf_backup.h). */
} imcbf_mode_t;

/** @brief What the certified mode applies when a check fails and a certified plan is stored. */
typedef enum {
    IMCBF_FALLBACK_TRACK = 0, /**< Default. The plan with an ancillary feedback around its predicted
                                   states: u = u_plan + pi(x) - pi(x_plan), clamped into U, where
                                   x_plan is the plan's predicted state, advanced one control period
                                   per followed step. When x = x_plan it is exactly the plan; off
                                   the model the backup's own velocity and attitude loops keep the
                                   drone on the plan instead of letting the error grow open loop. */
    IMCBF_FALLBACK_PLAN = 1   /**< The stored plan's inputs open loop (exactly what was certified). */
} imcbf_fallback_t;

/** @brief Regulation function lambda(h_I). */
typedef enum {
    IMCBF_REGULATION_EXP = 0,      /**< (10): lambda = 1 - exp(-beta h_I+), beta in 1/(units of h). */
    IMCBF_REGULATION_EXP_VPERP = 1 /**< (19): lambda = 1 - exp(-beta h_I+ / v_perp), beta in 1/s
                                        (distance form), v_perp clamped to [v_perp_min, v_perp_max]. */
} imcbf_regulation_t;

/** @brief Filter settings (immutable after init). */
typedef struct {
    imcbf_integrator_t integrator; /**< Backup-flow integrator. Default LAG_EXACT. */
    uint32_t steps;                /**< Integrator steps over the horizon (fine ones included),
                                        1..IMCBF_MAX_STEPS. Default 60. */
    uint32_t fine_steps;           /**< The first fine_steps steps have length fine_step_dt (for a fast
                                        start; unused by default), 0..steps. Default 0. */
    imcbf_real_t fine_step_dt;     /**< Length of a fine step, s; an integer multiple of control_period.
                                        Default 0.03. */
    imcbf_real_t step_dt;          /**< Length of the other steps, s; an integer multiple of
                                        control_period. Default 0.03. The horizon is
                                        T = fine_steps fine_step_dt + (steps - fine_steps) step_dt
                                        (default 60 x 0.03 s = 1.8 s). */
    imcbf_real_t control_period;   /**< Period of imcbf_*_step calls (zero-order hold), s. Default 0.0025 (400 Hz). */
    imcbf_mode_t mode;             /**< Default IMCBF_MODE_CERTIFIED. */
    imcbf_fallback_t fallback;     /**< Certified mode: how the stored plan is followed. Default
                                        IMCBF_FALLBACK_TRACK. */
    imcbf_regulation_t regulation; /**< Default IMCBF_REGULATION_EXP. */
    imcbf_real_t beta;             /**< Regulation gain (> 0). Default 2 (1/m for (10) on a distance-form fence). */
    imcbf_real_t beta_speed_ref;   /**< Regulation (10), quadrotor filter: the gain grows with the speed
                                        toward the active face, beta (1 + v_perp / beta_speed_ref), so
                                        that lambda is sharp while the drone approaches fast (h_I already
                                        holds the braking distance) and gentle while it is held at the
                                        face (no limit cycle with a pilot who keeps pushing), m/s; 0 turns
                                        it off (plain (10)), else in [0.01, 1000]. Default 2. */
    imcbf_real_t v_perp_min;       /**< Lower clamp of v_perp in (19), m/s (> 0). Default 1. */
    imcbf_real_t v_perp_max;       /**< Upper clamp of v_perp in (19), m/s. Default 60. */
    imcbf_real_t passthrough_tol;  /**< lambda is set to exactly 1 when exp(-beta h_I+ / v) < this,
                                        so that far from the fence the pilot input passes through
                                        bit for bit. In [0, 0.01]. Default 1e-4. */
    imcbf_real_t integration_margin; /**< Subtracted from every sample of h: covers the onboard
                                          integrator's error against the true flow, units of h.
                                          Default 0.02 m. */
    /* The uncertainty model: bounds of everything the filter's model and the state given to it
     * can get wrong. imcbf_robust_tube_derive (imcbf_robust.h, proofs/theory.md section 7,
     * "uncertainty model") maps them to the tube e(t) = e_p + e_v t + d t^2 / 2 that the quadrotor
     * filter adds to integration_margin on every interval of the prediction (t the interval's end
     * time from the measured state; distance form: in m; paper box form: 2 r e + e^2, r the
     * largest half size), and imcbf_monitor checks each bound online. The quadrotor filter only:
     * the generic engine rejects non-zero position, velocity and acceleration bounds and ignores
     * the others (its models have no latency compensation, attitude or rate loop). */
    imcbf_real_t model_error_accel;   /**< Bound of the unmodelled acceleration not covered by the
                                           drag, wind, thrust and attitude terms below, m/s^2, in
                                           [0, 100]; added to d as is. Default 0. */
    imcbf_real_t position_uncertainty; /**< Bound of the position error of the state given to the
                                            filter (estimator), m, in [0, 100]; added to e_p. Default 0. */
    imcbf_real_t velocity_uncertainty; /**< Bound of its velocity error, m/s, in [0, 100]; added to
                                            e_v. Default 0. */
    imcbf_real_t latency_s;            /**< Nominal latency of the state given to the filter, the delay
                                            the compensation (imcbf_filter_step_timed, or the caller's,
                                            imcbf_latency.h) predicts over, s, in [0, 0.1]. Not a margin
                                            by itself (only its uncertainty is); the monitor checks a
                                            measured latency against latency_s +- latency_uncertainty_s,
                                            and imcbf_filter_step_timed rejects a state older than
                                            latency_s + latency_uncertainty_s. Default 0 (these
                                            settings' own default; imcbf_default_config declares the
                                            default airframe's 0.025). */
    imcbf_real_t latency_uncertainty_s; /**< Bound of |true latency - latency_s|, jitter included, s,
                                             in [0, 0.1]. Adds v_b dL + (a_max + g) dL^2 / 2 to e_p,
                                             (a_max + g) dL to e_v and sqrt(2) w_r dL to the attitude
                                             error. Default 0.0025 (one default control period). */
    imcbf_real_t speed_bound;          /**< Speed the latency term is sized for (v_b), m/s, in [0, 1000];
                                            0 = the model's speed_limit. The monitor flags faster
                                            states. Default 0. */
    imcbf_real_t attitude_uncertainty; /**< Bound of the tilt error of the state's thrust axis, rad,
                                            in [0, 0.5]. Added to the attitude error. Default 0. */
    imcbf_real_t rate_uncertainty;     /**< Bound of the body-rate error, rad/s, in [0, 20]. Adds
                                            rate_uncertainty / C_lo to the attitude error. Default 0. */
    imcbf_real_t thrust_uncertainty;   /**< Bound of the thrust-curve error as a fraction of a_T, in
                                            [0, 0.5]. Adds f a_max to d (and scales the tilt term by
                                            1 + f). Default 0. */
    imcbf_real_t rate_lag_min;         /**< Lower end of the true rate lag C, 1/s, in [0, 1000]; 0 = the
                                            model's rate_lag. Default 0. */
    imcbf_real_t rate_lag_max;         /**< Upper end of the true rate lag C, 1/s, in [0, 1000]; 0 = the
                                            model's rate_lag. The range used is widened to contain the
                                            model's C. Default 0. */
    imcbf_real_t drag_linear_max;      /**< Bound of the linear drag coefficient k1 (a = -k1 v_air),
                                            1/s, in [0, 10]. Default 0. */
    imcbf_real_t drag_quadratic_max;   /**< Bound of the quadratic drag coefficient k2
                                            (a = -k2 |v_air| v_air), 1/m, in [0, 1]. Default 0. */
    imcbf_real_t wind_speed_max;       /**< Bound of the wind speed, mean plus gusts, m/s, in [0, 50].
                                            Drag and wind add k1 (W + v_push) + k2 (W + v_push)^2 to d.
                                            Default 0. */
} imcbf_settings_t;

/** @brief Diagnostics written by every step. All values finite. */
typedef struct {
    imcbf_status_t status;         /**< What the filter did. */
    imcbf_error_t error;           /**< Same as the step's return value. */
    imcbf_real_t h;                /**< h at the measured state (units of h); -1e30 if rejected. */
    imcbf_real_t h_implicit;       /**< Tightened h_I from this step's simulation: at x_k (paper mode)
                                        or at the predicted x_{k+1} (certified mode). */
    imcbf_real_t lambda;           /**< Blend weight applied this step, in [0, 1]. */
    imcbf_real_t lambda_next;      /**< Certified mode: weight of the next candidate, in [0, 1]. */
    imcbf_real_t v_perp;           /**< Speed toward the active constraint used by (19), m/s, before
                                        the [v_perp_min, v_perp_max] clamp of imcbf_regulation
                                        (v_perp_min when the backup-set term is active). */
    imcbf_constraint_t active;     /**< Constraint attaining h_I. */
    imcbf_real_t time_of_min_s;    /**< Time along the simulated trajectory at which h_I is attained, s. */
    imcbf_real_t time_to_violation_s; /**< First time the tightened h goes negative along the
                                           simulated trajectory, s; -1 if it never does. */
    uint32_t certified;            /**< 1 if the applied input is covered by a passed check
                                        (certified mode) or h_I >= 0 (paper mode). */
    uint32_t pilot_clamped;        /**< 1 if the pilot input was outside U and was clamped into it. */
    uint32_t limit_hit;            /**< 1 if the prediction hit a domain limit (counted unsafe). */
} imcbf_diagnostics_t;

/**
 * @brief Certified plan: the backup inputs of the last passed check, per integrator step.
 *
 * Double buffered in a caller-owned array: the check writes the inactive half, a pass
 * makes it active. Managed by the library; the caller only provides the buffer.
 */
typedef struct {
    imcbf_real_t *buffer;   /**< Caller-owned, IMCBF_PLAN_BUFFER_LEN(steps, inputs) reals. */
    uint32_t inputs;        /**< Input dimension m. */
    uint32_t steps;         /**< Segments per plan. */
    uint32_t periods_per_step; /**< step_dt / control_period (integer). */
    uint32_t fine_steps;       /**< Segments of the fine schedule at the start of the plan. */
    uint32_t periods_per_fine_step; /**< fine_step_dt / control_period (integer). */
    uint32_t active_half;   /**< 0 or 1: which half holds the certified plan. */
    uint32_t elapsed;       /**< Control periods elapsed since the active plan started. */
    uint32_t valid;         /**< 1 if the active half holds a certified plan. */
} imcbf_plan_t;

/**
 * @brief The state of the step that every filter shares (the quadrotor filter and the generic
 *        engine embed one): the certified plan, the blend weight for the next candidate, the
 *        last output and the rest input. Managed by the library; all members are private.
 */
typedef struct {
    imcbf_plan_t plan;        /**< Certified plan storage. */
    imcbf_real_t last_output[IMCBF_GENERIC_MAX_INPUTS]; /**< Last applied input (for hold), n_inputs values. */
    imcbf_real_t rest_input[IMCBF_GENERIC_MAX_INPUTS];  /**< Input stood in for a rejected pilot input and
                                                             written before the first step: level hover for
                                                             the quadrotor, the middle of U otherwise. */
    imcbf_real_t input_min[IMCBF_GENERIC_MAX_INPUTS];  /**< U as a box, lower bounds (n_inputs values, the
                                                             model's units: for the quadrotor throttle in
                                                             [0, 1], then body rates in rad/s). */
    imcbf_real_t input_max[IMCBF_GENERIC_MAX_INPUTS];  /**< U as a box, upper bounds, >= input_min. */
    imcbf_real_t plan_state[IMCBF_GENERIC_MAX_STATES]; /**< The plan's predicted state for the current
                                                            control period (n_states values). */
    imcbf_real_t lambda_next; /**< Certified mode: lambda of the next candidate, in [0, 1]. */
    imcbf_mode_t mode;        /**< Certified or paper mode. */
    imcbf_fallback_t fallback; /**< How a stored plan is followed. */
    uint32_t n_inputs;        /**< Input dimension m, 1..IMCBF_GENERIC_MAX_INPUTS. */
    uint32_t n_states;        /**< State dimension n, 1..IMCBF_GENERIC_MAX_STATES. */
    uint32_t magic;           /**< Set by a successful init. */
} imcbf_core_t;

/** @brief Length in reals of the caller-owned plan buffer for a given steps and input dimension. */
#define IMCBF_PLAN_BUFFER_LEN(steps, inputs) (2U * (uint32_t)(steps) * (uint32_t)(inputs))

/**
 * @brief Fill settings with the defaults documented above (imcbf_defaults.h).
 * @param[out] s written in full; ignored if NULL.
 */
void imcbf_default_settings(imcbf_settings_t *s);

/**
 * @brief Check settings: finite, positive, steps in range, step_dt an integer multiple
 *        (to 1e-6 relative) of control_period, modes and integrator known.
 * @param[in] s settings to check.
 * @param[out] report the first failed check (part IMCBF_PART_SETTINGS); may be NULL.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_INVALID_SETTINGS.
 */
imcbf_error_t imcbf_validate_settings(const imcbf_settings_t *s, imcbf_validation_t *report);


#ifdef __cplusplus
}
#endif

#endif /* IMCBF_SETTINGS_H */
