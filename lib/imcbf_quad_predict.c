/**
 * @file imcbf_quad_predict.c
 * @brief The quadrotor's backup-flow prediction and all its integrators: the lag-exact step,
 *        explicit Euler and RK4 with the input held, the state re-bounding, the between-samples
 *        margin, the prediction that the step checks, and the held-input RK4 of the latency
 *        predictor and the monitor. Everything in the prediction loop is inlined here, with no
 *        callback.
 */
#include "imcbf/imcbf_quad.h"
#include "imcbf_quad_predict.h"
#include "imcbf_robust.h"

/** Largest number of RK4 sub-steps of one held segment: ceil(IMCBF_QUAD_HOLD_MAX_S / IMCBF_QUAD_HOLD_MAX_SUBSTEP_S). */
#define HOLD_MAX_SUBSTEPS (40U)

/* ---------------------------------------------------------------- integrator constants */

/** The inner Lobatto nodes of the lag-exact step, tau_1 = (5 - sqrt 5) / 10 and tau_2 = 1 - tau_1, in units of dt. */
#define LOBATTO_TAU1 IMCBF_REAL(0.27639320225002103)
#define LOBATTO_TAU2 IMCBF_REAL(0.72360679774997897)

/** Rotation coefficients of the span [t, t + h] of a rate lag C (imcbf_step_coeffs_t's lag_span and magnus_span). */
static void span_coeffs(imcbf_real_t rate_lag, imcbf_real_t t, imcbf_real_t h, imcbf_real_t *lag, imcbf_real_t *magnus)
{
    const imcbf_real_t start = IMCBF_EXP(-rate_lag * t);
    const imcbf_real_t e = IMCBF_EXP(-rate_lag * h);
    *lag = start * ((IMCBF_REAL(1.0) - e) / rate_lag);
    *magnus = start * IMCBF_REAL(0.5) *
              ((((IMCBF_REAL(2.0) - ((IMCBF_REAL(2.0) + (rate_lag * h)) * e)) / (rate_lag * rate_lag)) - (h / rate_lag)));
}

void imcbf_quad_step_coeffs(imcbf_step_coeffs_t *c, imcbf_real_t dt, imcbf_real_t rate_lag, imcbf_real_t accel_bound,
                            imcbf_real_t tube_rate, imcbf_real_t tilt_rate)
{
    c->dt = dt;
    c->decay = IMCBF_EXP(-rate_lag * dt);
    c->span_short = LOBATTO_TAU1 * dt;
    c->span_mid = (LOBATTO_TAU2 - LOBATTO_TAU1) * dt;
    span_coeffs(rate_lag, IMCBF_REAL(0.0), c->span_short, &c->lag_span[0], &c->magnus_span[0]);
    span_coeffs(rate_lag, c->span_short, c->span_mid, &c->lag_span[1], &c->magnus_span[1]);
    span_coeffs(rate_lag, LOBATTO_TAU2 * dt, c->span_short, &c->lag_span[2], &c->magnus_span[2]);
    c->dip = accel_bound * dt * dt * IMCBF_REAL(0.125);
    {
        imcbf_tube_coeffs_t t;
        imcbf_tube_coeffs(tube_rate, dt, &t);
        c->tube_rho = t.rho;
        c->tube_g1 = t.g1;
        c->tube_g2 = t.g2;
        c->tube_tilt_decay = IMCBF_EXP(-tilt_rate * dt);
    }
}

/* ---------------------------------------------------------------- Euler and RK4, input held */


static inline void quad_state_axpy(imcbf_quad_state_t *out, const imcbf_quad_state_t *x, imcbf_real_t a,
                              const imcbf_quad_state_t *d)
{
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        out->p[i] = x->p[i] + (a * d->p[i]);
        out->v[i] = x->v[i] + (a * d->v[i]);
        out->w[i] = x->w[i] + (a * d->w[i]);
    }
    for (i = 0U; i < 4U; i++) {
        out->q[i] = x->q[i] + (a * d->q[i]);
    }
}

