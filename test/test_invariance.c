/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_invariance.c
 * @brief Closed-loop invariance on the library's own model (exact model, zero-order hold at
 *        the control period): seeded random initial states in S_I (h_I >= 0) and aggressive
 *        pilot inputs; the plant is integrated with fine RK4 substeps and h is checked at every
 *        substep. Fails on any violation (h < 0) and prints the figures.
 *
 * Usage: test_invariance quad|pendulum certified|paper [runs] [seed]
 * The run count can be lowered with the environment variable IMCBF_INVARIANCE_RUNS (used by
 * the sanitizer build, which is about ten times slower).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "closedloop.h"

static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];

typedef struct {
    unsigned long runs;
    unsigned long rejected_initial;
    unsigned long violations;
    unsigned long violating_runs;
    unsigned long errors;
    double min_h;
    double min_lambda;
    unsigned long status_count[IMCBF_STATUS_COUNT];
} summary_t;

static int run_quad(imcbf_mode_t mode, unsigned long runs, uint64_t seed, summary_t *s)
{
    imcbf_config_t cfg;
    imcbf_filter_t f;
    uint64_t rng = seed * 2654435761ULL + 1ULL;
    imcbf_exact_model_config(&cfg);
    cfg.settings.mode = mode;
    if (mode == IMCBF_MODE_PAPER) {
        /* The paper's configuration: explicit Euler, 100 x 30 ms, regulation (19). The paper mode has no
         * sampled-data guarantee; it stays inside the fence only with an integration margin that
         * covers Euler's error. Measured on this campaign (seed 1, 3,000 runs) with the default
         * backup (kv = 8, k_att = 18, tilt beyond tilt_max while braking a climb): margin 0.3 m ->
         * 1 violating run (worst h = -0.12 m); 0.5 m -> 3 runs (-0.17 m); 0.8 m -> none (min h
         * 0.17 m). (With the earlier kv = 4, k_att = 12 backup 0.3 m sufficed on 10,000 runs.)
         * That is the sampling and integration effect the certified mode removes.
         * IMCBF_PAPER_MARGIN overrides 0.8. */
        const char *margin = getenv("IMCBF_PAPER_MARGIN");
        cfg.settings.integrator = IMCBF_INTEGRATOR_EULER;
        cfg.backup.slide_decel = (imcbf_real_t)0.0; /* the paper's backup (see IMCBF_MODE_PAPER) */
        cfg.settings.regulation = IMCBF_REGULATION_EXP_VPERP; /* (19) with beta = 2 1/s */
        cfg.settings.beta = (imcbf_real_t)2.0;
        cfg.settings.steps = 100U;
        cfg.settings.fine_steps = 0U;
        cfg.settings.step_dt = (imcbf_real_t)0.03;
        cfg.settings.integration_margin = (imcbf_real_t)((margin != NULL) ? atof(margin) : 0.8);
    }
    /* A small fence so that the walls are always within reach. */
    if (cl_envelope_fence(&cfg.fence) != IMCBF_OK ||
        imcbf_filter_init(&f, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK) {
        fprintf(stderr, "configuration rejected\n");
        return 2;
    }
    while (s->runs < runs) {
        imcbf_quad_state_t x0;
        imcbf_real_t hI = 0;
        cl_pilot_t pilot;
        cl_result_t res;
        /* the envelope: anywhere in the box, tilt <= 60 deg, speed <= 30 m/s, rates <= 10 rad/s */
        cl_sample_state(&rng, &x0);
        if (imcbf_filter_evaluate(&f, &x0, &hI, NULL) != IMCBF_OK || hI < (imcbf_real_t)0.0) {
            s->rejected_initial++;
            continue;
        }
        memset(&pilot, 0, sizeof pilot);
        pilot.kind = CL_PILOT_RANDOM;
        pilot.rng = rng ^ 0x9E3779B97F4A7C15ULL;
        (void)imcbf_filter_reset(&f);
        cl_run(&f, &x0, &pilot, 1.5, NULL, NULL, &res);
        (void)cl_uniform(&rng);
        s->runs++;
        s->violations += res.violations;
        s->violating_runs += (res.violations > 0U) ? 1UL : 0UL;
        s->errors += res.errors;
        if (res.min_h < s->min_h) s->min_h = res.min_h;
        if (res.min_lambda < s->min_lambda) s->min_lambda = res.min_lambda;
        for (int k = 0; k < (int)IMCBF_STATUS_COUNT; k++) s->status_count[k] += res.status_count[k];
        if (res.violations > 0U && s->violating_runs <= 3UL) {
            fprintf(stderr, "violation: run %lu min_h %.4f x0 p=(%.3f %.3f %.3f) v=(%.3f %.3f %.3f)\n", s->runs,
                    res.min_h, (double)x0.p[0], (double)x0.p[1], (double)x0.p[2], (double)x0.v[0], (double)x0.v[1],
                    (double)x0.v[2]);
        }
    }
    return 0;
}

static int run_pendulum(imcbf_mode_t mode, unsigned long runs, uint64_t seed, summary_t *s)
{
    imcbf_pendulum_params_t p;
    imcbf_generic_model_t m;
    imcbf_settings_t set;
    imcbf_generic_filter_t f;
    uint64_t rng = seed * 2654435761ULL + 3ULL;
    imcbf_pendulum_default_params(&p);
    imcbf_generic_default_settings(&set);
    set.mode = mode;
    if (imcbf_pendulum_model(&m, &p) != IMCBF_OK ||
        imcbf_generic_init(&f, &m, &set, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK) {
        fprintf(stderr, "configuration rejected\n");
        return 2;
    }
    const double dt = (double)set.control_period;
    const unsigned n_steps = (unsigned)(3.0 / dt + 0.5);
    while (s->runs < runs) {
        imcbf_real_t x[2] = {(imcbf_real_t)(2.0 * cl_uniform(&rng) - 1.0), (imcbf_real_t)(2.8 * cl_uniform(&rng) - 1.4)};
        imcbf_real_t hI = 0;
        if (imcbf_generic_evaluate(&f, x, &hI, NULL) != IMCBF_OK || hI < (imcbf_real_t)0.0) {
            s->rejected_initial++;
            continue;
        }
        imcbf_generic_filter_t g = f; /* fresh copy: no plan, lambda 0 */
        double run_min = 1e30;
        unsigned long run_viol = 0;
        imcbf_real_t ud[1] = {0};
        unsigned hold = 0;
        for (unsigned k = 0; k < n_steps; k++) {
            imcbf_real_t uo[1];
            imcbf_diagnostics_t d;
            if (hold == 0U) {
                const double r = cl_uniform(&rng);
                ud[0] = (imcbf_real_t)((r < 0.3) ? 4.0 : ((r < 0.6) ? -4.0 : (r < 0.8 ? 2.0 : 8.0 * r - 4.0)));
                hold = 5U + (unsigned)(cl_uniform(&rng) * 60.0);
            }
            hold--;
            if (imcbf_generic_step(&g, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), &d) != IMCBF_OK) s->errors++;
            if ((uint32_t)d.status < (uint32_t)IMCBF_STATUS_COUNT) s->status_count[d.status]++;
            if (k > 0U && (double)d.lambda < s->min_lambda) s->min_lambda = (double)d.lambda;
            for (int sub = 0; sub < 10; sub++) {
                (void)imcbf_generic_integrate(&m, IMCBF_INTEGRATOR_RK4, x, uo, (imcbf_real_t)(dt / 10.0), x);
                const double h = (double)fmin(1.0 - (double)(x[0] * x[0]), 2.0 - (double)(x[1] * x[1]));
                if (h < run_min) run_min = h;
                if (h < 0.0) run_viol++;
            }
        }
        s->runs++;
        s->violations += run_viol;
        s->violating_runs += (run_viol > 0U) ? 1UL : 0UL;
        if (run_min < s->min_h) s->min_h = run_min;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_invariance quad|pendulum certified|paper [runs] [seed]\n");
        return 2;
    }
    const int quad = strcmp(argv[1], "quad") == 0;
    if (!quad && strcmp(argv[1], "pendulum") != 0) {
        fprintf(stderr, "unknown model '%s'\n", argv[1]);
        return 2;
    }
    imcbf_mode_t mode;
    if (strcmp(argv[2], "certified") == 0) {
        mode = IMCBF_MODE_CERTIFIED;
    } else if (strcmp(argv[2], "paper") == 0) {
        mode = IMCBF_MODE_PAPER;
    } else {
        fprintf(stderr, "unknown mode '%s'\n", argv[2]);
        return 2;
    }
    unsigned long runs = (argc > 3) ? strtoul(argv[3], NULL, 10) : 10000UL;
    const char *env = getenv("IMCBF_INVARIANCE_RUNS");
    if (env != NULL && strtoul(env, NULL, 10) > 0UL) runs = strtoul(env, NULL, 10);
    const uint64_t seed = (argc > 4) ? (uint64_t)strtoull(argv[4], NULL, 10) : 1ULL;
    summary_t s;
    memset(&s, 0, sizeof s);
    s.min_h = 1e30;
    s.min_lambda = 1.0;
    const int rc = quad ? run_quad(mode, runs, seed, &s) : run_pendulum(mode, runs, seed, &s);
    if (rc != 0) return rc;
    printf("invariance %s %s: runs %lu (seed %llu), initial states outside S_I rejected %lu, violations %lu "
           "(in %lu runs), min h %.4f, min lambda %.4f, step errors %lu\n",
           argv[1], argv[2], s.runs, (unsigned long long)seed, s.rejected_initial, s.violations, s.violating_runs,
           s.min_h, s.min_lambda, s.errors);
    printf("status counts: passive %lu, blended %lu, backup %lu, rejected-backup %lu, rejected-hold %lu\n",
           s.status_count[0], s.status_count[1], s.status_count[2], s.status_count[3], s.status_count[4]);
    /* The test must exercise the filter, not only fly far from the fence: it must blend and
     * come close to (or reach) full backup. */
    const int exercised = s.status_count[IMCBF_STATUS_BLENDED] > 0UL &&
                          (s.status_count[IMCBF_STATUS_BACKUP] > 0UL || s.min_lambda < 0.1);
    if (!exercised) {
        fprintf(stderr, "the campaign never blended or backed up: it tests nothing\n");
        return 1;
    }
    return (s.violations == 0UL && s.errors == 0UL && s.runs == runs) ? 0 : 1;
}
