/**
 * @file imcbf_engine.h
 * @brief Internal: the filter step shared by the quadrotor filter and the generic engine:
 *        regulation, blending, the certified plan, the status decision and the step itself,
 *        over model-specific operations (prediction, admission, clamp into U).
 */
#ifndef IMCBF_ENGINE_H
#define IMCBF_ENGINE_H

#include "imcbf/imcbf_settings.h"
#include "imcbf/imcbf_regulation.h"
#include "imcbf_math.h"

/** Value of imcbf_*_filter_t.magic after a successful init. */
#define IMCBF_MAGIC (0x494D4346UL)

#ifdef IMCBF_PROOF_WP /* WP only (proofs/wp/run_wp.sh) */
/* The invariants of a plan and of a core as init leaves them, as ACSL text: macros rather than
 * ACSL predicates, so that WP's simplifier sees each field read and can carry it across a call
 * whose assigns do not touch it (a folded predicate must be unfolded by the provers). */
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D7: used in ACSL annotations only */
#define IMCBF_PLAN_OK(p)                                                                              \
    (\valid(p) && (p)->inputs <= IMCBF_GENERIC_MAX_INPUTS && (p)->steps <= IMCBF_MAX_STEPS &&        \
     (p)->steps * (p)->inputs <= IMCBF_MAX_STEPS * IMCBF_GENERIC_MAX_INPUTS &&                         \
     ((p)->active_half == 0 || (p)->active_half == 1) &&                                              \
     \valid((p)->buffer + (0 .. (2 * (p)->steps * (p)->inputs) - 1)) &&                               \
     \separated((p), (p)->buffer + (0 .. (2 * (p)->steps * (p)->inputs) - 1)))
#endif

#ifdef IMCBF_PROOF_WP
/*@ lemma imcbf_mul_mono: \forall integer a, b, c; 0 <= c && a <= b ==> a * c <= b * c;
    // the segment of the plan that covers the current control period, in imcbf_plan_input's
    // uint32_t arithmetic
    logic integer imcbf_plan_segment{L}(imcbf_plan_t *p) =
      (p->elapsed < (uint32_t)(p->fine_steps * p->periods_per_fine_step))
        ? p->elapsed / ((p->periods_per_fine_step > 0) ? p->periods_per_fine_step : 1)
        : (uint32_t)(p->fine_steps +
                     (uint32_t)((uint32_t)(p->elapsed - (uint32_t)(p->fine_steps * p->periods_per_fine_step)) /
                                ((p->periods_per_step > 0) ? p->periods_per_step : 1)));
    // the index in the buffer of the active half's first input
    logic integer imcbf_plan_half_start{L}(imcbf_plan_t *p) =
      (p->active_half != 0) ? p->steps * p->inputs : 0;
    // the index in the buffer of the current segment's first input
    logic integer imcbf_plan_first{L}(imcbf_plan_t *p) =
      imcbf_plan_half_start(p) + (imcbf_plan_segment(p) * p->inputs);
*/
#endif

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
#ifdef IMCBF_PROOF_WP
/*@ requires ok: IMCBF_PLAN_OK(plan);
    assigns \nothing;
    ensures half: \result == ((plan->active_half == 0) ? plan->buffer + (plan->steps * plan->inputs) : plan->buffer);
*/
#endif
imcbf_real_t *imcbf_plan_scratch(const imcbf_plan_t *plan);

/** Make the scratch half the certified plan, starting now. */
#ifdef IMCBF_PROOF_WP
/*@ requires ok: IMCBF_PLAN_OK(plan);
    assigns plan->active_half, plan->elapsed, plan->valid;
    ensures ok: IMCBF_PLAN_OK(plan); */
#endif
void imcbf_plan_commit(imcbf_plan_t *plan);

/**
 * Write the certified plan's input for the current control period into u (inputs values),
 * without advancing. Returns 1 if the plan covers this period, 0 if there is no plan or it has
 * run out (u untouched).
 */
#ifdef IMCBF_PROOF_WP
/*@ requires ok: IMCBF_PLAN_OK(plan);
    requires valid: \valid(u + (0 .. plan->inputs - 1));
    requires separated: \separated(u + (0 .. plan->inputs - 1), plan,
                                    plan->buffer + (0 .. (2 * plan->steps * plan->inputs) - 1));
    assigns u[0 .. plan->inputs - 1];
    ensures flag: \result == 0 || \result == 1;
    ensures stored: \result == 1 ==> imcbf_plan_segment(plan) < plan->steps &&
                    (\forall integer j; 0 <= j < plan->inputs ==> u[j] == plan->buffer[imcbf_plan_first(plan) + j]);
    ensures untouched: \result == 0 ==> (\forall integer j; 0 <= j < plan->inputs ==> u[j] == \old(u[j])); */
#endif
uint32_t imcbf_plan_input(const imcbf_plan_t *plan, imcbf_real_t *u);

