/**
 * @file imcbf_engine.c
 * @brief Settings, regulation (10)/(19), blending (9) and the certified plan.
 */
#include "imcbf/imcbf_settings.h"
#include "imcbf/imcbf_robust.h"
#include "imcbf_engine.h"

/** Relative tolerance on step_dt being an integer multiple of control_period. */
#define RATIO_TOL (1.0e-6)

void imcbf_default_settings(imcbf_settings_t *s)
{
    if (s != NULL) {
        /* LAG_EXACT on 60 uniform steps of 30 ms: T = 1.8 s. The horizon only has to cover the
         * backup's stop (about 1.2 s from 44 m/s with the default gains); a shorter one both halves
         * the step's cost and keeps the robust tube (issue 9), which grows with the horizon, small:
         * on paper-horizontal with the truth plant and margins the closest approach is 0.41 m
         * against 2.38 m with T = 3 s. Accuracy from `imcbf accuracy` (CVODE rtol 1e-10 on the
         * same sampled backup policy, standard states): see docs/user-guide.md and the commit
         * that set these defaults. The rate lag is solved exactly, so short steps would only
         * resample the backup policy more often; a fine start did not pay. */
        s->integrator = IMCBF_INTEGRATOR_LAG_EXACT;
        s->steps = 60U;
        s->fine_steps = 0U;
        s->fine_step_dt = IMCBF_REAL(0.03);
        s->step_dt = IMCBF_REAL(0.03);
        s->control_period = IMCBF_REAL(0.0025);
        s->mode = IMCBF_MODE_CERTIFIED;
        /* (10) with beta = 10 1/m: lambda stays above 0.99 until h_I < 0.46 m, then the backup
         * takes over within a few periods. On paper-horizontal the braking distance is 1.46 times
         * the time-optimal one, against 3.95 for (19) with beta = 2 1/s, which starts blending
         * ~34 m out at 115 km/h (h_I / v_perp is small at speed). Cost: lambda reaches 0 during
         * the flip (the filter takes full authority), where (19) kept lambda >= 0.11. */
        s->regulation = IMCBF_REGULATION_EXP;
        s->beta = IMCBF_REAL(10.0);
        s->v_perp_min = IMCBF_REAL(1.0);
        s->v_perp_max = IMCBF_REAL(60.0);
        s->passthrough_tol = IMCBF_REAL(1.0e-4);
        s->integration_margin = IMCBF_REAL(0.02);
        imcbf_default_uncertainty(s);
    }
}

static uint32_t in_range(imcbf_real_t x, imcbf_real_t lo, imcbf_real_t hi)
{
    return ((imcbf_is_finite(x) != 0U) && (x >= lo) && (x <= hi)) ? 1U : 0U;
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

imcbf_error_t imcbf_validate_settings(const imcbf_settings_t *s)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (s != NULL) {
        uint32_t ok = ((s->steps >= 1U) && (s->steps <= IMCBF_MAX_STEPS)) ? 1U : 0U;
        ok &= ((s->integrator == IMCBF_INTEGRATOR_EULER) || (s->integrator == IMCBF_INTEGRATOR_RK4) ||
               (s->integrator == IMCBF_INTEGRATOR_LAG_EXACT)) ? 1U : 0U;
        ok &= ((s->mode == IMCBF_MODE_CERTIFIED) || (s->mode == IMCBF_MODE_PAPER)) ? 1U : 0U;
        ok &= ((s->regulation == IMCBF_REGULATION_EXP) || (s->regulation == IMCBF_REGULATION_EXP_VPERP)) ? 1U : 0U;
        ok &= in_range(s->control_period, IMCBF_REAL(1.0e-5), IMCBF_REAL(1.0));
        ok &= in_range(s->step_dt, IMCBF_REAL(1.0e-5), IMCBF_REAL(1.0));
        ok &= in_range(s->beta, IMCBF_REAL(1.0e-6), IMCBF_REAL(1.0e6));
        ok &= in_range(s->v_perp_min, IMCBF_REAL(1.0e-3), IMCBF_REAL(1000.0));
        ok &= in_range(s->v_perp_max, IMCBF_REAL(1.0e-3), IMCBF_REAL(1000.0));
        ok &= in_range(s->passthrough_tol, IMCBF_REAL(0.0), IMCBF_REAL(0.01));
        ok &= in_range(s->integration_margin, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        ok &= in_range(s->fine_step_dt, IMCBF_REAL(1.0e-5), IMCBF_REAL(1.0));
        ok &= (s->fine_steps <= s->steps) ? 1U : 0U;
        /* issue 9: robust margins */
        ok &= in_range(s->model_error_accel, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        ok &= in_range(s->position_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        ok &= in_range(s->velocity_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(100.0));
        ok &= in_range(s->latency_s, IMCBF_REAL(0.0), IMCBF_REAL(0.1));
        ok &= in_range(s->latency_uncertainty_s, IMCBF_REAL(0.0), IMCBF_REAL(0.1));
        ok &= in_range(s->speed_bound, IMCBF_REAL(0.0), IMCBF_REAL(1000.0));
        ok &= in_range(s->attitude_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(0.5));
        ok &= in_range(s->rate_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(20.0));
        ok &= in_range(s->thrust_uncertainty, IMCBF_REAL(0.0), IMCBF_REAL(0.5));
        ok &= in_range(s->rate_lag_min, IMCBF_REAL(0.0), IMCBF_REAL(1000.0));
        ok &= in_range(s->rate_lag_max, IMCBF_REAL(0.0), IMCBF_REAL(1000.0));
        ok &= in_range(s->drag_linear_max, IMCBF_REAL(0.0), IMCBF_REAL(10.0));
        ok &= in_range(s->drag_quadratic_max, IMCBF_REAL(0.0), IMCBF_REAL(1.0));
        ok &= in_range(s->wind_speed_max, IMCBF_REAL(0.0), IMCBF_REAL(50.0));
        if (ok != 0U) {
            ok = ((s->v_perp_min <= s->v_perp_max) && (periods_of(s->step_dt, s->control_period) != 0U) &&
                  (periods_of(s->fine_step_dt, s->control_period) != 0U)) ? 1U : 0U;
        }
        err = (ok != 0U) ? IMCBF_OK : IMCBF_ERR_INVALID_SETTINGS;
    }
    return err;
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
