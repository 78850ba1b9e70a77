/**
 * @file imcbf_engine.c
 * @brief Settings, blending (9), the certified plan and the filter step shared by every model.
 */
#include <string.h>
#include "imcbf/imcbf_settings.h"
#include "imcbf/imcbf_robust.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_engine.h"
#include "imcbf_model_ops.h" /* the calls annotations of the step name the models' operations */
#include "imcbf_check.h"

/** Relative tolerance on step_dt being an integer multiple of control_period. */
#define RATIO_TOL (1.0e-6)

void imcbf_default_settings(imcbf_settings_t *s)
{
    if (s != NULL) {
        s->integrator = IMCBF_INTEGRATOR_LAG_EXACT;
        s->steps = IMCBF_DEFAULT_STEPS;
        s->fine_steps = IMCBF_DEFAULT_FINE_STEPS;
        s->fine_step_dt = IMCBF_DEFAULT_FINE_STEP_DT_S;
        s->step_dt = IMCBF_DEFAULT_STEP_DT_S;
        s->control_period = IMCBF_DEFAULT_CONTROL_PERIOD_S;
        s->mode = IMCBF_MODE_CERTIFIED;
        s->fallback = IMCBF_FALLBACK_TRACK;
        s->regulation = IMCBF_REGULATION_EXP;
        s->beta = IMCBF_DEFAULT_BETA;
        s->beta_speed_ref = IMCBF_DEFAULT_BETA_SPEED_REF_MPS;
        s->v_perp_min = IMCBF_DEFAULT_V_PERP_MIN_MPS;
        s->v_perp_max = IMCBF_DEFAULT_V_PERP_MAX_MPS;
        s->passthrough_tol = IMCBF_DEFAULT_PASSTHROUGH_TOL;
        s->integration_margin = IMCBF_DEFAULT_INTEGRATION_MARGIN_M;
        imcbf_default_uncertainty(s);
    }
}

/**
 * The certified plan is followed per control period, so every step length must be an integer
 * multiple of the control period. Returns that integer (1..10000), or 0 if it is not one.
 * Computed in double so that the check does not depend on the real type.
 */
static uint32_t periods_of(imcbf_real_t dt, imcbf_real_t period)
{
    const double ratio = (double)dt / (double)period;
    uint32_t n = 0U;
    if ((ratio >= 0.5) && (ratio <= 10000.5)) {
        const double half_up = ratio + 0.5;
        const double rounded = (double)(uint32_t)half_up;
        n = (((ratio - rounded) <= (RATIO_TOL * ratio)) && ((rounded - ratio) <= (RATIO_TOL * ratio)))
                ? (uint32_t)rounded : 0U;
    }
    return n;
}

