/**
 * @file imcbf_generic.c
 * @brief Generic ImCBF engine over callbacks (used by the pendulum of Example 1).
 */
#include <string.h>
#include "imcbf/imcbf_generic.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_engine.h"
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
        for (i = 0U; (i < m->n_inputs) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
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
    uint32_t i;
    for (i = 0U; (i < m->n_inputs) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
        const imcbf_real_t c = imcbf_clamp(u[i], m->u_min[i], m->u_max[i]);
        *changed |= (c != u[i]) ? 1U : 0U;
        u[i] = c;
    }
}

static void middle_input(const imcbf_generic_model_t *m, imcbf_real_t *u)
{
    uint32_t i;
    for (i = 0U; (i < m->n_inputs) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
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
            (void)memset(filter, 0, sizeof(*filter));
            filter->model = *model;
            filter->settings = *settings;
            imcbf_plan_setup(&filter->plan, plan_buffer, model->n_inputs, settings);
            filter->lambda_next = IMCBF_REAL(0.0);
            middle_input(model, filter->last_output);
            filter->magic = IMCBF_MAGIC;
        }
    }
    return err;
}

/** Saturate |x_i| <= state_bound; returns 1 if a bound was hit or a value was not finite. */
static uint32_t generic_rebound(const imcbf_generic_model_t *m, imcbf_real_t *x)
{
    uint32_t hit = 0U;
    uint32_t i;
    for (i = 0U; (i < m->n_states) && (i < IMCBF_GENERIC_MAX_STATES); i++) {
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

typedef struct {
    imcbf_running_min_t first;
    imcbf_running_min_t tail;
    imcbf_real_t start[IMCBF_GENERIC_MAX_STATES];
    uint32_t failed; /**< A limit was hit or a callback failed. */
} generic_prediction_t;

static void generic_predict(const imcbf_generic_filter_t *f, const imcbf_real_t *x0, const imcbf_real_t *first,
                            imcbf_real_t *plan_out, generic_prediction_t *res)
{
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

    safe.kind = IMCBF_CONSTRAINT_SAFE_SET;
    safe.index = 0U;
    bset.kind = IMCBF_CONSTRAINT_BACKUP_SET;
    bset.index = 0U;
    imcbf_running_min_init(&res->first);
    imcbf_running_min_init(&res->tail);
    res->failed = 0U;
    for (j = 0U; (j < n) && (j < IMCBF_GENERIC_MAX_STATES); j++) {
        x[j] = x0[j];
    }
    h = m->safe_set(m->ctx, x);
    if (first != NULL) {
        const imcbf_real_t dt = s->control_period;
        imcbf_real_t hn;
        res->failed |= (imcbf_generic_integrate(m, s->integrator, x, first, dt, xn) != IMCBF_OK) ? 1U : 0U;
        res->failed |= generic_rebound(m, xn);
        hn = m->safe_set(m->ctx, xn);
        imcbf_running_min_add(&res->first,
                              imcbf_interval_bound(h, hn, m->h_accel_bound * dt * dt * IMCBF_REAL(0.125),
                                                   s->integration_margin),
                              t, safe);
        t = dt;
        h = hn;
        for (j = 0U; (j < n) && (j < IMCBF_GENERIC_MAX_STATES); j++) {
            x[j] = xn[j];
        }
    }
    for (j = 0U; (j < n) && (j < IMCBF_GENERIC_MAX_STATES); j++) {
        res->start[j] = x[j];
    }
    for (i = 0U; (i < s->steps) && (i < IMCBF_MAX_STEPS); i++) {
        const imcbf_real_t dt = imcbf_schedule_dt(s, i);
        imcbf_real_t hn;
        res->failed |= (m->backup(m->ctx, x, u) != 0) ? 1U : 0U;
        clamp_input(m, u, &dummy);
        if (plan_out != NULL) {
            for (j = 0U; (j < m->n_inputs) && (j < IMCBF_GENERIC_MAX_INPUTS); j++) {
                plan_out[(i * m->n_inputs) + j] = u[j];
            }
        }
        res->failed |= (imcbf_generic_integrate(m, s->integrator, x, u, dt, xn) != IMCBF_OK) ? 1U : 0U;
        res->failed |= generic_rebound(m, xn);
        hn = m->safe_set(m->ctx, xn);
        imcbf_running_min_add(&res->tail,
                              imcbf_interval_bound(h, hn, m->h_accel_bound * dt * dt * IMCBF_REAL(0.125),
                                                   s->integration_margin),
                              t, safe);
        t += dt;
        h = hn;
        for (j = 0U; (j < n) && (j < IMCBF_GENERIC_MAX_STATES); j++) {
            x[j] = xn[j];
        }
    }
    imcbf_running_min_add(&res->tail, m->backup_set(m->ctx, x), t, bset);
    if ((res->failed != 0U) || (imcbf_is_finite(res->tail.value) == 0U) || (imcbf_is_finite(res->first.value) == 0U)) {
        res->tail.value = IMCBF_REAL(-1.0);
        res->first.value = imcbf_min(res->first.value, IMCBF_REAL(-1.0));
        res->failed = 1U;
    }
}

static uint32_t vector_ok(const imcbf_real_t *v, uint32_t n, imcbf_real_t bound)
{
    uint32_t ok = 1U;
    uint32_t i;
    for (i = 0U; (i < n) && (i < IMCBF_GENERIC_MAX_STATES); i++) {
        ok &= ((imcbf_is_finite(v[i]) != 0U) && (IMCBF_FABS(v[i]) <= bound)) ? 1U : 0U;
    }
    return ok;
}

imcbf_error_t imcbf_generic_step(imcbf_generic_filter_t *filter, const imcbf_real_t *x,
                                 const imcbf_real_t *u_des, imcbf_real_t *u_out,
                                 imcbf_diagnostics_t *diag)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    imcbf_diagnostics_t d;
    (void)memset(&d, 0, sizeof(d));
    d.status = IMCBF_STATUS_REJECTED_HOLD;
    d.h = IMCBF_H_INVALID;
    d.h_implicit = IMCBF_H_INVALID;
    d.time_to_violation_s = IMCBF_REAL(-1.0);
    if ((filter == NULL) || (x == NULL) || (u_des == NULL) || (u_out == NULL) || (filter->magic != IMCBF_MAGIC)) {
        err = ((filter != NULL) && (x != NULL) && (u_des != NULL) && (u_out != NULL)) ? IMCBF_ERR_NOT_INITIALISED
                                                                                      : IMCBF_ERR_NULL_POINTER;
        if ((u_out != NULL) && (filter != NULL) && (filter->magic == IMCBF_MAGIC)) {
            middle_input(&filter->model, u_out);
        }
    } else {
        const imcbf_generic_model_t *m = &filter->model;
        const uint32_t nu = m->n_inputs;
        const uint32_t state_finite = vector_ok(x, m->n_states, IMCBF_REAL(1.0e30));
        const uint32_t state_ok = vector_ok(x, m->n_states, m->state_bound);
        const uint32_t pilot_ok = vector_ok(u_des, nu, IMCBF_REAL(1.0e30));
        const uint32_t certified_mode = (filter->settings.mode == IMCBF_MODE_CERTIFIED) ? 1U : 0U;
        imcbf_real_t xs[IMCBF_GENERIC_MAX_STATES] = {0};
        imcbf_real_t ud[IMCBF_GENERIC_MAX_INPUTS] = {0};
        imcbf_real_t upi[IMCBF_GENERIC_MAX_INPUTS] = {0};
        imcbf_real_t cand[IMCBF_GENERIC_MAX_INPUTS] = {0};
        imcbf_real_t applied[IMCBF_GENERIC_MAX_INPUTS] = {0};
        generic_prediction_t pred;
        imcbf_real_t lambda;
        uint32_t applied_cand;
        uint32_t clamped = 0U;
        uint32_t i;

        if (state_finite == 0U) {
            err = IMCBF_ERR_NONFINITE_STATE;
        } else if (state_ok == 0U) {
            err = IMCBF_ERR_STATE_OUT_OF_RANGE;
        } else if (pilot_ok == 0U) {
            err = IMCBF_ERR_NONFINITE_INPUT;
        } else {
            err = IMCBF_OK;
        }
        for (i = 0U; (i < m->n_states) && (i < IMCBF_GENERIC_MAX_STATES); i++) {
            xs[i] = (state_ok != 0U) ? x[i] : IMCBF_REAL(0.0);
        }
        for (i = 0U; (i < nu) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
            ud[i] = (pilot_ok != 0U) ? u_des[i] : IMCBF_REAL(0.0);
        }
        clamp_input(m, ud, &clamped);
        d.pilot_clamped = clamped & pilot_ok;
        if (m->backup(m->ctx, xs, upi) != 0) {
            middle_input(m, upi);
        }
        clamped = 0U;
        clamp_input(m, upi, &clamped);

        if (certified_mode != 0U) {
            lambda = (pilot_ok != 0U) ? filter->lambda_next : IMCBF_REAL(0.0);
            imcbf_blend(lambda, ud, upi, nu, cand);
            generic_predict(filter, xs, cand, imcbf_plan_scratch(&filter->plan), &pred);
            applied_cand = ((state_ok != 0U) && (pred.failed == 0U) && (pred.first.value >= IMCBF_REAL(0.0)) &&
                            (pred.tail.value >= IMCBF_REAL(0.0))) ? 1U : 0U;
            if (applied_cand != 0U) {
                for (i = 0U; (i < nu) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
                    applied[i] = cand[i];
                }
                imcbf_plan_commit(&filter->plan);
                filter->lambda_next = imcbf_regulation(&filter->settings, pred.tail.value, IMCBF_REAL(1.0));
                d.certified = 1U;
            } else {
                d.certified = imcbf_plan_follow(&filter->plan, applied);
                if (d.certified == 0U) {
                    for (i = 0U; (i < nu) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
                        applied[i] = (state_ok != 0U) ? upi[i] : filter->last_output[i];
                    }
                }
                lambda = IMCBF_REAL(0.0);
                filter->lambda_next = IMCBF_REAL(0.0);
            }
            imcbf_check_times(&pred.first, &pred.tail, &d.time_of_min_s, &d.time_to_violation_s);
        } else {
            generic_predict(filter, xs, NULL, NULL, &pred);
            lambda = (pilot_ok != 0U) ? imcbf_regulation(&filter->settings, pred.tail.value, IMCBF_REAL(1.0))
                                      : IMCBF_REAL(0.0);
            imcbf_blend(lambda, ud, upi, nu, applied);
            if (state_ok == 0U) {
                for (i = 0U; (i < nu) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
                    applied[i] = filter->last_output[i];
                }
                lambda = IMCBF_REAL(0.0);
            }
            applied_cand = state_ok;
            d.certified = ((state_ok != 0U) && (pred.tail.value >= IMCBF_REAL(0.0))) ? 1U : 0U;
            d.time_of_min_s = pred.tail.time_of_min;
            d.time_to_violation_s = pred.tail.time_to_violation;
        }
        clamped = 0U;
        clamp_input(m, applied, &clamped);
        for (i = 0U; (i < nu) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
            u_out[i] = applied[i];
            filter->last_output[i] = applied[i];
        }
        d.error = err;
        d.lambda = lambda;
        d.lambda_next = filter->lambda_next;
        d.h = (state_ok != 0U) ? m->safe_set(m->ctx, xs) : IMCBF_H_INVALID;
        d.h_implicit = (state_ok != 0U) ? pred.tail.value : IMCBF_H_INVALID;
        d.active = pred.tail.active;
        d.limit_hit = pred.failed;
        d.v_perp = IMCBF_REAL(1.0);
        d.status = imcbf_decide_status(state_ok, pilot_ok, applied_cand, lambda);
    }
    if (diag != NULL) {
        d.error = err;
        *diag = d;
    }
    return err;
}

imcbf_error_t imcbf_generic_evaluate(const imcbf_generic_filter_t *filter, const imcbf_real_t *x,
                                     imcbf_real_t *h_implicit)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((filter != NULL) && (x != NULL) && (h_implicit != NULL)) {
        *h_implicit = IMCBF_H_INVALID;
        err = IMCBF_ERR_NOT_INITIALISED;
        if (filter->magic == IMCBF_MAGIC) {
            if (vector_ok(x, filter->model.n_states, IMCBF_REAL(1.0e30)) == 0U) {
                err = IMCBF_ERR_NONFINITE_STATE;
            } else if (vector_ok(x, filter->model.n_states, filter->model.state_bound) == 0U) {
                err = IMCBF_ERR_STATE_OUT_OF_RANGE;
            } else {
                err = IMCBF_OK;
            }
        }
        if (err == IMCBF_OK) {
            /* As imcbf_filter_evaluate: in certified mode the check of a step whose candidate
             * is the backup; in paper mode eq. (7). */
            generic_prediction_t pred;
            imcbf_real_t upi[IMCBF_GENERIC_MAX_INPUTS] = {0};
            uint32_t clamped = 0U;
            const uint32_t certified_mode = (filter->settings.mode == IMCBF_MODE_CERTIFIED) ? 1U : 0U;
            if (filter->model.backup(filter->model.ctx, x, upi) != 0) {
                middle_input(&filter->model, upi);
            }
            clamp_input(&filter->model, upi, &clamped);
            generic_predict(filter, x, (certified_mode != 0U) ? upi : NULL, NULL, &pred);
            *h_implicit = (certified_mode != 0U) ? imcbf_min(pred.first.value, pred.tail.value) : pred.tail.value;
        }
    }
    return err;
}
