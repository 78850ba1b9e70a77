/**
 * @file imcbf_pendulum.c
 * @brief The inverted pendulum of the paper's Example 1 as a generic-engine model.
 */
#include <math.h>
#include "imcbf/imcbf_pendulum.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf_math.h"

#ifdef IMCBF_USE_FLOAT
#define PEND_SIN(x) sinf(x)
#else
#define PEND_SIN(x) sin(x)
#endif

/** (pi/12)^2, rad^2: the angle bound of the backup set (13). */
#define PEND_ANGLE_SQ IMCBF_REAL(0.06853891945200942)

void imcbf_pendulum_default_params(imcbf_pendulum_params_t *params)
{
    if (params != NULL) {
        params->gain[0] = IMCBF_PENDULUM_DEFAULT_GAIN_ANGLE;
        params->gain[1] = IMCBF_PENDULUM_DEFAULT_GAIN_RATE;
        params->u_max = IMCBF_PENDULUM_DEFAULT_U_MAX;
        params->delta = IMCBF_PENDULUM_DEFAULT_DELTA;
        params->backup_set_weight = IMCBF_PENDULUM_DEFAULT_BACKUP_SET_WEIGHT;
    }
}

static int32_t pend_dynamics(void *ctx, const imcbf_real_t *x, const imcbf_real_t *u, imcbf_real_t *xdot)
{
    (void)ctx;
    xdot[0] = x[1];
    xdot[1] = PEND_SIN(x[0]) + u[0];
    return 0;
}

static int32_t pend_backup(void *ctx, const imcbf_real_t *x, imcbf_real_t *u)
{
    const imcbf_pendulum_params_t *p = (const imcbf_pendulum_params_t *)ctx;
    u[0] = imcbf_clamp(-((p->gain[0] * x[0]) + (p->gain[1] * x[1])), -p->u_max, p->u_max);
    return 0;
}

static imcbf_real_t pend_safe(void *ctx, const imcbf_real_t *x)
{
    (void)ctx;
    return imcbf_min(IMCBF_REAL(1.0) - (x[0] * x[0]), IMCBF_REAL(2.0) - (x[1] * x[1]));
}

static imcbf_real_t pend_backup_set(void *ctx, const imcbf_real_t *x)
{
    const imcbf_pendulum_params_t *p = (const imcbf_pendulum_params_t *)ctx;
    return p->backup_set_weight * imcbf_min(PEND_ANGLE_SQ - (x[0] * x[0]), (p->delta * p->delta) - (x[1] * x[1]));
}

imcbf_error_t imcbf_pendulum_model(imcbf_generic_model_t *model, imcbf_pendulum_params_t *params)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((model != NULL) && (params != NULL)) {
        const uint32_t finite = imcbf_is_finite(params->gain[0]) & imcbf_is_finite(params->gain[1]) &
                                imcbf_is_finite(params->u_max) & imcbf_is_finite(params->delta) &
                                imcbf_is_finite(params->backup_set_weight);
        /* the comparisons run only on finite values (no FE_INVALID from a NaN) */
        const uint32_t ok = ((finite != 0U) && (params->gain[0] > IMCBF_REAL(1.0)) && (params->gain[1] > IMCBF_REAL(0.0)) &&
                             (params->u_max > IMCBF_REAL(0.0)) && (params->u_max <= IMCBF_REAL(100.0)) &&
                             (params->delta > IMCBF_REAL(0.0)) && (params->delta < IMCBF_REAL(1.0)) &&
                             (params->backup_set_weight > IMCBF_REAL(0.0)) &&
                             (params->backup_set_weight <= IMCBF_REAL(1.0e4))) ? 1U : 0U;
        err = IMCBF_ERR_INVALID_MODEL;
        if (ok != 0U) {
            const imcbf_real_t acc = IMCBF_REAL(1.0) + params->u_max; /* |theta''| in S */
            model->n_states = 2U;
            model->n_inputs = 1U;
            model->dynamics = &pend_dynamics;
            model->backup = &pend_backup;
            model->safe_set = &pend_safe;
            model->backup_set = &pend_backup_set;
            model->u_min[0] = -params->u_max;
            model->u_max[0] = params->u_max;
            /* In S (|x1| <= 1, |x2| <= sqrt 2) with the input held over a step:
             * (1 - x1^2)'' = -2 x2^2 - 2 x1 x2'  >= -(4 + 2 acc)
             * (2 - x2^2)'' = -2 x2'^2 - 2 x2 cos(x1) x2 >= -(2 acc^2 + 4). */
            model->h_accel_bound = imcbf_max(IMCBF_REAL(4.0) + (IMCBF_REAL(2.0) * acc),
                                             (IMCBF_REAL(2.0) * acc * acc) + IMCBF_REAL(4.0));
            model->state_bound = IMCBF_REAL(10.0);
            model->ctx = params;
            err = IMCBF_OK;
        }
    }
    return err;
}
