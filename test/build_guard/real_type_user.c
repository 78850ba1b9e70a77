/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file real_type_user.c
 * @brief A minimal program of the library: default configuration, init. The build_guard tests
 *        link it with the library's IMCBF_USE_FLOAT setting (must link) and with the other one
 *        (must fail at link time on the type-named init symbol).
 */
#include <stdio.h>
#include "imcbf/imcbf_filter.h"

static imcbf_filter_t filter;
static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

int main(void)
{
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    const imcbf_error_t err = imcbf_filter_init(&filter, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0]));
    (void)printf("%s\n", imcbf_error_message(err));
    return (err == IMCBF_OK) ? 0 : 1;
}
