/**
 * @file imcbf_filter.c
 * @brief The quadrotor filter: configuration, init, and its step, evaluate and predict. The
 *        step is the engine's (lib/imcbf_engine.c, the same for every model) over the quadrotor's
 *        operations below; the prediction is lib/imcbf_quad_predict.c.
 */
#include <string.h>
#include "imcbf/imcbf_filter.h"
#include "imcbf_quad_predict.h"
#include "imcbf_check.h"
#include "imcbf_robust.h"
#include "imcbf_model_ops.h"
#include "imcbf_latency_core.h"
#include "imcbf/imcbf_airframe.h"

/* ------------------------------------------------------------------ config */

void imcbf_default_config(imcbf_config_t *cfg)
{
    if (cfg != NULL) {
        imcbf_airframe_t af;
        imcbf_default_airframe(&af);
        /* the default airframe is valid and derives a valid configuration (test_airframe); on an
         * error imcbf_airframe_config leaves the exact-model settings in cfg */
        (void)imcbf_airframe_config(&af, cfg, NULL);
    }
}

void imcbf_exact_model_config(imcbf_config_t *cfg)
{
    if (cfg != NULL) {
        imcbf_quad_default_model(&cfg->model);
        imcbf_fence_default(&cfg->fence);
        imcbf_backup_default_config(&cfg->backup);
        imcbf_default_settings(&cfg->settings);
    }
}

/** tan(tilt_max): tilt_max <= 89 deg (validated), so tan <= 57.29. The clamp is a no-op that gives
 *  the bound to an analysis that only knows tan() returns a finite value (Frama-C's libc). */
static imcbf_real_t tilt_tan(const imcbf_backup_config_t *b)
{
    return imcbf_clamp(IMCBF_TAN(b->tilt_max), IMCBF_REAL(0.0), IMCBF_REAL(57.3));
}

/**
 * The robust tube (units of h) at t_end of a prediction that starts at rest and hovers (speed 0,
 * thrust acceleration g) through the full feedback. A necessary condition: the candidate's period
 * grows the prediction's tube open loop, and where the hover's reserves clip the feedback (a fence
 * within reach of the push-off on every side, a tube of metres) the prediction's tube is larger, so
 * a fence that passes may hold a hover the filter cannot certify (it then stays on its backup).
 * 1e30 when the tube cannot be derived (no room then).
 */
