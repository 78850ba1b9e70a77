/**
 * @file imcbf_filter.c
 * @brief The quadrotor filter: backup-flow prediction (specialised, inlined), ImCBF (7),
 *        regulation (9)/(10)/(19), certified sampled-data mode and the paper mode.
 */
#include <string.h>
#include "imcbf/imcbf_filter.h"
#include "imcbf_quad_core.h"
#include "imcbf_engine.h"
#include "imcbf_robust.h"
#include "imcbf_check.h"

/* ------------------------------------------------------------------ config */

void imcbf_default_config(imcbf_config_t *cfg)
{
    if (cfg != NULL) {
        imcbf_quad_default_model(&cfg->model);
        imcbf_fence_default(&cfg->fence);
        imcbf_backup_default_config(&cfg->backup);
        imcbf_default_settings(&cfg->settings);
    }
}

/**
 * The stopping margin: the least value of h at which a drone hovering at rest can be certified.
 * On the model the backup holds such a state where it is (no push-off once every constraint is
 * delta away; opposite push-offs balance in a narrower box), so along its prediction h stays
 * h(p) and the last interval's bound is h(p) - dip - integration_margin - tube(t_end), t_end the
 * end of the horizon (after the candidate's control period in certified mode). A fence with no
 * position where h reaches this margin has no certifiable state: the filter could only stay in
 * backup. dip is the between-samples margin of the last step at rest (paper form: speed
 * a dt / 2 within the step).
 */
static imcbf_real_t stopping_margin(const imcbf_config_t *cfg)
{
    const imcbf_settings_t *s = &cfg->settings;
    const imcbf_real_t dt = (s->fine_steps < s->steps) ? s->step_dt : s->fine_step_dt;
    const uint32_t tail_steps = s->steps - s->fine_steps;
    const imcbf_real_t horizon = ((imcbf_real_t)s->fine_steps * s->fine_step_dt) +
                                 ((imcbf_real_t)tail_steps * s->step_dt);
    const imcbf_real_t t_end = horizon + ((s->mode == IMCBF_MODE_CERTIFIED) ? s->control_period : IMCBF_REAL(0.0));
    const imcbf_real_t accel = quad_thrust(&cfg->model, cfg->model.throttle_max) + cfg->model.gravity;
    imcbf_real_t dip = accel * dt * dt * IMCBF_REAL(0.125);
    if (cfg->fence.form == IMCBF_FENCE_PAPER_BOX) {
        const imcbf_real_t r = imcbf_max(imcbf_max(cfg->fence.box_half_size[0], cfg->fence.box_half_size[1]),
                                         cfg->fence.box_half_size[2]);
        const imcbf_real_t vb = accel * dt * IMCBF_REAL(0.5);
        dip = IMCBF_REAL(2.0) * ((vb * vb) + (r * accel)) * dt * dt * IMCBF_REAL(0.125);
    }
    return s->integration_margin + dip + imcbf_robust_tube(s, &cfg->fence, t_end);
}

