/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fuzz_invariance.c
 * @brief libFuzzer target: bytes become an initial state in a 40 x 40 x 30 m fence (kept only
 *        if the certified filter can certify it, h_I >= 0) and an adversarial pilot: a stick
 *        input per 50 ms segment. Closed loop on the library's own model (RK4 plant at 0.25 ms,
 *        filter at 400 Hz, certified mode) for 2 s; traps if h ever drops below 0.
 */
#include "fuzz_fp_traps.h"
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "closedloop.h"
#include "fuzz_bytes.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static imcbf_config_t cfg;
    static imcbf_filter_t f;
    static int ready = 0;
    if (!ready) {
        const imcbf_real_t lo[3] = {-20, -20, (imcbf_real_t)0.5};
        const imcbf_real_t hi[3] = {20, 20, 30};
        imcbf_exact_model_config(&cfg);
        if (imcbf_fence_set_box(&cfg.fence, lo, hi) != IMCBF_OK ||
            imcbf_filter_init(&f, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK) {
            abort();
        }
        ready = 1;
    }
    size_t pos = 0U;
    imcbf_quad_state_t x;
    if (fuzz_start_in_invariant(&f, data, size, &pos, &x) == 0) {
        return 0; /* not in the certified invariant set: nothing is claimed */
    }
    double min_h = 1e30;
    uint32_t violations = 0U;
    imcbf_quad_input_t u = {0};
    for (uint32_t k = 0U; k < 800U; k++) {
        if ((k % 20U) == 0U) {
            u.throttle = (imcbf_real_t)fuzz_byte_in(data, size, &pos, 0, 1);
            for (int i = 0; i < 3; i++) {
                u.rate[i] = (imcbf_real_t)fuzz_byte_in(data, size, &pos, -(double)cfg.model.rate_max[i], (double)cfg.model.rate_max[i]);
            }
        }
        imcbf_quad_input_t out;
        (void)imcbf_filter_step(&f, &x, &u, &out, NULL);
        cl_plant_advance(&cfg, &x, &out, (double)cfg.settings.control_period, &min_h, &violations);
    }
    if (violations != 0U) abort(); /* invariance violated on the exact model */
    return 0;
}
