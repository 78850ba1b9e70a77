/**
 * @file imcbf_model_ops.h
 * @brief Internal: the step contexts and the step operations of the library's two models, the
 *        quadrotor (lib/imcbf_filter.c) and the generic engine (lib/imcbf_generic.c), with the
 *        contracts that the WP proof of the shared step (imcbf_engine_step) rests on.
 *
 * The shared step calls these through imcbf_model_ops_t. The contracts below state what each
 * operation writes and what it returns; WP assumes them at the step's calls (proofs/wp/README.md
 * says which are proved of the operations' bodies and which are not).
 */
#ifndef IMCBF_MODEL_OPS_H
#define IMCBF_MODEL_OPS_H

#include "imcbf/imcbf_filter.h"
#include "imcbf/imcbf_generic.h"
#include "imcbf_quad_core.h"
#include "imcbf_engine.h"

/** What the quadrotor's operations share within one step or evaluation. */
typedef struct imcbf_quad_step_ctx {
    const imcbf_filter_t *filter;
    const imcbf_quad_state_t *state; /**< The measured state. */
    imcbf_quad_state_t working;      /**< The measured state once admitted, else a stand-in. */
    quad_fence_scan_t scan;          /**< The fence at the working state. */
    imcbf_error_t reject;            /**< IMCBF_OK, or the error for which the caller rejects the state
                                          before it is admitted (its time stamp, imcbf_filter_step_timed). */
} quad_step_ctx_t;

/** What the generic operations share within one step or evaluation. */
typedef struct imcbf_generic_step_ctx {
    const imcbf_generic_filter_t *filter;
    const imcbf_real_t *state;                      /**< The measured state, n_states values. */
    imcbf_real_t working[IMCBF_GENERIC_MAX_STATES]; /**< The measured state once admitted, else zeros. */
    imcbf_real_t backup[IMCBF_GENERIC_MAX_INPUTS];  /**< pi at the working state, in U. */
} generic_step_ctx_t;

/* The contracts are compiled in for WP only (proofs/wp/run_wp.sh): Eva, which analyses the
 * bodies, must not assume them. Each operation writes its own context's working data and its
 * output arrays (at most the generic capacities), nothing else; prepare's verdict is one of the
 * state's. */
#ifdef IMCBF_PROOF_WP
/*@ requires ctx_valid: \valid_read(ctx) && \valid(ctx->quad);
    requires out_valid: \valid(u_backup + (0 .. IMCBF_GENERIC_MAX_INPUTS - 1));
    assigns *ctx->quad, u_backup[0 .. IMCBF_GENERIC_MAX_INPUTS - 1];
    ensures verdict: \result == IMCBF_OK || \result == IMCBF_ERR_NONFINITE_STATE ||
                     \result == IMCBF_ERR_STATE_OUT_OF_RANGE;
*/
#endif
/** The quadrotor's prepare (imcbf_model_ops_t.prepare): admits the state, scans the fence, pi. */
imcbf_error_t imcbf_quad_op_prepare(const imcbf_step_ctx_t *ctx, imcbf_real_t *u_backup);

#ifdef IMCBF_PROOF_WP
/*@ requires ctx_valid: \valid_read(ctx) && \valid_read(ctx->quad);
    requires res_valid: \valid(res);
    requires plan_valid: plan_out == \null || \valid(plan_out + (0 .. plan_out_len - 1));
    assigns *res, plan_out[0 .. plan_out_len - 1];
*/
#endif
/** The quadrotor's prediction (imcbf_model_ops_t.predict), by imcbf_quad_predict. */
void imcbf_quad_op_predict(const imcbf_step_ctx_t *ctx, const imcbf_real_t *first, imcbf_real_t *plan_out,
                           uint32_t plan_out_len, imcbf_prediction_t *res);

