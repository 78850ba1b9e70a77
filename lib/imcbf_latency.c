/**
 * @file imcbf_latency.c
 * @brief Latency compensation: input history ring and the delay prediction on the library's
 *        model (imcbf_quad_derivative with fixed-step RK4).
 */
#include <string.h>
#include "imcbf/imcbf_latency.h"
#include "imcbf_math.h"
#include "imcbf_quad_core.h"
#include "imcbf_check.h"
#include "imcbf_latency_core.h"

/** Value of imcbf_latency_t.magic after a successful init. */
#define LATENCY_MAGIC (0x4C415459UL)
/** Largest difference of two times of the clock that is taken as "later", us. */
#define LATENCY_HALF_RANGE_US (0x80000000UL)

imcbf_error_t imcbf_latency_validate_delays(imcbf_real_t nav_delay_s, imcbf_real_t actuation_delay_s,
                                            imcbf_validation_t *report)
{
    imcbf_check_t c;
    imcbf_check_begin(&c, IMCBF_PART_LATENCY, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    imcbf_check_range(&c, "nav_delay_s", "s", nav_delay_s, IMCBF_REAL(0.0), IMCBF_LATENCY_MAX_DELAY_S);
    imcbf_check_range(&c, "actuation_delay_s", "s", actuation_delay_s, IMCBF_REAL(0.0), IMCBF_LATENCY_MAX_DELAY_S);
    if (imcbf_check_ok(&c) != 0U) {
        /* both delays are finite and in [0, IMCBF_LATENCY_MAX_DELAY_S]: only the sum's upper bound
         * remains to check */
        imcbf_check_rule(&c, ((nav_delay_s + actuation_delay_s) <= IMCBF_LATENCY_MAX_DELAY_S) ? 1U : 0U,
                         "actuation_delay_s", IMCBF_VALIDATION_NO_INDEX, IMCBF_RULE_ABOVE_LIMIT,
                         "IMCBF_LATENCY_MAX_DELAY_S - latency.nav_delay_s", "s", actuation_delay_s,
                         IMCBF_LATENCY_MAX_DELAY_S - nav_delay_s);
    }
    return imcbf_check_end(&c, report);
}

imcbf_error_t imcbf_latency_init(imcbf_latency_t *lat, imcbf_real_t nav_delay_s, imcbf_real_t actuation_delay_s)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if (lat != NULL) {
        err = imcbf_latency_validate_delays(nav_delay_s, actuation_delay_s, NULL);
        if (err == IMCBF_OK) {
            (void)memset(lat, 0, sizeof(*lat));
            lat->nav_delay_s = nav_delay_s;
            lat->actuation_delay_s = actuation_delay_s;
            const imcbf_real_t delay_us = ((nav_delay_s + actuation_delay_s) * IMCBF_REAL(1.0e6)) + IMCBF_REAL(0.5);
            lat->delay_us = (uint32_t)delay_us;
            lat->magic = LATENCY_MAGIC;
            err = IMCBF_OK;
        }
    }
    return err;
}

imcbf_error_t imcbf_latency_init_default(imcbf_latency_t *lat)
{
    return imcbf_latency_init(lat, IMCBF_LATENCY_DEFAULT_NAV_DELAY_S, IMCBF_LATENCY_DEFAULT_ACTUATION_DELAY_S);
}

uint32_t imcbf_latency_ring_ok(uint32_t head, uint32_t count, uint32_t capacity)
{
    return ((head < capacity) && (count <= capacity)) ? 1U : 0U;
}

imcbf_error_t imcbf_latency_ring_push(imcbf_quad_input_t *input, uint32_t *time_us, uint32_t capacity, uint32_t *head,
                                      uint32_t *count, uint32_t t_send_us, const imcbf_quad_input_t *u)
{
    const uint32_t newest = (*head + capacity - 1U) % capacity;
    const uint32_t step = t_send_us - time_us[newest];
    imcbf_error_t err = IMCBF_OK;
    if (quad_input_finite(u) == 0U) {
        err = IMCBF_ERR_NONFINITE_INPUT;
    } else if ((*count > 0U) && ((step == 0U) || (step >= LATENCY_HALF_RANGE_US))) {
        err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
    } else {
        input[*head] = *u;
        time_us[*head] = t_send_us;
        *head = (*head + 1U) % capacity;
        *count += (*count < capacity) ? 1U : 0U;
    }
    return err;
}

imcbf_error_t imcbf_latency_push(imcbf_latency_t *lat, uint32_t t_send_us, const imcbf_quad_input_t *u)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((lat != NULL) && (u != NULL)) {
        err = IMCBF_ERR_NOT_INITIALISED;
        if ((lat->magic == LATENCY_MAGIC) && (imcbf_latency_ring_ok(lat->head, lat->count, IMCBF_LATENCY_CAPACITY) != 0U)) {
            err = imcbf_latency_ring_push(lat->input, lat->time_us, IMCBF_LATENCY_CAPACITY, &lat->head, &lat->count,
                                          t_send_us, u);
        }
    }
    return err;
}

