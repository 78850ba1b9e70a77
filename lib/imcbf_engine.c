/**
 * @file imcbf_engine.c
 * @brief Settings, regulation (10)/(19), blending (9) and the certified plan.
 */
#include "imcbf/imcbf_settings.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_engine.h"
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
        s->regulation = IMCBF_REGULATION_EXP;
        s->beta = IMCBF_DEFAULT_BETA;
        s->v_perp_min = IMCBF_DEFAULT_V_PERP_MIN_MPS;
        s->v_perp_max = IMCBF_DEFAULT_V_PERP_MAX_MPS;
        s->passthrough_tol = IMCBF_DEFAULT_PASSTHROUGH_TOL;
        s->integration_margin = IMCBF_DEFAULT_INTEGRATION_MARGIN_M;
        s->model_error_accel = IMCBF_DEFAULT_MODEL_ERROR_ACCEL_MPS2;
        s->position_uncertainty = IMCBF_DEFAULT_POSITION_UNCERTAINTY_M;
        s->velocity_uncertainty = IMCBF_DEFAULT_VELOCITY_UNCERTAINTY_MPS;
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
        imcbf_check_enum(&c, ((s->regulation == IMCBF_REGULATION_EXP) ||
                              (s->regulation == IMCBF_REGULATION_EXP_VPERP)) ? 1U : 0U, "regulation");
        imcbf_check_range(&c, "beta", "", s->beta, IMCBF_REAL(1.0e-6), IMCBF_REAL(1.0e6));
        imcbf_check_range(&c, "v_perp_min", "m/s", s->v_perp_min, IMCBF_REAL(1.0e-3), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "v_perp_max", "m/s", s->v_perp_max, IMCBF_REAL(1.0e-3), IMCBF_REAL(1000.0));
        imcbf_check_range(&c, "passthrough_tol", "", s->passthrough_tol, IMCBF_REAL(0.0), IMCBF_REAL(0.01));
        imcbf_check_range(&c, "integration_margin", "", s->integration_margin, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        imcbf_check_range(&c, "model_error_accel", "m/s^2", s->model_error_accel, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        imcbf_check_range(&c, "position_uncertainty", "m", s->position_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        imcbf_check_range(&c, "velocity_uncertainty", "m/s", s->velocity_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        /* Rules between fields, once every field is finite and in range. */
        if (imcbf_check_ok(&c) != 0U) {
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

imcbf_real_t imcbf_regulation(const imcbf_settings_t *s, imcbf_real_t h_implicit, imcbf_real_t v_perp)
{
    imcbf_real_t lambda = IMCBF_REAL(0.0);
    /* h_I <= 0 (and a non-finite h_I) gives lambda = 0 without evaluating exp: full backup. */
    if ((s != NULL) && (imcbf_is_finite(h_implicit) != 0U) && (h_implicit > IMCBF_REAL(0.0))) {
        const imcbf_real_t vp = (imcbf_is_finite(v_perp) != 0U) ? v_perp : s->v_perp_max;
        const imcbf_real_t scale = (s->regulation == IMCBF_REGULATION_EXP_VPERP)
                                       ? (IMCBF_REAL(1.0) / imcbf_clamp(vp, s->v_perp_min, s->v_perp_max))
                                       : IMCBF_REAL(1.0);
        /* exp of a large negative argument underflows to 0, never to NaN; the clamp keeps the
         * float build in range and gives imcbf_exp_neg its domain [0, 80] for any settings. */
        const imcbf_real_t arg = imcbf_clamp(s->beta * h_implicit * scale, IMCBF_REAL(0.0), IMCBF_REAL(80.0));
        const imcbf_real_t e = imcbf_exp_neg(arg);
        lambda = (e < s->passthrough_tol) ? IMCBF_REAL(1.0) : (IMCBF_REAL(1.0) - e);
        lambda = imcbf_clamp(lambda, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
    }
    return lambda;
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

imcbf_real_t *imcbf_plan_scratch(const imcbf_plan_t *plan)
{
    const uint32_t half = (plan->active_half == 0U) ? 1U : 0U;
    return &plan->buffer[(size_t)half * plan->steps * plan->inputs];
}

void imcbf_plan_commit(imcbf_plan_t *plan)
{
    plan->active_half = (plan->active_half == 0U) ? 1U : 0U;
    plan->elapsed = 0U;
    plan->valid = 1U;
}

uint32_t imcbf_plan_follow(imcbf_plan_t *plan, imcbf_real_t *u)
{
    uint32_t followed = 0U;
    const uint32_t fine_periods = plan->fine_steps * plan->periods_per_fine_step;
    /* Validated settings make both period counts >= 1; the guards keep the divisions safe. */
    const uint32_t segment = (plan->elapsed < fine_periods)
                                 ? (plan->elapsed / ((plan->periods_per_fine_step > 0U) ? plan->periods_per_fine_step : 1U))
                                 : (plan->fine_steps + ((plan->elapsed - fine_periods) /
                                                        ((plan->periods_per_step > 0U) ? plan->periods_per_step : 1U)));
    if ((plan->valid != 0U) && (segment < plan->steps)) {
        const imcbf_real_t *src = &plan->buffer[(((size_t)plan->active_half * plan->steps) + segment) * plan->inputs];
        uint32_t i;
        for (i = 0U; (i < plan->inputs) && (i < IMCBF_GENERIC_MAX_INPUTS); i++) {
            u[i] = src[i];
        }
        plan->elapsed++;
        followed = 1U;
    } else {
        plan->valid = 0U;
    }
    return followed;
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
