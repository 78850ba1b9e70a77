/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file closedloop.h
 * @brief Host-only closed loop on the library's own quadrotor model: the plant integrates
 *        imcbf_quad_derivative with RK4 substeps, the filter runs at its control period with
 *        zero-order hold, and a pilot model provides the desired input. Used by the demo and
 *        by the invariance tests (not part of the firmware build).
 */
#ifndef IMCBF_CLOSEDLOOP_H
#define IMCBF_CLOSEDLOOP_H

#include <stdint.h>
#include "imcbf/imcbf.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Plant substeps per control period (RK4): 10 -> 0.25 ms at 400 Hz. */
#define CL_SUBSTEPS (10U)

/** Pilot kinds. */
typedef enum {
    CL_PILOT_VELOCITY = 0,  /**< Tracks a world velocity target with a tilt limit ("keep pushing"). */
    CL_PILOT_NEUTRAL = 1,   /**< Radio loss: throttle 0, zero rates. */
    CL_PILOT_RANDOM = 2,    /**< Aggressive: full-stick random rates and throttle, switching often. */
    CL_PILOT_SEGMENTS = 3   /**< Piecewise-constant sticks: `segments[k]` held for `segment_steps` periods
                                 (the last one to the end); the falsifier's parametrised attack. */
} cl_pilot_kind_t;

/** Pilot model. */
typedef struct {
    cl_pilot_kind_t kind;
    imcbf_real_t v_target[3];  /**< CL_PILOT_VELOCITY: target velocity in W, m/s. */
    imcbf_real_t tilt_max;     /**< CL_PILOT_VELOCITY: tilt limit, rad. */
    uint64_t rng;              /**< CL_PILOT_RANDOM: xorshift state (non-zero). */
    imcbf_quad_input_t held;   /**< CL_PILOT_RANDOM: current stick input. */
    uint32_t hold_left;        /**< CL_PILOT_RANDOM: control periods until the next switch. */
    const imcbf_quad_input_t *segments; /**< CL_PILOT_SEGMENTS: n_segments inputs (caller-owned). */
    uint32_t n_segments;       /**< CL_PILOT_SEGMENTS: >= 1 */
    uint32_t segment_steps;    /**< CL_PILOT_SEGMENTS: control periods per segment, >= 1 */
    uint32_t step;             /**< CL_PILOT_SEGMENTS: calls so far (start at 0) */
} cl_pilot_t;

/** Per-step record for logging. */
typedef struct {
    double t;                   /**< s */
    imcbf_quad_state_t x;       /**< plant state at the step */
    imcbf_quad_input_t pilot;   /**< desired */
    imcbf_quad_input_t applied; /**< filtered */
    imcbf_diagnostics_t diag;
} cl_record_t;

/** Optional per-step callback. */
typedef void (*cl_logger_fn)(void *ctx, const cl_record_t *rec);

/** Result of one run. */
typedef struct {
    double min_h;              /**< closest approach: min of h over the plant substeps from the end of the
                                    first control period on (units of h); 1e30 for a run of no period */
    double start_h;            /**< h at the start state (the sampler's distance, not the filter's) */
    double first_period_min_h; /**< min of h over the substeps of the first control period */
    uint32_t violations;       /**< plant substeps with h < 0, over the whole run (first period included) */
    double top_speed;          /**< m/s */
    double min_lambda;         /**< over steps where the filter was not in its first step */
    double final_h;
    uint32_t steps;
    uint32_t errors;           /**< steps whose return code was not IMCBF_OK */
    uint32_t status_count[IMCBF_STATUS_COUNT];
    imcbf_quad_state_t final_state;
} cl_result_t;

/** xorshift64* random numbers in [0, 1). */
double cl_uniform(uint64_t *state);

/** One pilot input for the current state. */
void cl_pilot_input(cl_pilot_t *pilot, const imcbf_quad_model_t *model, const imcbf_quad_state_t *x,
                    imcbf_quad_input_t *u);

/** Advance the plant one control period dt with u held (RK4, CL_SUBSTEPS substeps); min_h and
 *  violations are updated at every substep against the fence. */
void cl_plant_advance(const imcbf_config_t *cfg, imcbf_quad_state_t *x, const imcbf_quad_input_t *u, double dt,
                      double *min_h, uint32_t *violations);

/** Run a filter (already initialised) in closed loop for `duration` s from x0. The closest approach
 *  (min_h) is counted from the end of the first control period, when the filter has acted once;
 *  the start's distance and the first period's minimum are reported apart. */
void cl_run(imcbf_filter_t *filter, const imcbf_quad_state_t *x0, cl_pilot_t *pilot, double duration,
            cl_logger_fn logger, void *log_ctx, cl_result_t *res);

/** A random unit quaternion whose thrust axis is tilted at most max_tilt rad from e3, any yaw. */
void cl_random_attitude(uint64_t *rng, double max_tilt, imcbf_real_t q[4]);

/** Uniform numbers per state of the test envelope (cl_state_from_unit). */
#define CL_STATE_UNITS (12U)

/** The fence of the invariance tests and campaigns: the box x, y in [-20, 20] m, z in [0.5, 30] m. */
imcbf_error_t cl_envelope_fence(imcbf_fence_t *fence);

/** A state of the test envelope from 12 numbers in [0, 1], in this order: position (uniform in
 *  the envelope box), attitude (yaw, tilt <= 60 deg, tilt direction: as cl_random_attitude),
 *  velocity (speed <= 30 m/s, azimuth, elevation uniform on the sphere), body rates (each in
 *  [-10, 10] rad/s). The same map serves random sampling and the falsifier's parameters. Whether
 *  the state is in S_I (h_I >= 0) is the caller's check. */
void cl_state_from_unit(const double u[CL_STATE_UNITS], imcbf_quad_state_t *x);

/** A random state of the test envelope: CL_STATE_UNITS draws of cl_uniform, then cl_state_from_unit. */
void cl_sample_state(uint64_t *rng, imcbf_quad_state_t *x);

/** A level state at rest at position p. */
void cl_level_state(imcbf_quad_state_t *x, double px, double py, double pz);

#ifdef __cplusplus
}
#endif

#endif