static imcbf_real_t hover_tube(const imcbf_config_t *cfg, imcbf_real_t t_end)
{
    imcbf_robust_tube_t tube;
    imcbf_tube_coeffs_t tc;
    imcbf_tube_state_t e;
    imcbf_real_t tube_h = IMCBF_REAL(1.0e30);
    if (imcbf_robust_tube_derive(&cfg->model, &cfg->backup, &cfg->settings, &tube) == IMCBF_OK) {
        imcbf_tube_coeffs(tube.feedback_rate_per_s, t_end, &tc);
        imcbf_tube_start(&tube, IMCBF_REAL(0.0), IMCBF_REAL(0.0), &e);
        tube_h = imcbf_robust_tube_h(&cfg->fence,
                                     imcbf_tube_advance(&e, &tc, imcbf_tube_accel(&tube, &e, cfg->model.gravity),
                                                        IMCBF_REAL(1.0)));
    }
    return tube_h;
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
    const imcbf_real_t t_first = (s->mode == IMCBF_MODE_CERTIFIED) ? s->control_period : IMCBF_REAL(0.0);
    const imcbf_real_t accel = quad_thrust(&cfg->model, cfg->model.throttle_max) + cfg->model.gravity;
    imcbf_real_t dip = accel * dt * dt * IMCBF_REAL(0.125);
    if (cfg->fence.form == IMCBF_FENCE_PAPER_BOX) {
        const imcbf_real_t r = imcbf_max(imcbf_max(cfg->fence.box_half_size[0], cfg->fence.box_half_size[1]),
                                         cfg->fence.box_half_size[2]);
        const imcbf_real_t vb = accel * dt * IMCBF_REAL(0.5);
        dip = IMCBF_REAL(2.0) * ((vb * vb) + (r * accel)) * dt * dt * IMCBF_REAL(0.125);
    }
    return s->integration_margin + dip + hover_tube(cfg, horizon + t_first);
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

imcbf_error_t imcbf_validate_init(const imcbf_config_t *cfg, uint32_t plan_buffer_len, imcbf_validation_t *report)
{
    imcbf_validation_t part;
    imcbf_error_t err = imcbf_validate_config(cfg, &part);
    if (err == IMCBF_OK) {
        const uint32_t needed = IMCBF_PLAN_BUFFER_LEN(cfg->settings.steps, IMCBF_QUAD_INPUTS);
        imcbf_check_t c;
        imcbf_check_begin(&c, IMCBF_PART_INIT, IMCBF_ERR_BUFFER_TOO_SMALL);
        imcbf_check_rule(&c, (plan_buffer_len >= needed) ? 1U : 0U, "plan_buffer_len", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_TOO_SHORT, "", "reals", (imcbf_real_t)plan_buffer_len, (imcbf_real_t)needed);
        err = imcbf_check_end(&c, &part);
    }
    if (report != NULL) {
        *report = part;
    }
    return err;
}

/** Level hover: a_T^-1(g), zero rates. */
static void hover_array(const imcbf_filter_t *f, imcbf_real_t a[IMCBF_QUAD_INPUTS])
{
    a[0] = f->hover_throttle;
    a[1] = IMCBF_REAL(0.0);
    a[2] = IMCBF_REAL(0.0);
    a[3] = IMCBF_REAL(0.0);
}

imcbf_error_t imcbf_filter_init(imcbf_filter_t *filter, const imcbf_config_t *cfg,
                                imcbf_real_t *plan_buffer, uint32_t plan_buffer_len)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((filter != NULL) && (cfg != NULL) && (plan_buffer != NULL)) {
        err = imcbf_validate_init(cfg, plan_buffer_len, NULL);
        if (err == IMCBF_OK) {
            const imcbf_settings_t *s = &cfg->settings;
            imcbf_real_t hover[IMCBF_QUAD_INPUTS];
            (void)memset(filter, 0, sizeof(*filter));
            filter->cfg = *cfg;
            err = imcbf_robust_tube_derive(&cfg->model, &cfg->backup, s, &filter->robust);
            filter->accel_bound = quad_thrust(&cfg->model, cfg->model.throttle_max) + cfg->model.gravity;
            filter->tan_tilt = tilt_tan(&cfg->backup);
            filter->hover_throttle = quad_throttle_for(&cfg->model, cfg->model.gravity);
            imcbf_quad_step_coeffs(&filter->coeff_step, s->step_dt, cfg->model.rate_lag, filter->accel_bound,
                                   filter->robust.feedback_rate_per_s, filter->robust.attitude_rate_per_s);
            imcbf_quad_step_coeffs(&filter->coeff_fine, s->fine_step_dt, cfg->model.rate_lag, filter->accel_bound,
                                   filter->robust.feedback_rate_per_s, filter->robust.attitude_rate_per_s);
            imcbf_quad_step_coeffs(&filter->coeff_ctrl, s->control_period, cfg->model.rate_lag, filter->accel_bound,
                                   filter->robust.feedback_rate_per_s, filter->robust.attitude_rate_per_s);
            hover_array(filter, hover);
            {
                /* U: throttle in [throttle_min, throttle_max], |rate_i| <= rate_max_i (rad/s) */
                const imcbf_quad_model_t *m = &cfg->model;
                const imcbf_real_t u_min[IMCBF_QUAD_INPUTS] = {m->throttle_min, -m->rate_max[0], -m->rate_max[1],
                                                               -m->rate_max[2]};
                const imcbf_real_t u_max[IMCBF_QUAD_INPUTS] = {m->throttle_max, m->rate_max[0], m->rate_max[1],
                                                               m->rate_max[2]};
                imcbf_core_setup(&filter->core, plan_buffer, QUAD_PLAN_REALS, IMCBF_QUAD_INPUTS, s, hover, u_min,
                                 u_max);
            }
            {
                /* the oldest state imcbf_filter_step_timed accepts: the declared latency bound */
                const imcbf_real_t max_age_s =
                    imcbf_min(s->latency_s + s->latency_uncertainty_s, IMCBF_LATENCY_MAX_DELAY_S);
                const imcbf_real_t max_age_us = (max_age_s * IMCBF_REAL(1.0e6)) + IMCBF_REAL(0.5);
                filter->sent.max_age_us = (uint32_t)max_age_us;
            }
            /* a tube that could not be derived leaves the filter uninitialised */
            filter->core.magic = (err == IMCBF_OK) ? filter->core.magic : 0U;
        }
    }
    return err;
}

