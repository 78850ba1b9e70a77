/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imcbf_abi.c
 * @brief The layout facts the Python bindings (python/imcbf) check before their first call: the
 *        size of the real type and of each structure they hold, and the offsets of the parts of
 *        imcbf_config_t. Built into the shared library of the bindings only (not the firmware's).
 */
#include <stddef.h>
#include "imcbf/imcbf.h"
#include "imcbf_abi.h"

uint32_t imcbf_abi_layout(uint32_t what)
{
    /* one entry per imcbf_abi_item_t, in its order */
    static const uint32_t layout[IMCBF_ABI_COUNT] = {
        (uint32_t)sizeof(imcbf_real_t),
        (uint32_t)sizeof(imcbf_config_t),
        (uint32_t)offsetof(imcbf_config_t, model),
        (uint32_t)offsetof(imcbf_config_t, fence),
        (uint32_t)offsetof(imcbf_config_t, backup),
        (uint32_t)offsetof(imcbf_config_t, settings),
        (uint32_t)sizeof(imcbf_quad_model_t),
        (uint32_t)sizeof(imcbf_fence_t),
        (uint32_t)sizeof(imcbf_filter_t),
        (uint32_t)sizeof(imcbf_latency_t),
        (uint32_t)sizeof(imcbf_quad_state_t),
        (uint32_t)sizeof(imcbf_quad_input_t),
        (uint32_t)sizeof(imcbf_diagnostics_t),
        (uint32_t)sizeof(imcbf_validation_t),
        (uint32_t)sizeof(imcbf_airframe_t),
        (uint32_t)offsetof(imcbf_settings_t, steps),
        (uint32_t)offsetof(imcbf_settings_t, control_period),
        (uint32_t)offsetof(imcbf_settings_t, fine_steps),
        (uint32_t)offsetof(imcbf_settings_t, fine_step_dt),
        (uint32_t)offsetof(imcbf_settings_t, step_dt),
    };
    uint32_t value = 0U;
    if (what < (uint32_t)IMCBF_ABI_COUNT) {
        value = layout[what];
    }
    return value;
}