/**
 * Advance the plan one control period if it covered this one (covered: imcbf_plan_input's
 * result for this period), else invalidate it. Returns covered.
 */
#ifdef IMCBF_PROOF_WP
/*@ requires ok: IMCBF_PLAN_OK(plan);
    assigns plan->elapsed, plan->valid;
    ensures ok: IMCBF_PLAN_OK(plan);
    ensures result: \result == covered; */
#endif
uint32_t imcbf_plan_advance(imcbf_plan_t *plan, uint32_t covered);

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

#ifdef IMCBF_PROOF_WP
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D7: used in ACSL annotations only */
#define IMCBF_CORE_OK(c)                                                                              \
    (1 <= (c)->n_inputs <= IMCBF_GENERIC_MAX_INPUTS && (c)->n_states <= IMCBF_GENERIC_MAX_STATES &&  \
     (c)->plan.inputs == (c)->n_inputs && IMCBF_PLAN_OK(&(c)->plan) &&                                \
     \separated((c), (c)->plan.buffer + (0 .. (2 * (c)->plan.steps * (c)->plan.inputs) - 1)) &&       \
     (\forall integer j; 0 <= j < (c)->n_inputs ==> (c)->input_min[j] <= (c)->input_max[j]))
/*@ predicate imcbf_step_admitted{L}(imcbf_core_t *core, integer args_present, imcbf_real_t *u_des,
                                     imcbf_real_t *u_out, integer u_out_len) =
      core != \null && args_present != 0 && u_des != \null && u_out != \null &&
      core->magic == IMCBF_MAGIC && u_out_len >= core->n_inputs;
*/
#endif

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
 * Add one interval [t_a, t_b] of a prediction, with samples h_a at its start and h_b at its end,
 * to a running minimum: the tightened bound of the interval, credited to the time and the
 * constraint of the lower sample (the start on a tie). Every model's prediction uses this, so
 * the reported times mean the same for every model.
 */
