/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file closedloop.c
 * @brief Host closed loop on the library's own model (see closedloop.h).
 */
#include "closedloop.h"
#include <math.h>
#include <string.h>

#define CL_PI 3.14159265358979323846

double cl_uniform(uint64_t *state)
{
    uint64_t x = *state;
    x ^= x >> 12U;
    x ^= x << 25U;
    x ^= x >> 27U;
    *state = x;
    return (double)((x * 2685821657736338717ULL) >> 11U) * (1.0 / 9007199254740992.0);
}

/* q = q_yaw (x) q_tilt, the tilt about a horizontal axis of direction dir */
static void attitude(double yaw, double tilt, double dir, imcbf_real_t q[4])
{
    const double cy = cos(0.5 * yaw), sy = sin(0.5 * yaw), ct = cos(0.5 * tilt), st = sin(0.5 * tilt);
    const double tx = st * cos(dir), ty = st * sin(dir);
    q[0] = (imcbf_real_t)(cy * ct);
    q[1] = (imcbf_real_t)(cy * tx - sy * ty);
    q[2] = (imcbf_real_t)(cy * ty + sy * tx);
    q[3] = (imcbf_real_t)(sy * ct);
}

void cl_random_attitude(uint64_t *rng, double max_tilt, imcbf_real_t q[4])
{
    const double yaw = 2.0 * CL_PI * cl_uniform(rng);
    const double tilt = max_tilt * cl_uniform(rng);
    const double dir = 2.0 * CL_PI * cl_uniform(rng);
    attitude(yaw, tilt, dir, q);
}

imcbf_error_t cl_envelope_fence(imcbf_fence_t *fence)
{
    const imcbf_real_t lo[3] = {-20, -20, (imcbf_real_t)0.5};
    const imcbf_real_t hi[3] = {20, 20, 30};
    return imcbf_fence_set_box(fence, lo, hi);
}

void cl_state_from_unit(const double u[CL_STATE_UNITS], imcbf_quad_state_t *x)
{
    cl_level_state(x, 40.0 * u[0] - 20.0, 40.0 * u[1] - 20.0, 0.5 + 29.5 * u[2]);
    attitude(2.0 * CL_PI * u[3], (CL_PI / 3.0) * u[4], 2.0 * CL_PI * u[5], x->q);
    {
        const double sp = 30.0 * u[6], az = 2.0 * CL_PI * u[7];
        const double el = asin(2.0 * u[8] - 1.0);
        x->v[0] = (imcbf_real_t)(sp * cos(el) * cos(az));
        x->v[1] = (imcbf_real_t)(sp * cos(el) * sin(az));
        x->v[2] = (imcbf_real_t)(sp * sin(el));
    }
    for (int i = 0; i < 3; i++) x->w[i] = (imcbf_real_t)(20.0 * u[9 + i] - 10.0);
}

void cl_sample_state(uint64_t *rng, imcbf_quad_state_t *x)
{
    double u[CL_STATE_UNITS];
    for (unsigned i = 0U; i < CL_STATE_UNITS; i++) u[i] = cl_uniform(rng);
    cl_state_from_unit(u, x);
}

void cl_level_state(imcbf_quad_state_t *x, double px, double py, double pz)
{
    memset(x, 0, sizeof(*x));
    x->p[0] = (imcbf_real_t)px;
    x->p[1] = (imcbf_real_t)py;
    x->p[2] = (imcbf_real_t)pz;
    x->q[0] = (imcbf_real_t)1.0;
}

static void body_axes(const imcbf_quad_state_t *x, double b1[3], double b2[3], double b3[3])
{
    const double w = x->q[0], qx = x->q[1], qy = x->q[2], qz = x->q[3];
    b1[0] = 1.0 - 2.0 * (qy * qy + qz * qz);
    b1[1] = 2.0 * (qx * qy + w * qz);
    b1[2] = 2.0 * (qx * qz - w * qy);
    b2[0] = 2.0 * (qx * qy - w * qz);
    b2[1] = 1.0 - 2.0 * (qx * qx + qz * qz);
    b2[2] = 2.0 * (qy * qz + w * qx);
    b3[0] = 2.0 * (qx * qz + w * qy);
    b3[1] = 2.0 * (qy * qz - w * qx);
    b3[2] = 1.0 - 2.0 * (qx * qx + qy * qy);
}

static double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