/** The rules between the parts of a configuration whose parts are valid each. */
static imcbf_error_t config_rules(const imcbf_config_t *cfg, imcbf_validation_t *report)
{
    imcbf_check_t c;
    const imcbf_settings_t *s = &cfg->settings;
    const imcbf_real_t longest = imcbf_max(s->step_dt, s->fine_step_dt);
    const imcbf_real_t limit = cfg->model.position_limit;
    imcbf_fence_room_t room;
    imcbf_check_begin(&c, IMCBF_PART_SETTINGS, IMCBF_ERR_INVALID_SETTINGS);
    /* The rotation series of quad_rotate is accurate for |theta| <= 2 rad per step. */
    imcbf_check_rule(&c, ((cfg->model.body_rate_limit * longest) <= IMCBF_REAL(2.0)) ? 1U : 0U,
                     (s->step_dt >= s->fine_step_dt) ? "step_dt" : "fine_step_dt", IMCBF_VALIDATION_NO_INDEX,
                     IMCBF_RULE_ROTATION_PER_STEP, "model.body_rate_limit", "s", longest,
                     IMCBF_REAL(2.0) / cfg->model.body_rate_limit);
    imcbf_check_part(&c, IMCBF_PART_FENCE, IMCBF_ERR_INVALID_FENCE);
    if (imcbf_check_ok(&c) != 0U) {
        /* Every position the fence allows must be a state the filter accepts. */
        imcbf_fence_room(&cfg->fence, IMCBF_REAL(0.0), IMCBF_FENCE_COORD_MAX, &room);
        imcbf_check_rule(&c, (room.extent <= limit) ? 1U : 0U, "", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_OUTSIDE_DOMAIN, "model.position_limit", "m", room.extent, limit);
    }
    if (imcbf_check_ok(&c) != 0U) {
        const imcbf_real_t margin = stopping_margin(cfg);
        imcbf_fence_room(&cfg->fence, margin, limit, &room);
        imcbf_check_rule(&c, room.has_room, "", IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_TOO_SMALL, "",
                         (cfg->fence.form == IMCBF_FENCE_PAPER_BOX) ? "m^2" : "m", IMCBF_REAL(0.0), margin);
    }
    return imcbf_check_end(&c, report);
}

imcbf_error_t imcbf_validate_config(const imcbf_config_t *cfg, imcbf_validation_t *report)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    imcbf_validation_t part;
    if (cfg == NULL) {
        imcbf_check_t c;
        imcbf_check_begin(&c, IMCBF_PART_INIT, IMCBF_ERR_NULL_POINTER);
        imcbf_check_null(&c, "cfg");
        err = imcbf_check_end(&c, &part);
    } else {
        err = imcbf_quad_validate_model(&cfg->model, &part);
        if (err == IMCBF_OK) {
            err = imcbf_fence_validate(&cfg->fence, &part);
        }
        if (err == IMCBF_OK) {
            err = imcbf_backup_validate_config(&cfg->backup, &part);
        }
        if (err == IMCBF_OK) {
            err = imcbf_validate_settings(&cfg->settings, &part);
        }
        if (err == IMCBF_OK) {
            err = config_rules(cfg, &part);
        }
    }
    if (report != NULL) {
        *report = part;
    }
    return err;
}

static void step_coeffs(imcbf_step_coeffs_t *c, imcbf_real_t dt, imcbf_real_t rate_lag, imcbf_real_t accel_bound)
{
    c->dt = dt;
    c->decay = IMCBF_EXP(-rate_lag * dt);
    c->decay_half = IMCBF_EXP(-rate_lag * dt * IMCBF_REAL(0.5));
    c->lag_integral = (IMCBF_REAL(1.0) - c->decay) / rate_lag;
    c->lag_integral_half = (IMCBF_REAL(1.0) - c->decay_half) / rate_lag;
    c->dip = accel_bound * dt * dt * IMCBF_REAL(0.125);
    c->magnus = (((IMCBF_REAL(2.0) - ((IMCBF_REAL(2.0) + (rate_lag * dt)) * c->decay)) / (rate_lag * rate_lag)) -
                 (dt / rate_lag));
    c->magnus_half = (((IMCBF_REAL(2.0) - ((IMCBF_REAL(2.0) + (rate_lag * dt * IMCBF_REAL(0.5))) * c->decay_half)) /
                       (rate_lag * rate_lag)) -
                      ((dt * IMCBF_REAL(0.5)) / rate_lag));
}

static void hover_input(const imcbf_filter_t *f, imcbf_quad_input_t *u)
{
    u->throttle = f->hover_throttle;
    u->rate[0] = IMCBF_REAL(0.0);
    u->rate[1] = IMCBF_REAL(0.0);
    u->rate[2] = IMCBF_REAL(0.0);
}