imcbf_error_t imcbf_filter_reset(imcbf_filter_t *filter)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (filter != NULL) {
        err = IMCBF_ERR_NOT_INITIALISED;
        if (filter->core.magic == IMCBF_MAGIC) {
            imcbf_core_reset(&filter->core);
            filter->sent.head = 0U;
            filter->sent.count = 0U;
            err = IMCBF_OK;
        }
    }
    return err;
}

/* ------------------------------------------------------------------ the quadrotor's step operations */

/** pi(x) for the fence scan s at x and the backup flow's slide at this point. */
static void quad_pi(const imcbf_filter_t *f, const imcbf_quad_state_t *x, const quad_fence_scan_t *s,
                    const quad_slide_t *slide, imcbf_quad_input_t *u)
{
    quad_backup_consts_t k;
    quad_backup_reserve_t reserve;
    imcbf_real_t v_d[3];
    quad_backup_consts(&f->cfg.model, f->accel_bound - f->cfg.model.gravity, f->tan_tilt, &k);
    quad_desired_velocity(s->v_push, slide, v_d);
    quad_backup(&f->cfg.model, &f->cfg.backup, &k, x, v_d, u, &reserve);
}

/** The stand-in for a rejected state: at rest and level at the origin. */
static const imcbf_quad_state_t quad_stand_in = {
    {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)},
    {IMCBF_REAL(1.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)},
    {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)},
    {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)}};

/**
 * Admit the measured state x: returns imcbf_quad_validate_state's verdict and writes the working
 * state, x when admitted, else a finite, in-domain stand-in at rest and level (for the
 * fixed-time path). x is read as reals only once admitted. The annotations are proved by WP
 * (proofs/eva/run_eva.sh runs it after Eva, which reduces its states by them).
 */
/*@ requires valid: \valid_read(m) && \valid_read(x) && \valid(working) && \separated(working, x);
    assigns *working; */
static imcbf_error_t quad_admit(const imcbf_quad_model_t *m, const imcbf_quad_state_t *x, imcbf_quad_state_t *working)
{
    const imcbf_error_t err = imcbf_quad_validate_state(m, x);
    if (err == IMCBF_OK) {
        /*@ assert admitted_finite: imcbf_quad_state_finite(x); */
        /*@ assert admitted_in_box: imcbf_quad_state_in_box(m, x); */
        *working = *x;
    } else {
        *working = quad_stand_in;
    }
    return err;
}

imcbf_error_t imcbf_quad_op_prepare(const imcbf_step_ctx_t *ctx, imcbf_real_t *u_backup)
{
    quad_step_ctx_t *c = ctx->quad;
    const imcbf_filter_t *f = c->filter;
    imcbf_error_t err = quad_admit(&f->cfg.model, c->state, &c->working);
    if ((err == IMCBF_OK) && (c->reject != IMCBF_OK)) {
        /* a state the caller rejected (by its time stamp) takes the rejected state's path */
        err = c->reject;
        c->working = quad_stand_in;
    }
    quad_fence_scan(&f->cfg.fence, &f->cfg.backup, c->working.p, &c->scan);
    {
        /* pi at the start of a backup flow from the working state */
        quad_slide_t slide;
        imcbf_quad_input_t backup;
        quad_slide_start(&f->cfg.fence, &f->cfg.backup, c->working.p, c->working.v, &slide);
        quad_pi(f, &c->working, &c->scan, &slide, &backup);
        quad_input_to_array(&backup, u_backup);
    }
    return err;
}

void imcbf_quad_op_predict(const imcbf_step_ctx_t *ctx, const imcbf_real_t *first, imcbf_real_t *plan_out,
                           uint32_t plan_out_len, imcbf_prediction_t *res)
{
    const quad_step_ctx_t *c = ctx->quad;
    /* the plan is written only where plan_out_len holds all of it */
    const uint32_t plan_fits = (plan_out_len >= (c->filter->cfg.settings.steps * IMCBF_QUAD_INPUTS)) ? 1U : 0U;
    imcbf_quad_input_t u;
    if (first != NULL) {
        quad_array_to_input(first, &u);
    }
    imcbf_quad_predict(c->filter, &c->working, &c->scan, (first != NULL) ? &u : NULL,
                       (plan_fits != 0U) ? plan_out : NULL, NULL, NULL, res);
}

