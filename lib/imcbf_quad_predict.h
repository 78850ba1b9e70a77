/**
 * @file imcbf_quad_predict.h
 * @brief Internal: the quadrotor's backup-flow prediction (lib/imcbf_quad_predict.c), shared by
 *        the filter's step, evaluate and predict (lib/imcbf_filter.c).
 */
#ifndef IMCBF_QUAD_PREDICT_H
#define IMCBF_QUAD_PREDICT_H

#include "imcbf/imcbf_filter.h"
#include "imcbf_quad_core.h"
#include "imcbf_engine.h"

/** Precompute the constants of one integrator step of length dt (s) for rate lag C (1/s), the
 *  acceleration bound (m/s^2) of the between-samples margin, the robust tube's feedback rate
 *  (1/s, 0 for the open-loop tube) and the decay rate of its transient tilt (1/s). */
void imcbf_quad_step_coeffs(imcbf_step_coeffs_t *c, imcbf_real_t dt, imcbf_real_t rate_lag, imcbf_real_t accel_bound,
                            imcbf_real_t tube_rate, imcbf_real_t tilt_rate);

/**
 * Simulate from x0 (whose fence scan is s0): optionally one control period with `first` held,
 * then the backup policy (pi with zero-order hold per integrator step) for the settings' steps.
 * Writes the backup inputs to plan_out (steps * IMCBF_QUAD_INPUTS reals) and the states to traj
 * (steps + 1 states, from the start of the backup flow) when those are not NULL, and the tightened
 * minima, h at x0, lambda (from the velocity at the start of the backup flow) and v_perp to res.
 */
void imcbf_quad_predict(const imcbf_filter_t *f, const imcbf_quad_state_t *x0, const quad_fence_scan_t *s0,
                        const imcbf_quad_input_t *first, imcbf_real_t *plan_out, imcbf_quad_state_t *traj,
                        imcbf_prediction_t *res);

/** Advance a state by one control period with u held (the configured integrator, re-bounded):
 *  the plan's predicted state on the control period's grid. */
void imcbf_quad_advance(const imcbf_filter_t *f, const imcbf_quad_state_t *x, const imcbf_quad_input_t *u,
                        imcbf_quad_state_t *xn);

/** Number of reals in the engine's array form of a quadrotor state. */
#define QUAD_STATE_REALS (13U)

/** The state as the engine's array [p(3), q(4), v(3), w(3)]. */
static inline void quad_state_to_array(const imcbf_quad_state_t *x, imcbf_real_t a[QUAD_STATE_REALS])
{
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        a[i] = x->p[i];
        a[7U + i] = x->v[i];
        a[10U + i] = x->w[i];
    }
    for (i = 0U; i < 4U; i++) {
        a[3U + i] = x->q[i];
    }
}

/** The engine's array [p(3), q(4), v(3), w(3)] as a state. */
static inline void quad_array_to_state(const imcbf_real_t a[QUAD_STATE_REALS], imcbf_quad_state_t *x)
{
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        x->p[i] = a[i];
        x->v[i] = a[7U + i];
        x->w[i] = a[10U + i];
    }
    for (i = 0U; i < 4U; i++) {
        x->q[i] = a[3U + i];
    }
}

/** Number of reals in the engine's array form of a plan's state: the drone's state and the
 *  backup flow's slide [v_s(2), coast]. */
#define QUAD_PLAN_REALS (QUAD_STATE_REALS + 3U)

#if (QUAD_PLAN_REALS > IMCBF_GENERIC_MAX_STATES)
#error "the quadrotor's plan state must fit the engine's state arrays"
#endif

/** A plan's state (the drone's and the slide's) as the engine's array. */
static inline void quad_plan_state_to_array(const imcbf_quad_state_t *x, const quad_slide_t *s,
                                            imcbf_real_t a[QUAD_PLAN_REALS])
{
    quad_state_to_array(x, a);
    a[QUAD_STATE_REALS] = s->v[0];
    a[QUAD_STATE_REALS + 1U] = s->v[1];
    a[QUAD_STATE_REALS + 2U] = s->coast_s;
}

/** The engine's array of a plan's state as the drone's state and the slide. */
static inline void quad_array_to_plan_state(const imcbf_real_t a[QUAD_PLAN_REALS], imcbf_quad_state_t *x,
                                            quad_slide_t *s)
{
    quad_array_to_state(a, x);
    s->v[0] = a[QUAD_STATE_REALS];
    s->v[1] = a[QUAD_STATE_REALS + 1U];
    s->coast_s = a[QUAD_STATE_REALS + 2U];
}

/** The input as the engine's array [throttle, wx, wy, wz]. */
static inline void quad_input_to_array(const imcbf_quad_input_t *u, imcbf_real_t a[IMCBF_QUAD_INPUTS])
{
    a[0] = u->throttle;
    a[1] = u->rate[0];
    a[2] = u->rate[1];
    a[3] = u->rate[2];
}

/** The engine's array [throttle, wx, wy, wz] as an input. */
static inline void quad_array_to_input(const imcbf_real_t a[IMCBF_QUAD_INPUTS], imcbf_quad_input_t *u)
{
    u->throttle = a[0];
    u->rate[0] = a[1];
    u->rate[1] = a[2];
    u->rate[2] = a[3];
}

#endif /* IMCBF_QUAD_PREDICT_H */
