/**
 * @file imcbf_latency.h
 * @brief Latency compensation: predict the measured state forward over the known navigation
 *        and actuation delay with the inputs already sent, before the filter evaluates it.
 *
 * Timing model (all times are the caller's microsecond clock, uint32_t, wrapping after
 * 71.6 min; differences are taken modulo 2^32 and must stay below 2^31 us):
 * - the navigation solution received at t_now describes the plant at t_now - nav_delay;
 * - an input sent at t_send takes effect at t_send + actuation_delay and is held until the
 *   next one takes effect (zero-order hold).
 *
 * imcbf_filter_step_timed (imcbf_filter.h) runs this compensation inside the filter, on the
 * outputs it sent itself and the age of each state; this header is the compensator for a caller
 * who runs it outside.
 *
 * The input the filter computes at t_now takes effect at t_now + actuation_delay, so the state
 * it must evaluate is x(t_now + actuation_delay). imcbf_latency_predict integrates the library's
 * own model (imcbf_quad_derivative, fixed-step RK4) from the measured state over the total delay
 * D = nav_delay + actuation_delay with the inputs sent in [t_now - D, t_now), each shifted by
 * actuation_delay. Usage, once per control period:
 *
 * @code
 * imcbf_quad_state_t x_c;
 * if (imcbf_latency_predict(&lat, &cfg.model, &nav, t_now_us, &x_c) != IMCBF_OK) { x_c = nav; }
 * (void)imcbf_filter_step(&filter, &x_c, &pilot, &out, &diag);
 * (void)imcbf_latency_push(&lat, t_now_us, &out);   // the input just sent
 * @endcode
 */
#ifndef IMCBF_LATENCY_H
#define IMCBF_LATENCY_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_quad.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf/imcbf_validation.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Capacity of the input history (entries): 64 = 160 ms of inputs at 400 Hz. */
#define IMCBF_LATENCY_CAPACITY (64U)
/** @brief Largest total delay nav_delay + actuation_delay accepted, s. */
#define IMCBF_LATENCY_MAX_DELAY_S IMCBF_QUAD_HOLD_MAX_S

/** @brief Caller-owned latency compensator: the delays and a ring of the inputs sent. */
typedef struct {
    imcbf_quad_input_t input[IMCBF_LATENCY_CAPACITY]; /**< Inputs sent (ring). */
    uint32_t time_us[IMCBF_LATENCY_CAPACITY];         /**< Send time of each input, us. */
    uint32_t head;                /**< Index the next push writes. */
    uint32_t count;               /**< Entries held, 0..IMCBF_LATENCY_CAPACITY. */
    uint32_t delay_us;            /**< nav_delay + actuation_delay, us. */
    imcbf_real_t nav_delay_s;     /**< Age of the navigation solution on arrival, s. */
    imcbf_real_t actuation_delay_s; /**< From sending an input to its taking effect, s. */
    uint32_t magic;               /**< Set by a successful imcbf_latency_init. */
} imcbf_latency_t;

/**
 * @brief Check the delays of imcbf_latency_init (the check it runs): each finite, in
 *        [0, IMCBF_LATENCY_MAX_DELAY_S], and their sum at most IMCBF_LATENCY_MAX_DELAY_S.
 * @param[in] nav_delay_s navigation delay, s.
 * @param[in] actuation_delay_s actuation delay, s.
 * @param[out] report the first failed check (part IMCBF_PART_LATENCY); may be NULL.
 * @return IMCBF_OK or IMCBF_ERR_ARGUMENT_OUT_OF_RANGE.
 */
imcbf_error_t imcbf_latency_validate_delays(imcbf_real_t nav_delay_s, imcbf_real_t actuation_delay_s,
                                            imcbf_validation_t *report);

/**
 * @brief Initialise a compensator with empty history.
 * @param[out] lat instance (caller-owned).
 * @param[in] nav_delay_s navigation delay, s, >= 0.
 * @param[in] actuation_delay_s actuation delay, s, >= 0; the sum of both <= IMCBF_LATENCY_MAX_DELAY_S.
 * @return IMCBF_OK; IMCBF_ERR_NULL_POINTER; IMCBF_ERR_ARGUMENT_OUT_OF_RANGE for a negative,
 *         non-finite or too large delay (lat is then not initialised).
 */
imcbf_error_t imcbf_latency_init(imcbf_latency_t *lat, imcbf_real_t nav_delay_s, imcbf_real_t actuation_delay_s);

/**
 * @brief imcbf_latency_init with IMCBF_LATENCY_DEFAULT_NAV_DELAY_S and
 *        IMCBF_LATENCY_DEFAULT_ACTUATION_DELAY_S (the paper's setup).
 * @param[out] lat instance (caller-owned).
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER.
 */
imcbf_error_t imcbf_latency_init_default(imcbf_latency_t *lat);

/**
 * @brief Record an input at its send time. When the ring is full the oldest entry is dropped.
 * @param[in,out] lat initialised instance.
 * @param[in] t_send_us send time, us; strictly after the previous push (modulo 2^32, by less than 2^31 us).
 * @param[in] u input as sent (finite).
 * @return IMCBF_OK; IMCBF_ERR_NULL_POINTER; IMCBF_ERR_NOT_INITIALISED; IMCBF_ERR_NONFINITE_INPUT;
 *         IMCBF_ERR_ARGUMENT_OUT_OF_RANGE if time did not advance. Nothing is stored on error.
 */
imcbf_error_t imcbf_latency_push(imcbf_latency_t *lat, uint32_t t_send_us, const imcbf_quad_input_t *u);

/**
 * @brief Predict the measured state forward over the total delay with the recorded inputs.
 *
 * Fixed work: at most IMCBF_LATENCY_CAPACITY segments, each split into at most
 * ceil(IMCBF_LATENCY_MAX_DELAY_S / IMCBF_QUAD_HOLD_MAX_SUBSTEP_S) RK4 sub-steps. The quaternion of
 * the result is renormalised. With a zero total delay x_out = x_meas (no history needed).
 * @param[in] lat initialised instance.
 * @param[in] model validated model (the filter's).
 * @param[in] x_meas navigation state received at t_now_us (plant state at t_now - nav_delay).
 * @param[in] t_now_us current time, us (not before the newest push).
 * @param[out] x_out predicted state at t_now + actuation_delay. On error: x_meas when x_meas is
 *             valid, else the state at rest at the origin (unit quaternion); feed the raw
 *             measurement to the filter then, which rejects a bad one itself.
 * @return IMCBF_OK; IMCBF_ERR_NULL_POINTER; IMCBF_ERR_NOT_INITIALISED; IMCBF_ERR_INVALID_MODEL;
 *         IMCBF_ERR_NONFINITE_STATE / IMCBF_ERR_STATE_OUT_OF_RANGE (x_meas, or the prediction);
 *         IMCBF_ERR_BUFFER_TOO_SMALL if the history does not reach back to t_now - D (empty, or
 *         the ring was overwritten); IMCBF_ERR_ARGUMENT_OUT_OF_RANGE if t_now_us is before the
 *         newest push.
 */
imcbf_error_t imcbf_latency_predict(const imcbf_latency_t *lat, const imcbf_quad_model_t *model,
                                    const imcbf_quad_state_t *x_meas, uint32_t t_now_us,
                                    imcbf_quad_state_t *x_out);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_LATENCY_H */