void imcbf_quad_op_track(const imcbf_step_ctx_t *ctx, const imcbf_real_t *x_plan, const imcbf_real_t *u_plan,
                         imcbf_real_t *u_track, imcbf_real_t *x_plan_next)
{
    const quad_step_ctx_t *c = ctx->quad;
    const imcbf_filter_t *f = c->filter;
    imcbf_quad_state_t xp;
    imcbf_quad_state_t xp_next;
    quad_slide_t slide;
    imcbf_quad_input_t up;
    imcbf_quad_input_t pi_plan;
    imcbf_quad_input_t pi_now;
    imcbf_quad_input_t u;
    quad_fence_scan_t sp;
    quad_array_to_plan_state(x_plan, &xp, &slide);
    quad_array_to_input(u_plan, &up);
    quad_fence_scan(&f->cfg.fence, &f->cfg.backup, xp.p, &sp);
    /* both at the plan's point of its flow: the same slide */
    quad_pi(f, &xp, &sp, &slide, &pi_plan);
    quad_pi(f, &c->working, &c->scan, &slide, &pi_now);
    /* u_plan + (pi(x) - pi(x_plan)): the difference is exactly 0 when x = x_plan */
    u.throttle = up.throttle + (pi_now.throttle - pi_plan.throttle);
    u.rate[0] = up.rate[0] + (pi_now.rate[0] - pi_plan.rate[0]);
    u.rate[1] = up.rate[1] + (pi_now.rate[1] - pi_plan.rate[1]);
    u.rate[2] = up.rate[2] + (pi_now.rate[2] - pi_plan.rate[2]);
    quad_input_to_array(&u, u_track);
    (void)imcbf_clamp_box(f->core.input_min, f->core.input_max, IMCBF_QUAD_INPUTS, u_track);
    imcbf_quad_advance(f, &xp, &up, &xp_next);
    quad_slide_advance(&f->cfg.backup, f->cfg.settings.control_period, &slide);
    quad_plan_state_to_array(&xp_next, &slide, x_plan_next);
}

static const imcbf_model_ops_t quad_ops = {imcbf_quad_op_prepare, imcbf_quad_op_predict, imcbf_quad_op_track};

/* ------------------------------------------------------------------ step, evaluate, predict */

/** The step of imcbf_filter_step, with the state rejected for `reject` when that is not IMCBF_OK. */
static imcbf_error_t filter_step(imcbf_filter_t *filter, const imcbf_quad_state_t *state, imcbf_error_t reject,
                                 const imcbf_quad_input_t *pilot, imcbf_quad_input_t *out, imcbf_diagnostics_t *diag)
{
    imcbf_diagnostics_t d;
    imcbf_real_t a_des[IMCBF_QUAD_INPUTS] = {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)};
    imcbf_real_t a_out[IMCBF_QUAD_INPUTS] = {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)};
    quad_step_ctx_t ctx;
    imcbf_step_ctx_t step_ctx;
    imcbf_error_t err;
    (void)memset(&ctx, 0, sizeof(ctx));
    ctx.filter = filter;
    ctx.state = state;
    ctx.reject = reject;
    if (pilot != NULL) {
        /* by its bits: the engine classifies the pilot input before reading it as reals */
        imcbf_copy_real(&a_des[0], &pilot->throttle);
        imcbf_copy_real(&a_des[1], &pilot->rate[0]);
        imcbf_copy_real(&a_des[2], &pilot->rate[1]);
        imcbf_copy_real(&a_des[3], &pilot->rate[2]);
    }
    step_ctx.quad = &ctx;
    step_ctx.generic = NULL;
    err = imcbf_engine_step((filter != NULL) ? &filter->core : NULL, &quad_ops, &step_ctx, (state != NULL) ? 1U : 0U,
                            (pilot != NULL) ? a_des : NULL, (out != NULL) ? a_out : NULL, IMCBF_QUAD_INPUTS, &d);
    if (out != NULL) {
        quad_array_to_input(a_out, out);
    }
    if (diag != NULL) {
        *diag = d;
    }
    return err;
}

imcbf_error_t imcbf_filter_step(imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                const imcbf_quad_input_t *pilot, imcbf_quad_input_t *out,
                                imcbf_diagnostics_t *diag)
{
    return filter_step(filter, state, IMCBF_OK, pilot, out, diag);
}

/** Largest difference of two times of the clock that is taken as "later", us. */
#define FILTER_HALF_RANGE_US (0x80000000UL)

