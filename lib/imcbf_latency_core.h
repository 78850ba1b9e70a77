/**
 * @file imcbf_latency_core.h
 * @brief Internal: the input history ring and the delay prediction of lib/imcbf_latency.c, over
 *        a ring of any capacity up to IMCBF_LATENCY_CAPACITY, so that the caller's compensator
 *        (imcbf_latency_t) and the filter's own history (imcbf_filter_step_timed) run the same code.
 */
#ifndef IMCBF_LATENCY_CORE_H
#define IMCBF_LATENCY_CORE_H

#include "imcbf/imcbf_latency.h"

/** A read-only view of an input ring: the arrays live in the owner's instance. */
typedef struct {
    const imcbf_quad_input_t *input; /**< Inputs sent, capacity entries. */
    const uint32_t *time_us;         /**< Send time of each input, us, capacity entries. */
    uint32_t head;                   /**< Index the next push writes, < capacity. */
    uint32_t count;                  /**< Entries held, 0..capacity. */
    uint32_t capacity;               /**< Entries of the arrays, 1..IMCBF_LATENCY_CAPACITY. */
} imcbf_latency_ring_t;

/** 1 when head and count are inside capacity (a compile-time constant in 1..IMCBF_LATENCY_CAPACITY
 *  at every call). */
uint32_t imcbf_latency_ring_ok(uint32_t head, uint32_t count, uint32_t capacity);

/** Record u at t_send_us in the ring (input, time_us) of `capacity` entries whose indices
 *  imcbf_latency_ring_ok accepts (imcbf_latency_push's contract and errors). */
imcbf_error_t imcbf_latency_ring_push(imcbf_quad_input_t *input, uint32_t *time_us, uint32_t capacity, uint32_t *head,
                                      uint32_t *count, uint32_t t_send_us, const imcbf_quad_input_t *u);

/** Predict x_meas forward over delay_us (<= IMCBF_LATENCY_MAX_DELAY_S) with the ring's inputs
 *  (imcbf_latency_predict's contract, outputs and errors, the ring's indices checked). */
imcbf_error_t imcbf_latency_ring_predict(const imcbf_latency_ring_t *r, uint32_t delay_us, const imcbf_quad_model_t *model,
                                         const imcbf_quad_state_t *x_meas, uint32_t t_now_us, imcbf_quad_state_t *x_out);

/** The state put out on error: x_meas if it is valid, else at rest at the origin. */
void imcbf_latency_fallback_state(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x_meas,
                                  imcbf_quad_state_t *x_out);

#endif /* IMCBF_LATENCY_CORE_H */
