/**
 * @file imcbf_generic.c
 * @brief Generic ImCBF engine over callbacks (used by the pendulum of Example 1).
 */
#include <string.h>
#include "imcbf/imcbf_generic.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_engine.h"
#include "imcbf_model_ops.h"
#include "imcbf_check.h"

/** Bound on the magnitude of a model number (a finiteness check that keeps the arithmetic finite). */
#define GENERIC_BIG IMCBF_REAL(1.0e30)
/** Smallest value accepted where a number must be > 0. */
#define GENERIC_POSITIVE IMCBF_REAL(1.0e-9)

void imcbf_generic_default_settings(imcbf_settings_t *s)
{
    if (s != NULL) {
        imcbf_default_settings(s);
        s->integrator = IMCBF_INTEGRATOR_RK4;
        s->steps = IMCBF_GENERIC_DEFAULT_STEPS;
        s->fine_steps = 0U;
        s->fine_step_dt = IMCBF_GENERIC_DEFAULT_STEP_DT_S;
        s->step_dt = IMCBF_GENERIC_DEFAULT_STEP_DT_S;
        s->control_period = IMCBF_GENERIC_DEFAULT_CONTROL_PERIOD_S;
        s->regulation = IMCBF_REGULATION_EXP;
        s->beta = IMCBF_GENERIC_DEFAULT_BETA;
        s->beta_speed_ref = IMCBF_REAL(0.0); /* no faces: the speed sharpening is the quadrotor's */
        s->integration_margin = IMCBF_GENERIC_DEFAULT_INTEGRATION_MARGIN;
    }
}