imcbf_error_t imcbf_filter_step_timed(imcbf_filter_t *filter, const imcbf_quad_state_t *state, uint32_t t_state_us,
                                      uint32_t t_now_us, const imcbf_quad_input_t *pilot, imcbf_quad_input_t *out,
                                      imcbf_diagnostics_t *diag)
{
    imcbf_error_t err;
    if ((filter == NULL) || (state == NULL) || (pilot == NULL) || (out == NULL) || (filter->core.magic != IMCBF_MAGIC)) {
        /* the plain step's answer to a missing or uninitialised argument */
        err = filter_step(filter, state, IMCBF_OK, pilot, out, diag);
    } else {
        imcbf_input_history_t *h = &filter->sent;
        if (imcbf_latency_ring_ok(h->head, h->count, IMCBF_FILTER_HISTORY_LEN) == 0U) {
            /* indices that no step writes (a corrupted instance): the history is forgotten */
            h->head = 0U;
            h->count = 0U;
        }
        const uint32_t newest = (h->head + IMCBF_FILTER_HISTORY_LEN - 1U) % IMCBF_FILTER_HISTORY_LEN;
        const uint32_t advance = t_now_us - h->time_us[newest];
        const uint32_t age_us = t_now_us - t_state_us;
        imcbf_error_t time_err = IMCBF_OK;
        imcbf_quad_state_t x_now;
        imcbf_quad_input_t sent;
        if ((h->count > 0U) && ((advance == 0U) || (advance >= FILTER_HALF_RANGE_US))) {
            /* the clock stood still or went backwards: the history no longer tells what was
             * applied when; it restarts with this step's output */
            time_err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
            h->head = 0U;
            h->count = 0U;
        } else if ((age_us >= FILTER_HALF_RANGE_US) || (age_us > h->max_age_us)) {
            /* a state from the future, or older than the declared latency bound */
            time_err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        } else {
            /* accepted */
        }
        {
            const imcbf_latency_ring_t ring = {h->input, h->time_us, h->head, h->count, IMCBF_FILTER_HISTORY_LEN};
            const uint32_t delay_us = (age_us < h->max_age_us) ? age_us : h->max_age_us;
            const imcbf_error_t pred_err =
                imcbf_latency_ring_predict(&ring, delay_us, &filter->cfg.model, state, t_now_us, &x_now);
            time_err = (time_err == IMCBF_OK) ? pred_err : time_err;
        }
        err = filter_step(filter, &x_now, time_err, pilot, &sent, diag);
        /* the output is recorded whatever the verdict: it is what the drone receives */
        (void)imcbf_latency_ring_push(h->input, h->time_us, IMCBF_FILTER_HISTORY_LEN, &h->head, &h->count, t_now_us,
                                      &sent);
        *out = sent;
    }
    return err;
}

imcbf_error_t imcbf_filter_evaluate(const imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                    imcbf_real_t *h_implicit, imcbf_diagnostics_t *diag)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    imcbf_diagnostics_t d;
    imcbf_diag_clear(&d, err);
    if ((filter != NULL) && (state != NULL) && (h_implicit != NULL)) {
        *h_implicit = IMCBF_H_INVALID;
        err = IMCBF_ERR_NOT_INITIALISED;
        d.error = err;
        if (filter->core.magic == IMCBF_MAGIC) {
            quad_step_ctx_t ctx;
            imcbf_step_ctx_t step_ctx;
            (void)memset(&ctx, 0, sizeof(ctx));
            ctx.filter = filter;
            ctx.state = state;
            step_ctx.quad = &ctx;
            step_ctx.generic = NULL;
            err = imcbf_engine_evaluate(&filter->core, &quad_ops, &step_ctx, h_implicit, &d);
        }
    }
    if (diag != NULL) {
        *diag = d;
    }
    return err;
}

imcbf_error_t imcbf_filter_predict_tube(const imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                        imcbf_quad_state_t *traj, imcbf_real_t *tube_h, uint32_t len)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((filter != NULL) && (state != NULL) && (traj != NULL)) {
        err = IMCBF_ERR_NOT_INITIALISED;
        if (filter->core.magic == IMCBF_MAGIC) {
            err = (len < (filter->cfg.settings.steps + 1U)) ? IMCBF_ERR_BUFFER_TOO_SMALL
                                                            : imcbf_quad_validate_state(&filter->cfg.model, state);
        }
        if (err == IMCBF_OK) {
            quad_fence_scan_t s0;
            imcbf_prediction_t pred;
            quad_fence_scan(&filter->cfg.fence, &filter->cfg.backup, state->p, &s0);
            imcbf_quad_predict(filter, state, &s0, NULL, NULL, traj, tube_h, &pred);
        }
    }
    return err;
}

imcbf_error_t imcbf_filter_predict(const imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                   imcbf_quad_state_t *traj, uint32_t traj_len)
{
    return imcbf_filter_predict_tube(filter, state, traj, NULL, traj_len);
}