static inline void imcbf_running_min_interval(imcbf_running_min_t *r, imcbf_real_t h_a, imcbf_real_t h_b,
                                              imcbf_real_t dip, imcbf_real_t margin, imcbf_real_t t_a,
                                              imcbf_real_t t_b, imcbf_constraint_t active_a,
                                              imcbf_constraint_t active_b)
{
    const uint32_t at_start = (h_a <= h_b) ? 1U : 0U;
    imcbf_running_min_add(r, imcbf_interval_bound(h_a, h_b, dip, margin), (at_start != 0U) ? t_a : t_b,
                          (at_start != 0U) ? active_a : active_b);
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

/* ---------------------------------------------------------------- the step, once for every model */

/** What a model's prediction reports to the engine. */
typedef struct {
    imcbf_running_min_t first; /**< Certified mode: the candidate's control period (else untouched, +1e30). */
    imcbf_running_min_t tail;  /**< The backup flow, h_B at its end included: h_I. <= -1 when the
                                    prediction hit a domain limit or a callback failed. */
    imcbf_real_t h_start;      /**< h at the working state (the measured state, or the stand-in). */
    imcbf_real_t start[IMCBF_GENERIC_MAX_STATES]; /**< The state where the backup flow starts
                                                       (n_states values): a plan committed from
                                                       this prediction starts there. */
    imcbf_real_t lambda;       /**< The regulation of this prediction, in [0, 1]; 0 when h_I <= 0. */
    imcbf_real_t v_perp;       /**< Speed toward the active constraint used by lambda, m/s. */
    uint32_t limit_hit;        /**< 1 if a domain limit was hit or a model callback failed. */
} imcbf_prediction_t;

struct imcbf_quad_step_ctx;
struct imcbf_generic_step_ctx;

/**
 * The context of one step or evaluation, which the model's step function sets up (the filter,
 * the measured state, the working state): the model's own member is set, the other is NULL.
 * Typed so that no operation casts a pointer back from an opaque one.
 */
typedef struct {
    struct imcbf_quad_step_ctx *quad;       /**< The quadrotor's (lib/imcbf_model_ops.h), or NULL. */
    struct imcbf_generic_step_ctx *generic; /**< The generic engine's (lib/imcbf_model_ops.h), or NULL. */
} imcbf_step_ctx_t;

/**
 * The model-specific operations of a step over its context. Inputs are arrays of n_inputs
 * reals. Clamping into U is the engine's own (imcbf_clamp_box over the core's box).
 */
typedef struct {
    /** Admit the measured state: returns IMCBF_OK or its error (non-finite, out of range). Either
     *  way it leaves a finite working state in ctx (the measured state, or a stand-in) and writes
     *  the backup input pi at the working state, inside U, to u_backup. */
    imcbf_error_t (*prepare)(const imcbf_step_ctx_t *ctx, imcbf_real_t *u_backup);
    /** Predict from the working state: one control period with `first` held (NULL: none, the
     *  paper mode), then the backup flow, whose inputs go to plan_out (steps * n_inputs reals)
     *  when it is not NULL and plan_out_len (reals) holds them; nothing is written past
     *  plan_out_len. */
    void (*predict)(const imcbf_step_ctx_t *ctx, const imcbf_real_t *first, imcbf_real_t *plan_out,
                    uint32_t plan_out_len, imcbf_prediction_t *res);
    /** Follow a plan with feedback: u_track = u_plan + pi(x) - pi(x_plan), clamped into U (x the
     *  working state; u_track = u_plan bit for bit when x = x_plan), and x_plan_next = x_plan
     *  advanced one control period with u_plan held (the plan's own prediction, on the control
     *  period's grid). */
    void (*track)(const imcbf_step_ctx_t *ctx, const imcbf_real_t *x_plan, const imcbf_real_t *u_plan,
                  imcbf_real_t *u_track, imcbf_real_t *x_plan_next);
} imcbf_model_ops_t;

/** Set up a core after a validated init: plan over the caller's buffer, rest input, mode. */
void imcbf_core_setup(imcbf_core_t *core, imcbf_real_t *plan_buffer, uint32_t n_states, uint32_t n_inputs,
                      const imcbf_settings_t *s, const imcbf_real_t *rest_input, const imcbf_real_t *input_min,
                      const imcbf_real_t *input_max);

#ifdef IMCBF_PROOF_WP /* WP only (proofs/wp/run_wp.sh): real-model properties Eva must not assume */
/*@ predicate imcbf_in_box{L}(imcbf_real_t *lo, imcbf_real_t *hi, integer n, imcbf_real_t *u) =
      \forall integer j; 0 <= j < n ==> lo[j] <= u[j] <= hi[j];
*/
#endif

/**
 * Clamp n inputs into the box [lo, hi] in place (U of every model is a box). Returns 1 if
 * anything was changed. Contract: WP (proofs/wp/run_wp.sh), real model: the output is in the
 * box, an input already in it passes unchanged (result 0).
 */
#ifdef IMCBF_PROOF_WP
/*@ requires n_range: n <= IMCBF_GENERIC_MAX_INPUTS;
    requires valid: \valid(u + (0 .. n - 1)) && \valid_read(lo + (0 .. n - 1)) && \valid_read(hi + (0 .. n - 1));
    requires separated: \separated(u + (0 .. n - 1), lo + (0 .. n - 1)) && \separated(u + (0 .. n - 1), hi + (0 .. n - 1));
    requires ordered: \forall integer j; 0 <= j < n ==> lo[j] <= hi[j];
    assigns u[0 .. n - 1];
    ensures in_box: imcbf_in_box(lo, hi, n, u);
    ensures clamped: \forall integer j; 0 <= j < n ==> u[j] == \min(\max(\old(u[j]), lo[j]), hi[j]);
    ensures pass_through: imcbf_in_box{Pre}(lo, hi, n, u) ==>
                          (\result == 0 && \forall integer j; 0 <= j < n ==> u[j] == \old(u[j]));
*/
#endif
uint32_t imcbf_clamp_box(const imcbf_real_t *lo, const imcbf_real_t *hi, uint32_t n, imcbf_real_t *u);

/** Forget the plan and the blending state, as after init (the output held is the rest input). */
void imcbf_core_reset(imcbf_core_t *core);

/**
 * One filter step for any model (admission and error precedence, the certified or paper
 * decision, plan commit/follow/backup/hold, lambda_next, diagnostics and status).
 * @param core the filter's core; NULL or not initialised gives an error with a defined output.
 * @param args_present 0 if the model's own required arguments (the state) were NULL.
 * @param u_des desired input (n_inputs values) or NULL.
 * @param u_out output, u_out_len values, or NULL: always written when not NULL (the rest input of
 *        an initialised core, zeros otherwise, on errors before admission).
 * @param u_out_len capacity of u_out in reals.
 * @param d diagnostics, always written in full.
 */
imcbf_error_t imcbf_engine_step(imcbf_core_t *core, const imcbf_model_ops_t *ops, const imcbf_step_ctx_t *ctx, uint32_t args_present,
                                const imcbf_real_t *u_des, imcbf_real_t *u_out, uint32_t u_out_len,
                                imcbf_diagnostics_t *d);

/**
 * h_I at the admitted state without changing the filter: in certified mode the check of a step
 * whose candidate is the backup (pi held for one control period, then the backup flow), in paper
 * mode eq. (7). The caller has checked core and its arguments; d is always written in full.
 */
imcbf_error_t imcbf_engine_evaluate(const imcbf_core_t *core, const imcbf_model_ops_t *ops,
                                    const imcbf_step_ctx_t *ctx,
                                    imcbf_real_t *h_implicit, imcbf_diagnostics_t *d);

/** Diagnostics of a step that did nothing: status REJECTED_HOLD, h and h_I invalid, error err. */
void imcbf_diag_clear(imcbf_diagnostics_t *d, imcbf_error_t err);

#endif /* IMCBF_ENGINE_H */
