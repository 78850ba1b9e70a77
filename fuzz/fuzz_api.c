/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fuzz_api.c
 * @brief libFuzzer target: bytes become settings, fence and model tweaks, states and pilot
 *        inputs, NaN, Inf, denormals and huge values included. Every call must return an error
 *        code or a finite output inside U, with lambda in [0, 1]; traps otherwise.
 */
#include "fuzz_fp_traps.h"
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "imcbf/imcbf.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

typedef struct {
    const uint8_t *data;
    size_t size;
    size_t pos;
} reader_t;

static uint8_t take_byte(reader_t *r)
{
    return (r->pos < r->size) ? r->data[r->pos++] : 0U;
}

/* Either a plausible value around `typical` or a raw bit pattern of the real type (NaN, Inf,
 * signalling NaN and denormals included). No floating-point operation touches a raw pattern
 * here (not even a double-to-float conversion), so only the library can raise the trapped
 * exceptions. */
static imcbf_real_t take_value(reader_t *r, double typical)
{
    const uint8_t sel = take_byte(r);
    imcbf_real_t raw = (imcbf_real_t)0;
    if (r->pos + sizeof raw <= r->size) {
        memcpy(&raw, r->data + r->pos, sizeof raw);
        r->pos += sizeof raw;
    }
#ifdef IMCBF_USE_FLOAT
    uint32_t bits;
    memcpy(&bits, &raw, sizeof bits);
    const int finite = ((bits >> 23) & 0xFFU) != 0xFFU;
#else
    uint64_t bits;
    memcpy(&bits, &raw, sizeof bits);
    const int finite = ((bits >> 52) & 0x7FFU) != 0x7FFU;
#endif
    imcbf_real_t v = raw;
    if ((sel & 3U) != 0U) {
        v = (imcbf_real_t)(finite ? typical * (1.0 + 0.5 * sin(fmod((double)raw, 1000.0))) : typical);
    }
    return v;
}

static int input_ok(const imcbf_quad_model_t *m, const imcbf_quad_input_t *u)
{
    int ok = isfinite((double)u->throttle) && u->throttle >= m->throttle_min && u->throttle <= m->throttle_max;
    for (int i = 0; i < 3; i++) {
        ok = ok && isfinite((double)u->rate[i]) && fabs((double)u->rate[i]) <= (double)m->rate_max[i];
    }
    return ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader_t r = {data, size, 0U};
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_exact_model_config(&cfg);
    const uint8_t what = take_byte(&r);
    if (what & 1U) cfg.settings.beta = take_value(&r, 2.0);
    if (what & 2U) cfg.settings.mode = (imcbf_mode_t)(take_byte(&r) % 3U);
    if (what & 4U) cfg.settings.integrator = (imcbf_integrator_t)(take_byte(&r) % 4U);
    if (what & 8U) cfg.settings.steps = (uint32_t)take_byte(&r) + 1U;
    if (what & 16U) cfg.backup.push_distance = take_value(&r, 1.0);
    if (what & 32U) cfg.model.rate_lag = take_value(&r, 50.0);
    if (what & 64U) {
        const imcbf_real_t lo[3] = {take_value(&r, -20.0), take_value(&r, -20.0), take_value(&r, 0.5)};
        const imcbf_real_t hi[3] = {take_value(&r, 20.0), take_value(&r, 20.0), take_value(&r, 30.0)};
        (void)imcbf_fence_set_box(&cfg.fence, lo, hi);
    }
    if (what & 128U) {
        const imcbf_real_t c[2] = {take_value(&r, 0.0), take_value(&r, 0.0)};
        (void)imcbf_fence_add_cylinder(&cfg.fence, c, take_value(&r, 2.0));
    }
    const imcbf_error_t e = imcbf_filter_init(&f, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0]));
    if (e != IMCBF_OK) {
        if ((unsigned)e >= (unsigned)IMCBF_ERR_COUNT) abort();
        return 0;
    }
    uint32_t now = 1000000U;
    for (int k = 0; k < 6 && r.pos < r.size; k++) {
        imcbf_quad_state_t x;
        imcbf_quad_input_t u, out;
        imcbf_diagnostics_t d;
        x.p[0] = take_value(&r, 0.0);
        x.p[1] = take_value(&r, 0.0);
        x.p[2] = take_value(&r, 10.0);
        x.q[0] = take_value(&r, 1.0);
        x.q[1] = take_value(&r, 0.01);
        x.q[2] = take_value(&r, 0.01);
        x.q[3] = take_value(&r, 0.01);
        for (int i = 0; i < 3; i++) {
            x.v[i] = take_value(&r, 10.0);
            x.w[i] = take_value(&r, 2.0);
        }
        u.throttle = take_value(&r, 0.5);
        for (int i = 0; i < 3; i++) u.rate[i] = take_value(&r, 3.0);
        /* the timed step on any clock: time that stands still or goes back, states from the
         * future or too old */
        const uint8_t timed = take_byte(&r);
        imcbf_error_t se;
        if ((timed & 1U) != 0U) {
            now += (uint32_t)take_byte(&r) * 250U - ((timed & 2U) != 0U ? 40000U : 0U);
            se = imcbf_filter_step_timed(&f, &x, now - (uint32_t)take_byte(&r) * 250U, now, &u, &out, &d);
        } else {
            se = imcbf_filter_step(&f, &x, &u, &out, &d);
        }
        if ((unsigned)se >= (unsigned)IMCBF_ERR_COUNT) abort();
        if (!input_ok(&cfg.model, &out)) abort();
        if (!(d.lambda >= (imcbf_real_t)0.0 && d.lambda <= (imcbf_real_t)1.0)) abort();
        if (!isfinite((double)d.h) || !isfinite((double)d.h_implicit) || !isfinite((double)d.v_perp)) abort();
        if ((unsigned)d.status >= (unsigned)IMCBF_STATUS_COUNT) abort();
    }
    return 0;
}