imcbf_error_t imcbf_filter_init(imcbf_filter_t *filter, const imcbf_config_t *cfg,
                                imcbf_real_t *plan_buffer, uint32_t plan_buffer_len)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((filter != NULL) && (cfg != NULL) && (plan_buffer != NULL)) {
        err = imcbf_validate_config(cfg, NULL);
        if ((err == IMCBF_OK) && (plan_buffer_len < IMCBF_PLAN_BUFFER_LEN(cfg->settings.steps, IMCBF_QUAD_INPUTS))) {
            err = IMCBF_ERR_BUFFER_TOO_SMALL;
        }
        if (err == IMCBF_OK) {
            const imcbf_settings_t *s = &cfg->settings;
            (void)memset(filter, 0, sizeof(*filter));
            filter->cfg = *cfg;
            filter->accel_bound = quad_thrust(&cfg->model, cfg->model.throttle_max) + cfg->model.gravity;
            /* tilt_max <= 89 deg (validated): tan <= 57.29. The clamp is a no-op that gives the
             * bound to an analysis that only knows tan() returns a finite value (Frama-C's libc). */
            filter->tan_tilt = imcbf_clamp(IMCBF_TAN(cfg->backup.tilt_max), IMCBF_REAL(0.0), IMCBF_REAL(57.3));
            filter->hover_throttle = quad_throttle_for(&cfg->model, cfg->model.gravity);
            step_coeffs(&filter->coeff_step, s->step_dt, cfg->model.rate_lag, filter->accel_bound);
            step_coeffs(&filter->coeff_fine, s->fine_step_dt, cfg->model.rate_lag, filter->accel_bound);
            step_coeffs(&filter->coeff_ctrl, s->control_period, cfg->model.rate_lag, filter->accel_bound);
            imcbf_plan_setup(&filter->plan, plan_buffer, IMCBF_QUAD_INPUTS, s);
            filter->lambda_next = IMCBF_REAL(0.0);
            hover_input(filter, &filter->last_output);
            filter->magic = IMCBF_MAGIC;
        }
    }
    return err;
}

imcbf_error_t imcbf_filter_reset(imcbf_filter_t *filter)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (filter != NULL) {
        err = IMCBF_ERR_NOT_INITIALISED;
        if (filter->magic == IMCBF_MAGIC) {
            imcbf_plan_clear(&filter->plan);
            filter->lambda_next = IMCBF_REAL(0.0);
            hover_input(filter, &filter->last_output);
            err = IMCBF_OK;
        }
    }
    return err;
}

