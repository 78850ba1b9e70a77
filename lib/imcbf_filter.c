/**
 * @file imcbf_filter.c
 * @brief The quadrotor filter: configuration, init, and its step, evaluate and predict. The
 *        step is the engine's (lib/imcbf_engine.c, the same for every model) over the quadrotor's
 *        operations below; the prediction is lib/imcbf_quad_predict.c.
 */
#include <string.h>
#include "imcbf/imcbf_filter.h"
#include "imcbf_quad_predict.h"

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

imcbf_error_t imcbf_validate_config(const imcbf_config_t *cfg)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (cfg != NULL) {
        err = imcbf_quad_validate_model(&cfg->model);
        if (err == IMCBF_OK) {
            err = imcbf_fence_validate(&cfg->fence);
        }
        if (err == IMCBF_OK) {
            err = imcbf_backup_validate_config(&cfg->backup);
        }
        if (err == IMCBF_OK) {
            err = imcbf_validate_settings(&cfg->settings);
        }
        if (err == IMCBF_OK) {
            /* Rotation series of quad_rotate is accurate for |theta| <= 2 rad per step. */
            const imcbf_real_t turn = cfg->model.body_rate_limit *
                                      imcbf_max(cfg->settings.step_dt, cfg->settings.fine_step_dt);
            if (turn > IMCBF_REAL(2.0)) {
                err = IMCBF_ERR_INVALID_SETTINGS;
            }
        }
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
        err = imcbf_validate_config(cfg);
        if ((err == IMCBF_OK) && (plan_buffer_len < IMCBF_PLAN_BUFFER_LEN(cfg->settings.steps, IMCBF_QUAD_INPUTS))) {
            err = IMCBF_ERR_BUFFER_TOO_SMALL;
        }
        if (err == IMCBF_OK) {
            const imcbf_settings_t *s = &cfg->settings;
            imcbf_real_t hover[IMCBF_QUAD_INPUTS];
            (void)memset(filter, 0, sizeof(*filter));
            filter->cfg = *cfg;
            err = imcbf_robust_tube_derive(&cfg->model, &cfg->backup, s, &filter->robust);
            filter->accel_bound = quad_thrust(&cfg->model, cfg->model.throttle_max) + cfg->model.gravity;
            /* tilt_max <= 89 deg (validated): tan <= 57.29. The clamp is a no-op that gives the
             * bound to an analysis that only knows tan() returns a finite value (Frama-C's libc). */
            filter->tan_tilt = imcbf_clamp(IMCBF_TAN(cfg->backup.tilt_max), IMCBF_REAL(0.0), IMCBF_REAL(57.3));
            filter->hover_throttle = quad_throttle_for(&cfg->model, cfg->model.gravity);
            imcbf_quad_step_coeffs(&filter->coeff_step, s->step_dt, cfg->model.rate_lag, filter->accel_bound,
                                   filter->robust.feedback_rate_per_s);
            imcbf_quad_step_coeffs(&filter->coeff_fine, s->fine_step_dt, cfg->model.rate_lag, filter->accel_bound,
                                   filter->robust.feedback_rate_per_s);
            imcbf_quad_step_coeffs(&filter->coeff_ctrl, s->control_period, cfg->model.rate_lag, filter->accel_bound,
                                   filter->robust.feedback_rate_per_s);
            hover_array(filter, hover);
            imcbf_core_setup(&filter->core, plan_buffer, QUAD_STATE_REALS, IMCBF_QUAD_INPUTS, s, hover);
            if (err != IMCBF_OK) {
                filter->core.magic = 0U; /* the tube could not be derived: not initialised */
            }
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
            err = IMCBF_OK;
        }
    }
    return err;
}

/* ------------------------------------------------------------------ the quadrotor's step operations */

/** What the quadrotor's operations share within one step or evaluation. */
typedef struct {
    const imcbf_filter_t *filter;
    const imcbf_quad_state_t *state; /**< The measured state. */
    imcbf_quad_state_t working;      /**< The measured state once admitted, else a stand-in. */
    quad_fence_scan_t scan;          /**< The fence at the working state. */
    imcbf_quad_input_t backup;       /**< pi at the working state. */
} quad_step_ctx_t;

/** pi(x) for the fence scan s at x. */
static void quad_pi(const imcbf_filter_t *f, const imcbf_quad_state_t *x, const quad_fence_scan_t *s,
                    imcbf_quad_input_t *u)
{
    quad_backup_consts_t k;
    k.accel_max = f->accel_bound - f->cfg.model.gravity;
    k.tan_tilt = f->tan_tilt;
    quad_backup(&f->cfg.model, &f->cfg.backup, &k, x, s->v_push, u);
}

static imcbf_error_t quad_prepare(void *ctx, imcbf_real_t *u_backup)
{
    /* cppcheck-suppress misra-c2012-11.5 ; MISRA.md D2: the engine passes back the context set up by this file */
    quad_step_ctx_t *c = (quad_step_ctx_t *)ctx;
    const imcbf_filter_t *f = c->filter;
    const imcbf_error_t err = imcbf_quad_validate_state(&f->cfg.model, c->state);
    if (err == IMCBF_OK) {
        c->working = *c->state;
    } else {
        /* A finite, in-domain stand-in, at rest and level, for the fixed-time path. */
        (void)memset(&c->working, 0, sizeof(c->working));
        c->working.q[0] = IMCBF_REAL(1.0);
    }
    quad_fence_scan(&f->cfg.fence, &f->cfg.backup, c->working.p, &c->scan);
    quad_pi(f, &c->working, &c->scan, &c->backup);
    quad_input_to_array(&c->backup, u_backup);
    return err;
}

