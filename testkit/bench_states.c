/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file bench_states.c
 * @brief The benchmark's configurations and state set (see bench_states.h).
 */
#include "bench_states.h"

#include <string.h>

uint64_t bench_splitmix64(uint64_t z)
{
    uint64_t x = z + 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31U);
}

/** Uniform in [0, 1) from the stream (seed, index, k). */
static double uni(uint64_t seed, uint32_t index, uint32_t k)
{
    const uint64_t r = bench_splitmix64(bench_splitmix64(seed ^ ((uint64_t)index << 20U)) + (uint64_t)k);
    return (double)(r >> 11U) * (1.0 / 9007199254740992.0);
}

/** Uniform in [-1, 1). */
static double sym(uint64_t seed, uint32_t index, uint32_t k)
{
    return (2.0 * uni(seed, index, k)) - 1.0;
}

/** Newton square root for the generator only (x >= 0); keeps this file free of libm. */
static double root(double x)
{
    double r = (x > 1.0) ? x : 1.0;
    uint32_t i;
    for (i = 0U; i < 60U; i++) {
        r = 0.5 * (r + (x / r));
    }
    return r;
}

static const char *const config_names[BENCH_CONFIG_COUNT] = {
    "default", "paper-euler-100x30ms", "rk4-100x30ms", "lag-exact-60x50ms", "lag-exact-40x5ms+70x40ms"};

const char *bench_config_name(uint32_t i)
{
    return (i < BENCH_CONFIG_COUNT) ? config_names[i] : NULL;
}

imcbf_error_t bench_config(uint32_t i, imcbf_config_t *cfg)
{
    imcbf_error_t err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
    if ((cfg != NULL) && (i < BENCH_CONFIG_COUNT)) {
        const imcbf_real_t lo[3] = {IMCBF_REAL(-50.0), IMCBF_REAL(-50.0), IMCBF_REAL(0.5)};
        const imcbf_real_t hi[3] = {IMCBF_REAL(50.0), IMCBF_REAL(50.0), IMCBF_REAL(100.0)};
        imcbf_settings_t *s = &cfg->settings;
        imcbf_exact_model_config(cfg);
        err = imcbf_fence_set_box(&cfg->fence, lo, hi);
        if (i == 1U) {
            s->integrator = IMCBF_INTEGRATOR_EULER;
            s->steps = 100U;
            s->fine_steps = 0U;
            s->step_dt = IMCBF_REAL(0.03);
            s->fine_step_dt = IMCBF_REAL(0.03);
        } else if (i == 2U) {
            s->integrator = IMCBF_INTEGRATOR_RK4;
            s->steps = 100U;
            s->fine_steps = 0U;
            s->step_dt = IMCBF_REAL(0.03);
            s->fine_step_dt = IMCBF_REAL(0.03);
        } else if (i == 3U) {
            s->integrator = IMCBF_INTEGRATOR_LAG_EXACT;
            s->steps = 60U;
            s->fine_steps = 0U;
            s->step_dt = IMCBF_REAL(0.05);
            s->fine_step_dt = IMCBF_REAL(0.05);
        } else if (i == 4U) {
            s->integrator = IMCBF_INTEGRATOR_LAG_EXACT;
            s->steps = 110U;
            s->fine_steps = 40U;
            s->step_dt = IMCBF_REAL(0.04);
            s->fine_step_dt = IMCBF_REAL(0.005);
        } else {
            /* 0: the library defaults */
        }
    }
    return err;
}

void bench_sample(uint64_t seed, uint32_t index, bench_sample_t *out)
{
    const uint32_t kind = index % (uint32_t)BENCH_KIND_COUNT;
    double v[3];
    double w[3];
    double q[4];
    double n;
    uint32_t i;

    (void)memset(out, 0, sizeof(*out));
    out->kind = (kind < (uint32_t)BENCH_ON_FENCE) ? BENCH_NOMINAL : (bench_kind_t)kind;
    for (i = 0U; i < 3U; i++) {
        v[i] = 40.0 * sym(seed, index, i) / 1.7320508075688772;
        w[i] = 10.0 * sym(seed, index, 3U + i) / 1.7320508075688772;
    }
    /* Attitude: normalise (1, a, b, c), a, b, c in [-0.5, 0.5): tilt up to ~70 deg, any sign of yaw. */
    q[0] = 1.0;
    q[1] = 0.5 * sym(seed, index, 6U);
    q[2] = 0.5 * sym(seed, index, 7U);
    q[3] = 0.5 * sym(seed, index, 8U);
    n = root((q[0] * q[0]) + (q[1] * q[1]) + (q[2] * q[2]) + (q[3] * q[3]));
    for (i = 0U; i < 4U; i++) {
        out->state.q[i] = (imcbf_real_t)(q[i] / n);
    }
    out->state.p[0] = (imcbf_real_t)(45.0 * sym(seed, index, 9U));
    out->state.p[1] = (imcbf_real_t)(45.0 * sym(seed, index, 10U));
    out->state.p[2] = (imcbf_real_t)(50.0 + (45.0 * sym(seed, index, 11U)));
    if (kind == (uint32_t)BENCH_ON_FENCE) {
        /* on the +x face, moving outward at up to 40 m/s */
        out->state.p[0] = IMCBF_REAL(50.0);
        v[0] = 40.0 * uni(seed, index, 12U);
    } else if (kind == (uint32_t)BENCH_MAX_SPEED) {
        n = root((v[0] * v[0]) + (v[1] * v[1]) + (v[2] * v[2]));
        for (i = 0U; i < 3U; i++) {
            v[i] = (n > 1.0e-9) ? (99.0 * v[i] / n) : ((i == 0U) ? 99.0 : 0.0);
        }
    } else {
        /* nominal, NaN input and bad state share the nominal state */
    }
    for (i = 0U; i < 3U; i++) {
        out->state.v[i] = (imcbf_real_t)v[i];
        out->state.w[i] = (imcbf_real_t)w[i];
    }
    out->pilot.throttle = (imcbf_real_t)uni(seed, index, 13U);
    out->pilot.rate[0] = (imcbf_real_t)(10.0 * sym(seed, index, 14U));
    out->pilot.rate[1] = (imcbf_real_t)(10.0 * sym(seed, index, 15U));
    out->pilot.rate[2] = (imcbf_real_t)(6.0 * sym(seed, index, 16U));
    if (kind == (uint32_t)BENCH_NAN_INPUT) {
        const union { uint64_t u; double d; } qnan = {0x7FF8000000000000ULL};
        out->pilot.rate[1] = (imcbf_real_t)qnan.d;
    } else if (kind == (uint32_t)BENCH_BAD_STATE) {
        const union { uint64_t u; double d; } inf = {0x7FF0000000000000ULL};
        out->state.v[2] = (imcbf_real_t)inf.d;
    } else {
        /* finite */
    }
}