/* ------------------------------------------------------------------ integration */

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
 * Lag-exact step with the input held: w(t) = w_d + (w0 - w_d) e^{-Ct} exactly; the attitude
 * is rotated by the second-order Magnus expansion of that rate history, in closed form:
 * theta = int w + 1/2 (w_d x (w0 - w_d)) [(2 - (2 + C dt) e^{-C dt}) / C^2 - dt / C]
 * (the commutator term; it cuts the rotation error of a 5 ms step from 5e-5 to 5e-8 for rates
 * of 10 rad/s, checked against a fine RK4 of q' = 1/2 q (x) w(t)); thrust
 * direction sampled at 0, dt/2 and dt, velocity by Simpson's rule and position by the
 * matching rule for the double integral, dp = dt v0 + dt^2 (a_0 + 2 a_half) / 6.
 */
static inline void step_lag_exact(const imcbf_quad_model_t *m, const imcbf_step_coeffs_t *c,
                                  const imcbf_quad_state_t *x, const imcbf_quad_input_t *u, imcbf_quad_state_t *xn)
{
    imcbf_real_t th_half[3];
    imcbf_real_t th_full[3];
    imcbf_real_t q_half[4];
    imcbf_real_t b0[3];
    imcbf_real_t bh[3];
    imcbf_real_t b1[3];
    const imcbf_real_t dt = c->dt;
    const imcbf_real_t at = quad_thrust(m, u->throttle);
    const imcbf_real_t at6 = at / IMCBF_REAL(6.0);
    uint32_t i;
    /* w_d x (w0 - w_d) = w_d x w0 */
    const imcbf_real_t cx = (u->rate[1] * x->w[2]) - (u->rate[2] * x->w[1]);
    const imcbf_real_t cy = (u->rate[2] * x->w[0]) - (u->rate[0] * x->w[2]);
    const imcbf_real_t cz = (u->rate[0] * x->w[1]) - (u->rate[1] * x->w[0]);
    const imcbf_real_t cross[3] = {cx, cy, cz};
    for (i = 0U; i < 3U; i++) {
        const imcbf_real_t dw = x->w[i] - u->rate[i];
        th_half[i] = (u->rate[i] * dt * IMCBF_REAL(0.5)) + (dw * c->lag_integral_half) +
                     (IMCBF_REAL(0.5) * c->magnus_half * cross[i]);
        th_full[i] = (u->rate[i] * dt) + (dw * c->lag_integral) + (IMCBF_REAL(0.5) * c->magnus * cross[i]);
        xn->w[i] = u->rate[i] + (dw * c->decay);
    }
    quad_rotate(x->q, th_half, q_half);
    quad_rotate(x->q, th_full, xn->q);
    quad_body_z(x->q, b0);
    quad_body_z(q_half, bh);
    quad_body_z(xn->q, b1);
    for (i = 0U; i < 3U; i++) {
        const imcbf_real_t g = (i == 2U) ? m->gravity : IMCBF_REAL(0.0);
        xn->v[i] = x->v[i] + (dt * ((at6 * (b0[i] + (IMCBF_REAL(4.0) * bh[i]) + b1[i])) - g));
        xn->p[i] = x->p[i] + (dt * x->v[i]) +
                   (dt * dt * ((at6 * (b0[i] + (IMCBF_REAL(2.0) * bh[i]))) - (IMCBF_REAL(0.5) * g)));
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

/* ---- issue 9 hook: margin of an interval ending at t_end (s from the measured state) ---- */
static inline imcbf_real_t quad_margin(const imcbf_filter_t *f, imcbf_real_t t_end)
{
    return f->cfg.settings.integration_margin + imcbf_robust_tube(&f->cfg.settings, &f->cfg.fence, t_end);
}
/* ---- end of issue 9 hook ---- */

/* ------------------------------------------------------------------ prediction */

typedef struct {
    imcbf_running_min_t first; /**< Certified mode: the candidate's control period. */
    imcbf_running_min_t tail;  /**< The backup flow, including h_B at its end: h_I. */
    imcbf_real_t face_min;     /**< The fence part of h_I (min over the tail's intervals). */
    imcbf_constraint_t face_active; /**< The face attaining face_min. */
    imcbf_real_t backup_set_h; /**< h_B at the end of the horizon. */
    imcbf_quad_state_t start;  /**< State where the backup flow starts (x_{k+1} or x_k). */
    uint32_t limit_hit;        /**< 1 if any step hit a domain limit. */
} quad_prediction_t;

static inline void input_to_array(const imcbf_quad_input_t *u, imcbf_real_t a[IMCBF_QUAD_INPUTS])
{
    a[0] = u->throttle;
    a[1] = u->rate[0];
    a[2] = u->rate[1];
    a[3] = u->rate[2];
}

static inline void array_to_input(const imcbf_real_t a[IMCBF_QUAD_INPUTS], imcbf_quad_input_t *u)
{
    u->throttle = a[0];
    u->rate[0] = a[1];
    u->rate[1] = a[2];
    u->rate[2] = a[3];
}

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
}

/**
 * Simulate from x0 (whose fence scan is s0): optionally one control period with `first`
 * held, then the backup policy (pi with zero-order hold per integrator step) for `steps`
 * steps. Writes the backup inputs to plan_out (steps * 4 reals) and the states to traj
 * (steps + 1 states, from the start of the backup flow) when those are not NULL.
 */
static void quad_predict(const imcbf_filter_t *f, const imcbf_quad_state_t *x0, const quad_fence_scan_t *s0,
                         const imcbf_quad_input_t *first, imcbf_real_t *plan_out, imcbf_quad_state_t *traj,
                         quad_prediction_t *res)
{
    const imcbf_settings_t *set = &f->cfg.settings;
    quad_backup_consts_t k;
    /* The step writes xn/sn, then they are copied field by field into x/s: a struct assignment
     * is a memcpy call on the M7 (8% of the step), and swapping pointers between two slots
     * makes Frama-C Eva merge the slots (weak updates), which loses every bound it proves. */
    imcbf_quad_state_t x_now;
    imcbf_quad_state_t x_next;
    quad_fence_scan_t s_now;
    quad_fence_scan_t s_next;
    imcbf_quad_state_t *x = &x_now;
    imcbf_quad_state_t *xn = &x_next;
    quad_fence_scan_t *s = &s_now;
    quad_fence_scan_t *sn = &s_next;
    imcbf_real_t t = IMCBF_REAL(0.0);
    uint32_t i;

    quad_state_copy(x, x0);
    quad_scan_copy(s, s0);
    k.accel_max = f->accel_bound - f->cfg.model.gravity;
    k.tan_tilt = f->tan_tilt;
    imcbf_running_min_init(&res->first);
    imcbf_running_min_init(&res->tail);
    res->limit_hit = 0U;

    if (first != NULL) {
        res->limit_hit |= quad_step(f, &f->coeff_ctrl, x, first, xn);
        quad_fence_scan(&f->cfg.fence, &f->cfg.backup, xn->p, sn);
        imcbf_running_min_add(&res->first,
                              imcbf_interval_bound(s->h, sn->h, quad_dip(f, &f->coeff_ctrl, x, xn),
                                                   quad_margin(f, f->coeff_ctrl.dt)),
                              (s->h <= sn->h) ? t : f->coeff_ctrl.dt, (s->h <= sn->h) ? s->active : sn->active);
        t = f->coeff_ctrl.dt;
        quad_state_copy(x, xn);
        quad_scan_copy(s, sn);
    }
    res->start = *x;
    if (traj != NULL) {
        traj[0] = *x;
    }
    for (i = 0U; (i < set->steps) && (i < IMCBF_MAX_STEPS); i++) {
        const imcbf_step_coeffs_t *c = (i < set->fine_steps) ? &f->coeff_fine : &f->coeff_step;
        imcbf_quad_input_t u;
        quad_backup(&f->cfg.model, &f->cfg.backup, &k, x, s->v_push, &u);
        if (plan_out != NULL) {
            input_to_array(&u, &plan_out[(size_t)i * IMCBF_QUAD_INPUTS]);
        }
        res->limit_hit |= quad_step(f, c, x, &u, xn);
        quad_fence_scan(&f->cfg.fence, &f->cfg.backup, xn->p, sn);
        imcbf_running_min_add(&res->tail,
                              imcbf_interval_bound(s->h, sn->h, quad_dip(f, c, x, xn), quad_margin(f, t + c->dt)),
                              (s->h <= sn->h) ? t : (t + c->dt), (s->h <= sn->h) ? s->active : sn->active);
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
        res->face_min = res->tail.value;
        res->face_active = res->tail.active;
        res->backup_set_h = quad_backup_set(&f->cfg.backup, x->v, s->v_push);
        imcbf_running_min_add(&res->tail, res->backup_set_h, t, backup_set);
    }
    if (res->limit_hit != 0U) {
        /* A prediction that reaches the edge of the domain is not trusted: count it unsafe. */
        res->tail.value = imcbf_min(res->tail.value, IMCBF_REAL(-1.0));
    }
}

/** Speed toward a face constraint (m/s, >= 0); v_perp_min for anything that is not a face. */
static imcbf_real_t quad_v_perp(const imcbf_filter_t *f, imcbf_constraint_t active, const imcbf_quad_state_t *x)
{
    imcbf_real_t vp = f->cfg.settings.v_perp_min;
    if ((active.kind != IMCBF_CONSTRAINT_BACKUP_SET) && (active.kind != IMCBF_CONSTRAINT_NONE)) {
        imcbf_real_t n[3];
        quad_inward_normal(&f->cfg.fence, active, x->p, n);
        vp = imcbf_max(-imcbf_dot3(n, x->v), IMCBF_REAL(0.0));
    }
    return vp;
}

/**
 * lambda from a prediction: the minimum of the regulation of the fence part (scaled by the
 * speed toward its face, (19)) and of the backup-set part (which is not a face, so it is scaled
 * by v_perp_min). Taking the minimum of the two lambdas (not the lambda of the minimum h) keeps
 * lambda continuous when the attaining term switches. 0 whenever h_I <= 0.
 * @param x state whose velocity gives v_perp (x_k in paper mode, the predicted x_{k+1} otherwise).
 */
static imcbf_real_t quad_lambda(const imcbf_filter_t *f, const quad_prediction_t *pred, const imcbf_quad_state_t *x,
                                imcbf_real_t *v_perp)
{
    const imcbf_settings_t *s = &f->cfg.settings;
    const imcbf_real_t lf = imcbf_regulation(s, pred->face_min, quad_v_perp(f, pred->face_active, x));
    const imcbf_real_t lb = imcbf_regulation(s, pred->backup_set_h, s->v_perp_min);
    *v_perp = quad_v_perp(f, pred->face_active, x);
    return (pred->tail.value > IMCBF_REAL(0.0)) ? imcbf_min(lf, lb) : IMCBF_REAL(0.0);
}

/* ------------------------------------------------------------------ step */

static void diag_clear(imcbf_diagnostics_t *d, imcbf_error_t err)
{
    (void)memset(d, 0, sizeof(*d));
    d->status = IMCBF_STATUS_REJECTED_HOLD;
    d->error = err;
    d->h = IMCBF_H_INVALID;
    d->h_implicit = IMCBF_H_INVALID;
    d->time_to_violation_s = IMCBF_REAL(-1.0);
}

/** A finite, in-domain stand-in state for the fixed-time path when the measured one is rejected. */
static void standin_state(imcbf_quad_state_t *x)
{
    (void)memset(x, 0, sizeof(*x));
    x->q[0] = IMCBF_REAL(1.0);
}

imcbf_error_t imcbf_filter_step(imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                const imcbf_quad_input_t *pilot, imcbf_quad_input_t *out,
                                imcbf_diagnostics_t *diag)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    imcbf_diagnostics_t d;

    if ((filter == NULL) || (state == NULL) || (pilot == NULL) || (out == NULL) ||
        (filter->magic != IMCBF_MAGIC)) {
        err = ((filter != NULL) && (state != NULL) && (pilot != NULL) && (out != NULL))
                  ? IMCBF_ERR_NOT_INITIALISED : IMCBF_ERR_NULL_POINTER;
        diag_clear(&d, err);
        if (out != NULL) {
            if ((filter != NULL) && (filter->magic == IMCBF_MAGIC)) {
                hover_input(filter, out);
            } else {
                (void)memset(out, 0, sizeof(*out));
            }
        }
    } else {
        const imcbf_error_t state_err = imcbf_quad_validate_state(&filter->cfg.model, state);
        const uint32_t state_ok = (state_err == IMCBF_OK) ? 1U : 0U;
        const uint32_t pilot_ok = quad_input_finite(pilot);
        const uint32_t certified_mode = (filter->cfg.settings.mode == IMCBF_MODE_CERTIFIED) ? 1U : 0U;
        imcbf_quad_state_t xs;
        imcbf_quad_input_t pilot_c;
        imcbf_quad_input_t u_pi;
        imcbf_quad_input_t cand;
        imcbf_quad_input_t applied;
        imcbf_real_t a_des[IMCBF_QUAD_INPUTS];
        imcbf_real_t a_pi[IMCBF_QUAD_INPUTS];
        imcbf_real_t a_out[IMCBF_QUAD_INPUTS];
        quad_fence_scan_t s0;
        quad_prediction_t pred;
        imcbf_real_t lambda;
        uint32_t candidate_applied;

        if (state_ok == 0U) {
            err = state_err;
        } else if (pilot_ok == 0U) {
            err = IMCBF_ERR_NONFINITE_INPUT;
        } else {
            err = IMCBF_OK;
        }
        diag_clear(&d, err);

        /* Fixed time: a rejected state or input is replaced by a stand-in and the same
         * computation runs; its result is then discarded by the selections below. */
        if (state_ok != 0U) {
            xs = *state;
        } else {
            standin_state(&xs);
        }
        if (pilot_ok != 0U) {
            pilot_c = *pilot;
        } else {
            hover_input(filter, &pilot_c);
        }
        d.pilot_clamped = quad_clamp_input(&filter->cfg.model, &pilot_c) & pilot_ok;

        quad_fence_scan(&filter->cfg.fence, &filter->cfg.backup, xs.p, &s0);
        {
            quad_backup_consts_t k;
            k.accel_max = filter->accel_bound - filter->cfg.model.gravity;
            k.tan_tilt = filter->tan_tilt;
            quad_backup(&filter->cfg.model, &filter->cfg.backup, &k, &xs, s0.v_push, &u_pi);
        }
        input_to_array(&pilot_c, a_des);
        input_to_array(&u_pi, a_pi);

        if (certified_mode != 0U) {
            /* Candidate: blend with the lambda certified by the previous step's tail. */
            lambda = (pilot_ok != 0U) ? filter->lambda_next : IMCBF_REAL(0.0);
            imcbf_blend(lambda, a_des, a_pi, IMCBF_QUAD_INPUTS, a_out);
            array_to_input(a_out, &cand);
            quad_predict(filter, &xs, &s0, &cand, imcbf_plan_scratch(&filter->plan), NULL, &pred);
            candidate_applied = ((state_ok != 0U) && (pred.first.value >= IMCBF_REAL(0.0)) &&
                                 (pred.tail.value >= IMCBF_REAL(0.0)) && (pred.limit_hit == 0U)) ? 1U : 0U;
            if (candidate_applied != 0U) {
                applied = cand;
                imcbf_plan_commit(&filter->plan);
                filter->lambda_next = quad_lambda(filter, &pred, &pred.start, &d.v_perp);
                d.certified = 1U;
            } else {
                /* Fall back to exactly what the last passed check certified. */
                d.certified = imcbf_plan_follow(&filter->plan, a_out);
                if (d.certified != 0U) {
                    array_to_input(a_out, &applied);
                } else if (state_ok != 0U) {
                    applied = u_pi; /* no plan (first step, or plan ran out): fresh backup */
                } else {
                    applied = filter->last_output; /* nothing known: hold */
                }
                lambda = IMCBF_REAL(0.0);
                filter->lambda_next = IMCBF_REAL(0.0);
            }
            d.h_implicit = pred.tail.value;
            d.active = pred.tail.active;
            imcbf_check_times(&pred.first, &pred.tail, &d.time_of_min_s, &d.time_to_violation_s);
        } else {
            quad_predict(filter, &xs, &s0, NULL, NULL, NULL, &pred);
            lambda = quad_lambda(filter, &pred, &xs, &d.v_perp);
            lambda = (pilot_ok != 0U) ? lambda : IMCBF_REAL(0.0);
            imcbf_blend(lambda, a_des, a_pi, IMCBF_QUAD_INPUTS, a_out);
            array_to_input(a_out, &applied);
            if (state_ok == 0U) {
                applied = filter->last_output;
                lambda = IMCBF_REAL(0.0);
            }
            candidate_applied = state_ok;
            d.certified = ((state_ok != 0U) && (pred.tail.value >= IMCBF_REAL(0.0))) ? 1U : 0U;
            d.h_implicit = pred.tail.value;
            d.active = pred.tail.active;
            d.time_of_min_s = pred.tail.time_of_min;
            d.time_to_violation_s = pred.tail.time_to_violation;
        }
        /* Blends of two inputs in U stay in U; clamp anyway so that rounding cannot leave it. */
        (void)quad_clamp_input(&filter->cfg.model, &applied);
        *out = applied;
        filter->last_output = applied;

        d.lambda = lambda;
        d.lambda_next = filter->lambda_next;
        d.limit_hit = pred.limit_hit;
        d.h = (state_ok != 0U) ? s0.h : IMCBF_H_INVALID;
        d.status = imcbf_decide_status(state_ok, pilot_ok, candidate_applied, lambda);
        if (state_ok == 0U) {
            d.h_implicit = IMCBF_H_INVALID;
            d.certified = (certified_mode != 0U) ? d.certified : 0U;
        }
    }
    if (diag != NULL) {
        *diag = d;
    }
    return err;
}

imcbf_error_t imcbf_filter_evaluate(const imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                    imcbf_real_t *h_implicit, imcbf_diagnostics_t *diag)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    imcbf_diagnostics_t d;
    diag_clear(&d, err);
    if ((filter != NULL) && (state != NULL) && (h_implicit != NULL)) {
        *h_implicit = IMCBF_H_INVALID;
        err = (filter->magic == IMCBF_MAGIC) ? imcbf_quad_validate_state(&filter->cfg.model, state)
                                             : IMCBF_ERR_NOT_INITIALISED;
        d.error = err;
        if (err == IMCBF_OK) {
            quad_fence_scan_t s0;
            quad_prediction_t pred;
            quad_backup_consts_t k;
            imcbf_quad_input_t u_pi;
            const uint32_t certified_mode = (filter->cfg.settings.mode == IMCBF_MODE_CERTIFIED) ? 1U : 0U;
            k.accel_max = filter->accel_bound - filter->cfg.model.gravity;
            k.tan_tilt = filter->tan_tilt;
            quad_fence_scan(&filter->cfg.fence, &filter->cfg.backup, state->p, &s0);
            quad_backup(&filter->cfg.model, &filter->cfg.backup, &k, state, s0.v_push, &u_pi);
            /* Certified mode: exactly the check of a step whose candidate is the backup, pi(x)
             * held for one control period and then the backup flow (a certified plan exists
             * from x iff this is >= 0). Paper mode: the backup flow from x, eq. (7). */
            quad_predict(filter, state, &s0, (certified_mode != 0U) ? &u_pi : NULL, NULL, NULL, &pred);
            *h_implicit = (certified_mode != 0U) ? imcbf_min(pred.first.value, pred.tail.value) : pred.tail.value;
            d.h_implicit = *h_implicit;
            d.h = s0.h;
            d.active = pred.tail.active;
            d.lambda = quad_lambda(filter, &pred, state, &d.v_perp);
            d.lambda_next = d.lambda;
            d.time_of_min_s = pred.tail.time_of_min;
            d.time_to_violation_s = pred.tail.time_to_violation;
            d.limit_hit = pred.limit_hit;
            d.certified = (pred.tail.value >= IMCBF_REAL(0.0)) ? 1U : 0U;
            d.status = imcbf_decide_status(1U, 1U, 1U, d.lambda);
        }
    }
    if (diag != NULL) {
        *diag = d;
    }
    return err;
}

imcbf_error_t imcbf_filter_predict(const imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                   imcbf_quad_state_t *traj, uint32_t traj_len)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((filter != NULL) && (state != NULL) && (traj != NULL)) {
        err = IMCBF_ERR_NOT_INITIALISED;
        if (filter->magic == IMCBF_MAGIC) {
            err = (traj_len < (filter->cfg.settings.steps + 1U)) ? IMCBF_ERR_BUFFER_TOO_SMALL
                                                                 : imcbf_quad_validate_state(&filter->cfg.model, state);
        }
        if (err == IMCBF_OK) {
            quad_fence_scan_t s0;
            quad_prediction_t pred;
            quad_fence_scan(&filter->cfg.fence, &filter->cfg.backup, state->p, &s0);
            quad_predict(filter, state, &s0, NULL, NULL, traj, &pred);
        }
    }
    return err;
}
