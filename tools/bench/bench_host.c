/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file bench_host.c
 * @brief Host part of the benchmark: nanoseconds per imcbf_filter_step, per configuration,
 *        over the shared state set (bench_states.h). Built in the double and in the float
 *        preset; prints a table and, with --json FILE, writes the figures.
 *
 * Usage: imcbf_bench_host [--states N] [--seed S] [--repeat R] [--config NAME] [--json FILE]
 * Each sample's step is timed R times (CLOCK_MONOTONIC) and the minimum kept, which removes
 * most scheduler noise from a shared machine; the figure is the median over samples.
 */
#define _POSIX_C_SOURCE 199309L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_states.h"

#define MAX_STATES 100000U

static double now_ns(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return ((double)ts.tv_sec * 1e9) + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a;
    const double y = *(const double *)b;
    return (x > y) - (x < y);
}

static int parse_u(const char *s, unsigned long long lo, unsigned long long hi, unsigned long long *out)
{
    char *end = NULL;
    unsigned long long v;
    errno = 0;
    v = strtoull(s, &end, 10);
    if ((errno != 0) || (end == s) || (*end != '\0') || (v < lo) || (v > hi) || (s[0] == '-')) {
        return 0;
    }
    *out = v;
    return 1;
}

int main(int argc, char **argv)
{
    unsigned long long n_states = 2000U;
    unsigned long long seed = 1U;
    unsigned long long repeat = 5U;
    const char *json_path = NULL;
    const char *only = NULL;
    static double times[MAX_STATES];
    static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
    static imcbf_filter_t filter;
    FILE *json = NULL;
    int wrote_any = 0;
    uint32_t c;
    int i;

    for (i = 1; i < argc; i++) {
        const int has_value = (i + 1) < argc;
        if ((strcmp(argv[i], "--states") == 0) && has_value) {
            if (!parse_u(argv[++i], 10U, MAX_STATES, &n_states)) {
                fprintf(stderr, "imcbf_bench_host: --states must be an integer in [10, %u]\n", MAX_STATES);
                return 2;
            }
        } else if ((strcmp(argv[i], "--seed") == 0) && has_value) {
            if (!parse_u(argv[++i], 0U, ~0ULL, &seed)) {
                fprintf(stderr, "imcbf_bench_host: --seed must be a non-negative integer\n");
                return 2;
            }
        } else if ((strcmp(argv[i], "--repeat") == 0) && has_value) {
            if (!parse_u(argv[++i], 1U, 1000U, &repeat)) {
                fprintf(stderr, "imcbf_bench_host: --repeat must be an integer in [1, 1000]\n");
                return 2;
            }
        } else if ((strcmp(argv[i], "--config") == 0) && has_value) {
            only = argv[++i];
        } else if ((strcmp(argv[i], "--json") == 0) && has_value) {
            json_path = argv[++i];
        } else {
            fprintf(stderr, "usage: imcbf_bench_host [--states N] [--seed S] [--repeat R] [--config NAME] [--json FILE]\n");
            return 2;
        }
    }
    if (only != NULL) {
        for (c = 0U; (c < BENCH_CONFIG_COUNT) && (strcmp(bench_config_name(c), only) != 0); c++) {
        }
        if (c == BENCH_CONFIG_COUNT) {
            fprintf(stderr, "imcbf_bench_host: unknown configuration '%s'\n", only);
            return 2;
        }
    }
    if (json_path != NULL) {
        json = fopen(json_path, "w");
        if (json == NULL) {
            fprintf(stderr, "imcbf_bench_host: cannot write %s: %s\n", json_path, strerror(errno));
            return 1;
        }
        fprintf(json, "{\"real\": \"%s\", \"states\": %llu, \"seed\": %llu, \"configurations\": [",
                (sizeof(imcbf_real_t) == 4U) ? "float" : "double", n_states, seed);
    }
    printf("host ns per imcbf_filter_step (%s build), %llu states, seed %llu, min of %llu repeats per state\n",
           (sizeof(imcbf_real_t) == 4U) ? "float" : "double", n_states, seed, repeat);
    printf("%-28s %6s %10s %10s %10s %14s\n", "configuration", "steps", "min_ns", "median_ns", "max_ns", "workspace_B");
    for (c = 0U; c < BENCH_CONFIG_COUNT; c++) {
        imcbf_config_t cfg;
        uint32_t k;
        size_t workspace;
        if ((only != NULL) && (strcmp(bench_config_name(c), only) != 0)) {
            continue;
        }
        if ((bench_config(c, &cfg) != IMCBF_OK) ||
            (imcbf_filter_init(&filter, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK)) {
            fprintf(stderr, "imcbf_bench_host: configuration %s does not initialise\n", bench_config_name(c));
            return 1;
        }
        for (k = 0U; k < (uint32_t)n_states; k++) {
            bench_sample_t smp;
            imcbf_quad_input_t out;
            imcbf_diagnostics_t diag;
            double best = 1e300;
            unsigned long long r;
            bench_sample(seed, k, &smp);
            for (r = 0U; r < repeat; r++) {
                const double t0 = now_ns();
                (void)imcbf_filter_step(&filter, &smp.state, &smp.pilot, &out, &diag);
                {
                    const double dt = now_ns() - t0;
                    best = (dt < best) ? dt : best;
                }
            }
            times[k] = best;
        }
        qsort(times, (size_t)n_states, sizeof times[0], cmp_double);
        workspace = sizeof(imcbf_filter_t) +
                    (sizeof(imcbf_real_t) * IMCBF_PLAN_BUFFER_LEN(cfg.settings.steps, IMCBF_QUAD_INPUTS));
        printf("%-28s %6u %10.0f %10.0f %10.0f %14zu\n", bench_config_name(c), (unsigned)cfg.settings.steps, times[0],
               times[n_states / 2U], times[n_states - 1U], workspace);
        if (json != NULL) {
            fprintf(json,
                    "%s{\"name\": \"%s\", \"steps\": %u, \"host_ns_per_step_min\": %.1f, "
                    "\"host_ns_per_step_median\": %.1f, \"host_ns_per_step_max\": %.1f, \"workspace_bytes\": %zu}",
                    (wrote_any != 0) ? ", " : "", bench_config_name(c), (unsigned)cfg.settings.steps, times[0],
                    times[n_states / 2U], times[n_states - 1U], workspace);
            wrote_any = 1;
        }
    }
    if (json != NULL) {
        fprintf(json, "]}\n");
        if (fclose(json) != 0) {
            fprintf(stderr, "imcbf_bench_host: error writing %s\n", json_path);
            return 1;
        }
    }
    return 0;
}