#ifdef IMCBF_PROOF_WP
/*@ requires ctx_valid: \valid_read(ctx) && \valid_read(ctx->quad);
    requires out_valid: \valid(u_track + (0 .. IMCBF_GENERIC_MAX_INPUTS - 1)) &&
                        \valid(x_plan_next + (0 .. IMCBF_GENERIC_MAX_STATES - 1));
    assigns u_track[0 .. IMCBF_GENERIC_MAX_INPUTS - 1], x_plan_next[0 .. IMCBF_GENERIC_MAX_STATES - 1];
*/
#endif
/** The quadrotor's plan tracking (imcbf_model_ops_t.track). */
void imcbf_quad_op_track(const imcbf_step_ctx_t *ctx, const imcbf_real_t *x_plan, const imcbf_real_t *u_plan,
                         imcbf_real_t *u_track, imcbf_real_t *x_plan_next);

#ifdef IMCBF_PROOF_WP
/*@ requires ctx_valid: \valid_read(ctx) && \valid(ctx->generic);
    requires out_valid: \valid(u_backup + (0 .. IMCBF_GENERIC_MAX_INPUTS - 1));
    assigns *ctx->generic, u_backup[0 .. IMCBF_GENERIC_MAX_INPUTS - 1];
    ensures verdict: \result == IMCBF_OK || \result == IMCBF_ERR_NONFINITE_STATE ||
                     \result == IMCBF_ERR_STATE_OUT_OF_RANGE;
*/
#endif
/** The generic engine's prepare (imcbf_model_ops_t.prepare): admits the state by value, pi. */
imcbf_error_t imcbf_generic_op_prepare(const imcbf_step_ctx_t *ctx, imcbf_real_t *u_backup);

#ifdef IMCBF_PROOF_WP
/*@ requires ctx_valid: \valid_read(ctx) && \valid_read(ctx->generic);
    requires res_valid: \valid(res);
    requires plan_valid: plan_out == \null || \valid(plan_out + (0 .. plan_out_len - 1));
    assigns *res, plan_out[0 .. plan_out_len - 1];
*/
#endif
/** The generic engine's prediction (imcbf_model_ops_t.predict) over the model's callbacks. */
void imcbf_generic_op_predict(const imcbf_step_ctx_t *ctx, const imcbf_real_t *first, imcbf_real_t *plan_out,
                              uint32_t plan_out_len, imcbf_prediction_t *res);

#ifdef IMCBF_PROOF_WP
/*@ requires ctx_valid: \valid_read(ctx) && \valid_read(ctx->generic);
    requires out_valid: \valid(u_track + (0 .. IMCBF_GENERIC_MAX_INPUTS - 1)) &&
                        \valid(x_plan_next + (0 .. IMCBF_GENERIC_MAX_STATES - 1));
    assigns u_track[0 .. IMCBF_GENERIC_MAX_INPUTS - 1], x_plan_next[0 .. IMCBF_GENERIC_MAX_STATES - 1];
*/
#endif
/** The generic engine's plan tracking (imcbf_model_ops_t.track). */
void imcbf_generic_op_track(const imcbf_step_ctx_t *ctx, const imcbf_real_t *x_plan, const imcbf_real_t *u_plan,
                            imcbf_real_t *u_track, imcbf_real_t *x_plan_next);

#ifdef IMCBF_PROOF_WP
/* The step's operations are the quadrotor's or the generic engine's, as ACSL text (a macro, so
 * that WP's simplifier sees the fields it reads). */
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D7: used in ACSL annotations only */
#define IMCBF_QUAD_OPS(ops, ctx)                                                                      \
    ((ops)->prepare == &imcbf_quad_op_prepare && (ops)->predict == &imcbf_quad_op_predict &&         \
     (ops)->track == &imcbf_quad_op_track && \valid((ctx)->quad))
/* cppcheck-suppress misra-c2012-2.5 ; MISRA.md D7: used in ACSL annotations only */
#define IMCBF_GENERIC_OPS(ops, ctx)                                                                   \
    ((ops)->prepare == &imcbf_generic_op_prepare && (ops)->predict == &imcbf_generic_op_predict &&   \
     (ops)->track == &imcbf_generic_op_track && \valid((ctx)->generic))
#endif

#endif
