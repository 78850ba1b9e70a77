/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_plant.h
 * @brief The reference plant of the latency, tube and monitor tests: the library's model plus a
 *        world-frame extra acceleration, integrated by a fine RK4 of its own; a seeded generator
 *        of inputs.
 */
#ifndef IMCBF_TEST_PLANT_H
#define IMCBF_TEST_PLANT_H

#include "test_util.h"

/** Library model plus a world-frame extra acceleration a_extra(v) = a_const - k2 |v| v. */
typedef struct {
    imcbf_quad_model_t model;
    double a_const[3]; /* m/s^2 */
    double drag_q;     /* 1/m */
} test_plant_t;

static inline void plant_deriv(const test_plant_t *pl, const imcbf_quad_state_t *x, const imcbf_quad_input_t *u,
                               imcbf_quad_state_t *d)
{
    assert_int_equal(imcbf_quad_derivative(&pl->model, x, u, d), IMCBF_OK);
    const double sp = sqrt((double)x->v[0] * (double)x->v[0] + (double)x->v[1] * (double)x->v[1] + (double)x->v[2] * (double)x->v[2]);
    for (int i = 0; i < 3; i++) {
        d->v[i] += (imcbf_real_t)(pl->a_const[i] - pl->drag_q * sp * (double)x->v[i]);
    }
}

static inline void axpy(imcbf_quad_state_t *o, const imcbf_quad_state_t *x, double a, const imcbf_quad_state_t *d)
{
    for (int i = 0; i < 3; i++) {
        o->p[i] = (imcbf_real_t)((double)x->p[i] + a * (double)d->p[i]);
        o->v[i] = (imcbf_real_t)((double)x->v[i] + a * (double)d->v[i]);
        o->w[i] = (imcbf_real_t)((double)x->w[i] + a * (double)d->w[i]);
    }
    for (int i = 0; i < 4; i++) o->q[i] = (imcbf_real_t)((double)x->q[i] + a * (double)d->q[i]);
}

/** Fine RK4 (0.05 ms steps), independent of the library's sub-step choice. */
static inline void plant_hold(const test_plant_t *pl, imcbf_quad_state_t *x, const imcbf_quad_input_t *u, double dur)
{
    const int n = (int)ceil(dur / 5e-5);
    const double h = dur / n;
    for (int s = 0; s < n; s++) {
        imcbf_quad_state_t k1, k2, k3, k4, t;
        plant_deriv(pl, x, u, &k1);
        axpy(&t, x, h / 2, &k1);
        plant_deriv(pl, &t, u, &k2);
        axpy(&t, x, h / 2, &k2);
        plant_deriv(pl, &t, u, &k3);
        axpy(&t, x, h, &k3);
        plant_deriv(pl, &t, u, &k4);
        for (int i = 0; i < 3; i++) {
            x->p[i] += (imcbf_real_t)(h / 6 * ((double)k1.p[i] + 2 * ((double)k2.p[i] + (double)k3.p[i]) + (double)k4.p[i]));
            x->v[i] += (imcbf_real_t)(h / 6 * ((double)k1.v[i] + 2 * ((double)k2.v[i] + (double)k3.v[i]) + (double)k4.v[i]));
            x->w[i] += (imcbf_real_t)(h / 6 * ((double)k1.w[i] + 2 * ((double)k2.w[i] + (double)k3.w[i]) + (double)k4.w[i]));
        }
        for (int i = 0; i < 4; i++)
            x->q[i] += (imcbf_real_t)(h / 6 * ((double)k1.q[i] + 2 * ((double)k2.q[i] + (double)k3.q[i]) + (double)k4.q[i]));
    }
    double n2 = 0;
    for (int i = 0; i < 4; i++) n2 += (double)x->q[i] * (double)x->q[i];
    for (int i = 0; i < 4; i++) x->q[i] = (imcbf_real_t)((double)x->q[i] / sqrt(n2));
}

static inline double urand(void)
{
    static uint64_t rng_state = 0x12345678ULL; /* one sequence per test program */
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

static inline void random_input(const imcbf_quad_model_t *m, imcbf_quad_input_t *u)
{
    u->throttle = (imcbf_real_t)(0.15 + 0.6 * urand());
    for (int i = 0; i < 3; i++) u->rate[i] = (imcbf_real_t)((2.0 * urand() - 1.0) * 0.6 * (double)m->rate_max[i]);
}

static inline void start_state(imcbf_quad_state_t *x)
{
    cl_level_state(x, 0.0, 0.0, 50.0);
    x->v[0] = 30; /* 108 km/h */
    x->v[1] = -5;
}

static inline double dist3(const imcbf_real_t *a, const imcbf_real_t *b)
{
    double s = 0;
    for (int i = 0; i < 3; i++) s += ((double)a[i] - (double)b[i]) * ((double)a[i] - (double)b[i]);
    return sqrt(s);
}

#endif
