/* SPDX-License-Identifier: Apache-2.0 */
/* A firmware-shaped consumer: one filter step, which pulls in the library's use of libm. */
#include <stddef.h>

#include "imcbf/imcbf.h"

static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

int main(void)
{
    imcbf_config_t cfg;
    imcbf_filter_t filter;
    imcbf_quad_state_t x = {0};
    imcbf_quad_input_t pilot = {0};
    imcbf_quad_input_t out;
    imcbf_default_config(&cfg);
    if (imcbf_filter_init(&filter, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK) {
        return 1;
    }
    x.q[0] = (imcbf_real_t)1;
    x.p[2] = (imcbf_real_t)10;
    pilot.throttle = (imcbf_real_t)0.3;
    return (imcbf_filter_step(&filter, &x, &pilot, &out, NULL) == IMCBF_OK) ? 0 : 2;
}
