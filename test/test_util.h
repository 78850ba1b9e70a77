/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_util.h
 * @brief Shared helpers of the ctest executables (cmocka).
 */
#ifndef IMCBF_TEST_UTIL_H
#define IMCBF_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "imcbf/imcbf.h"
#include "closedloop.h"

/** Tolerance for comparisons that depend on the real type. */
#ifdef IMCBF_USE_FLOAT
#define TEST_TOL (1e-4)
#else
#define TEST_TOL (1e-9)
#endif

/** Plan buffer big enough for every configuration. */
#define TEST_PLAN_LEN IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)

static inline int input_in_bounds(const imcbf_quad_model_t *m, const imcbf_quad_input_t *u)
{
    int ok = isfinite((double)u->throttle) && u->throttle >= m->throttle_min && u->throttle <= m->throttle_max;
    for (int i = 0; i < 3; i++) {
        ok = ok && isfinite((double)u->rate[i]) && fabs((double)u->rate[i]) <= (double)m->rate_max[i];
    }
    return ok;
}

#endif
