/**
 * @file imcbf_demo.c
 * @brief Closed-loop demo of the paper's test cases on the library's own model.
 *
 * Usage: imcbf_demo [--csv-dir DIR] [--mode certified|paper] [--integrator euler|rk4|lag-exact] [--steps N] [--dt S] [--beta B]
 * Runs paper-horizontal (107+ km/h toward a wall, pilot keeps pushing), horizontal-150 and
 * paper-freefall (radio loss at 70 m, barrier 0.5 m above ground), prints a summary table,
 * and writes one CSV per scenario for tools/plot_demo.py. Exit code 0 if no scenario crossed
 * the fence, 1 if one did, 2 on bad usage.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "closedloop.h"

typedef struct {
    FILE *csv;
    int face_axis;      /* axis of the face the scenario flies at */
    double face_pos;    /* its coordinate, m */
    double brake_start; /* distance to that face when lambda first drops below 0.99, m */
    int braking;
} log_ctx_t;

static void logger(void *ctx, const cl_record_t *r)
{
    log_ctx_t *lc = (log_ctx_t *)ctx;
    if (lc->csv != NULL) {
        fprintf(lc->csv, "%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d\n", r->t,
                (double)r->x.p[0], (double)r->x.p[1], (double)r->x.p[2], (double)r->x.v[0], (double)r->x.v[1],
                (double)r->x.v[2], (double)r->pilot.throttle, (double)r->applied.throttle, (double)r->pilot.rate[1],
                (double)r->applied.rate[1], (double)r->diag.lambda, (double)r->diag.h_implicit, (int)r->diag.status);
    }
    if (!lc->braking && r->diag.lambda < (imcbf_real_t)0.99 && r->t > 0.01) {
        lc->braking = 1;
        lc->brake_start = fabs(lc->face_pos - (double)r->x.p[lc->face_axis]);
    }
}

typedef struct {
    const char *name;
    double x0[3];
    double v_target[3];
    cl_pilot_kind_t pilot;
    double duration;
    int face_axis;
    double face_pos;
} scenario_t;