imcbf_error_t imcbf_validate_settings(const imcbf_settings_t *s, imcbf_validation_t *report)
{
    imcbf_check_t c;
    imcbf_check_begin(&c, IMCBF_PART_SETTINGS, IMCBF_ERR_INVALID_SETTINGS);
    if (s == NULL) {
        imcbf_check_null(&c, "");
    } else {
        /* One line per field, in the order of imcbf_settings_t; the first failure is reported. */
        imcbf_check_enum(&c, ((s->integrator == IMCBF_INTEGRATOR_EULER) || (s->integrator == IMCBF_INTEGRATOR_RK4) ||
                              (s->integrator == IMCBF_INTEGRATOR_LAG_EXACT)) ? 1U : 0U, "integrator");
        imcbf_check_count(&c, "steps", s->steps, 1U, IMCBF_MAX_STEPS);
        imcbf_check_count(&c, "fine_steps", s->fine_steps, 0U, s->steps);
        imcbf_check_range(&c, "fine_step_dt", "s", s->fine_step_dt, IMCBF_REAL(1.0e-5), IMCBF_REAL(1.0));
        imcbf_check_range(&c, "step_dt", "s", s->step_dt, IMCBF_REAL(1.0e-5), IMCBF_REAL(1.0));
        imcbf_check_range(&c, "control_period", "s", s->control_period, IMCBF_REAL(1.0e-5), IMCBF_REAL(1.0));
        imcbf_check_enum(&c, ((s->mode == IMCBF_MODE_CERTIFIED) || (s->mode == IMCBF_MODE_PAPER)) ? 1U : 0U, "mode");
        imcbf_check_enum(&c, ((s->fallback == IMCBF_FALLBACK_TRACK) || (s->fallback == IMCBF_FALLBACK_PLAN)) ? 1U : 0U,
                         "fallback");
        imcbf_check_enum(&c, ((s->regulation == IMCBF_REGULATION_EXP) ||
                              (s->regulation == IMCBF_REGULATION_EXP_VPERP)) ? 1U : 0U, "regulation");
        imcbf_check_range(&c, "beta", "", s->beta, IMCBF_REAL(1.0e-6), IMCBF_REAL(1.0e6));
        imcbf_check_range(&c, "beta_speed_ref", "m/s", s->beta_speed_ref, IMCBF_REAL(0.0), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "v_perp_min", "m/s", s->v_perp_min, IMCBF_REAL(1.0e-3), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "v_perp_max", "m/s", s->v_perp_max, IMCBF_REAL(1.0e-3), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "passthrough_tol", "", s->passthrough_tol, IMCBF_REAL(0.0), IMCBF_REAL(0.01));
        imcbf_check_range(&c, "integration_margin", "", s->integration_margin, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        imcbf_check_range(&c, "model_error_accel", "m/s^2", s->model_error_accel, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        imcbf_check_range(&c, "position_uncertainty", "m", s->position_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        imcbf_check_range(&c, "velocity_uncertainty", "m/s", s->velocity_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        imcbf_check_range(&c, "latency_s", "s", s->latency_s, IMCBF_REAL(0.0), IMCBF_REAL(0.1));
        imcbf_check_range(&c, "latency_uncertainty_s", "s", s->latency_uncertainty_s, IMCBF_REAL(0.0), IMCBF_REAL(0.1));
        imcbf_check_range(&c, "speed_bound", "m/s", s->speed_bound, IMCBF_REAL(0.0), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "attitude_uncertainty", "rad", s->attitude_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(0.5));
        imcbf_check_range(&c, "rate_uncertainty", "rad/s", s->rate_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(20.0));
        imcbf_check_range(&c, "thrust_uncertainty", "", s->thrust_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(0.5));
        imcbf_check_range(&c, "rate_lag_min", "1/s", s->rate_lag_min, IMCBF_REAL(0.0), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "rate_lag_max", "1/s", s->rate_lag_max, IMCBF_REAL(0.0), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "drag_linear_max", "1/s", s->drag_linear_max, IMCBF_REAL(0.0), IMCBF_REAL(10.0));
        imcbf_check_range(&c, "drag_quadratic_max", "1/m", s->drag_quadratic_max, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
        imcbf_check_range(&c, "wind_speed_max", "m/s", s->wind_speed_max, IMCBF_REAL(0.0), IMCBF_REAL(50.0));
        /* Rules between fields, once every field is finite and in range. */
        if (imcbf_check_ok(&c) != 0U) {
            imcbf_check_rule(&c, ((s->beta_speed_ref == IMCBF_REAL(0.0)) || (s->beta_speed_ref >= IMCBF_REAL(0.01))) ? 1U : 0U,
                             "beta_speed_ref", IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_NOT_ABOVE, "0.01 m/s (or 0: off)",
                             "m/s", s->beta_speed_ref, IMCBF_REAL(0.01));
            imcbf_check_rule(&c, (s->v_perp_min <= s->v_perp_max) ? 1U : 0U, "v_perp_min", IMCBF_VALIDATION_NO_INDEX,
                             IMCBF_RULE_ABOVE_LIMIT, "settings.v_perp_max", "m/s", s->v_perp_min, s->v_perp_max);
            imcbf_check_rule(&c, (periods_of(s->step_dt, s->control_period) != 0U) ? 1U : 0U, "step_dt",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_NOT_MULTIPLE, "settings.control_period", "s",
                             s->step_dt, s->control_period);
            imcbf_check_rule(&c, (periods_of(s->fine_step_dt, s->control_period) != 0U) ? 1U : 0U, "fine_step_dt",
                             IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_NOT_MULTIPLE, "settings.control_period", "s",
                             s->fine_step_dt, s->control_period);
        }
    }
    return imcbf_check_end(&c, report);
}

void imcbf_plan_setup(imcbf_plan_t *plan, imcbf_real_t *buffer, uint32_t inputs, const imcbf_settings_t *s)
{
    plan->buffer = buffer;
    plan->inputs = inputs;
    plan->steps = s->steps;
    plan->periods_per_step = periods_of(s->step_dt, s->control_period);
    plan->fine_steps = s->fine_steps;
    plan->periods_per_fine_step = periods_of(s->fine_step_dt, s->control_period);
    imcbf_plan_clear(plan);
}

void imcbf_plan_clear(imcbf_plan_t *plan)
{
    plan->active_half = 0U;
    plan->elapsed = 0U;
    plan->valid = 0U;
}

/** Index in the plan buffer of the first input of the active half. */
#ifdef IMCBF_PROOF_WP
/*@ requires ok: IMCBF_PLAN_OK(plan);
    assigns \nothing;
    ensures start: \result == imcbf_plan_half_start(plan); */
#endif
static size_t active_half_start(const imcbf_plan_t *plan)
{
    return (plan->active_half != 0U) ? ((size_t)plan->steps * plan->inputs) : 0U;
}

/** Offset of segment's first input from the start of its half (segment < steps). */
#ifdef IMCBF_PROOF_WP
/*@ requires segment_range: segment < steps;
    requires inputs_range: inputs <= IMCBF_GENERIC_MAX_INPUTS;
    requires steps_range: steps <= IMCBF_MAX_STEPS;
    assigns \nothing;
    ensures offset: \result == segment * inputs;
    ensures in_half: \result + inputs <= steps * inputs; */
#endif
static size_t segment_offset(uint32_t segment, uint32_t steps, uint32_t inputs)
{
#ifdef IMCBF_PROOF_WP
    /*@ assert next: segment + 1 <= steps; */
    /*@ assert mono: (segment + 1) * inputs <= steps * inputs; */
#endif
    (void)steps; /* read by the annotations only */
    return (size_t)segment * inputs;
}

imcbf_real_t *imcbf_plan_scratch(const imcbf_plan_t *plan)
{
    return (plan->active_half == 0U) ? &plan->buffer[(size_t)plan->steps * plan->inputs] : &plan->buffer[0];
}

void imcbf_plan_commit(imcbf_plan_t *plan)
{
    plan->active_half = (plan->active_half == 0U) ? 1U : 0U;
    plan->elapsed = 0U;
    plan->valid = 1U;
}

uint32_t imcbf_plan_input(const imcbf_plan_t *plan, imcbf_real_t *u)
{
    uint32_t covered = 0U;
    const uint32_t fine_periods = plan->fine_steps * plan->periods_per_fine_step;
    /* Validated settings make both period counts >= 1; the guards keep the divisions safe. */
    const uint32_t segment = (plan->elapsed < fine_periods)
                                 ? (plan->elapsed / ((plan->periods_per_fine_step > 0U) ? plan->periods_per_fine_step : 1U))
                                 : (plan->fine_steps + ((plan->elapsed - fine_periods) /
                                                        ((plan->periods_per_step > 0U) ? plan->periods_per_step : 1U)));
    if ((plan->valid != 0U) && (segment < plan->steps)) {
        /* the segment's inputs, in the active half */
        const size_t first = active_half_start(plan) + segment_offset(segment, plan->steps, plan->inputs);
        uint32_t i;
#ifdef IMCBF_PROOF_WP
        /*@ assert segment_is: segment == imcbf_plan_segment(plan); */
        /*@ assert first_is: first == imcbf_plan_first(plan); */
        /*@ loop invariant bound: 0 <= i <= plan->inputs;
            loop invariant copied: \forall integer j; 0 <= j < i ==> u[j] == plan->buffer[first + j];
            loop assigns i, u[0 .. plan->inputs - 1];
            loop variant plan->inputs - i; */
#endif
        for (i = 0U; i < imcbf_count_cap(plan->inputs, IMCBF_GENERIC_MAX_INPUTS); i++) {
            u[i] = plan->buffer[first + i];
        }
#ifdef IMCBF_PROOF_WP
        /*@ assert holds: \forall integer j; 0 <= j < plan->inputs ==> u[j] == plan->buffer[first + j]; */
#endif
        covered = 1U;
    }
    return covered;
}

uint32_t imcbf_plan_advance(imcbf_plan_t *plan, uint32_t covered)
{
    if (covered != 0U) {
        plan->elapsed++;
    } else {
        plan->valid = 0U;
    }
    return covered;
}

void imcbf_blend(imcbf_real_t lambda, const imcbf_real_t *u_des, const imcbf_real_t *u_backup, uint32_t n,
                 imcbf_real_t *u)
{
    uint32_t i;
#ifdef IMCBF_PROOF_WP
    /*@ loop invariant bound: 0 <= i <= n;
        loop invariant pass_through: lambda == 1.0 ==> (\forall integer j; 0 <= j < i ==> u[j] == \at(u_des[j], Pre));
        loop invariant full_backup: lambda == 0.0 ==> (\forall integer j; 0 <= j < i ==> u[j] == \at(u_backup[j], Pre));
        loop invariant between: \forall integer j; 0 <= j < i ==>
                                  \min(\at(u_des[j], Pre), \at(u_backup[j], Pre)) <= u[j] <=
                                  \max(\at(u_des[j], Pre), \at(u_backup[j], Pre));
        loop assigns i, u[0 .. n - 1];
        loop variant n - i; */
#endif
    for (i = 0U; (i < n) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
        u[i] = (lambda == IMCBF_REAL(1.0)) ? u_des[i]
                                           : ((lambda * u_des[i]) + ((IMCBF_REAL(1.0) - lambda) * u_backup[i]));
    }
}

uint32_t imcbf_clamp_box(const imcbf_real_t *lo, const imcbf_real_t *hi, uint32_t n, imcbf_real_t *u)
{
    uint32_t changed = 0U;
    uint32_t i;
#ifdef IMCBF_PROOF_WP
    /*@ loop invariant bound: 0 <= i <= n;
        loop invariant done: \forall integer j; 0 <= j < i ==>
                               u[j] == \min(\max(\at(u[j], Pre), lo[j]), hi[j]);
        loop invariant todo: \forall integer j; i <= j < n ==> u[j] == \at(u[j], Pre);
        loop invariant kept: imcbf_in_box{Pre}(lo, hi, n, u) ==> changed == 0;
        loop assigns i, changed, u[0 .. n - 1];
        loop variant n - i; */
#endif
    for (i = 0U; (i < n) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
        const imcbf_real_t c = imcbf_clamp(u[i], lo[i], hi[i]);
        changed |= (c != u[i]) ? 1U : 0U;
        u[i] = c;
    }
    return changed;
}

#ifdef IMCBF_PROOF_WP
/*@ assigns \nothing;
    ensures rejected_state: state_ok == 0 ==> \result == IMCBF_STATUS_REJECTED_HOLD;
    ensures rejected_pilot: state_ok != 0 && pilot_ok == 0 ==> \result == IMCBF_STATUS_REJECTED_BACKUP;
    ensures admitted: state_ok != 0 && pilot_ok != 0 ==>
                      (\result == IMCBF_STATUS_PASSIVE || \result == IMCBF_STATUS_BLENDED ||
                       \result == IMCBF_STATUS_BACKUP);
    ensures passive: \result == IMCBF_STATUS_PASSIVE ==> candidate_applied != 0 && lambda >= 1.0 &&
                     state_ok != 0 && pilot_ok != 0; */
#endif
imcbf_status_t imcbf_decide_status(uint32_t state_ok, uint32_t pilot_ok, uint32_t candidate_applied,
                                   imcbf_real_t lambda)
{
    imcbf_status_t st = IMCBF_STATUS_BACKUP;
    if (state_ok == 0U) {
        st = IMCBF_STATUS_REJECTED_HOLD;
    } else if (pilot_ok == 0U) {
        st = IMCBF_STATUS_REJECTED_BACKUP;
    } else if ((candidate_applied != 0U) && (lambda >= IMCBF_REAL(1.0))) {
        st = IMCBF_STATUS_PASSIVE;
    } else if ((candidate_applied != 0U) && (lambda > IMCBF_REAL(0.0))) {
        st = IMCBF_STATUS_BLENDED;
    } else {
        st = IMCBF_STATUS_BACKUP; /* the candidate was not applied, or lambda <= 0 */
    }
    return st;
}

/* ---------------------------------------------------------------- the step */

#ifdef IMCBF_PROOF_WP
/*@ requires valid: \valid(d);
    assigns *d;
    ensures error: d->error == err;
    ensures status: d->status == IMCBF_STATUS_REJECTED_HOLD; */
#endif
void imcbf_diag_clear(imcbf_diagnostics_t *d, imcbf_error_t err)
{
    d->status = IMCBF_STATUS_REJECTED_HOLD;
    d->error = err;
    d->h = IMCBF_H_INVALID;
    d->h_implicit = IMCBF_H_INVALID;
    d->lambda = IMCBF_REAL(0.0);
    d->lambda_next = IMCBF_REAL(0.0);
    d->v_perp = IMCBF_REAL(0.0);
    d->active.kind = IMCBF_CONSTRAINT_NONE;
    d->active.index = 0U;
    d->time_of_min_s = IMCBF_REAL(0.0);
    d->time_to_violation_s = IMCBF_REAL(-1.0);
    d->certified = 0U;
    d->pilot_clamped = 0U;
    d->limit_hit = 0U;
}

/** dst[0 .. n-1] = src[0 .. n-1], n bounded by the generic capacity. */
#ifdef IMCBF_PROOF_WP
/*@ requires n_range: n <= IMCBF_GENERIC_MAX_INPUTS;
    requires valid: \valid(dst + (0 .. n - 1)) && \valid_read(src + (0 .. n - 1));
    requires separated: \separated(dst + (0 .. n - 1), src + (0 .. n - 1));
    assigns dst[0 .. n - 1];
    ensures copied: \forall integer j; 0 <= j < n ==> dst[j] == \old(src[j]); */
#endif
static void copy_inputs(imcbf_real_t *dst, const imcbf_real_t *src, uint32_t n)
{
    uint32_t i;
#ifdef IMCBF_PROOF_WP
    /*@ loop invariant bound: 0 <= i <= n;
        loop invariant copied: \forall integer j; 0 <= j < i ==> dst[j] == \at(src[j], Pre);
        loop assigns i, dst[0 .. n - 1];
        loop variant n - i; */
#endif
    for (i = 0U; i < imcbf_count_cap(n, IMCBF_GENERIC_MAX_INPUTS); i++) {
        dst[i] = src[i];
    }
}

/** dst[0 .. n-1] = src[0 .. n-1], n bounded by the generic state capacity. */
#ifdef IMCBF_PROOF_WP
/*@ requires n_range: n <= IMCBF_GENERIC_MAX_STATES;
    requires valid: \valid(dst + (0 .. n - 1)) && \valid_read(src + (0 .. n - 1));
    requires separated: \separated(dst + (0 .. n - 1), src + (0 .. n - 1));
    assigns dst[0 .. n - 1];
    ensures copied: \forall integer j; 0 <= j < n ==> dst[j] == \old(src[j]); */
#endif
static void copy_states(imcbf_real_t *dst, const imcbf_real_t *src, uint32_t n)
{
    uint32_t i;
#ifdef IMCBF_PROOF_WP
    /*@ loop invariant bound: 0 <= i <= n;
        loop invariant copied: \forall integer j; 0 <= j < i ==> dst[j] == \at(src[j], Pre);
        loop assigns i, dst[0 .. n - 1];
        loop variant n - i; */
#endif
    for (i = 0U; i < imcbf_count_cap(n, IMCBF_GENERIC_MAX_STATES); i++) {
        dst[i] = src[i];
    }
}

void imcbf_core_setup(imcbf_core_t *core, imcbf_real_t *plan_buffer, uint32_t n_states, uint32_t n_inputs,
                      const imcbf_settings_t *s, const imcbf_real_t *rest_input, const imcbf_real_t *input_min,
                      const imcbf_real_t *input_max)
{
    uint32_t i;
    (void)memset(core, 0, sizeof(*core));
    core->n_inputs = (n_inputs <= IMCBF_GENERIC_MAX_INPUTS) ? n_inputs : IMCBF_GENERIC_MAX_INPUTS;
    core->n_states = (n_states <= IMCBF_GENERIC_MAX_STATES) ? n_states : IMCBF_GENERIC_MAX_STATES;
    core->mode = s->mode;
    core->fallback = s->fallback;
    copy_inputs(core->rest_input, rest_input, core->n_inputs);
    copy_inputs(core->input_min, input_min, core->n_inputs);
    for (i = 0U; i < imcbf_count_cap(core->n_inputs, IMCBF_GENERIC_MAX_INPUTS); i++) {
        /* the models validate min <= max; the max makes the box ordered by construction, which
         * imcbf_clamp_box's proof of "the output is in U" needs */
        core->input_max[i] = imcbf_max(input_min[i], input_max[i]);
    }
    imcbf_plan_setup(&core->plan, plan_buffer, core->n_inputs, s);
    imcbf_core_reset(core);
    core->magic = IMCBF_MAGIC;
}

void imcbf_core_reset(imcbf_core_t *core)
{
    imcbf_plan_clear(&core->plan);
    core->lambda_next = IMCBF_REAL(0.0);
    copy_inputs(core->last_output, core->rest_input, core->n_inputs);
}

/** Error of a call that cannot be admitted (precedence: NULL, not initialised, short output). */
#ifdef IMCBF_PROOF_WP
/*@ requires valid: core == \null || \valid_read(core);
    assigns \nothing;
    ensures admitted: \result == IMCBF_OK <==> imcbf_step_admitted(core, args_present, u_des, u_out, u_out_len);
    ensures entry: \result == IMCBF_OK || \result == IMCBF_ERR_NULL_POINTER ||
                   \result == IMCBF_ERR_NOT_INITIALISED || \result == IMCBF_ERR_BUFFER_TOO_SMALL; */
#endif
static imcbf_error_t entry_error(const imcbf_core_t *core, uint32_t args_present, const imcbf_real_t *u_des,
                                 const imcbf_real_t *u_out, uint32_t u_out_len)
{
    imcbf_error_t err = IMCBF_OK;
    if ((core == NULL) || (args_present == 0U) || (u_des == NULL) || (u_out == NULL)) {
        err = IMCBF_ERR_NULL_POINTER;
    } else if (core->magic != IMCBF_MAGIC) {
        err = IMCBF_ERR_NOT_INITIALISED;
    } else if (u_out_len < core->n_inputs) {
        err = IMCBF_ERR_BUFFER_TOO_SMALL;
    } else {
        err = IMCBF_OK;
    }
    return err;
}

/**
 * a = u_des if every one of its n values is finite, else a = rest (n values); returns 1 if u_des
 * was taken. u_des is classified by its bits (imcbf_is_finite_at) and each value is read as a
 * real only once its own classification says finite (the second test is redundant when the
 * first pass found all finite; it lets the proof of pilot_finite stay local). Any bit pattern
 * is accepted without a floating-point exception. The annotations are proved by WP
 * (proofs/eva/run_eva.sh runs it after Eva, which reduces its states by pilot_finite).
 */
#ifdef IMCBF_PROOF_WP
/* WP only (Eva checks the contract below): u_des is taken bit for bit when every value is finite */
/*@ ensures taken: \result == 1 ==> \forall integer j; 0 <= j < n ==> a[j] == \old(u_des[j]); */
static uint32_t accept_input(const imcbf_real_t *u_des, const imcbf_real_t *rest, uint32_t n, imcbf_real_t *a);
#endif
/*@ requires n_range: n <= IMCBF_GENERIC_MAX_INPUTS;
    requires valid: \valid_read(u_des + (0 .. n - 1)) && \valid_read(rest + (0 .. n - 1)) && \valid(a + (0 .. n - 1));
    requires separated: \separated(a + (0 .. n - 1), u_des + (0 .. n - 1), rest + (0 .. n - 1));
    assigns a[0 .. n - 1];
    ensures flag: \result == 0 || \result == 1; */
static uint32_t accept_input(const imcbf_real_t *u_des, const imcbf_real_t *rest, uint32_t n, imcbf_real_t *a)
{
    uint32_t ok = 1U;
    uint32_t i;
#ifdef IMCBF_PROOF_WP
    /*@ loop invariant bound: 0 <= i <= n;
        loop invariant flag: ok == 0 || ok == 1;
        loop invariant finite: ok == 1 ==> \forall integer j; 0 <= j < i ==> \is_finite(u_des[j]);
        loop assigns i, ok;
        loop variant n - i; */
#else
    /*@ loop invariant bound: 0 <= i <= n;
        loop invariant flag: ok == 0 || ok == 1;
        loop assigns i, ok;
        loop variant n - i; */
#endif
    for (i = 0U; (i < n) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
        ok &= imcbf_is_finite_at(&u_des[i]);
    }
#ifdef IMCBF_PROOF_WP
    /*@ loop invariant bound: 0 <= i <= n;
        loop invariant taken: ok == 1 ==> \forall integer j; 0 <= j < i ==> a[j] == \at(u_des[j], Pre);
        loop assigns i, a[0 .. n - 1];
        loop variant n - i; */
#else
    /*@ loop invariant bound: 0 <= i <= n;
        loop assigns i, a[0 .. n - 1];
        loop variant n - i; */
#endif
    for (i = 0U; (i < n) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
        if ((imcbf_is_finite_at(&u_des[i]) != 0U) && (ok != 0U)) {
            /*@ assert pilot_finite: \is_finite(u_des[i]); */
            a[i] = u_des[i];
        } else {
            a[i] = rest[i];
        }
    }
    return ok;
}

/** What a step works on: the admitted inputs, its output before the final clamp, lambda and
 *  what its diagnostics report (inputs: n_inputs values of the generic capacity). */
typedef struct {
    imcbf_real_t des[IMCBF_GENERIC_MAX_INPUTS];    /**< The pilot input (or the rest input), clamped into U. */
    imcbf_real_t backup[IMCBF_GENERIC_MAX_INPUTS]; /**< pi at the working state, in U. */
    imcbf_real_t out[IMCBF_GENERIC_MAX_INPUTS];    /**< The input the step applies. */
    imcbf_real_t lambda;                           /**< The blend weight applied, in [0, 1]. */
    imcbf_real_t v_perp;                           /**< For the diagnostics: speed toward the active
                                                        constraint used by lambda, m/s (0 if none). */
    imcbf_real_t time_of_min_s;                    /**< For the diagnostics, s. */
    imcbf_real_t time_to_violation_s;              /**< For the diagnostics, s (-1: none). */
    uint32_t certified;                            /**< For the diagnostics: 1 if the output is certified. */
} step_work_t;

#ifdef IMCBF_PROOF_WP
/* The buffer of a core's plan, both halves. */
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D7: used in ACSL annotations only */
#define IMCBF_PLAN_CELLS(c) (c)->plan.buffer + (0 .. (2 * (c)->plan.steps * (c)->plan.inputs) - 1)
#endif

/**
 * Certified mode: check the candidate (the pilot input blended with the lambda the last passed
 * check certified) and apply it if it passes, else follow the stored plan, else the backup or,
 * with the state rejected, hold. Returns 1 if the candidate was applied.
 */
#ifdef IMCBF_PROOF_WP
/*@ requires core_ok: \valid(core) && IMCBF_CORE_OK(core);
    requires ops_model: \valid_read(ops) && \valid_read(ctx) &&
                        (IMCBF_QUAD_OPS(ops, ctx) || IMCBF_GENERIC_OPS(ops, ctx));
    requires valid: \valid(w) && \valid(pred);
    requires separated: \separated(w, pred, core, ops, ctx, IMCBF_PLAN_CELLS(core)) &&
                        \separated(pred, core, ops, ctx, IMCBF_PLAN_CELLS(core)) &&
                        \separated(ctx->quad, w, pred, core, ops, ctx, IMCBF_PLAN_CELLS(core)) &&
                        \separated(ctx->generic, w, pred, core, ops, ctx, IMCBF_PLAN_CELLS(core));
    assigns w->out[0 .. IMCBF_GENERIC_MAX_INPUTS - 1], w->lambda, *pred, w->v_perp, w->certified,
            w->time_of_min_s, w->time_to_violation_s, core->plan.active_half, core->plan.elapsed,
            core->plan.valid, core->plan.buffer[0 .. (2 * core->plan.steps * core->plan.inputs) - 1],
            core->plan_state[0 .. IMCBF_GENERIC_MAX_STATES - 1],
            core->lambda_next, *ctx->quad, *ctx->generic;
    ensures core_ok: IMCBF_CORE_OK(core);
    ensures flag: \result == 0 || \result == 1;
    ensures applied: \result == 1 ==> state_ok != 0;
    ensures passive: \result == 1 && w->lambda >= 1.0 ==>
                     (\forall integer j; 0 <= j < core->n_inputs ==> w->out[j] == \old(w->des[j]));
    ensures state_not_read: state_ok == 0 ==>
              ((\forall integer j; 0 <= j < core->n_inputs ==> w->out[j] == \old(core->last_output[j])) ||
               (\forall integer j; 0 <= j < core->n_inputs ==>
                  w->out[j] == \old(core->plan.buffer[imcbf_plan_first(&core->plan) + j]))); */
#endif
static uint32_t step_certified(imcbf_core_t *core, const imcbf_model_ops_t *ops, const imcbf_step_ctx_t *ctx,
                               uint32_t state_ok, uint32_t pilot_ok, step_work_t *w, imcbf_prediction_t *pred)
{
    const uint32_t n = core->n_inputs;
    imcbf_real_t a_cand[IMCBF_GENERIC_MAX_INPUTS] = {0};
    imcbf_real_t a_plan[IMCBF_GENERIC_MAX_INPUTS] = {0};
    imcbf_real_t a_track[IMCBF_GENERIC_MAX_INPUTS] = {0};
    imcbf_real_t x_plan_next[IMCBF_GENERIC_MAX_STATES] = {0};
    uint32_t covered;
    uint32_t applied;
    /* Candidate: blend with the lambda certified by the previous step's tail. */
    /* lambda_next is in [0, 1] (set from a prediction's regulation); the clamp, a no-op
     * then, makes imcbf_blend's precondition hold here by construction (WP) */
    w->lambda = (pilot_ok != 0U) ? imcbf_clamp(core->lambda_next, IMCBF_REAL(0.0), IMCBF_REAL(1.0)) : IMCBF_REAL(0.0);
    imcbf_blend(w->lambda, w->des, w->backup, n, a_cand);
    /* The stored plan's input for this period, read before the check writes the other half.
     * Fixed time: it and its tracking input are computed on every step, and used only when
     * the plan is followed. */
    covered = imcbf_plan_input(&core->plan, a_plan);
    /*@ calls imcbf_quad_op_predict, imcbf_generic_op_predict; */
    ops->predict(ctx, a_cand, imcbf_plan_scratch(&core->plan), core->plan.steps * core->plan.inputs, pred);
    /*@ calls imcbf_quad_op_track, imcbf_generic_op_track; */
    ops->track(ctx, core->plan_state, a_plan, a_track, x_plan_next);
    applied = ((state_ok != 0U) && (pred->first.value >= IMCBF_REAL(0.0)) &&
                         (pred->tail.value >= IMCBF_REAL(0.0)) && (pred->limit_hit == 0U)) ? 1U : 0U;
    if (applied != 0U) {
        copy_inputs(w->out, a_cand, n);
        imcbf_plan_commit(&core->plan);
        copy_states(core->plan_state, pred->start, core->n_states);
        core->lambda_next = pred->lambda;
        w->v_perp = pred->v_perp;
        w->certified = 1U;
    } else {
        /* Fall back to the plan that the last passed check certified: with the feedback
         * around its predicted state (x = x_plan gives exactly the plan), or open loop as
         * configured, and open loop whenever the measured state was rejected. */
        w->certified = imcbf_plan_advance(&core->plan, covered);
        if (w->certified != 0U) {
            copy_inputs(w->out, ((state_ok != 0U) && (core->fallback == IMCBF_FALLBACK_TRACK)) ? a_track : a_plan, n);
        }
#if !defined(IMCBF_PLANTED_BUG_TRACK)
        if (w->certified != 0U) {
            copy_states(core->plan_state, x_plan_next, core->n_states);
        }
#else
        /* TEST ONLY (CMake option IMCBF_PLANTED_BUG_TRACK, off by default, refused in
         * firmware builds): the tracked plan's predicted state is not advanced, so the
         * feedback pulls toward where the plan started; the campaign and the invariance
         * fuzzer must report violations (tools/scripts/planted-bug.sh). */
        (void)x_plan_next;
#endif
        if (w->certified == 0U) {
            /* No plan (first step, or the plan ran out): a fresh backup, or, with nothing
             * known about the state, hold. */
            copy_inputs(w->out, (state_ok != 0U) ? w->backup : core->last_output, n);
        }
        w->lambda = IMCBF_REAL(0.0);
        core->lambda_next = IMCBF_REAL(0.0);
    }
    imcbf_check_times(&pred->first, &pred->tail, &w->time_of_min_s, &w->time_to_violation_s);
    return applied;
}

/**
 * Paper mode: blend the pilot input with the backup by the regulation of this step's
 * prediction from the working state, eq. (9); hold with the state rejected. Returns state_ok.
 */
#ifdef IMCBF_PROOF_WP
/*@ requires core_ok: \valid(core) && IMCBF_CORE_OK(core);
    requires ops_model: \valid_read(ops) && \valid_read(ctx) &&
                        (IMCBF_QUAD_OPS(ops, ctx) || IMCBF_GENERIC_OPS(ops, ctx));
    requires valid: \valid(w) && \valid(pred);
    requires separated: \separated(w, pred, core, ops, ctx, IMCBF_PLAN_CELLS(core)) &&
                        \separated(pred, core, ops, ctx, IMCBF_PLAN_CELLS(core)) &&
                        \separated(ctx->quad, w, pred, core, ops, ctx, IMCBF_PLAN_CELLS(core)) &&
                        \separated(ctx->generic, w, pred, core, ops, ctx, IMCBF_PLAN_CELLS(core));
    assigns w->out[0 .. IMCBF_GENERIC_MAX_INPUTS - 1], w->lambda, *pred, w->v_perp, w->certified,
            w->time_of_min_s, w->time_to_violation_s, *ctx->quad, *ctx->generic;
    ensures flag: \result == 0 || \result == 1;
    ensures applied: \result == 1 ==> state_ok != 0;
    ensures passive: \result == 1 && w->lambda >= 1.0 ==>
                     (\forall integer j; 0 <= j < core->n_inputs ==> w->out[j] == \old(w->des[j]));
    ensures state_not_read: state_ok == 0 ==>
              (\forall integer j; 0 <= j < core->n_inputs ==> w->out[j] == \old(core->last_output[j])); */
#endif
static uint32_t step_paper(const imcbf_core_t *core, const imcbf_model_ops_t *ops, const imcbf_step_ctx_t *ctx,
                           uint32_t state_ok, uint32_t pilot_ok, step_work_t *w, imcbf_prediction_t *pred)
{
    const uint32_t n = core->n_inputs;
    uint32_t applied;
    /*@ calls imcbf_quad_op_predict, imcbf_generic_op_predict; */
    ops->predict(ctx, NULL, NULL, 0U, pred);
    /* the prediction's lambda is in [0, 1] (the regulation's); the clamp as in step_certified */
    w->lambda = (pilot_ok != 0U) ? imcbf_clamp(pred->lambda, IMCBF_REAL(0.0), IMCBF_REAL(1.0)) : IMCBF_REAL(0.0);
    w->v_perp = pred->v_perp;
    imcbf_blend(w->lambda, w->des, w->backup, n, w->out);
    if (state_ok == 0U) {
        copy_inputs(w->out, core->last_output, n);
        w->lambda = IMCBF_REAL(0.0);
    }
    applied = state_ok;
    w->certified = ((state_ok != 0U) && (pred->tail.value >= IMCBF_REAL(0.0))) ? 1U : 0U;
    w->time_of_min_s = pred->tail.time_of_min;
    w->time_to_violation_s = pred->tail.time_to_violation;
    return applied;
}

#ifdef IMCBF_PROOF_WP
/* The step's contract (WP, real model; proofs/wp/README.md). The operations of the model are
 * those of the quadrotor or of the generic engine (their contracts: lib/imcbf_model_ops.h), the
 * core is as init left it (IMCBF_CORE_OK) and the caller's objects do not overlap. */
/*@ requires ops_model: \valid_read(ops) && \valid_read(ctx) &&
                        (IMCBF_QUAD_OPS(ops, ctx) || IMCBF_GENERIC_OPS(ops, ctx));
    requires d_valid: \valid(d);
    requires core_valid: core == \null || \valid(core);
    requires core_ok: core != \null && core->magic == IMCBF_MAGIC ==> IMCBF_CORE_OK(core);
    requires out_valid: u_out == \null || \valid(u_out + (0 .. u_out_len - 1));
    requires des_valid: imcbf_step_admitted(core, args_present, u_des, u_out, u_out_len) ==>
                        \valid_read(u_des + (0 .. core->n_inputs - 1));
    requires separated: \separated(d, core, ops, ctx, u_out + (0 .. u_out_len - 1));
    requires separated_admitted: imcbf_step_admitted(core, args_present, u_des, u_out, u_out_len) ==>
               \separated(core->plan.buffer + (0 .. (2 * core->plan.steps * core->plan.inputs) - 1),
                           d, ops, ctx, u_out + (0 .. u_out_len - 1), u_des + (0 .. core->n_inputs - 1)) &&
               \separated(u_des + (0 .. core->n_inputs - 1), d, core, u_out + (0 .. u_out_len - 1)) &&
               \separated(ctx->quad, d, core, ops, ctx, u_out + (0 .. u_out_len - 1), u_des + (0 .. core->n_inputs - 1),
                           core->plan.buffer + (0 .. (2 * core->plan.steps * core->plan.inputs) - 1)) &&
               \separated(ctx->generic, d, core, ops, ctx, u_out + (0 .. u_out_len - 1), u_des + (0 .. core->n_inputs - 1),
                           core->plan.buffer + (0 .. (2 * core->plan.steps * core->plan.inputs) - 1));
    assigns *d, u_out[0 .. u_out_len - 1], core->plan.active_half, core->plan.elapsed, core->plan.valid,
            core->plan.buffer[0 .. (2 * core->plan.steps * core->plan.inputs) - 1],
            core->plan_state[0 .. IMCBF_GENERIC_MAX_STATES - 1], core->lambda_next,
            core->last_output[0 .. IMCBF_GENERIC_MAX_INPUTS - 1], *ctx->quad, *ctx->generic;
    ensures error: d->error == \result;
    behavior entry:
      assumes !imcbf_step_admitted(core, args_present, u_des, u_out, u_out_len);
      ensures code: \result == IMCBF_ERR_NULL_POINTER || \result == IMCBF_ERR_NOT_INITIALISED ||
                    \result == IMCBF_ERR_BUFFER_TOO_SMALL;
      ensures status: d->status == IMCBF_STATUS_REJECTED_HOLD;
    behavior admitted:
      assumes imcbf_step_admitted(core, args_present, u_des, u_out, u_out_len);
      ensures code: \result == IMCBF_OK || \result == IMCBF_ERR_NONFINITE_STATE ||
                    \result == IMCBF_ERR_STATE_OUT_OF_RANGE || \result == IMCBF_ERR_NONFINITE_INPUT;
      ensures in_U: imcbf_in_box(&core->input_min[0], &core->input_max[0], core->n_inputs, u_out);
      ensures status_ok: \result == IMCBF_OK ==> (d->status == IMCBF_STATUS_PASSIVE ||
                         d->status == IMCBF_STATUS_BLENDED || d->status == IMCBF_STATUS_BACKUP);
      ensures status_state: (\result == IMCBF_ERR_NONFINITE_STATE || \result == IMCBF_ERR_STATE_OUT_OF_RANGE) ==>
                            d->status == IMCBF_STATUS_REJECTED_HOLD;
      ensures status_pilot: \result == IMCBF_ERR_NONFINITE_INPUT ==> d->status == IMCBF_STATUS_REJECTED_BACKUP;
      ensures passive: d->status == IMCBF_STATUS_PASSIVE ==>
                       (\forall integer j; 0 <= j < core->n_inputs ==>
                          u_out[j] == \min(\max(\old(u_des[j]), core->input_min[j]), core->input_max[j]));
      ensures state_not_read: (\result == IMCBF_ERR_NONFINITE_STATE || \result == IMCBF_ERR_STATE_OUT_OF_RANGE) ==>
                 ((\forall integer j; 0 <= j < core->n_inputs ==>
                     u_out[j] == \min(\max(\old(core->last_output[j]), core->input_min[j]), core->input_max[j])) ||
                  (\forall integer j; 0 <= j < core->n_inputs ==>
                     u_out[j] == \min(\max(\old(core->plan.buffer[imcbf_plan_first(&core->plan) + j]),
                                           core->input_min[j]), core->input_max[j])));
    complete behaviors;
    disjoint behaviors;
*/
#endif
imcbf_error_t imcbf_engine_step(imcbf_core_t *core, const imcbf_model_ops_t *ops, const imcbf_step_ctx_t *ctx,
                                uint32_t args_present,
                                const imcbf_real_t *u_des, imcbf_real_t *u_out, uint32_t u_out_len,
                                imcbf_diagnostics_t *d)
{
    imcbf_error_t err = entry_error(core, args_present, u_des, u_out, u_out_len);
    if (err != IMCBF_OK) {
        imcbf_diag_clear(d, err);
        if (u_out != NULL) {
            const uint32_t initialised = ((core != NULL) && (core->magic == IMCBF_MAGIC)) ? 1U : 0U;
            uint32_t i;
#ifdef IMCBF_PROOF_WP
            /*@ loop invariant bound: 0 <= i <= IMCBF_GENERIC_MAX_INPUTS;
                loop assigns i, u_out[0 .. u_out_len - 1];
                loop variant IMCBF_GENERIC_MAX_INPUTS - i; */
#endif
            for (i = 0U; i < imcbf_count_cap(u_out_len, IMCBF_GENERIC_MAX_INPUTS); i++) {
                u_out[i] = ((initialised != 0U) && (i < core->n_inputs)) ? core->rest_input[i] : IMCBF_REAL(0.0);
            }
        }
    } else {
        const uint32_t n = core->n_inputs;
        step_work_t w = {0};
        imcbf_prediction_t pred = {0};
        uint32_t pilot_clamped;
        imcbf_error_t state_err;
        uint32_t state_ok;
        uint32_t pilot_ok;
        uint32_t candidate_applied;
        /* Fixed time: a rejected state is replaced by a stand-in (prepare) and a rejected pilot
         * input by the rest input, and the same computation runs; the selections in the mode's
         * decision discard what must not reach the output. */
        /*@ calls imcbf_quad_op_prepare, imcbf_generic_op_prepare; */
        state_err = ops->prepare(ctx, w.backup);
        state_ok = (state_err == IMCBF_OK) ? 1U : 0U;
        pilot_ok = accept_input(u_des, core->rest_input, n, w.des);
        if (state_ok == 0U) {
            err = state_err;
        } else if (pilot_ok == 0U) {
            err = IMCBF_ERR_NONFINITE_INPUT;
        } else {
            err = IMCBF_OK;
        }
        pilot_clamped = imcbf_clamp_box(core->input_min, core->input_max, n, w.des) & pilot_ok;
        candidate_applied = (core->mode == IMCBF_MODE_CERTIFIED)
                                ? step_certified(core, ops, ctx, state_ok, pilot_ok, &w, &pred)
                                : step_paper(core, ops, ctx, state_ok, pilot_ok, &w, &pred);
        /* Blends of two inputs in U stay in U; clamp anyway so that rounding cannot leave it. */
        (void)imcbf_clamp_box(core->input_min, core->input_max, n, w.out);
        copy_inputs(u_out, w.out, n);
        copy_inputs(core->last_output, w.out, n);

        /* the diagnostics are written once the decision is made */
        imcbf_diag_clear(d, err);
        d->pilot_clamped = pilot_clamped;
        d->certified = w.certified;
        d->v_perp = w.v_perp;
        d->time_of_min_s = w.time_of_min_s;
        d->time_to_violation_s = w.time_to_violation_s;
        d->lambda = w.lambda;
        d->lambda_next = core->lambda_next;
        d->limit_hit = pred.limit_hit;
        d->active = pred.tail.active;
        d->h = (state_ok != 0U) ? pred.h_start : IMCBF_H_INVALID;
        d->h_implicit = (state_ok != 0U) ? pred.tail.value : IMCBF_H_INVALID;
        d->status = imcbf_decide_status(state_ok, pilot_ok, candidate_applied, w.lambda);
    }
    return err;
}

imcbf_error_t imcbf_engine_evaluate(const imcbf_core_t *core, const imcbf_model_ops_t *ops,
                                    const imcbf_step_ctx_t *ctx,
                                    imcbf_real_t *h_implicit, imcbf_diagnostics_t *d)
{
    imcbf_real_t a_pi[IMCBF_GENERIC_MAX_INPUTS] = {0};
    const imcbf_error_t err = ops->prepare(ctx, a_pi);
    imcbf_diag_clear(d, err);
    *h_implicit = IMCBF_H_INVALID;
    if (err == IMCBF_OK) {
        imcbf_prediction_t pred;
        const uint32_t certified_mode = (core->mode == IMCBF_MODE_CERTIFIED) ? 1U : 0U;
        /* Certified mode: exactly the check of a step whose candidate is the backup (a certified
         * plan exists from x iff this is >= 0). Paper mode: the backup flow from x, eq. (7). */
        ops->predict(ctx, (certified_mode != 0U) ? a_pi : NULL, NULL, 0U, &pred);
        *h_implicit = (certified_mode != 0U) ? imcbf_min(pred.first.value, pred.tail.value) : pred.tail.value;
        d->h_implicit = *h_implicit;
        d->h = pred.h_start;
        d->active = pred.tail.active;
        d->lambda = pred.lambda;
        d->lambda_next = pred.lambda;
        d->v_perp = pred.v_perp;
        d->time_of_min_s = pred.tail.time_of_min;
        d->time_to_violation_s = pred.tail.time_to_violation;
        d->limit_hit = pred.limit_hit;
        d->certified = (pred.tail.value >= IMCBF_REAL(0.0)) ? 1U : 0U;
        d->status = imcbf_decide_status(1U, 1U, 1U, d->lambda);
    }
    return err;
}
