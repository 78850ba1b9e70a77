/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imcbf_abi.h
 * @brief Layout facts of the shared library for the Python bindings (python/imcbf/_lib.py holds
 *        the same list and refuses a library whose layout differs from its mirror structures).
 */
#ifndef IMCBF_ABI_H
#define IMCBF_ABI_H

#include "imcbf/imcbf_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief What imcbf_abi_layout reports (sizes and offsets in bytes). */
typedef enum {
    IMCBF_ABI_REAL_SIZE = 0,         /**< sizeof(imcbf_real_t): 8 (double) or 4 (float). */
    IMCBF_ABI_CONFIG_SIZE = 1,       /**< sizeof(imcbf_config_t). */
    IMCBF_ABI_CONFIG_MODEL = 2,      /**< offsetof(imcbf_config_t, model). */
    IMCBF_ABI_CONFIG_FENCE = 3,      /**< offsetof(imcbf_config_t, fence). */
    IMCBF_ABI_CONFIG_BACKUP = 4,     /**< offsetof(imcbf_config_t, backup). */
    IMCBF_ABI_CONFIG_SETTINGS = 5,   /**< offsetof(imcbf_config_t, settings). */
    IMCBF_ABI_MODEL_SIZE = 6,        /**< sizeof(imcbf_quad_model_t). */
    IMCBF_ABI_FENCE_SIZE = 7,        /**< sizeof(imcbf_fence_t). */
    IMCBF_ABI_FILTER_SIZE = 8,       /**< sizeof(imcbf_filter_t). */
    IMCBF_ABI_LATENCY_SIZE = 9,      /**< sizeof(imcbf_latency_t). */
    IMCBF_ABI_STATE_SIZE = 10,       /**< sizeof(imcbf_quad_state_t). */
    IMCBF_ABI_INPUT_SIZE = 11,       /**< sizeof(imcbf_quad_input_t). */
    IMCBF_ABI_DIAGNOSTICS_SIZE = 12, /**< sizeof(imcbf_diagnostics_t). */
    IMCBF_ABI_VALIDATION_SIZE = 13,  /**< sizeof(imcbf_validation_t). */
    IMCBF_ABI_AIRFRAME_SIZE = 14,    /**< sizeof(imcbf_airframe_t). */
    IMCBF_ABI_SETTINGS_STEPS = 15,   /**< offsetof(imcbf_settings_t, steps). */
    IMCBF_ABI_SETTINGS_PERIOD = 16,  /**< offsetof(imcbf_settings_t, control_period). */
    IMCBF_ABI_SETTINGS_FINE_STEPS = 17, /**< offsetof(imcbf_settings_t, fine_steps). */
    IMCBF_ABI_SETTINGS_FINE_DT = 18, /**< offsetof(imcbf_settings_t, fine_step_dt). */
    IMCBF_ABI_SETTINGS_STEP_DT = 19, /**< offsetof(imcbf_settings_t, step_dt). */
    IMCBF_ABI_COUNT = 20             /**< Number of items (not an item). */
} imcbf_abi_item_t;

/**
 * @brief A size or offset of the library's layout.
 * @param[in] what an imcbf_abi_item_t value.
 * @return the size or offset in bytes; 0 for a value outside the enumeration.
 */
uint32_t imcbf_abi_layout(uint32_t what);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_ABI_H */
