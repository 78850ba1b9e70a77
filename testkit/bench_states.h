/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file bench_states.h
 * @brief The benchmark's state set and configurations, shared by the host benchmark and the
 *        Cortex-M7 (QEMU) benchmark image so that both measure exactly the same work.
 *
 * Portable C11 with no libm and no heap: the same code builds for the host and for
 * arm-none-eabi. The set is a pure function of (seed, index), so any subset reproduces.
 */
#ifndef IMCBF_BENCH_STATES_H
#define IMCBF_BENCH_STATES_H

#include <stdint.h>
#include "imcbf/imcbf.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Kinds of benchmark sample (index modulo BENCH_KIND_COUNT). */
typedef enum {
    BENCH_NOMINAL = 0,      /**< Inside the fence, |v| <= 40 m/s, |w| <= 10 rad/s, tilt <= ~70 deg. */
    BENCH_ON_FENCE = 6,     /**< On a face of the fence (h = 0), moving toward it. */
    BENCH_MAX_SPEED = 7,    /**< |v| = 0.99 speed_limit in a random direction. */
    BENCH_NAN_INPUT = 8,    /**< Pilot input with a NaN rate (rejected input path). */
    BENCH_BAD_STATE = 9,    /**< State with a NaN/Inf component (rejected state path). */
    BENCH_KIND_COUNT = 10
} bench_kind_t;

/** One benchmark sample: the measured state and the pilot's input. */
typedef struct {
    imcbf_quad_state_t state; /**< World frame W (z up), m, m/s, unit quaternion W<-B, rad/s in B. */
    imcbf_quad_input_t pilot; /**< Throttle [0,1] and body rates rad/s. */
    bench_kind_t kind;
} bench_sample_t;

/** Number of benchmark configurations. */
#define BENCH_CONFIG_COUNT (5U)

/** @brief Name of configuration i (NULL if i is out of range). */
const char *bench_config_name(uint32_t i);

/**
 * @brief Configuration i of the benchmark: the library defaults with the integrator, schedule
 *        and mode of that configuration, and the bench fence (box -50..50 x -50..50 x 0.5..100 m).
 * @return IMCBF_OK, or IMCBF_ERR_ARGUMENT_OUT_OF_RANGE if i >= BENCH_CONFIG_COUNT (cfg untouched).
 */
imcbf_error_t bench_config(uint32_t i, imcbf_config_t *cfg);

/** splitmix64, the testkit's one hash of a counter: a counter-based generator, so sample i needs
 *  no state from sample i - 1 (the benchmark's state set and the campaigns' run streams). */
uint64_t bench_splitmix64(uint64_t z);

/** @brief Sample `index` of the set with `seed` (deterministic; kind = index mod BENCH_KIND_COUNT). */
void bench_sample(uint64_t seed, uint32_t index, bench_sample_t *out);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_BENCH_STATES_H */
