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
#include "imcbf_robust.h"

/** Precompute the constants of one integrator step of length dt (s) for rate lag C (1/s), the
 *  acceleration bound (m/s^2) of the between-samples margin, the robust tube's feedback rate
 *  (1/s, 0 for the open-loop tube) and the decay rate of its transient tilt (1/s). */
void imcbf_quad_step_coeffs(imcbf_step_coeffs_t *c, imcbf_real_t dt, imcbf_real_t rate_lag, imcbf_real_t accel_bound,
                            imcbf_real_t tube_rate, imcbf_real_t tilt_rate);

/**
 * Simulate from x0 (whose fence scan is s0): optionally one control period with `first` held,
 * then the backup policy (pi with zero-order hold per integrator step) for the settings' steps.
 * Writes the backup inputs to plan_out (steps * IMCBF_QUAD_INPUTS reals), the states to traj
 * (steps + 1 states, from the start of the backup flow) and the robust tube at those states to
 * tube_out (steps + 1 reals, units of h) when those are not NULL, and the tightened minima, h at
 * x0, lambda (from the velocity at the start of the backup flow) and v_perp to res.
 */
void imcbf_quad_predict(const imcbf_filter_t *f, const imcbf_quad_state_t *x0, const quad_fence_scan_t *s0,
                        const imcbf_quad_input_t *first, imcbf_real_t *plan_out, imcbf_quad_state_t *traj,
                        imcbf_real_t *tube_out, imcbf_prediction_t *res);

/**
 * The share sigma in [0, 1] of the tracked fallback's correction that the backup's limits leave
 * over an interval of length dt (proofs/theory.md section 7.2, "saturation"). A deviation of the
 * plant from the plan inside the tube changes the demanded acceleration by at most
 *   dev = kv (e_v + L_push e_p)                                         (m/s^2)
 * (L_push = push_reach push_gain, the push-off's slope near the plan) and tilts the thrust axis by
 * at most theta = tilt + theta_p, so the thrust a . b3 moves by at most
 *   dev_thrust = dev + |a| theta                                        (m/s^2).
 * A limit at distance r from the plan's command (the reserve r at the interval's start, which the
 * interval holds: assumption A8) clips the correction to at least the share r / dev of it (clamp
 * and projection scale it, never reverse it), so sigma = min(1, r_accel / dev, r_thrust /
 * dev_thrust), 0 where a limit is active. A plan whose own roll or pitch command is at rate_max (as
 * in a flip) leaves no rate to correct with: sigma = 0; a correction that reaches rate_max while the
 * plan's command is off it is rate-limited, not removed (assumption A7). The tube is taken at the
 * interval's end with the open-loop growth (an upper bound either way); the push-off's slope is
 * local only while the tube is inside push_distance, beyond it the deviation of v_push is bounded
 * by its cap, 2 push_speed_max.
 */
static inline imcbf_real_t quad_tube_authority(const imcbf_backup_config_t *b, const imcbf_fence_t *fence,
                                               const imcbf_robust_tube_t *tube, const imcbf_step_coeffs_t *c,
                                               const imcbf_tube_state_t *e, imcbf_real_t a,
                                               const quad_backup_reserve_t *r, imcbf_real_t push_reach)
{
    const imcbf_real_t e_v = e->e_v + (a * c->dt);
    const imcbf_real_t e_p = e->e_p + (e->e_v * c->dt) + (IMCBF_REAL(0.5) * a * c->dt * c->dt);
    /* v_push is capped at push_speed_max: its deviation is at most twice that, and beyond
     * push_distance of the plan (in units of h) the local slope no longer bounds it */
    const imcbf_real_t push_cap = IMCBF_REAL(2.0) * b->push_speed_max;
    const imcbf_real_t push_dev = (imcbf_robust_tube_h(fence, e_p) <= b->push_distance)
                                      ? imcbf_min(push_reach * b->push_gain * e_p, push_cap)
                                      : push_cap;
    const imcbf_real_t dev = b->velocity_gain * (e_v + push_dev);
    const imcbf_real_t tilt = e->tilt + tube->attitude_persistent_rad;
    const imcbf_real_t dev_thrust = dev + (r->demand_mps2 * tilt);
    const imcbf_real_t share = imcbf_min(r->accel_mps2 / imcbf_max(dev, IMCBF_TINY),
                                         r->thrust_mps2 / imcbf_max(dev_thrust, IMCBF_TINY));
#if !defined(IMCBF_PLANTED_BUG_SATURATION)
    return (r->rate_radps > IMCBF_REAL(0.0)) ? imcbf_clamp(share, IMCBF_REAL(0.0), IMCBF_REAL(1.0)) : IMCBF_REAL(0.0);
#else
    /* TEST ONLY (CMake option IMCBF_PLANTED_BUG_SATURATION, off by default, refused in firmware
     * builds): the tube contracts at the full feedback rate whatever the backup's limits leave, so
     * the corner falsifier and the tracked replays must report it (tools/scripts/planted-bug.sh). */
    (void)share;
    return IMCBF_REAL(1.0);
#endif
}

/**
 * The tube (units of h) at the end of an interval: the tube state e is advanced over it with the acceleration error bound a (m/s^2) for the thrust of the
 * input held on it (proofs/theory.md section 7.2), through the feedback at the share sigma of its
 * rate: sigma k instead of k. e^{-sigma x} is convex in sigma, so the chord between the open loop
 * (sigma = 0: rho = 1, g1 = dt, g2 = dt^2 / 2, the tilt held) and the full feedback (sigma = 1, the
 * step's tube coefficients) bounds each coefficient from above: the blend is conservative, and
 * needs no exp().
 */
static inline imcbf_real_t quad_tube_blend(const imcbf_fence_t *fence, const imcbf_step_coeffs_t *c,
                                           imcbf_tube_state_t *e, imcbf_real_t a, imcbf_real_t sigma)
{
    imcbf_tube_coeffs_t tc;
    const imcbf_real_t g2_open = IMCBF_REAL(0.5) * c->dt * c->dt;
    tc.rho = IMCBF_REAL(1.0) - (sigma * (IMCBF_REAL(1.0) - c->tube_rho));
    tc.g1 = c->dt - (sigma * (c->dt - c->tube_g1));
    tc.g2 = g2_open - (sigma * (g2_open - c->tube_g2));
    const imcbf_real_t e_p = imcbf_tube_advance(e, &tc, a, IMCBF_REAL(1.0) - (sigma * (IMCBF_REAL(1.0) - c->tube_tilt_decay)));
    /* A tube wider than the fence's domain fails every check whatever its value: held there, the
     * recursion stays finite for an analysis that cannot bound its growth (IMCBF_FENCE_COORD_MAX m, m/s). */
    e->e_p = imcbf_min(e_p, IMCBF_FENCE_COORD_MAX);
    e->e_v = imcbf_min(e->e_v, IMCBF_FENCE_COORD_MAX);
    return imcbf_robust_tube_h(fence, e->e_p);
}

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
