/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fuzz_invariance_bounds.c
 * @brief libFuzzer target: the configuration of the corner population (imcbf_airframe_config of
 *        the default airframe with 12.5 +- 12.5 ms of latency) flown against a plant that
 *        differs from the filter's model anywhere inside the declared bounds. The bytes choose
 *        the plant (thrust error in [-5 %, +5 %], rate lag in [45, 55] 1/s, linear and quadratic
 *        drag up to the declared maxima, a steady wind up to the declared speed, state age in
 *        [0, 25] ms in 0.25 ms steps, a constant estimator error per axis up to the declared
 *        3-sigma values of position, velocity, tilt and body rate), an
 *        initial state in a 40 x 40 x 29.5 m fence (kept only if the filter certifies it,
 *        h_I >= 0) and an adversarial pilot (a stick input per 50 ms segment). Each parameter
 *        byte falls on an end of its bound with probability 2/3 (the corners, where the
 *        backup's inputs saturate), between them otherwise. The filter runs through
 *        imcbf_filter_step_timed at 400 Hz on the plant's state as it was one age earlier,
 *        stamped with the nominal latency (the filter does not know the true age: that is the
 *        latency uncertainty it declares), its output applied at once (RK4 plant at 0.25 ms
 *        substeps) for 2 s; traps if h drops below 0 after the first control period.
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

/* plant substep 0.25 ms; the oldest state the filter is given is 25 ms = 100 substeps old */
#define SUBSTEP_US 250U
#define AGE_MAX_SUBSTEPS 100U
#define HISTORY (AGE_MAX_SUBSTEPS + 1U)

static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

/* A value of [lo, hi] biased to its ends: lo for bytes 0..85, hi for 170..255, between them
 * linearly otherwise. */
static double byte_corner(const uint8_t *data, size_t size, size_t *pos, double lo, double hi)
{
    const unsigned b = (*pos < size) ? (unsigned)data[(*pos)++] : 128U;
    double r;
    if (b <= 85U) {
        r = lo;
    } else if (b >= 170U) {
        r = hi;
    } else {
        r = lo + (hi - lo) * (double)(b - 85U) / 85.0;
    }
    return r;
}

/* The plant: the filter's model with the thrust curve scaled, its own rate lag and drag. */
typedef struct {
    imcbf_quad_model_t model;
    double drag_linear;    /* 1/s */
    double drag_quadratic; /* 1/m */
    double wind[3];        /* world frame, m/s */
} plant_t;

static void plant_derivative(const plant_t *pl, const imcbf_quad_state_t *x, const imcbf_quad_input_t *u,
                             imcbf_quad_state_t *dx)
{
    (void)imcbf_quad_derivative(&pl->model, x, u, dx);
    double v_air[3];
    for (int i = 0; i < 3; i++) {
        v_air[i] = (double)x->v[i] - pl->wind[i];
    }
    const double air_speed = sqrt(v_air[0] * v_air[0] + v_air[1] * v_air[1] + v_air[2] * v_air[2]);
    for (int i = 0; i < 3; i++) {
        dx->v[i] -= (imcbf_real_t)((pl->drag_linear + pl->drag_quadratic * air_speed) * v_air[i]);
    }
}

static void axpy(imcbf_quad_state_t *out, const imcbf_quad_state_t *x, double a, const imcbf_quad_state_t *d)
{
    for (int i = 0; i < 3; i++) {
        out->p[i] = (imcbf_real_t)((double)x->p[i] + a * (double)d->p[i]);
        out->v[i] = (imcbf_real_t)((double)x->v[i] + a * (double)d->v[i]);
        out->w[i] = (imcbf_real_t)((double)x->w[i] + a * (double)d->w[i]);
    }
    for (int i = 0; i < 4; i++) {
        out->q[i] = (imcbf_real_t)((double)x->q[i] + a * (double)d->q[i]);
    }
}

/* One RK4 substep of h s with u held, the quaternion renormalised. */
static void plant_substep(const plant_t *pl, imcbf_quad_state_t *x, const imcbf_quad_input_t *u, double h)
{
    imcbf_quad_state_t k1, k2, k3, k4, t;
    plant_derivative(pl, x, u, &k1);
    axpy(&t, x, 0.5 * h, &k1);
    plant_derivative(pl, &t, u, &k2);
    axpy(&t, x, 0.5 * h, &k2);
    plant_derivative(pl, &t, u, &k3);
    axpy(&t, x, h, &k3);
    plant_derivative(pl, &t, u, &k4);
    for (int i = 0; i < 3; i++) {
        x->p[i] += (imcbf_real_t)(h / 6.0 * (double)(k1.p[i] + 2 * (k2.p[i] + k3.p[i]) + k4.p[i]));
        x->v[i] += (imcbf_real_t)(h / 6.0 * (double)(k1.v[i] + 2 * (k2.v[i] + k3.v[i]) + k4.v[i]));
        x->w[i] += (imcbf_real_t)(h / 6.0 * (double)(k1.w[i] + 2 * (k2.w[i] + k3.w[i]) + k4.w[i]));
    }
    double qn = 0.0;
    for (int i = 0; i < 4; i++) {
        x->q[i] += (imcbf_real_t)(h / 6.0 * (double)(k1.q[i] + 2 * (k2.q[i] + k3.q[i]) + k4.q[i]));
        qn += (double)x->q[i] * (double)x->q[i];
    }
    qn = sqrt(qn);
    for (int i = 0; i < 4; i++) {
        x->q[i] = (imcbf_real_t)((double)x->q[i] / qn);
    }
}

/* What the estimator reports of the true state x: x with the biases added, the attitude tilted
 * by the small rotation (tilt_x, tilt_y) about the world's horizontal axes. */
static void estimate(imcbf_quad_state_t *x, const double bp[3], const double bv[3], const double bw[3],
                     const double tilt[2])
{
    for (int i = 0; i < 3; i++) {
        x->p[i] = (imcbf_real_t)((double)x->p[i] + bp[i]);
        x->v[i] = (imcbf_real_t)((double)x->v[i] + bv[i]);
        x->w[i] = (imcbf_real_t)((double)x->w[i] + bw[i]);
    }
    /* dq = [1, tilt_x / 2, tilt_y / 2, 0] (first order), q' = dq * q, renormalised */
    const double d[4] = {1.0, 0.5 * tilt[0], 0.5 * tilt[1], 0.0};
    const double q[4] = {(double)x->q[0], (double)x->q[1], (double)x->q[2], (double)x->q[3]};
    double r[4];
    r[0] = d[0] * q[0] - d[1] * q[1] - d[2] * q[2] - d[3] * q[3];
    r[1] = d[0] * q[1] + d[1] * q[0] + d[2] * q[3] - d[3] * q[2];
    r[2] = d[0] * q[2] - d[1] * q[3] + d[2] * q[0] + d[3] * q[1];
    r[3] = d[0] * q[3] + d[1] * q[2] - d[2] * q[1] + d[3] * q[0];
    const double n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    for (int i = 0; i < 4; i++) {
        x->q[i] = (imcbf_real_t)(r[i] / n);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static imcbf_config_t cfg;
    static imcbf_filter_t f;
    static int ready = 0;
    static imcbf_quad_state_t history[HISTORY]; /* the plant's state at each substep, newest at head */
    static imcbf_airframe_t af;
    if (!ready) {
        imcbf_default_airframe(&af);
        af.latency_s = (imcbf_real_t)0.0125;
        af.latency_bound_s = (imcbf_real_t)0.0125;
        if (imcbf_airframe_config(&af, &cfg, NULL) != IMCBF_OK || cl_envelope_fence(&cfg.fence) != IMCBF_OK ||
            imcbf_filter_init(&f, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK) {
            abort();
        }
        ready = 1;
    }
    size_t pos = 0U;
    /* the plant: inside the airframe's declared bounds */
    plant_t pl;
    pl.model = cfg.model;
    {
        const double thrust = 1.0 + byte_corner(data, size, &pos, -(double)af.thrust_error, (double)af.thrust_error);
        for (int i = 0; i < 3; i++) {
            pl.model.thrust_coeff[i] = (imcbf_real_t)(thrust * (double)cfg.model.thrust_coeff[i]);
        }
    }
    pl.model.rate_lag = (imcbf_real_t)byte_corner(data, size, &pos, (double)af.rate_lag_min, (double)af.rate_lag_max);
    pl.drag_linear = byte_corner(data, size, &pos, 0.0, (double)af.drag_linear_max);
    pl.drag_quadratic = byte_corner(data, size, &pos, 0.0, (double)af.drag_quadratic_max);
    {
        /* wind: its speed biased to the ends, any horizontal direction, up or down by up to 30 deg */
        const double speed = byte_corner(data, size, &pos, 0.0, (double)af.wind_max_mps);
        const double az = fuzz_byte_in(data, size, &pos, 0, 2 * M_PI), el = fuzz_byte_in(data, size, &pos, -M_PI / 6, M_PI / 6);
        pl.wind[0] = speed * cos(el) * cos(az);
        pl.wind[1] = speed * cos(el) * sin(az);
        pl.wind[2] = speed * sin(el);
    }
    /* the estimator's error, constant over the run: a bias per axis at or inside its 3 sigma */
    double bias_p[3], bias_v[3], bias_w[3], bias_tilt[2];
    for (int i = 0; i < 3; i++) {
        bias_p[i] = byte_corner(data, size, &pos, -(double)af.position_3sigma_m, (double)af.position_3sigma_m);
        bias_v[i] = byte_corner(data, size, &pos, -(double)af.velocity_3sigma_mps, (double)af.velocity_3sigma_mps);
        bias_w[i] = byte_corner(data, size, &pos, -(double)af.rate_3sigma_radps, (double)af.rate_3sigma_radps);
    }
    for (int i = 0; i < 2; i++) {
        bias_tilt[i] = byte_corner(data, size, &pos, -(double)af.attitude_3sigma_rad, (double)af.attitude_3sigma_rad);
    }
    const double age_lo = (double)(af.latency_s - af.latency_bound_s) * 1e6 / (double)SUBSTEP_US;
    const double age_hi = (double)(af.latency_s + af.latency_bound_s) * 1e6 / (double)SUBSTEP_US;
    const uint32_t age = (uint32_t)lround(byte_corner(data, size, &pos, age_lo, age_hi)); /* substeps */
    const uint32_t nominal = (uint32_t)lround((double)af.latency_s * 1e6 / (double)SUBSTEP_US); /* substeps */
    if (age > AGE_MAX_SUBSTEPS || nominal > AGE_MAX_SUBSTEPS) abort();

    imcbf_quad_state_t x;
    if (fuzz_start_in_invariant(&f, data, size, &pos, &x) == 0) {
        return 0; /* not in the certified invariant set: nothing is claimed */
    }
    const uint32_t substeps = (uint32_t)(lround((double)cfg.settings.control_period * 1e6) / SUBSTEP_US);
    if (substeps * SUBSTEP_US != (uint32_t)lround((double)cfg.settings.control_period * 1e6)) abort();
    const uint32_t t0_us = 1000000U; /* the clock at the start (any value: the filter uses differences) */
    uint32_t head = 0U;
    uint32_t flown = 0U; /* substeps flown so far */
    history[0] = x;
    double min_h = 1e30;
    imcbf_quad_input_t u = {0};
    for (uint32_t k = 0U; k < 800U; k++) {
        if ((k % 20U) == 0U) {
            /* the pilot: full stick or anywhere between */
            u.throttle = (imcbf_real_t)byte_corner(data, size, &pos, 0, 1);
            for (int i = 0; i < 3; i++) {
                u.rate[i] = (imcbf_real_t)byte_corner(data, size, &pos, -(double)cfg.model.rate_max[i],
                                                      (double)cfg.model.rate_max[i]);
            }
        }
        /* the state one age old (the start state while the run is younger than that), stamped
         * as the nominal latency old */
        const uint32_t back = (flown < age) ? flown : age;
        const uint32_t stamp = (flown < nominal) ? flown : nominal;
        imcbf_quad_state_t seen = history[(head + HISTORY - back) % HISTORY];
        estimate(&seen, bias_p, bias_v, bias_w, bias_tilt);
        const uint32_t t_now = t0_us + flown * SUBSTEP_US;
        imcbf_quad_input_t out;
        if (imcbf_filter_step_timed(&f, &seen, t_now - stamp * SUBSTEP_US, t_now, &u, &out, NULL) != IMCBF_OK) {
            abort(); /* every state is inside the declared latency bound: the step must accept it */
        }
        for (uint32_t s = 0U; s < substeps; s++) {
            plant_substep(&pl, &x, &out, (double)SUBSTEP_US * 1e-6);
            head = (head + 1U) % HISTORY;
            history[head] = x;
            flown++;
            if (k > 0U) {
                const imcbf_real_t p[3] = {x.p[0], x.p[1], x.p[2]};
                const double h = (double)imcbf_fence_h(&cfg.fence, p, NULL);
                min_h = (h < min_h) ? h : min_h;
            }
        }
    }
    if (min_h < 0.0) abort(); /* the drone left the fence inside the declared bounds */
    return 0;
}