static uint32_t quad_clamp(const void *ctx, imcbf_real_t *u)
{
    /* cppcheck-suppress misra-c2012-11.5 ; MISRA.md D2 */
    const quad_step_ctx_t *c = (const quad_step_ctx_t *)ctx;
    imcbf_quad_input_t v;
    uint32_t changed;
    quad_array_to_input(u, &v);
    changed = quad_clamp_input(&c->filter->cfg.model, &v);
    quad_input_to_array(&v, u);
    return changed;
}

static void quad_predict_op(void *ctx, const imcbf_real_t *first, imcbf_real_t *plan_out, imcbf_prediction_t *res)
{
    /* cppcheck-suppress misra-c2012-11.5 ; MISRA.md D2 */
    const quad_step_ctx_t *c = (const quad_step_ctx_t *)ctx;
    imcbf_quad_input_t u;
    if (first != NULL) {
        quad_array_to_input(first, &u);
    }
    imcbf_quad_predict(c->filter, &c->working, &c->scan, (first != NULL) ? &u : NULL, plan_out, NULL, res);
}

static void quad_track(void *ctx, const imcbf_real_t *x_plan, const imcbf_real_t *u_plan, imcbf_real_t *u_track,
                       imcbf_real_t *x_plan_next)
{
    /* cppcheck-suppress misra-c2012-11.5 ; MISRA.md D2 */
    const quad_step_ctx_t *c = (const quad_step_ctx_t *)ctx;
    const imcbf_filter_t *f = c->filter;
    imcbf_quad_state_t xp;
    imcbf_quad_state_t xp_next;
    imcbf_quad_input_t up;
    imcbf_quad_input_t pi_plan;
    imcbf_quad_input_t u;
    quad_fence_scan_t sp;
    quad_array_to_state(x_plan, &xp);
    quad_array_to_input(u_plan, &up);
    quad_fence_scan(&f->cfg.fence, &f->cfg.backup, xp.p, &sp);
    quad_pi(f, &xp, &sp, &pi_plan);
    /* u_plan + (pi(x) - pi(x_plan)): the difference is exactly 0 when x = x_plan */
    u.throttle = up.throttle + (c->backup.throttle - pi_plan.throttle);
    u.rate[0] = up.rate[0] + (c->backup.rate[0] - pi_plan.rate[0]);
    u.rate[1] = up.rate[1] + (c->backup.rate[1] - pi_plan.rate[1]);
    u.rate[2] = up.rate[2] + (c->backup.rate[2] - pi_plan.rate[2]);
    (void)quad_clamp_input(&f->cfg.model, &u);
    quad_input_to_array(&u, u_track);
    imcbf_quad_advance(f, &xp, &up, &xp_next);
    quad_state_to_array(&xp_next, x_plan_next);
}

static const imcbf_model_ops_t quad_ops = {quad_prepare, quad_clamp, quad_predict_op, quad_track};

/* ------------------------------------------------------------------ step, evaluate, predict */

imcbf_error_t imcbf_filter_step(imcbf_filter_t *filter, const imcbf_quad_state_t *state,
                                const imcbf_quad_input_t *pilot, imcbf_quad_input_t *out,
                                imcbf_diagnostics_t *diag)
{
    imcbf_diagnostics_t d;
    imcbf_real_t a_des[IMCBF_QUAD_INPUTS] = {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)};
    imcbf_real_t a_out[IMCBF_QUAD_INPUTS] = {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0)};
    quad_step_ctx_t ctx;
    imcbf_error_t err;
    (void)memset(&ctx, 0, sizeof(ctx));
    ctx.filter = filter;
    ctx.state = state;
    if (pilot != NULL) {
        quad_input_to_array(pilot, a_des);
    }
    err = imcbf_engine_step((filter != NULL) ? &filter->core : NULL, &quad_ops, &ctx, (state != NULL) ? 1U : 0U,
                            (pilot != NULL) ? a_des : NULL, (out != NULL) ? a_out : NULL, IMCBF_QUAD_INPUTS, &d);
    if (out != NULL) {
        quad_array_to_input(a_out, out);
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
    imcbf_diag_clear(&d, err);
    if ((filter != NULL) && (state != NULL) && (h_implicit != NULL)) {
        *h_implicit = IMCBF_H_INVALID;
        err = IMCBF_ERR_NOT_INITIALISED;
        d.error = err;
        if (filter->core.magic == IMCBF_MAGIC) {
            quad_step_ctx_t ctx;
            (void)memset(&ctx, 0, sizeof(ctx));
            ctx.filter = filter;
            ctx.state = state;
            err = imcbf_engine_evaluate(&filter->core, &quad_ops, &ctx, h_implicit, &d);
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
        if (filter->core.magic == IMCBF_MAGIC) {
            err = (traj_len < (filter->cfg.settings.steps + 1U)) ? IMCBF_ERR_BUFFER_TOO_SMALL
                                                                 : imcbf_quad_validate_state(&filter->cfg.model, state);
        }
        if (err == IMCBF_OK) {
            quad_fence_scan_t s0;
            imcbf_prediction_t pred;
            quad_fence_scan(&filter->cfg.fence, &filter->cfg.backup, state->p, &s0);
            imcbf_quad_predict(filter, state, &s0, NULL, NULL, traj, &pred);
        }
    }
    return err;
}