static inline void quad_step_euler(const imcbf_quad_model_t *m, imcbf_real_t dt, const imcbf_quad_state_t *x,
                              const imcbf_quad_input_t *u, imcbf_quad_state_t *xn)
{
    imcbf_quad_state_t d;
    quad_derivative(m, x, u, &d);
    quad_state_axpy(xn, x, dt, &d);
}

static inline void quad_step_rk4(const imcbf_quad_model_t *m, imcbf_real_t dt, const imcbf_quad_state_t *x,
                            const imcbf_quad_input_t *u, imcbf_quad_state_t *xn)
{
    imcbf_quad_state_t k1;
    imcbf_quad_state_t k2;
    imcbf_quad_state_t k3;
    imcbf_quad_state_t k4;
    imcbf_quad_state_t tmp;
    const imcbf_real_t h2 = dt * IMCBF_REAL(0.5);
    const imcbf_real_t h6 = dt / IMCBF_REAL(6.0);
    uint32_t i;
    quad_derivative(m, x, u, &k1);
    quad_state_axpy(&tmp, x, h2, &k1);
    quad_derivative(m, &tmp, u, &k2);
    quad_state_axpy(&tmp, x, h2, &k2);
    quad_derivative(m, &tmp, u, &k3);
    quad_state_axpy(&tmp, x, dt, &k3);
    quad_derivative(m, &tmp, u, &k4);
    for (i = 0U; i < 3U; i++) {
        xn->p[i] = x->p[i] + (h6 * (k1.p[i] + (IMCBF_REAL(2.0) * (k2.p[i] + k3.p[i])) + k4.p[i]));
        xn->v[i] = x->v[i] + (h6 * (k1.v[i] + (IMCBF_REAL(2.0) * (k2.v[i] + k3.v[i])) + k4.v[i]));
        xn->w[i] = x->w[i] + (h6 * (k1.w[i] + (IMCBF_REAL(2.0) * (k2.w[i] + k3.w[i])) + k4.w[i]));
    }
    for (i = 0U; i < 4U; i++) {
        xn->q[i] = x->q[i] + (h6 * (k1.q[i] + (IMCBF_REAL(2.0) * (k2.q[i] + k3.q[i])) + k4.q[i]));
    }
}

/* ---------------------------------------------------------------- the lag-exact step and the prediction */


/**
 * Re-bound a predicted state so that every step starts from a box the analysis can bound:
 * quaternion renormalised (guarded norm), speed, position and body rate saturated at the
 * model's domain limits. Returns 1 if a limit was hit (the prediction then counts as unsafe).
 */
static inline uint32_t quad_rebound(const imcbf_quad_model_t *m, imcbf_quad_state_t *x)
{
    uint32_t hit = 0U;
    uint32_t i;
    const imcbf_real_t qn = IMCBF_SQRT(imcbf_max((x->q[0] * x->q[0]) + (x->q[1] * x->q[1]) +
                                                     (x->q[2] * x->q[2]) + (x->q[3] * x->q[3]),
                                                 IMCBF_TINY));
    const imcbf_real_t qinv = IMCBF_REAL(1.0) / qn;
    const imcbf_real_t speed = IMCBF_SQRT(imcbf_dot3(x->v, x->v));
    const imcbf_real_t vscale = imcbf_min(IMCBF_REAL(1.0), m->speed_limit / imcbf_max(speed, IMCBF_TINY));
    hit |= (speed > m->speed_limit) ? 1U : 0U;
    /* After the normalisation |q_i| <= 1 and |v_i| <= speed_limit; the clamps are no-ops on
     * those values and give a non-relational analysis (Frama-C Eva) the bounds of the box. */
    for (i = 0U; i < 4U; i++) {
#ifndef IMCBF_PROOF_BROKEN_REBOUND
        x->q[i] = imcbf_clamp(x->q[i] * qinv, IMCBF_REAL(-1.0), IMCBF_REAL(1.0));
#else
        x->q[i] *= qinv; /* proofs/eva/run_eva.sh --broken only: Eva must then raise alarms */
#endif
    }
    for (i = 0U; i < 3U; i++) {
        const imcbf_real_t p = imcbf_clamp(x->p[i], -m->position_limit, m->position_limit);
        const imcbf_real_t w = imcbf_clamp(x->w[i], -m->body_rate_limit, m->body_rate_limit);
        hit |= ((p != x->p[i]) || (w != x->w[i])) ? 1U : 0U;
        x->p[i] = p;
        x->w[i] = w;
        x->v[i] = imcbf_clamp(x->v[i] * vscale, -m->speed_limit, m->speed_limit);
    }
    return hit;
}

