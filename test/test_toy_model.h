/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_toy_model.h
 * @brief A toy model of the generic engine whose callbacks fail on request: a double integrator
 *        x'' = u on a line, safe while x <= 10.
 */
#ifndef IMCBF_TEST_TOY_MODEL_H
#define IMCBF_TEST_TOY_MODEL_H

#include "test_util.h"

typedef struct {
    int fail_dynamics;
    int fail_backup;
} toy_ctx_t;

/* double integrator x'' = u on a line, safe while x <= 10 */
static inline int32_t toy_dyn(void *ctx, const imcbf_real_t *x, const imcbf_real_t *u, imcbf_real_t *xd)
{
    const toy_ctx_t *c = (const toy_ctx_t *)ctx;
    xd[0] = x[1];
    xd[1] = u[0];
    return c->fail_dynamics;
}
static inline int32_t toy_backup(void *ctx, const imcbf_real_t *x, imcbf_real_t *u)
{
    const toy_ctx_t *c = (const toy_ctx_t *)ctx;
    u[0] = (imcbf_real_t)(-2.0 * (double)x[1]);
    return c->fail_backup;
}
static inline imcbf_real_t toy_h(void *ctx, const imcbf_real_t *x)
{
    (void)ctx;
    return (imcbf_real_t)10.0 - x[0];
}
static inline imcbf_real_t toy_hb(void *ctx, const imcbf_real_t *x)
{
    (void)ctx;
    return (imcbf_real_t)(0.5 - fabs((double)x[1]));
}

static inline void toy_model(imcbf_generic_model_t *m, toy_ctx_t *c)
{
    memset(m, 0, sizeof *m);
    m->n_states = 2U;
    m->n_inputs = 1U;
    m->dynamics = toy_dyn;
    m->backup = toy_backup;
    m->safe_set = toy_h;
    m->backup_set = toy_hb;
    m->u_min[0] = (imcbf_real_t)-5.0;
    m->u_max[0] = (imcbf_real_t)5.0;
    m->h_accel_bound = (imcbf_real_t)5.0;
    m->state_bound = (imcbf_real_t)100.0;
    m->ctx = c;
}

#endif