/** The pilot's own velocity tracker (independent of the library's backup controller). */
static void pilot_velocity(const cl_pilot_t *p, const imcbf_quad_model_t *m, const imcbf_quad_state_t *x,
                           imcbf_quad_input_t *u)
{
    double b1[3], b2[3], b3[3], a[3], e[3];
    const double kv = 2.0, katt = 8.0;
    for (int i = 0; i < 3; i++) {
        a[i] = kv * ((double)p->v_target[i] - (double)x->v[i]);
    }
    a[2] += (double)m->gravity;
    a[2] = clampd(a[2], 1.0, 60.0);
    const double ah = sqrt(a[0] * a[0] + a[1] * a[1]);
    const double ah_max = a[2] * tan((double)p->tilt_max);
    if (ah > ah_max) {
        a[0] *= ah_max / ah;
        a[1] *= ah_max / ah;
    }
    const double an = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    body_axes(x, b1, b2, b3);
    e[0] = b3[1] * a[2] / an - b3[2] * a[1] / an;
    e[1] = b3[2] * a[0] / an - b3[0] * a[2] / an;
    e[2] = b3[0] * a[1] / an - b3[1] * a[0] / an;
    u->rate[0] = (imcbf_real_t)(katt * (b1[0] * e[0] + b1[1] * e[1] + b1[2] * e[2]));
    u->rate[1] = (imcbf_real_t)(katt * (b2[0] * e[0] + b2[1] * e[1] + b2[2] * e[2]));
    u->rate[2] = (imcbf_real_t)0.0;
    /* throttle by bisection on the thrust polynomial for the thrust along b3 */
    const double want = a[0] * b3[0] + a[1] * b3[1] + a[2] * b3[2];
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 40; it++) {
        const double mid = 0.5 * (lo + hi);
        if ((double)imcbf_quad_thrust_accel(m, (imcbf_real_t)mid) < want) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    u->throttle = (imcbf_real_t)(0.5 * (lo + hi));
}

void cl_pilot_input(cl_pilot_t *pilot, const imcbf_quad_model_t *model, const imcbf_quad_state_t *x,
                    imcbf_quad_input_t *u)
{
    switch (pilot->kind) {
    case CL_PILOT_VELOCITY:
        pilot_velocity(pilot, model, x, u);
        break;
    case CL_PILOT_RANDOM:
        if (pilot->hold_left == 0U) {
            pilot->held.throttle = (imcbf_real_t)((cl_uniform(&pilot->rng) < 0.5) ? 1.0 : cl_uniform(&pilot->rng));
            for (int i = 0; i < 3; i++) {
                const double r = cl_uniform(&pilot->rng);
                const double full = (double)model->rate_max[i];
                pilot->held.rate[i] = (imcbf_real_t)((r < 0.35) ? -full : ((r < 0.7) ? full : (2.0 * r - 1.0) * full));
            }
            pilot->hold_left = 8U + (uint32_t)(cl_uniform(&pilot->rng) * 120.0);
        }
        pilot->hold_left--;
        *u = pilot->held;
        break;
    case CL_PILOT_SEGMENTS: {
        uint32_t k = (pilot->segment_steps > 0U) ? pilot->step / pilot->segment_steps : 0U;
        if (pilot->segments == NULL || pilot->n_segments == 0U) {
            memset(u, 0, sizeof(*u));
            break;
        }
        if (k >= pilot->n_segments) k = pilot->n_segments - 1U;
        *u = pilot->segments[k];
        pilot->step++;
        break;
    }
    case CL_PILOT_NEUTRAL:
    default:
        memset(u, 0, sizeof(*u));
        break;
    }
}

static void deriv(const imcbf_quad_model_t *m, const double *x, const imcbf_quad_input_t *u, double *dx)
{
    imcbf_quad_state_t s, d;
    for (int i = 0; i < 3; i++) {
        s.p[i] = (imcbf_real_t)x[i];
        s.v[i] = (imcbf_real_t)x[7 + i];
        s.w[i] = (imcbf_real_t)x[10 + i];
    }
    for (int i = 0; i < 4; i++) {
        s.q[i] = (imcbf_real_t)x[3 + i];
    }
    (void)imcbf_quad_derivative(m, &s, u, &d);
    for (int i = 0; i < 3; i++) {
        dx[i] = (double)d.p[i];
        dx[7 + i] = (double)d.v[i];
        dx[10 + i] = (double)d.w[i];
    }
    for (int i = 0; i < 4; i++) {
        dx[3 + i] = (double)d.q[i];
    }
}

static double fence_h(const imcbf_config_t *cfg, const double *x)
{
    const imcbf_real_t p[3] = {(imcbf_real_t)x[0], (imcbf_real_t)x[1], (imcbf_real_t)x[2]};
    return (double)imcbf_fence_h(&cfg->fence, p, NULL);
}