void imcbf_latency_fallback_state(const imcbf_quad_model_t *model, const imcbf_quad_state_t *x_meas,
                                  imcbf_quad_state_t *x_out)
{
    if ((x_meas != NULL) && (model != NULL) && (imcbf_quad_validate_state(model, x_meas) == IMCBF_OK)) {
        *x_out = *x_meas;
    } else {
        (void)memset(x_out, 0, sizeof(*x_out));
        x_out->q[0] = IMCBF_REAL(1.0);
    }
}

imcbf_error_t imcbf_latency_ring_predict(const imcbf_latency_ring_t *r, uint32_t delay_us, const imcbf_quad_model_t *model,
                                         const imcbf_quad_state_t *x_meas, uint32_t t_now_us, imcbf_quad_state_t *x_out)
{
    imcbf_error_t err = imcbf_quad_validate_model(model, NULL);
    imcbf_error_t state_err = IMCBF_OK;
    const uint32_t count = r->count;
    const uint32_t cap = r->capacity;
    if (err == IMCBF_OK) {
        state_err = imcbf_quad_validate_state(model, x_meas);
    }
    if ((err == IMCBF_OK) && (delay_us > 0U)) {
        const uint32_t oldest = (r->head + cap - count) % cap;
        const uint32_t newest = (r->head + cap - 1U) % cap;
        if (count == 0U) { /* NOLINT(bugprone-branch-clone): MISRA.md T3 */
            err = IMCBF_ERR_BUFFER_TOO_SMALL;
        } else if ((t_now_us - r->time_us[newest]) >= LATENCY_HALF_RANGE_US) {
            err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        } else if ((t_now_us - r->time_us[oldest]) < delay_us) {
            err = IMCBF_ERR_BUFFER_TOO_SMALL; /* the window starts before the oldest input */
        } else {
            imcbf_quad_state_t x;
            uint32_t i;
            /* a rejected measurement is replaced by the fallback state and integrated all the
             * same, so that the work of a call does not depend on the state (fixed time) */
            imcbf_latency_fallback_state(model, x_meas, &x);
            /* Entry i holds on ages [age(i+1), age(i)] (ages in us before t_now; the newest
             * holds until now); integrate its overlap with the window [0, D], oldest first.
             * The annotation lets Frama-C Eva follow each entry on its own rather than merge
             * them, which loses every bound of the state (proofs/eva/README.md). */
            /*@ loop unroll IMCBF_LATENCY_CAPACITY; */
            for (i = 0U; i < imcbf_count_cap(count, IMCBF_LATENCY_CAPACITY); i++) {
                const uint32_t idx = (oldest + i) % cap;
                const uint32_t nxt = (idx + 1U) % cap;
                const uint32_t age_start = t_now_us - r->time_us[idx];
                const uint32_t age_end = ((i + 1U) < count) ? (t_now_us - r->time_us[nxt]) : 0U;
                const uint32_t from = (age_start < delay_us) ? age_start : delay_us;
                if (from > age_end) {
                    const uint32_t span_us = from - age_end;
                    /* span <= the delay <= IMCBF_QUAD_HOLD_MAX_S; the min keeps the rounding of
                     * the conversion inside the accepted range */
                    const imcbf_real_t span_s = imcbf_min(((imcbf_real_t)span_us) * IMCBF_REAL(1.0e-6),
                                                          IMCBF_QUAD_HOLD_MAX_S);
                    (void)imcbf_quad_predict_held(model, &x, &r->input[idx], span_s, &x);
                }
            }
            err = imcbf_quad_validate_state(model, &x);
            if ((err == IMCBF_OK) && (state_err == IMCBF_OK)) {
                *x_out = x;
            }
        }
    }
    if (state_err != IMCBF_OK) {
        err = state_err; /* a rejected measurement is reported before any history error */
    }
    if ((err == IMCBF_OK) && (delay_us == 0U)) {
        *x_out = *x_meas;
    }
    if (err != IMCBF_OK) {
        imcbf_latency_fallback_state(model, x_meas, x_out);
    }
    return err;
}

imcbf_error_t imcbf_latency_predict(const imcbf_latency_t *lat, const imcbf_quad_model_t *model,
                                    const imcbf_quad_state_t *x_meas, uint32_t t_now_us,
                                    imcbf_quad_state_t *x_out)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((lat != NULL) && (model != NULL) && (x_meas != NULL) && (x_out != NULL)) {
        if ((lat->magic == LATENCY_MAGIC) && (imcbf_latency_ring_ok(lat->head, lat->count, IMCBF_LATENCY_CAPACITY) != 0U)) {
            const imcbf_latency_ring_t r = {lat->input, lat->time_us, lat->head, lat->count, IMCBF_LATENCY_CAPACITY};
            err = imcbf_latency_ring_predict(&r, lat->delay_us, model, x_meas, t_now_us, x_out);
        } else {
            err = IMCBF_ERR_NOT_INITIALISED;
            imcbf_latency_fallback_state(model, x_meas, x_out);
        }
    } else if (x_out != NULL) {
        imcbf_latency_fallback_state(model, x_meas, x_out);
    } else {
        /* nothing to write */
    }
    return err;
}