/**
 * Lag-exact step with the input held. The rate is exact, w(t) = w_d + (w0 - w_d) e^{-Ct}. The
 * thrust direction enters by 4-point Gauss-Lobatto quadrature (nodes 0, tau_1, tau_2, 1 of dt;
 * weights 1/12, 5/12, 5/12, 1/12; exact for polynomials of degree 5): velocity
 * dv = dt (a_T sum_k w_k b3(tau_k) - g), position by the same nodes for the double integral,
 * dp = dt v0 + dt^2 (a_T sum_k w_k (1 - tau_k) b3(tau_k) - g / 2). The attitude reaches the
 * nodes by three chained rotations, one per span between nodes, each the second-order Magnus
 * expansion of that span's rate history in closed form,
 * theta_k = w_d h_k + (w0 - w_d) lag_span[k] + (w_d x w0) magnus_span[k]
 * (the commutator term of a span starting at t_k carries e^{-C t_k}, because w_d x w(t_k) =
 * e^{-C t_k} w_d x w0). Against CVODE on the standard state set (`imcbf accuracy`) the largest
 * h_I error is 0.64 mm at 30 ms steps and 6.2 mm at 50 ms (docs/user-guide.md section 7.2).
 */
static inline void step_lag_exact(const imcbf_quad_model_t *m, const imcbf_step_coeffs_t *c,
                                  const imcbf_quad_state_t *x, const imcbf_quad_input_t *u, imcbf_quad_state_t *xn)
{
    imcbf_real_t dw[3];
    imcbf_real_t th[3];
    imcbf_real_t q1[4];
    imcbf_real_t q2[4];
    imcbf_real_t b0[3];
    imcbf_real_t b1[3];
    imcbf_real_t b2[3];
    imcbf_real_t b3[3];
    const imcbf_real_t dt = c->dt;
    const imcbf_real_t at12 = quad_thrust(m, u->throttle) / IMCBF_REAL(12.0);
    /* w_d x (w0 - w_d) = w_d x w0 */
    const imcbf_real_t cross[3] = {(u->rate[1] * x->w[2]) - (u->rate[2] * x->w[1]),
                                   (u->rate[2] * x->w[0]) - (u->rate[0] * x->w[2]),
                                   (u->rate[0] * x->w[1]) - (u->rate[1] * x->w[0])};
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        dw[i] = x->w[i] - u->rate[i];
        xn->w[i] = u->rate[i] + (dw[i] * c->decay);
        th[i] = (u->rate[i] * c->span_short) + (dw[i] * c->lag_span[0]) + (cross[i] * c->magnus_span[0]);
    }
    quad_rotate(x->q, th, q1);
    for (i = 0U; i < 3U; i++) {
        th[i] = (u->rate[i] * c->span_mid) + (dw[i] * c->lag_span[1]) + (cross[i] * c->magnus_span[1]);
    }
    quad_rotate(q1, th, q2);
    for (i = 0U; i < 3U; i++) {
        th[i] = (u->rate[i] * c->span_short) + (dw[i] * c->lag_span[2]) + (cross[i] * c->magnus_span[2]);
    }
    quad_rotate(q2, th, xn->q);
    quad_body_z(x->q, b0);
    quad_body_z(q1, b1);
    quad_body_z(q2, b2);
    quad_body_z(xn->q, b3);
    for (i = 0U; i < 3U; i++) {
        const imcbf_real_t g = (i == 2U) ? m->gravity : IMCBF_REAL(0.0);
        const imcbf_real_t inner = IMCBF_REAL(5.0) * (b1[i] + b2[i]);
        /* 5 (1 - tau_1) = 5 tau_2 and 5 (1 - tau_2) = 5 tau_1 */
        const imcbf_real_t inner_p = IMCBF_REAL(5.0) * ((LOBATTO_TAU2 * b1[i]) + (LOBATTO_TAU1 * b2[i]));
        xn->v[i] = x->v[i] + (dt * ((at12 * (b0[i] + inner + b3[i])) - g));
        xn->p[i] = x->p[i] + (dt * x->v[i]) + (dt * dt * ((at12 * (b0[i] + inner_p)) - (IMCBF_REAL(0.5) * g)));
    }
}

