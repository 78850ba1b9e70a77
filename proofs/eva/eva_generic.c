/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file eva_generic.c
 * @brief Frama-C Eva entry point for the generic engine with the paper's pendulum model (the
 *        library's own callbacks): default settings, validation, init, then a loop of
 *        imcbf_generic_step over the state box |x_i| <= 2 with any desired input, finite or
 *        any non-finite bit pattern, then _evaluate; plus NULL arguments and an uninitialised
 *        instance.
 *
 * Analysed only by proofs/eva/run_eva.sh; not part of any build.
 */
#include <stdint.h>
#include <string.h>
#include "__fc_builtin.h"
#include "eva_nondet.h"
#include "imcbf/imcbf_generic.h"
#include "imcbf/imcbf_pendulum.h"
#include "imcbf/imcbf_defaults.h"

#ifndef EVA_STEPS
#define EVA_STEPS 16
#endif

static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_GENERIC_DEFAULT_STEPS, 1U)];


void eva_generic(void)
{
    static imcbf_generic_filter_t filter;
    static imcbf_pendulum_params_t params;
    imcbf_generic_model_t model;
    imcbf_settings_t s;
    imcbf_diagnostics_t diag;
    imcbf_real_t x[2];
    imcbf_real_t u_des[1];
    imcbf_real_t u_out[1];
    imcbf_real_t h;
    int k;
    imcbf_pendulum_default_params(&params);
    imcbf_generic_default_settings(&s);
    (void)imcbf_generic_step(&filter, x, u_des, u_out, 1U, &diag); /* not initialised */
    (void)imcbf_generic_step(NULL, NULL, NULL, u_out, 1U, NULL);
    if ((imcbf_pendulum_model(&model, &params) == IMCBF_OK) &&
        (imcbf_generic_init(&filter, &model, &s, plan, (uint32_t)(sizeof plan / sizeof plan[0])) == IMCBF_OK)) {
        for (k = 0; k < EVA_STEPS; k++) {
            x[0] = eva_real_interval(IMCBF_REAL(-2.0), IMCBF_REAL(2.0));
            x[1] = eva_real_interval(IMCBF_REAL(-2.0), IMCBF_REAL(2.0));
            eva_any_real(&u_des[0], IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
            (void)imcbf_generic_step(&filter, x, u_des, u_out, 1U, &diag);
        }
        (void)imcbf_generic_evaluate(&filter, x, &h, &diag);
        (void)imcbf_generic_step(&filter, x, u_des, u_out, 0U, &diag); /* output too short */
        /* run_eva.sh checks that the analysis gets here (model and init pass) */
        Frama_C_show_each_case_reached(0);
    }
}
