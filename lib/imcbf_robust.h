/**
 * @file imcbf_robust.h
 * @brief Internal: evaluation of the robust tube (proofs/theory.md section 7), shared by the
 *        quadrotor prediction (imcbf_quad_predict.c) and the public imcbf_robust_margin. The tube's
 *        coefficients come from imcbf_robust_tube_derive (imcbf/imcbf_robust.h).
 */
#ifndef IMCBF_ROBUST_H
#define IMCBF_ROBUST_H

#include "imcbf/imcbf_robust.h"
#include "imcbf/imcbf_fence.h"
#include "imcbf_math.h"

/** The position tube (m) mapped to h: itself for the distance form (each constraint is 1-Lipschitz
 *  in p), 2 r e + e^2 for the paper's squared box (r the largest half size:
 *  |r_i^2 - (d + de)^2 - (r_i^2 - d^2)| <= 2 |d| e + e^2 with |d| <= r_i inside). */
static inline imcbf_real_t imcbf_robust_tube_h(const imcbf_fence_t *f, imcbf_real_t e)
{
    imcbf_real_t m = e;
    if (f->form == IMCBF_FENCE_PAPER_BOX) {
        const imcbf_real_t r = imcbf_max(imcbf_max(f->box_half_size[0], f->box_half_size[1]), f->box_half_size[2]);
        m = (IMCBF_REAL(2.0) * r * e) + (e * e);
    }
    return m;
}

/**
 * The tube's propagation over one interval of length dt, in closed form for a constant
 * acceleration error a over the interval: with k = feedback_rate_per_s,
 *   e_v' = -k e_v + a,  e_p' = e_v,
 * so e_v(dt) = e_v rho + a g1 and e_p(dt) = e_p + e_v g1 + a g2, rho = e^{-k dt},
 * g1 = (1 - rho) / k, g2 = (dt - g1) / k (k = 0: rho = 1, g1 = dt, g2 = dt^2 / 2).
 */
typedef struct {
    imcbf_real_t rho; /**< e^{-k dt}, 1. */
    imcbf_real_t g1;  /**< s. */
    imcbf_real_t g2;  /**< s^2. */
} imcbf_tube_coeffs_t;

static inline void imcbf_tube_coeffs(imcbf_real_t k, imcbf_real_t dt, imcbf_tube_coeffs_t *c)
{
    if (k > IMCBF_REAL(0.0)) {
        c->rho = IMCBF_EXP(-k * dt);
        c->g1 = (IMCBF_REAL(1.0) - c->rho) / k;
        c->g2 = (dt - c->g1) / k;
    } else {
        c->rho = IMCBF_REAL(1.0);
        c->g1 = dt;
        c->g2 = IMCBF_REAL(0.5) * dt * dt;
    }
}

/** The tube's state along a prediction: position and velocity error bounds (m, m/s) and, for the
 *  tracked fallback, the transient tilt still to be removed by the attitude loop (rad). */
typedef struct {
    imcbf_real_t e_p;
    imcbf_real_t e_v;
    imcbf_real_t tilt;
} imcbf_tube_state_t;

/** The tube at the measured state: the open-loop or the tracked coefficients. speed_mps and
 *  rate_radps are the speed and the larger roll/pitch rate magnitude of the state the prediction
 *  starts from (values at or above the bounds give the tube of imcbf_robust_tube_derive): the
 *  latency terms are what that state can fly in the uncertain window dL. */
static inline void imcbf_tube_start(const imcbf_robust_tube_t *tube, imcbf_real_t speed_mps, imcbf_real_t rate_radps,
                                    imcbf_tube_state_t *e)
{
    const imcbf_real_t v_window = imcbf_min(imcbf_max(speed_mps, IMCBF_REAL(0.0)) +
                                                (tube->accel_bound_mps2 * tube->latency_bound_s),
                                            tube->speed_bound_mps);
    const imcbf_real_t w0 = imcbf_min(imcbf_max(rate_radps, IMCBF_REAL(0.0)), tube->rate_bound_radps);
    const imcbf_real_t tilt = tube->attitude_static_rad +
                              (IMCBF_REAL(1.41421356237) *
                               ((w0 * tube->latency_bound_s) + ((tube->rate_bound_radps + w0) * tube->latency_lag_s)));
    e->e_p = tube->position_m - ((tube->speed_bound_mps - v_window) * tube->latency_bound_s);
    e->e_v = tube->velocity_mps;
    e->tilt = (tube->feedback_rate_per_s > IMCBF_REAL(0.0)) ? imcbf_min(tilt, tube->attitude_transient_rad)
                                                            : IMCBF_REAL(0.0);
}

/** The acceleration error bound while the thrust acceleration is a_T (m/s^2, >= 0), with the
 *  transient tilt of the tracked tube at its current value. */
static inline imcbf_real_t imcbf_tube_accel(const imcbf_robust_tube_t *tube, const imcbf_tube_state_t *e,
                                            imcbf_real_t a_t)
{
    const imcbf_real_t a = imcbf_max(a_t, IMCBF_REAL(0.0));
    const imcbf_real_t per = (tube->feedback_rate_per_s > IMCBF_REAL(0.0)) ? tube->track_accel_per_thrust
                                                                          : tube->accel_per_thrust;
    return tube->accel_const_mps2 + (per * a) +
           ((IMCBF_REAL(1.0) + tube->thrust_error) * a * imcbf_min(e->tilt, IMCBF_REAL(2.0)));
}

/** Advance the tube over one interval with acceleration error bound a (taken at the interval's
 *  start, the transient tilt decaying by tilt_decay = e^{-k_a dt} over it); returns e_p at its end, m. */
static inline imcbf_real_t imcbf_tube_advance(imcbf_tube_state_t *e, const imcbf_tube_coeffs_t *c, imcbf_real_t a,
                                              imcbf_real_t tilt_decay)
{
    const imcbf_real_t e_v = e->e_v;
    e->e_p = e->e_p + (e_v * c->g1) + (a * c->g2);
    e->e_v = (e_v * c->rho) + (a * c->g1);
    e->tilt = e->tilt * tilt_decay;
    return e->e_p;
}

/**
 * Margin in units of h at time t (s) after the measured state, for a thrust of a_max throughout
 * (the bound that depends on t alone): the open-loop tube e_p + e_v t + d t^2 / 2, or the tracked
 * tube of section 7.2.
 */
static inline imcbf_real_t imcbf_robust_tube(const imcbf_robust_tube_t *tube, const imcbf_fence_t *f, imcbf_real_t t)
{
    imcbf_tube_coeffs_t c;
    imcbf_tube_state_t e;
    imcbf_tube_coeffs(tube->feedback_rate_per_s, t, &c);
    imcbf_tube_start(tube, tube->speed_bound_mps, tube->rate_bound_radps, &e);
    /* one interval of length t: the transient tilt held at its start value (an upper bound) */
    return imcbf_robust_tube_h(f, imcbf_tube_advance(&e, &c, imcbf_tube_accel(tube, &e, tube->thrust_accel_max_mps2),
                                                     IMCBF_REAL(1.0)));
}

#endif /* IMCBF_ROBUST_H */