/** One step of the configured integrator with u held, then re-bounding. Returns the limit flag. */
static inline uint32_t quad_step(const imcbf_filter_t *f, const imcbf_step_coeffs_t *c, const imcbf_quad_state_t *x,
                                 const imcbf_quad_input_t *u, imcbf_quad_state_t *xn)
{
    const imcbf_quad_model_t *m = &f->cfg.model;
    if (f->cfg.settings.integrator == IMCBF_INTEGRATOR_EULER) {
        quad_step_euler(m, c->dt, x, u, xn);
    } else if (f->cfg.settings.integrator == IMCBF_INTEGRATOR_RK4) {
        quad_step_rk4(m, c->dt, x, u, xn);
    } else {
        step_lag_exact(m, c, x, u, xn);
    }
    return quad_rebound(m, xn);
}

/** Between-samples margin of one interval. Distance form: constant; paper form: from speed. */
static inline imcbf_real_t quad_dip(const imcbf_filter_t *f, const imcbf_step_coeffs_t *c,
                                    const imcbf_quad_state_t *xa, const imcbf_quad_state_t *xb)
{
    imcbf_real_t dip = c->dip;
    if (f->cfg.fence.form == IMCBF_FENCE_PAPER_BOX) {
        /* h_i = r^2 - d^2: h'' = -2 d'^2 - 2 d d'' >= -2 (v^2 + r a). */
        const imcbf_real_t sa = IMCBF_SQRT(imcbf_dot3(xa->v, xa->v));
        const imcbf_real_t sb = IMCBF_SQRT(imcbf_dot3(xb->v, xb->v));
        const imcbf_real_t vb = imcbf_max(sa, sb) + (f->accel_bound * c->dt * IMCBF_REAL(0.5));
        const imcbf_real_t r = imcbf_max(imcbf_max(f->cfg.fence.box_half_size[0], f->cfg.fence.box_half_size[1]),
                                         f->cfg.fence.box_half_size[2]);
        dip = IMCBF_REAL(2.0) * ((vb * vb) + (r * f->accel_bound)) * c->dt * c->dt * IMCBF_REAL(0.125);
    }
    return dip;
}

/** Margin of the interval that ends now (integration margin and robust tube, units of h, from
 *  quad_tube_blend); writes the tube to *tube_out when it is not NULL. */
static inline imcbf_real_t quad_margin(const imcbf_filter_t *f, const imcbf_step_coeffs_t *c, imcbf_tube_state_t *e,
                                       imcbf_real_t a, imcbf_real_t sigma, imcbf_real_t *tube_out)
{
    const imcbf_real_t tube = quad_tube_blend(&f->cfg.fence, c, e, a, sigma);
    if (tube_out != NULL) {
        *tube_out = tube;
    }
    return f->cfg.settings.integration_margin + tube;
}

/* ------------------------------------------------------------------ prediction */


/** dst = src, field by field (see quad_predict for why not a struct assignment). */
static inline void quad_state_copy(imcbf_quad_state_t *dst, const imcbf_quad_state_t *src)
{
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        dst->p[i] = src->p[i];
        dst->v[i] = src->v[i];
        dst->w[i] = src->w[i];
    }
    for (i = 0U; i < 4U; i++) {
        dst->q[i] = src->q[i];
    }
}

