/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file main.c
 * @brief Out-of-tree consumer of an installed imcbf: one filter step from hover.
 *
 * Exit status 0 only if init and one step succeed and the output throttle is finite
 * and inside [0, 1].
 */
#include <imcbf/imcbf.h>

#include <math.h>
#include <stdio.h>

#ifndef CONSUMER_EXPECT_FLOAT
#error "CONSUMER_EXPECT_FLOAT must be defined by the consumer build"
#endif

/* The precision must come with the package (INTERFACE define / .pc Cflags). */
#if CONSUMER_EXPECT_FLOAT
_Static_assert(sizeof(imcbf_real_t) == sizeof(float), "installed imcbf is float: IMCBF_USE_FLOAT not propagated");
#else
_Static_assert(sizeof(imcbf_real_t) == sizeof(double), "installed imcbf is double: unexpected IMCBF_USE_FLOAT");
#endif

static imcbf_filter_t filter;
static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

int main(void)
{
    imcbf_config_t cfg;
    imcbf_quad_state_t state = {
        { IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(20.0) },
        { IMCBF_REAL(1.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0) },
        { IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0) },
        { IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0) }
    };
    imcbf_quad_input_t pilot = { IMCBF_REAL(0.315), { IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0) } };
    imcbf_quad_input_t out = { IMCBF_REAL(-1.0), { IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(0.0) } };
    imcbf_diagnostics_t diag;
    imcbf_error_t err;
    int rc = 0;

    imcbf_default_config(&cfg);
    err = imcbf_filter_init(&filter, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0]));
    if (err != IMCBF_OK) {
        (void)fprintf(stderr, "consumer: imcbf_filter_init failed: %s\n", imcbf_error_message(err));
        rc = 1;
    } else {
        err = imcbf_filter_step(&filter, &state, &pilot, &out, &diag);
        if (err != IMCBF_OK) {
            (void)fprintf(stderr, "consumer: imcbf_filter_step failed: %s\n", imcbf_error_message(err));
            rc = 2;
        } else if ((isfinite(out.throttle) == 0) || (out.throttle < IMCBF_REAL(0.0)) ||
                   (out.throttle > IMCBF_REAL(1.0))) {
            (void)fprintf(stderr, "consumer: output throttle out of [0, 1]\n");
            rc = 3;
        } else {
            (void)printf("consumer: imcbf %d.%d.%d (%s): status '%s', throttle %.6f\n",
                         IMCBF_VERSION_MAJOR, IMCBF_VERSION_MINOR, IMCBF_VERSION_PATCH,
                         (sizeof(imcbf_real_t) == sizeof(float)) ? "float" : "double",
                         imcbf_status_message(diag.status), (double)out.throttle);
        }
    }
    return rc;
}