void cl_plant_advance(const imcbf_config_t *cfg, imcbf_quad_state_t *xs, const imcbf_quad_input_t *u, double dt,
                      double *min_h, uint32_t *violations)
{
    double x[13], k1[13], k2[13], k3[13], k4[13], t[13];
    const double h = dt / (double)CL_SUBSTEPS;
    for (int i = 0; i < 3; i++) {
        x[i] = (double)xs->p[i];
        x[7 + i] = (double)xs->v[i];
        x[10 + i] = (double)xs->w[i];
    }
    for (int i = 0; i < 4; i++) {
        x[3 + i] = (double)xs->q[i];
    }
    for (uint32_t s = 0U; s < CL_SUBSTEPS; s++) {
        deriv(&cfg->model, x, u, k1);
        for (int i = 0; i < 13; i++) t[i] = x[i] + 0.5 * h * k1[i];
        deriv(&cfg->model, t, u, k2);
        for (int i = 0; i < 13; i++) t[i] = x[i] + 0.5 * h * k2[i];
        deriv(&cfg->model, t, u, k3);
        for (int i = 0; i < 13; i++) t[i] = x[i] + h * k3[i];
        deriv(&cfg->model, t, u, k4);
        for (int i = 0; i < 13; i++) x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        const double qn = sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
        for (int i = 3; i < 7; i++) x[i] /= qn;
        const double hv = fence_h(cfg, x);
        if (hv < *min_h) *min_h = hv;
        if (hv < 0.0) (*violations)++;
    }
    for (int i = 0; i < 3; i++) {
        xs->p[i] = (imcbf_real_t)x[i];
        xs->v[i] = (imcbf_real_t)x[7 + i];
        xs->w[i] = (imcbf_real_t)x[10 + i];
    }
    for (int i = 0; i < 4; i++) {
        xs->q[i] = (imcbf_real_t)x[3 + i];
    }
}

void cl_run(imcbf_filter_t *filter, const imcbf_quad_state_t *x0, cl_pilot_t *pilot, double duration,
            cl_logger_fn logger, void *log_ctx, cl_result_t *res)
{
    const imcbf_config_t *cfg = &filter->cfg;
    const double dt = (double)cfg->settings.control_period;
    const uint32_t n = (uint32_t)(duration / dt + 0.5);
    imcbf_quad_state_t x = *x0;
    memset(res, 0, sizeof(*res));
    res->min_h = 1e30;
    res->first_period_min_h = 1e30;
    res->min_lambda = 1.0;
    {
        const imcbf_real_t p[3] = {x.p[0], x.p[1], x.p[2]};
        res->start_h = (double)imcbf_fence_h(&cfg->fence, p, NULL);
    }
    for (uint32_t k = 0U; k < n; k++) {
        cl_record_t rec;
        imcbf_error_t err;
        cl_pilot_input(pilot, &cfg->model, &x, &rec.pilot);
        err = imcbf_filter_step(filter, &x, &rec.pilot, &rec.applied, &rec.diag);
        if (err != IMCBF_OK) res->errors++;
        if ((uint32_t)rec.diag.status < (uint32_t)IMCBF_STATUS_COUNT) res->status_count[rec.diag.status]++;
        if (k > 0U && (double)rec.diag.lambda < res->min_lambda) res->min_lambda = (double)rec.diag.lambda;
        rec.t = (double)k * dt;
        rec.x = x;
        if (logger != NULL) logger(log_ctx, &rec);
        if (k == 0U) {
            /* the first period: reported apart; its last substep (the end of the period) starts
               the closest approach */
            cl_plant_advance(cfg, &x, &rec.applied, dt, &res->first_period_min_h, &res->violations);
            {
                const imcbf_real_t p[3] = {x.p[0], x.p[1], x.p[2]};
                res->min_h = (double)imcbf_fence_h(&cfg->fence, p, NULL);
            }
        } else {
            cl_plant_advance(cfg, &x, &rec.applied, dt, &res->min_h, &res->violations);
        }
        const double sp = sqrt((double)(x.v[0] * x.v[0] + x.v[1] * x.v[1] + x.v[2] * x.v[2]));
        if (sp > res->top_speed) res->top_speed = sp;
    }
    res->steps = n;
    res->final_state = x;
    {
        const imcbf_real_t p[3] = {x.p[0], x.p[1], x.p[2]};
        res->final_h = (double)imcbf_fence_h(&cfg->fence, p, NULL);
    }
}