imcbf_error_t imcbf_generic_validate(const imcbf_generic_model_t *m, const imcbf_settings_t *settings,
                                     imcbf_validation_t *report)
{
    imcbf_check_t c;
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    imcbf_check_begin(&c, IMCBF_PART_GENERIC_MODEL, IMCBF_ERR_INVALID_MODEL);
    if (m == NULL) {
        imcbf_check_null(&c, "");
    } else {
        uint32_t i;
        imcbf_check_count(&c, "n_states", m->n_states, 1U, IMCBF_GENERIC_MAX_STATES);
        imcbf_check_count(&c, "n_inputs", m->n_inputs, 1U, IMCBF_GENERIC_MAX_INPUTS);
        imcbf_check_rule(&c, (m->dynamics != NULL) ? 1U : 0U, "dynamics", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_NULL_POINTER, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
        imcbf_check_rule(&c, (m->backup != NULL) ? 1U : 0U, "backup", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_NULL_POINTER, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
        imcbf_check_rule(&c, (m->safe_set != NULL) ? 1U : 0U, "safe_set", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_NULL_POINTER, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
        imcbf_check_rule(&c, (m->backup_set != NULL) ? 1U : 0U, "backup_set", IMCBF_VALIDATION_NO_INDEX,
                         IMCBF_RULE_NULL_POINTER, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
        imcbf_check_range(&c, "h_accel_bound", "", m->h_accel_bound, IMCBF_REAL(0.0), GENERIC_BIG);
        imcbf_check_range(&c, "state_bound", "", m->state_bound, GENERIC_POSITIVE, GENERIC_BIG);
        for (i = 0U; i < imcbf_count_cap(m->n_inputs, IMCBF_GENERIC_MAX_INPUTS); i++) {
            imcbf_check_range_at(&c, "u_min", i, "", m->u_min[i], -GENERIC_BIG, GENERIC_BIG);
            imcbf_check_range_at(&c, "u_max", i, "", m->u_max[i], -GENERIC_BIG, GENERIC_BIG);
            if (imcbf_check_ok(&c) != 0U) {
                imcbf_check_rule(&c, (m->u_min[i] <= m->u_max[i]) ? 1U : 0U, "u_min", i, IMCBF_RULE_ABOVE_LIMIT,
                                 "generic_model.u_max", "", m->u_min[i], m->u_max[i]);
            }
        }
        err = imcbf_check_end(&c, report);
        if (err == IMCBF_OK) {
            err = imcbf_validate_settings(settings, report);
        }
        if (err == IMCBF_OK) {
            imcbf_check_begin(&c, IMCBF_PART_SETTINGS, IMCBF_ERR_INVALID_SETTINGS);
            /* The engine integrates with Euler or RK4 and regulates with (10) only; the robust tube
             * is defined for the quadrotor's position and velocity only. */
            imcbf_check_rule(&c, (settings->integrator != IMCBF_INTEGRATOR_LAG_EXACT) ? 1U : 0U, "integrator",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_UNSUPPORTED, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
            imcbf_check_rule(&c, (settings->regulation == IMCBF_REGULATION_EXP) ? 1U : 0U, "regulation",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_UNSUPPORTED, "", "", IMCBF_REAL(0.0), IMCBF_REAL(0.0));
            imcbf_check_rule(&c, (settings->model_error_accel <= IMCBF_REAL(0.0)) ? 1U : 0U, "model_error_accel",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_UNSUPPORTED, "", "m/s^2", settings->model_error_accel,
                             IMCBF_REAL(0.0));
            imcbf_check_rule(&c, (settings->position_uncertainty <= IMCBF_REAL(0.0)) ? 1U : 0U, "position_uncertainty",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_UNSUPPORTED, "", "m", settings->position_uncertainty,
                             IMCBF_REAL(0.0));
            imcbf_check_rule(&c, (settings->velocity_uncertainty <= IMCBF_REAL(0.0)) ? 1U : 0U, "velocity_uncertainty",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_UNSUPPORTED, "", "m/s", settings->velocity_uncertainty,
                             IMCBF_REAL(0.0));
            err = imcbf_check_end(&c, report);
        }
    }
    if (m == NULL) {
        err = imcbf_check_end(&c, report);
    }
    return err;
}

static void clamp_input(const imcbf_generic_model_t *m, imcbf_real_t *u, uint32_t *changed)
{
    *changed |= imcbf_clamp_box(m->u_min, m->u_max, m->n_inputs, u);
}

static void middle_input(const imcbf_generic_model_t *m, imcbf_real_t *u)
{
    uint32_t i;
    for (i = 0U; i < imcbf_count_cap(m->n_inputs, IMCBF_GENERIC_MAX_INPUTS); i++) {
        u[i] = IMCBF_REAL(0.5) * (m->u_min[i] + m->u_max[i]);
    }
}

imcbf_error_t imcbf_generic_init(imcbf_generic_filter_t *filter, const imcbf_generic_model_t *model,
                                 const imcbf_settings_t *settings, imcbf_real_t *plan_buffer,
                                 uint32_t plan_buffer_len)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((filter != NULL) && (model != NULL) && (settings != NULL) && (plan_buffer != NULL)) {
        err = imcbf_generic_validate(model, settings, NULL);
        if ((err == IMCBF_OK) && (plan_buffer_len < IMCBF_PLAN_BUFFER_LEN(settings->steps, model->n_inputs))) {
            err = IMCBF_ERR_BUFFER_TOO_SMALL;
        }
        if (err == IMCBF_OK) {
            imcbf_real_t middle[IMCBF_GENERIC_MAX_INPUTS] = {0};
            (void)memset(filter, 0, sizeof(*filter));
            filter->model = *model;
            filter->settings = *settings;
            middle_input(model, middle);
            imcbf_core_setup(&filter->core, plan_buffer, model->n_states, model->n_inputs, settings, middle,
                             model->u_min, model->u_max);
        }
    }
    return err;
}

/** Saturate |x_i| <= state_bound; returns 1 if a bound was hit or a value was not finite. */
static uint32_t generic_rebound(const imcbf_generic_model_t *m, imcbf_real_t *x)
{
    uint32_t hit = 0U;
    uint32_t i;
    for (i = 0U; i < imcbf_count_cap(m->n_states, IMCBF_GENERIC_MAX_STATES); i++) {
        const imcbf_real_t v = (imcbf_is_finite(x[i]) != 0U) ? x[i] : IMCBF_REAL(0.0);
        const imcbf_real_t c = imcbf_clamp(v, -m->state_bound, m->state_bound);
        hit |= ((c != x[i]) ? 1U : 0U);
        x[i] = c;
    }
    return hit;
}

imcbf_error_t imcbf_generic_integrate(const imcbf_generic_model_t *model, imcbf_integrator_t integrator,
                                      const imcbf_real_t *x, const imcbf_real_t *u, imcbf_real_t dt,
                                      imcbf_real_t *x_next)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (x != NULL) && (u != NULL) && (x_next != NULL) && (model->dynamics != NULL)) {
        imcbf_real_t k[4][IMCBF_GENERIC_MAX_STATES] = {0};
        imcbf_real_t tmp[IMCBF_GENERIC_MAX_STATES] = {0};
        imcbf_real_t x0[IMCBF_GENERIC_MAX_STATES] = {0};
        const uint32_t n = (model->n_states <= IMCBF_GENERIC_MAX_STATES) ? model->n_states : IMCBF_GENERIC_MAX_STATES;
        int32_t rc = 0;
        uint32_t i;
        err = ((integrator == IMCBF_INTEGRATOR_EULER) || (integrator == IMCBF_INTEGRATOR_RK4))
                  ? IMCBF_OK : IMCBF_ERR_INVALID_SETTINGS;
        for (i = 0U; i < n; i++) {
            x0[i] = x[i];
        }
        if ((err == IMCBF_OK) && (integrator == IMCBF_INTEGRATOR_EULER)) {
            rc = model->dynamics(model->ctx, x0, u, k[0]);
            for (i = 0U; i < n; i++) {
                tmp[i] = x0[i] + (dt * k[0][i]);
            }
        } else if (err == IMCBF_OK) {
            const imcbf_real_t h2 = dt * IMCBF_REAL(0.5);
            rc = model->dynamics(model->ctx, x0, u, k[0]);
            for (i = 0U; i < n; i++) {
                tmp[i] = x0[i] + (h2 * k[0][i]);
            }
            rc |= model->dynamics(model->ctx, tmp, u, k[1]);
            for (i = 0U; i < n; i++) {
                tmp[i] = x0[i] + (h2 * k[1][i]);
            }
            rc |= model->dynamics(model->ctx, tmp, u, k[2]);
            for (i = 0U; i < n; i++) {
                tmp[i] = x0[i] + (dt * k[2][i]);
            }
            rc |= model->dynamics(model->ctx, tmp, u, k[3]);
            for (i = 0U; i < n; i++) {
                tmp[i] = x0[i] + ((dt / IMCBF_REAL(6.0)) *
                                  (k[0][i] + (IMCBF_REAL(2.0) * (k[1][i] + k[2][i])) + k[3][i]));
            }
        } else {
            /* invalid integrator: reported below */
        }
        if ((err == IMCBF_OK) && (rc != 0)) {
            err = IMCBF_ERR_INVALID_MODEL;
        }
        for (i = 0U; i < n; i++) {
            x_next[i] = (err == IMCBF_OK) ? tmp[i] : x0[i];
        }
    }
    return err;
}


/** pi(x) clamped into U; the middle of U if the callback fails. */
static void generic_pi(const imcbf_generic_model_t *m, const imcbf_real_t *x, imcbf_real_t *u)
{
    uint32_t clamped = 0U;
    if (m->backup(m->ctx, x, u) != 0) {
        middle_input(m, u);
    }
    clamp_input(m, u, &clamped);
}

/** 1 if the n values are finite and |v_i| <= bound. */
static uint32_t vector_ok(const imcbf_real_t *v, uint32_t n, imcbf_real_t bound)
{
    uint32_t ok = 1U;
    uint32_t i;
    for (i = 0U; i < imcbf_count_cap(n, IMCBF_GENERIC_MAX_STATES); i++) {
        ok &= ((imcbf_is_finite(v[i]) != 0U) && (IMCBF_FABS(v[i]) <= bound)) ? 1U : 0U;
    }
    return ok;
}

imcbf_error_t imcbf_generic_op_prepare(const imcbf_step_ctx_t *ctx, imcbf_real_t *u_backup)
{
    generic_step_ctx_t *c = ctx->generic;
    const imcbf_generic_model_t *m = &c->filter->model;
    imcbf_error_t err = IMCBF_OK;
    uint32_t i;
    if (vector_ok(c->state, m->n_states, IMCBF_REAL(1.0e30)) == 0U) {
        err = IMCBF_ERR_NONFINITE_STATE;
    } else if (vector_ok(c->state, m->n_states, m->state_bound) == 0U) {
        err = IMCBF_ERR_STATE_OUT_OF_RANGE;
    } else {
        err = IMCBF_OK;
    }
    for (i = 0U; i < imcbf_count_cap(m->n_states, IMCBF_GENERIC_MAX_STATES); i++) {
        c->working[i] = (err == IMCBF_OK) ? c->state[i] : IMCBF_REAL(0.0);
    }
    generic_pi(m, c->working, c->backup);
    for (i = 0U; i < imcbf_count_cap(m->n_inputs, IMCBF_GENERIC_MAX_INPUTS); i++) {
        u_backup[i] = c->backup[i];
    }
    return err;
}

void imcbf_generic_op_predict(const imcbf_step_ctx_t *ctx, const imcbf_real_t *first, imcbf_real_t *plan_out,
                              uint32_t plan_out_len, imcbf_prediction_t *res)
{
    const generic_step_ctx_t *c = ctx->generic;
    const imcbf_generic_filter_t *f = c->filter;
    const imcbf_generic_model_t *m = &f->model;
    const imcbf_settings_t *s = &f->settings;
    const uint32_t n = m->n_states;
    imcbf_real_t x[IMCBF_GENERIC_MAX_STATES] = {0};
    imcbf_real_t xn[IMCBF_GENERIC_MAX_STATES] = {0};
    imcbf_real_t u[IMCBF_GENERIC_MAX_INPUTS] = {0};
    imcbf_constraint_t safe;
    imcbf_constraint_t bset;
    imcbf_real_t h;
    imcbf_real_t t = IMCBF_REAL(0.0);
    uint32_t i;
    uint32_t j;
    uint32_t dummy = 0U;
    /* the plan is written only where plan_out_len holds all of it */
    const uint32_t plan_fits =
        ((plan_out != NULL) && (plan_out_len >= (s->steps * m->n_inputs))) ? 1U : 0U;

    safe.kind = IMCBF_CONSTRAINT_SAFE_SET;
    safe.index = 0U;
    bset.kind = IMCBF_CONSTRAINT_BACKUP_SET;
    bset.index = 0U;
    imcbf_running_min_init(&res->first);
    imcbf_running_min_init(&res->tail);
    res->limit_hit = 0U;
    res->v_perp = IMCBF_REAL(1.0);
    for (j = 0U; j < imcbf_count_cap(n, IMCBF_GENERIC_MAX_STATES); j++) {
        x[j] = c->working[j];
    }
    h = m->safe_set(m->ctx, x);
    res->h_start = h;
    if (first != NULL) {
        const imcbf_real_t dt = s->control_period;
        imcbf_real_t hn;
        res->limit_hit |= (imcbf_generic_integrate(m, s->integrator, x, first, dt, xn) != IMCBF_OK) ? 1U : 0U;
        res->limit_hit |= generic_rebound(m, xn);
        hn = m->safe_set(m->ctx, xn);
        imcbf_running_min_interval(&res->first, h, hn, m->h_accel_bound * dt * dt * IMCBF_REAL(0.125),
                                   s->integration_margin, t, dt, safe, safe);
        t = dt;
        h = hn;
        for (j = 0U; j < imcbf_count_cap(n, IMCBF_GENERIC_MAX_STATES); j++) {
            x[j] = xn[j];
        }
    }
    for (j = 0U; j < imcbf_count_cap(n, IMCBF_GENERIC_MAX_STATES); j++) {
        res->start[j] = x[j];
    }
    for (i = 0U; i < imcbf_count_cap(s->steps, IMCBF_MAX_STEPS); i++) {
        const imcbf_real_t dt = imcbf_schedule_dt(s, i);
        imcbf_real_t hn;
        res->limit_hit |= (m->backup(m->ctx, x, u) != 0) ? 1U : 0U;
        clamp_input(m, u, &dummy);
        if (plan_fits != 0U) {
            for (j = 0U; j < imcbf_count_cap(m->n_inputs, IMCBF_GENERIC_MAX_INPUTS); j++) {
                plan_out[((size_t)i * m->n_inputs) + j] = u[j];
            }
        }
        res->limit_hit |= (imcbf_generic_integrate(m, s->integrator, x, u, dt, xn) != IMCBF_OK) ? 1U : 0U;
        res->limit_hit |= generic_rebound(m, xn);
        hn = m->safe_set(m->ctx, xn);
        imcbf_running_min_interval(&res->tail, h, hn, m->h_accel_bound * dt * dt * IMCBF_REAL(0.125),
                                   s->integration_margin, t, t + dt, safe, safe);
        t += dt;
        h = hn;
        for (j = 0U; j < imcbf_count_cap(n, IMCBF_GENERIC_MAX_STATES); j++) {
            x[j] = xn[j];
        }
    }
    imcbf_running_min_add(&res->tail, m->backup_set(m->ctx, x), t, bset);
    if ((res->limit_hit != 0U) || (imcbf_is_finite(res->tail.value) == 0U) ||
        (imcbf_is_finite(res->first.value) == 0U)) {
        /* A failed callback, a domain limit or a non-finite h: the prediction is not trusted. */
        res->tail.value = IMCBF_REAL(-1.0);
        res->first.value = imcbf_min(res->first.value, IMCBF_REAL(-1.0));
        res->limit_hit = 1U;
    }
    res->h_start = (imcbf_is_finite(res->h_start) != 0U) ? res->h_start : IMCBF_H_INVALID;
    res->lambda = imcbf_regulation(s, res->tail.value, IMCBF_REAL(1.0));
}

void imcbf_generic_op_track(const imcbf_step_ctx_t *ctx, const imcbf_real_t *x_plan, const imcbf_real_t *u_plan,
                            imcbf_real_t *u_track, imcbf_real_t *x_plan_next)
{
    const generic_step_ctx_t *c = ctx->generic;
    const imcbf_generic_model_t *m = &c->filter->model;
    imcbf_real_t xp[IMCBF_GENERIC_MAX_STATES] = {0};
    imcbf_real_t pi_plan[IMCBF_GENERIC_MAX_INPUTS] = {0};
    uint32_t clamped = 0U;
    uint32_t i;
    for (i = 0U; i < imcbf_count_cap(m->n_states, IMCBF_GENERIC_MAX_STATES); i++) {
        xp[i] = x_plan[i];
    }
    generic_pi(m, xp, pi_plan);
    for (i = 0U; i < imcbf_count_cap(m->n_inputs, IMCBF_GENERIC_MAX_INPUTS); i++) {
        /* u_plan + (pi(x) - pi(x_plan)): the difference is exactly 0 when x = x_plan */
        u_track[i] = u_plan[i] + (c->backup[i] - pi_plan[i]);
    }
    clamp_input(m, u_track, &clamped);
    /* on a failed callback x_plan_next is a copy of x_plan (imcbf_generic_integrate) */
    (void)imcbf_generic_integrate(m, c->filter->settings.integrator, xp, u_plan, c->filter->settings.control_period,
                                  x_plan_next);
    (void)generic_rebound(m, x_plan_next);
}

static const imcbf_model_ops_t generic_ops = {imcbf_generic_op_prepare, imcbf_generic_op_predict,
                                              imcbf_generic_op_track};

imcbf_error_t imcbf_generic_step(imcbf_generic_filter_t *filter, const imcbf_real_t *x,
                                 const imcbf_real_t *u_des, imcbf_real_t *u_out, uint32_t u_out_len,
                                 imcbf_diagnostics_t *diag)
{
    imcbf_diagnostics_t d;
    generic_step_ctx_t ctx;
    imcbf_step_ctx_t step_ctx;
    imcbf_error_t err;
    (void)memset(&ctx, 0, sizeof(ctx));
    ctx.filter = filter;
    ctx.state = x;
    step_ctx.quad = NULL;
    step_ctx.generic = &ctx;
    err = imcbf_engine_step((filter != NULL) ? &filter->core : NULL, &generic_ops, &step_ctx, (x != NULL) ? 1U : 0U, u_des,
                            u_out, u_out_len, &d);
    if (diag != NULL) {
        *diag = d;
    }
    return err;
}

imcbf_error_t imcbf_generic_evaluate(const imcbf_generic_filter_t *filter, const imcbf_real_t *x,
                                     imcbf_real_t *h_implicit, imcbf_diagnostics_t *diag)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    imcbf_diagnostics_t d;
    imcbf_diag_clear(&d, err);
    if ((filter != NULL) && (x != NULL) && (h_implicit != NULL)) {
        *h_implicit = IMCBF_H_INVALID;
        err = IMCBF_ERR_NOT_INITIALISED;
        d.error = err;
        if (filter->core.magic == IMCBF_MAGIC) {
            generic_step_ctx_t ctx;
            imcbf_step_ctx_t step_ctx;
            (void)memset(&ctx, 0, sizeof(ctx));
            ctx.filter = filter;
            ctx.state = x;
            step_ctx.quad = NULL;
            step_ctx.generic = &ctx;
            err = imcbf_engine_evaluate(&filter->core, &generic_ops, &step_ctx, h_implicit, &d);
        }
    }
    if (diag != NULL) {
        *diag = d;
    }
    return err;
}
