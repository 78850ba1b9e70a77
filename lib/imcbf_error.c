/**
 * @file imcbf_error.c
 * @brief Message strings for every error code and status value.
 */
#include "imcbf/imcbf_types.h"

const char *imcbf_error_message(imcbf_error_t err)
{
    static const char *const error_messages[IMCBF_ERR_COUNT] = {
        "ok",
        "a required pointer argument was NULL",
        "the instance was not initialised",
        "invalid model parameters (non-finite or out of range)",
        "invalid fence (empty, non-finite, non-unit normal, bad radius or size, or over capacity)",
        "invalid backup controller or backup set parameters",
        "invalid filter settings (horizon, steps, step/control period ratio, gains or modes)",
        "a caller-owned buffer is shorter than documented",
        "the state contains NaN or Inf",
        "the state is outside the documented domain",
        "the pilot input contains NaN or Inf",
        "an argument is outside its documented range",
        "the fence leaves no safe position (empty safe set)",
        "the fence allows positions outside the model's domain (position_limit)",
        "the fence is too small to hold the backup set with the stopping margin",
    };
    const char *msg = "unknown error code";
    if (((uint32_t)err) < (uint32_t)IMCBF_ERR_COUNT) {
        msg = error_messages[(uint32_t)err];
    }
    return msg;
}

const char *imcbf_status_message(imcbf_status_t status)
{
    static const char *const status_messages[IMCBF_STATUS_COUNT] = {
        "passive: pilot input passed through unchanged",
        "blended: pilot input mixed with the backup",
        "backup: the backup input was applied",
        "pilot input rejected: backup applied",
        "state rejected: certified plan followed or output held",
    };
    const char *msg = "unknown status";
    if (((uint32_t)status) < (uint32_t)IMCBF_STATUS_COUNT) {
        msg = status_messages[(uint32_t)status];
    }
    return msg;
}
