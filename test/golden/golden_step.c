/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file golden_step.c
 * @brief Golden outputs of the filter step: for the benchmark's fixed state set
 *        (testkit/bench_states.h, seed 1) and each configuration below, one line per state with
 *        what the public step returned. tools/scripts/golden.py writes the committed files from
 *        this output and compares a fresh run against them (ctest golden_step).
 *
 * Usage: imcbf_golden_step [states]   (default GOLDEN_STATES, at most 1000)
 *
 * Output (stdout), '#' lines are comments:
 *   # imcbf golden step precision <double|float> states <n> seed <seed>
 *   <config> <index> <step> <kind> <error> <status> <throttle> <rate_x> <rate_y> <rate_z> <h_I> <lambda>
 * (step: the number of the step since the reset that the line records; kind: bench_kind_t;
 * error: imcbf_error_t returned; status: imcbf_status_t; h_I: diag.h_implicit).
 * Reals are printed with enough digits to round-trip imcbf_real_t (%.17g double, %.9g float),
 * so the files hold the exact values the step returned.
 *
 * Configurations (all with the bench fence of bench_config, so that every configuration sees
 * the same geometry as the benchmark):
 *   default        imcbf_default_config, imcbf_filter_step
 *   default+timed  imcbf_default_config, imcbf_filter_step_timed with a state DEFAULT_AGE_US old
 *   exact-model    bench_config(0): imcbf_exact_model_config, imcbf_filter_step
 *   <bench name>   bench_config(1..), the benchmark's integrators and schedules, imcbf_filter_step
 *   airframe+latency  imcbf_airframe_config(imcbf_default_airframe), imcbf_filter_step_timed with
 *                  a state as old as the airframe's nominal latency (nav_delay), as the firmware
 *                  application steps it and as the benchmark's `airframe+latency` measures it
 * Every state starts from a freshly reset filter and is stepped on its own state only, so its
 * lines do not depend on the other states or on their order. In certified mode the weight a
 * step applies is the one the previous step predicted (lambda_next), so the first step after a
 * reset is always the backup: the plain configurations record step 1 (that backup path) and
 * step 2 (the same state again, the pilot's input weighted as in flight). The timed
 * configurations refuse a state older than their output history reaches back, so they first
 * fill it with IMCBF_FILTER_HISTORY_LEN timed steps on the same state one control period apart
 * (those before the history reaches back by the age refused, as after any reset) and record
 * the next step.
 */
#include <stdio.h>
#include <stdlib.h>

#include "bench_states.h"
#include "imcbf/imcbf.h"
#include "imcbf/imcbf_airframe.h"

/** States per configuration by default: every kind of bench_sample 20 times, well under a second. */
#define GOLDEN_STATES (200U)
#define GOLDEN_MAX_STATES (1000U)
/** The benchmark's seed, so that the golden states are the benchmark's states. */
#define GOLDEN_SEED (1U)
/** Age of the state in `default+timed`: 10 ms, shorter than the declared 25 ms latency, so that
 *  this configuration predicts over a different span from `airframe+latency`. */
#define DEFAULT_AGE_US (10000U)

typedef enum { STEP_PLAIN = 0, STEP_TIMED = 1 } step_kind_t;

typedef struct {
    const char *name;
    imcbf_config_t cfg;
    step_kind_t step;
    uint32_t age_us;    /**< Age of the state (timed only), us. */
    uint32_t period_us; /**< Control period, us (timed only). */
} golden_config_t;

static imcbf_filter_t filter;
static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

/** Round a positive time in seconds to microseconds. */
static uint32_t to_us(imcbf_real_t s)
{
    return (uint32_t)((s * IMCBF_REAL(1.0e6)) + IMCBF_REAL(0.5));
}

/** The bench fence onto cfg (bench_config's box, so the geometry is the benchmark's). */
static imcbf_error_t bench_fence(imcbf_config_t *cfg)
{
    imcbf_config_t bench;
    const imcbf_error_t err = bench_config(0U, &bench);
    if (err == IMCBF_OK) {
        cfg->fence = bench.fence;
    }
    return err;
}

/** The configurations of the golden file, in output order; returns how many, 0 on a failure. */
static uint32_t make_configs(golden_config_t *out, uint32_t cap)
{
    uint32_t n = 0U;
    uint32_t b;
    imcbf_error_t err = IMCBF_OK;
    imcbf_airframe_t af;
    imcbf_real_t nav_delay_s = IMCBF_REAL(0.0);

    if (cap < (BENCH_CONFIG_COUNT + 3U)) {
        return 0U;
    }
    out[n].name = "default";
    imcbf_default_config(&out[n].cfg);
    err = (err == IMCBF_OK) ? bench_fence(&out[n].cfg) : err;
    out[n].step = STEP_PLAIN;
    out[n].age_us = 0U;
    n++;

    out[n] = out[n - 1U];
    out[n].name = "default+timed";
    out[n].step = STEP_TIMED;
    out[n].age_us = DEFAULT_AGE_US;
    n++;

    /* bench_config(0) is imcbf_exact_model_config with the bench fence */
    for (b = 0U; (b < BENCH_CONFIG_COUNT) && (err == IMCBF_OK); b++) {
        out[n].name = (b == 0U) ? "exact-model" : bench_config_name(b);
        err = bench_config(b, &out[n].cfg);
        out[n].step = STEP_PLAIN;
        out[n].age_us = 0U;
        n++;
    }

    imcbf_default_airframe(&af);
    out[n].name = "airframe+latency";
    err = (err == IMCBF_OK) ? imcbf_airframe_config(&af, &out[n].cfg, &nav_delay_s) : err;
    err = (err == IMCBF_OK) ? bench_fence(&out[n].cfg) : err;
    out[n].step = STEP_TIMED;
    out[n].age_us = to_us(nav_delay_s);
    n++;

    for (b = 0U; b < n; b++) {
        out[b].period_us = to_us(out[b].cfg.settings.control_period);
    }
    return (err == IMCBF_OK) ? n : 0U;
}

/* the real type is printed through double: exact for both precisions */
#ifdef IMCBF_USE_FLOAT
#define GOLDEN_FMT "%.9g"
#else
#define GOLDEN_FMT "%.17g"
#endif

static void print_line(const golden_config_t *c, uint32_t index, uint32_t step, const bench_sample_t *smp,
                       imcbf_error_t err, const imcbf_quad_input_t *out, const imcbf_diagnostics_t *diag)
{
    (void)printf("%s %u %u %u %u %u " GOLDEN_FMT " " GOLDEN_FMT " " GOLDEN_FMT " " GOLDEN_FMT " " GOLDEN_FMT
                 " " GOLDEN_FMT "\n",
                 c->name, (unsigned)index, (unsigned)step, (unsigned)smp->kind, (unsigned)err, (unsigned)diag->status,
                 (double)out->throttle, (double)out->rate[0], (double)out->rate[1], (double)out->rate[2],
                 (double)diag->h_implicit, (double)diag->lambda);
}

/** The golden lines of sample `index` under c, from a freshly reset filter (file comment). */
static int run_state(const golden_config_t *c, uint32_t index)
{
    bench_sample_t smp;
    imcbf_quad_input_t out;
    imcbf_diagnostics_t diag;
    imcbf_error_t err;

    if (imcbf_filter_reset(&filter) != IMCBF_OK) {
        return 1;
    }
    bench_sample(GOLDEN_SEED, index, &smp);
    if (c->step == STEP_TIMED) {
        uint32_t now_us = c->age_us;
        uint32_t i;
        for (i = 0U; i < IMCBF_FILTER_HISTORY_LEN; i++) {
            now_us += c->period_us;
            (void)imcbf_filter_step_timed(&filter, &smp.state, now_us - c->age_us, now_us, &smp.pilot, &out, NULL);
        }
        now_us += c->period_us;
        err = imcbf_filter_step_timed(&filter, &smp.state, now_us - c->age_us, now_us, &smp.pilot, &out, &diag);
        print_line(c, index, IMCBF_FILTER_HISTORY_LEN + 1U, &smp, err, &out, &diag);
    } else {
        uint32_t step;
        for (step = 1U; step <= 2U; step++) {
            err = imcbf_filter_step(&filter, &smp.state, &smp.pilot, &out, &diag);
            print_line(c, index, step, &smp, err, &out, &diag);
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    static golden_config_t configs[BENCH_CONFIG_COUNT + 3U];
    uint32_t n_states = GOLDEN_STATES;
    uint32_t n_configs;
    uint32_t c;

    if (argc > 1) {
        char *end = NULL;
        const unsigned long v = strtoul(argv[1], &end, 10);
        if ((end == argv[1]) || (*end != '\0') || (v == 0UL) || (v > GOLDEN_MAX_STATES)) {
            (void)fprintf(stderr, "usage: imcbf_golden_step [states 1..%u]\n", (unsigned)GOLDEN_MAX_STATES);
            return 2;
        }
        n_states = (uint32_t)v;
    }
    n_configs = make_configs(configs, (uint32_t)(sizeof configs / sizeof configs[0]));
    if (n_configs == 0U) {
        (void)fprintf(stderr, "imcbf_golden_step: a configuration does not build\n");
        return 1;
    }
#ifdef IMCBF_USE_FLOAT
    (void)printf("# imcbf golden step precision float states %u seed %u\n", (unsigned)n_states, (unsigned)GOLDEN_SEED);
#else
    (void)printf("# imcbf golden step precision double states %u seed %u\n", (unsigned)n_states, (unsigned)GOLDEN_SEED);
#endif
    (void)printf("# config index step kind error status throttle rate_x rate_y rate_z h_I lambda\n");
    for (c = 0U; c < n_configs; c++) {
        uint32_t k;
        if (imcbf_filter_init(&filter, &configs[c].cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK) {
            (void)fprintf(stderr, "imcbf_golden_step: configuration %s does not initialise\n", configs[c].name);
            return 1;
        }
        for (k = 0U; k < n_states; k++) {
            if (run_state(&configs[c], k) != 0) {
                (void)fprintf(stderr, "imcbf_golden_step: %s: the reset failed\n", configs[c].name);
                return 1;
            }
        }
    }
    return (fflush(stdout) == 0) ? 0 : 1;
}
