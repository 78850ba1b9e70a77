/**
 * @file imcbf_engine.h
 * @brief Internal: the parts of a filter step shared by the quadrotor filter and the generic
 *        engine: regulation, blending, the certified plan and the status decision.
 */
#ifndef IMCBF_ENGINE_H
#define IMCBF_ENGINE_H

#include "imcbf/imcbf_settings.h"
#include "imcbf_math.h"

/** Value of imcbf_*_filter_t.magic after a successful init. */
#define IMCBF_MAGIC (0x494D4346UL)

/** Wire up a plan over a caller buffer (already length-checked). */
void imcbf_plan_setup(imcbf_plan_t *plan, imcbf_real_t *buffer, uint32_t inputs, const imcbf_settings_t *s);

/** Length in s of integrator step i of the schedule (fine steps first). */
static inline imcbf_real_t imcbf_schedule_dt(const imcbf_settings_t *s, uint32_t i)
{
    return (i < s->fine_steps) ? s->fine_step_dt : s->step_dt;
}

/** Forget the certified plan. */
void imcbf_plan_clear(imcbf_plan_t *plan);

/** The half that a check writes its plan into (steps * inputs reals). */
imcbf_real_t *imcbf_plan_scratch(const imcbf_plan_t *plan);

/** Make the scratch half the certified plan, starting now. */
void imcbf_plan_commit(imcbf_plan_t *plan);

/**
 * Write the certified plan's input for the current control period into u (inputs values)
 * and advance one period. Returns 1 if the plan covered this period, 0 if there is no plan
 * or it has run out (u untouched, plan invalidated).
 */
uint32_t imcbf_plan_follow(imcbf_plan_t *plan, imcbf_real_t *u);

/**
 * u = lambda u_des + (1 - lambda) u_backup, elementwise over n values; when lambda == 1
 * exactly, u_des is copied bit for bit. Contract: WP (proofs/wp/run_wp.sh), real model;
 * `between` holds up to rounding in floating point (the filter clamps its output into U).
 */
#ifdef IMCBF_PROOF_WP /* WP only (proofs/wp/run_wp.sh): real-model properties Eva must not assume */
/*@ requires n_range: n <= IMCBF_GENERIC_MAX_INPUTS;
    requires lambda_range: 0.0 <= lambda <= 1.0;
    requires valid: \valid_read(u_des + (0 .. n - 1)) && \valid_read(u_backup + (0 .. n - 1)) &&
                    \valid(u + (0 .. n - 1));
    requires separated: \separated(u + (0 .. n - 1), u_des + (0 .. n - 1)) &&
                        \separated(u + (0 .. n - 1), u_backup + (0 .. n - 1));
    assigns u[0 .. n - 1];
    ensures pass_through: lambda == 1.0 ==> (\forall integer j; 0 <= j < n ==> u[j] == \old(u_des[j]));
    ensures full_backup: lambda == 0.0 ==> (\forall integer j; 0 <= j < n ==> u[j] == \old(u_backup[j]));
    ensures between: \forall integer j; 0 <= j < n ==>
                       \min(\old(u_des[j]), \old(u_backup[j])) <= u[j] <= \max(\old(u_des[j]), \old(u_backup[j]));
*/
#endif
void imcbf_blend(imcbf_real_t lambda, const imcbf_real_t *u_des, const imcbf_real_t *u_backup, uint32_t n,
                 imcbf_real_t *u);

/** Status from what the step saw and did. */
imcbf_status_t imcbf_decide_status(uint32_t state_ok, uint32_t pilot_ok, uint32_t candidate_applied,
                                   imcbf_real_t lambda);

/** Tightened lower bound of h over one interval between samples h_a and h_b. */
static inline imcbf_real_t imcbf_interval_bound(imcbf_real_t h_a, imcbf_real_t h_b, imcbf_real_t dip,
                                                imcbf_real_t margin)
{
    return imcbf_min(h_a, h_b) - dip - margin;
}

/** Running minimum along a trajectory, with the time of the minimum and of the first violation. */
typedef struct {
    imcbf_real_t value;        /**< Minimum so far. */
    imcbf_real_t time_of_min;  /**< s. */
    imcbf_real_t time_to_violation; /**< s, -1 while none. */
    imcbf_constraint_t active; /**< Constraint at the minimum. */
} imcbf_running_min_t;

static inline void imcbf_running_min_init(imcbf_running_min_t *r)
{
    r->value = IMCBF_REAL(1.0e30);
    r->time_of_min = IMCBF_REAL(0.0);
    r->time_to_violation = IMCBF_REAL(-1.0);
    r->active.kind = IMCBF_CONSTRAINT_NONE;
    r->active.index = 0U;
}

static inline void imcbf_running_min_add(imcbf_running_min_t *r, imcbf_real_t bound, imcbf_real_t t,
                                         imcbf_constraint_t active)
{
    if (bound < r->value) {
        r->value = bound;
        r->time_of_min = t;
        r->active = active;
    }
    if ((bound < IMCBF_REAL(0.0)) && (r->time_to_violation < IMCBF_REAL(0.0))) {
        r->time_to_violation = t;
    }
}

/**
 * Times reported by a certified check: its trajectory is the candidate's control period, then
 * the backup tail (both minima carry absolute times from the start of the check).
 */
static inline void imcbf_check_times(const imcbf_running_min_t *first, const imcbf_running_min_t *tail,
                                     imcbf_real_t *time_of_min, imcbf_real_t *time_to_violation)
{
    *time_of_min = (first->value < tail->value) ? first->time_of_min : tail->time_of_min;
    *time_to_violation = (first->time_to_violation >= IMCBF_REAL(0.0)) ? first->time_to_violation
                                                                       : tail->time_to_violation;
}

#endif /* IMCBF_ENGINE_H */