/** dst = src, field by field. */
static inline void quad_scan_copy(quad_fence_scan_t *dst, const quad_fence_scan_t *src)
{
    dst->h = src->h;
    dst->active.kind = src->active.kind;
    dst->active.index = src->active.index;
    dst->v_push[0] = src->v_push[0];
    dst->v_push[1] = src->v_push[1];
    dst->v_push[2] = src->v_push[2];
    dst->push_reach = src->push_reach;
}

/** Speed toward a face constraint (m/s, >= 0); v_perp_min for anything that is not a face. */
static inline imcbf_real_t quad_v_perp(const imcbf_filter_t *f, imcbf_constraint_t active, const imcbf_quad_state_t *x)
{
    imcbf_real_t vp = f->cfg.settings.v_perp_min;
    if ((active.kind != IMCBF_CONSTRAINT_BACKUP_SET) && (active.kind != IMCBF_CONSTRAINT_NONE)) {
        imcbf_real_t n[3];
        quad_inward_normal(&f->cfg.fence, active, x->p, n);
        vp = imcbf_max(-imcbf_dot3(n, x->v), IMCBF_REAL(0.0));
    }
    return vp;
}

void imcbf_quad_predict(const imcbf_filter_t *f, const imcbf_quad_state_t *x0, const quad_fence_scan_t *s0,
                        const imcbf_quad_input_t *first, imcbf_real_t *plan_out, imcbf_quad_state_t *traj,
                        imcbf_real_t *tube_out, imcbf_prediction_t *res)
{
    const imcbf_settings_t *set = &f->cfg.settings;
    quad_backup_consts_t k;
    /* The step writes xn/sn, then they are copied field by field into x/s: a struct assignment
     * is a memcpy call on the M7 (8% of the step), and swapping pointers between two slots
     * makes Frama-C Eva merge the slots (weak updates), which loses every bound it proves. */
    imcbf_quad_state_t x_now;
    imcbf_quad_state_t x_next;
    imcbf_quad_state_t x_start;
    quad_fence_scan_t s_now;
    quad_fence_scan_t s_next;
    imcbf_quad_state_t *x = &x_now;
    imcbf_quad_state_t *xn = &x_next;
    quad_fence_scan_t *s = &s_now;
    quad_fence_scan_t *sn = &s_next;
    imcbf_real_t t = IMCBF_REAL(0.0);
    imcbf_tube_state_t tube;
    imcbf_real_t face_min;
    imcbf_real_t backup_set_h;
    imcbf_constraint_t face_active;
    quad_slide_t slide;
    uint32_t i;

    quad_state_copy(x, x0);
    quad_scan_copy(s, s0);
    quad_backup_consts(&f->cfg.model, f->accel_bound - f->cfg.model.gravity, f->tan_tilt, &k);
    imcbf_running_min_init(&res->first);
    imcbf_running_min_init(&res->tail);
    res->limit_hit = 0U;
    res->h_start = s0->h;
    imcbf_tube_start(&f->robust, IMCBF_SQRT(imcbf_dot3(x0->v, x0->v)),
                     imcbf_max(IMCBF_FABS(x0->w[0]), IMCBF_FABS(x0->w[1])), &tube);

    if (first != NULL) {
        res->limit_hit |= quad_step(f, &f->coeff_ctrl, x, first, xn);
        quad_fence_scan(&f->cfg.fence, &f->cfg.backup, xn->p, sn);
        /* the candidate is held with no feedback: its period grows the tube open loop */
        imcbf_running_min_interval(&res->first, s->h, sn->h, quad_dip(f, &f->coeff_ctrl, x, xn),
                                   quad_margin(f, &f->coeff_ctrl, &tube,
                                               imcbf_tube_accel(&f->robust, &tube,
                                                                quad_thrust(&f->cfg.model, first->throttle)),
                                               IMCBF_REAL(0.0), NULL),
                                   t, f->coeff_ctrl.dt, s->active, sn->active);
        t = f->coeff_ctrl.dt;
        quad_state_copy(x, xn);
        quad_scan_copy(s, sn);
    }
    quad_state_copy(&x_start, x);
    quad_slide_start(&f->cfg.fence, &f->cfg.backup, x->p, x->v, &slide);
    quad_plan_state_to_array(x, &slide, res->start);
    if (traj != NULL) {
        traj[0] = *x;
    }
    if (tube_out != NULL) {
        tube_out[0] = imcbf_robust_tube_h(&f->cfg.fence, tube.e_p);
    }
    for (i = 0U; i < imcbf_count_cap(set->steps, IMCBF_MAX_STEPS); i++) {
        const imcbf_step_coeffs_t *c = (i < set->fine_steps) ? &f->coeff_fine : &f->coeff_step;
        imcbf_quad_input_t u;
        quad_backup_reserve_t reserve;
        imcbf_real_t v_d[3];
        imcbf_real_t a_err;
        quad_desired_velocity(s->v_push, &slide, v_d);
        quad_backup(&f->cfg.model, &f->cfg.backup, &k, x, v_d, &u, &reserve);
        quad_slide_advance(&f->cfg.backup, c->dt, &slide);
        if (plan_out != NULL) {
            quad_input_to_array(&u, &plan_out[(size_t)i * IMCBF_QUAD_INPUTS]);
        }
        res->limit_hit |= quad_step(f, c, x, &u, xn);
        quad_fence_scan(&f->cfg.fence, &f->cfg.backup, xn->p, sn);
        a_err = imcbf_tube_accel(&f->robust, &tube, quad_thrust(&f->cfg.model, u.throttle));
        imcbf_running_min_interval(
            &res->tail, s->h, sn->h, quad_dip(f, c, x, xn),
            quad_margin(f, c, &tube, a_err,
                        quad_tube_authority(&f->cfg.backup, &f->cfg.fence, &f->robust, c, &tube, a_err, &reserve,
                                            imcbf_max(s->push_reach, sn->push_reach)),
                        (tube_out != NULL) ? &tube_out[i + 1U] : NULL),
            t, t + c->dt, s->active, sn->active);
        t += c->dt;
        quad_state_copy(x, xn);
        quad_scan_copy(s, sn);
        if (traj != NULL) {
            traj[i + 1U] = *x;
        }
    }
    {
        imcbf_constraint_t backup_set;
        backup_set.kind = IMCBF_CONSTRAINT_BACKUP_SET;
        backup_set.index = 0U;
#if defined(IMCBF_PLANTED_BUG)
        /* TEST ONLY (CMake option IMCBF_PLANTED_BUG, off by default, never in firmware): the
         * prediction over-states the distance to the fence by 0.5 m, so the campaign and the
         * invariance fuzzer must report violations (tools/scripts/planted-bug.sh). */
        res->first.value += IMCBF_REAL(0.5);
        res->tail.value += IMCBF_REAL(0.5);
#endif
        face_min = res->tail.value;
        face_active = res->tail.active;
        backup_set_h = quad_backup_set(&f->cfg.backup, x->v, s->v_push);
        imcbf_running_min_add(&res->tail, backup_set_h, t, backup_set);
    }
    if (res->limit_hit != 0U) {
        /* A prediction that reaches the edge of the domain is not trusted: count it unsafe. */
        res->tail.value = imcbf_min(res->tail.value, IMCBF_REAL(-1.0));
    }
    {
        /* lambda: the minimum of the regulation of the fence part (scaled by the speed toward its
         * face at the start of the backup flow, (19)) and of the backup-set part (not a face, so
         * scaled by v_perp_min). The minimum of the two lambdas, not the lambda of the minimum h,
         * keeps lambda continuous when the attaining term switches. 0 whenever h_I <= 0. */
        const imcbf_real_t vp = quad_v_perp(f, face_active, &x_start);
        /* (10) sharpened with the approach speed: the fence part enters as h_I (1 + v_perp / v_ref) */
        const imcbf_real_t sharpen = ((set->regulation == IMCBF_REGULATION_EXP) && (set->beta_speed_ref > IMCBF_REAL(0.0)))
                                         ? (IMCBF_REAL(1.0) + (imcbf_min(vp, set->v_perp_max) /
                                                               imcbf_max(set->beta_speed_ref, IMCBF_TINY)))
                                         : IMCBF_REAL(1.0);
        const imcbf_real_t lf = imcbf_regulation(set, face_min * sharpen, vp);
        const imcbf_real_t lb = imcbf_regulation(set, backup_set_h, set->v_perp_min);
        res->v_perp = vp;
        res->lambda = (res->tail.value > IMCBF_REAL(0.0)) ? imcbf_min(lf, lb) : IMCBF_REAL(0.0);
    }
}