int main(int argc, char **argv)
{
    const char *csv_dir = NULL;
    imcbf_mode_t mode = IMCBF_MODE_CERTIFIED;
    long steps = 0;
    double step_dt = 0.0;
    double beta = 0.0;
    long integrator = -1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--csv-dir") == 0 && i + 1 < argc) {
            csv_dir = argv[++i];
        } else if (strcmp(argv[i], "--beta") == 0 && i + 1 < argc) {
            beta = strtod(argv[++i], NULL);
        } else if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
            steps = strtol(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--dt") == 0 && i + 1 < argc) {
            step_dt = strtod(argv[++i], NULL);
        } else if (strcmp(argv[i], "--integrator") == 0 && i + 1 < argc) {
            const char *m = argv[++i];
            integrator = strcmp(m, "euler") == 0 ? 0 : (strcmp(m, "rk4") == 0 ? 1 : (strcmp(m, "lag-exact") == 0 ? 2 : -2));
            if (integrator == -2) {
                fprintf(stderr, "imcbf_demo: unknown integrator '%s' (euler|rk4|lag-exact)\n", m);
                return 2;
            }
        } else if (strcmp(argv[i], "--mode") == 0 && i + 1 < argc) {
            const char *m = argv[++i];
            if (strcmp(m, "certified") == 0) {
                mode = IMCBF_MODE_CERTIFIED;
            } else if (strcmp(m, "paper") == 0) {
                mode = IMCBF_MODE_PAPER;
            } else {
                fprintf(stderr, "imcbf_demo: unknown mode '%s' (certified|paper)\n", m);
                return 2;
            }
        } else {
            fprintf(stderr, "usage: imcbf_demo [--csv-dir DIR] [--mode certified|paper] [--integrator euler|rk4|lag-exact] [--steps N] [--dt S] [--beta B]\n");
            return 2;
        }
    }
    /* Fence: x in [-250, 120] m (the wall at +120 m), y in [-50, 50] m, z in [0.5, 150] m. */
    const scenario_t sc[] = {
        {"paper-horizontal", {-200.0, 0.0, 20.0}, {32.0, 0.0, 0.0}, CL_PILOT_VELOCITY, 16.0, 0, 120.0},
        {"horizontal-150", {-240.0, 0.0, 20.0}, {44.0, 0.0, 0.0}, CL_PILOT_VELOCITY, 16.0, 0, 120.0},
        {"paper-freefall", {0.0, 0.0, 70.0}, {0.0, 0.0, 0.0}, CL_PILOT_NEUTRAL, 10.0, 2, 0.5},
    };
    static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
    int crossed = 0;
    printf("imcbf closed-loop demo on the library's own model (mode %s, %s precision)\n",
           mode == IMCBF_MODE_CERTIFIED ? "certified" : "paper", sizeof(imcbf_real_t) == 8 ? "double" : "single");
    printf("%-18s %10s %12s %10s %10s %10s %12s\n", "scenario", "top km/h", "closest m", "min lambda", "violations",
           "brake@ m", "final h m");
    for (size_t s = 0; s < sizeof sc / sizeof sc[0]; s++) {
        imcbf_config_t cfg;
        imcbf_filter_t filter;
        imcbf_quad_state_t x0;
        cl_pilot_t pilot;
        cl_result_t res;
        log_ctx_t lc = {NULL, sc[s].face_axis, sc[s].face_pos, -1.0, 0};
        const imcbf_real_t lo[3] = {-250, -50, (imcbf_real_t)0.5};
        const imcbf_real_t hi[3] = {120, 50, 150};
        imcbf_default_config(&cfg);
        cfg.settings.mode = mode;
        if (steps > 0) cfg.settings.steps = (uint32_t)steps;
        if (step_dt > 0.0) cfg.settings.step_dt = (imcbf_real_t)step_dt;
        if (integrator >= 0) cfg.settings.integrator = (imcbf_integrator_t)integrator;
        if (beta > 0.0) cfg.settings.beta = (imcbf_real_t)beta;
        if (imcbf_fence_set_box(&cfg.fence, lo, hi) != IMCBF_OK ||
            imcbf_filter_init(&filter, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) != IMCBF_OK) {
            fprintf(stderr, "imcbf_demo: configuration rejected\n");
            return 2;
        }
        cl_level_state(&x0, sc[s].x0[0], sc[s].x0[1], sc[s].x0[2]);
        memset(&pilot, 0, sizeof pilot);
        pilot.kind = sc[s].pilot;
        pilot.tilt_max = (imcbf_real_t)1.2;
        for (int i = 0; i < 3; i++) pilot.v_target[i] = (imcbf_real_t)sc[s].v_target[i];
        if (csv_dir != NULL) {
            char path[512];
            snprintf(path, sizeof path, "%s/%s.csv", csv_dir, sc[s].name);
            lc.csv = fopen(path, "w");
            if (lc.csv == NULL) {
                fprintf(stderr, "imcbf_demo: cannot write %s\n", path);
                return 2;
            }
            fprintf(lc.csv, "t,px,py,pz,vx,vy,vz,thr_pilot,thr_out,pitch_pilot,pitch_out,lambda,h_implicit,status\n");
        }
        cl_run(&filter, &x0, &pilot, sc[s].duration, logger, &lc, &res);
        if (lc.csv != NULL) fclose(lc.csv);
        printf("%-18s %10.1f %12.3f %10.3f %10u %10.1f %12.3f\n", sc[s].name, res.top_speed * 3.6, res.min_h,
               res.min_lambda, res.violations, lc.brake_start, res.final_h);
        if (res.violations > 0U) crossed = 1;
    }
    printf("closest = min of h over the run (m above the nearest face); brake@ = distance to the face when lambda first < 0.99\n");
    return crossed;
}