void imcbf_quad_advance(const imcbf_filter_t *f, const imcbf_quad_state_t *x, const imcbf_quad_input_t *u,
                        imcbf_quad_state_t *xn)
{
    (void)quad_step(f, &f->coeff_ctrl, x, u, xn);
}

/* ---------------------------------------------------------------- held input over a duration */

/** Normalise the quaternion; each component bounded to [-1, 1] (imcbf_unit_bound: the box of
 *  the next hold for Frama-C Eva; a NaN passes, for the caller's validation to reject). */
static void normalise_q(imcbf_quad_state_t *x)
{
    const imcbf_real_t n2 = (x->q[0] * x->q[0]) + (x->q[1] * x->q[1]) + (x->q[2] * x->q[2]) + (x->q[3] * x->q[3]);
    const imcbf_real_t inv = IMCBF_REAL(1.0) / IMCBF_SQRT(imcbf_max(n2, IMCBF_TINY));
    uint32_t i;
    for (i = 0U; i < 4U; i++) {
        x->q[i] = imcbf_unit_bound(x->q[i] * inv);
    }
}

/** Hold u for duration (0 <= duration <= IMCBF_LATENCY_MAX_DELAY_S, checked by the caller). */
static void hold(const imcbf_quad_model_t *m, const imcbf_quad_input_t *u, imcbf_real_t duration, imcbf_quad_state_t *x)
{
    const imcbf_real_t ratio = duration / IMCBF_QUAD_HOLD_MAX_SUBSTEP_S;
    uint32_t n = (uint32_t)ratio;
    uint32_t i;
    /* a span that the microsecond conversion rounds a hair above a whole number of sub-steps
     * (2,500 us * 1e-6 against 0.0025) takes no extra sub-step */
    n += ((((imcbf_real_t)n) + IMCBF_REAL(1.0e-4)) < ratio) ? 1U : 0U;
    n = (n > HOLD_MAX_SUBSTEPS) ? HOLD_MAX_SUBSTEPS : n;
    if (n > 0U) {
        const imcbf_real_t h = duration / (imcbf_real_t)n;
        /* Frama-C Eva follows each sub-step on its own (merged, they lose every bound of the
         * state: proofs/eva/README.md) */
        /*@ loop unroll HOLD_MAX_SUBSTEPS; */
        for (i = 0U; i < n; i++) {
            imcbf_quad_state_t xn;
            quad_step_rk4(m, h, x, u, &xn);
            *x = xn;
        }
        normalise_q(x);
    }
}

imcbf_error_t imcbf_quad_predict_held(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x,
                                      const imcbf_quad_input_t *u, imcbf_real_t duration_s,
                                      imcbf_quad_state_t *x_out)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (x != NULL) && (u != NULL) && (x_out != NULL)) {
        *x_out = *x;
        err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        if ((imcbf_is_finite(duration_s) != 0U) && (duration_s >= IMCBF_REAL(0.0)) &&
            (duration_s <= IMCBF_QUAD_HOLD_MAX_S)) {
            hold(model, u, duration_s, x_out);
            err = IMCBF_OK;
        }
    }
    return err;
}

