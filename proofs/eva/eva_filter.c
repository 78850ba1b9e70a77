/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file eva_filter.c
 * @brief Frama-C Eva entry points for the quadrotor filter: configuration defaults,
 *        validation and init, then a loop of imcbf_filter_step over the documented state
 *        domain and any pilot input, either possibly holding any non-finite bit pattern, then
 *        _evaluate, _predict and _reset, for every mode, integrator and fence form (each case
 *        analysed on its own by a split), plus the misuse paths.
 *
 * Analysed only by proofs/eva/run_eva.sh; not part of any build.
 */
#include <stdint.h>
#include <string.h>
#include "__fc_builtin.h"
#include "eva_nondet.h"
#include "imcbf/imcbf_filter.h"
#include "imcbf/imcbf_latency.h"
#include "imcbf/imcbf_monitor.h"

static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
static imcbf_quad_state_t traj[IMCBF_MAX_STEPS + 1U];
static imcbf_filter_t filter;

/** Steps of the loop in eva_filter: more than a plan segment's control periods (12 with the
 *  default settings: step_dt 0.03 s, control period 0.0025 s), so that a stored plan is
 *  followed past its first segment. */
#ifndef EVA_STEPS
#define EVA_STEPS 16
#endif

/** The state domain D of the default model around the default fence: every component in its
 *  box (|q_i| <= 1.1, so |q| covers [0, 2.2], out-of-domain norms included). */
static void domain_state(imcbf_quad_state_t *x)
{
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        x->p[i] = eva_real_interval(IMCBF_REAL(-60.0), IMCBF_REAL(110.0));
        x->v[i] = eva_real_interval(IMCBF_REAL(-60.0), IMCBF_REAL(60.0));
        x->w[i] = eva_real_interval(IMCBF_REAL(-40.0), IMCBF_REAL(40.0));
    }
    for (i = 0U; i < 4U; i++) {
        x->q[i] = eva_real_interval(IMCBF_REAL(-1.1), IMCBF_REAL(1.1));
    }
}

/** The box of domain_state, each component possibly replaced by any non-finite bit pattern. */
static void any_state(imcbf_quad_state_t *x)
{
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        eva_any_real(&x->p[i], IMCBF_REAL(-60.0), IMCBF_REAL(110.0));
        eva_any_real(&x->v[i], IMCBF_REAL(-60.0), IMCBF_REAL(60.0));
        eva_any_real(&x->w[i], IMCBF_REAL(-40.0), IMCBF_REAL(40.0));
    }
    for (i = 0U; i < 4U; i++) {
        eva_any_real(&x->q[i], IMCBF_REAL(-1.1), IMCBF_REAL(1.1));
    }
}

/** Any pilot input within +-1e6 (out of U included: it is clamped), each component possibly
 *  any non-finite bit pattern. */
static void any_input(imcbf_quad_input_t *u)
{
    eva_any_real(&u->throttle, IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
    eva_any_real(&u->rate[0], IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
    eva_any_real(&u->rate[1], IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
    eva_any_real(&u->rate[2], IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
}

/** Case c: bit 0 mode (certified, paper), c / 2 integrator (LAG_EXACT, RK4, EULER),
 *  c >= 6: the paper box fence (6) or a fence with a keep-out cylinder (7), LAG_EXACT. */
static imcbf_error_t configure(imcbf_config_t *cfg, int c)
{
    imcbf_error_t err = IMCBF_OK;
    imcbf_exact_model_config(cfg);
    cfg->settings.mode = ((c % 2) == 0) ? IMCBF_MODE_CERTIFIED : IMCBF_MODE_PAPER;
    if (c < 2) {
        cfg->settings.integrator = IMCBF_INTEGRATOR_LAG_EXACT;
    } else if (c < 4) {
        cfg->settings.integrator = IMCBF_INTEGRATOR_RK4;
    } else if (c < 6) {
        cfg->settings.integrator = IMCBF_INTEGRATOR_EULER;
    } else if (c == 6) {
        const imcbf_real_t centre[3] = {IMCBF_REAL(0.0), IMCBF_REAL(0.0), IMCBF_REAL(50.0)};
        const imcbf_real_t half[3] = {IMCBF_REAL(50.0), IMCBF_REAL(50.0), IMCBF_REAL(49.5)};
        err = imcbf_fence_set_paper_box(&cfg->fence, centre, half);
        cfg->settings.regulation = IMCBF_REGULATION_EXP;
    } else {
        const imcbf_real_t axis[2] = {IMCBF_REAL(10.0), IMCBF_REAL(-5.0)};
        err = imcbf_fence_add_cylinder(&cfg->fence, axis, IMCBF_REAL(2.0));
    }
    return err;
}

void eva_filter(void)
{
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot;
    imcbf_quad_input_t out;
    imcbf_diagnostics_t diag;
    imcbf_real_t h;
#ifdef EVA_ONE_CASE
    int c = 0; /* run_eva.sh --broken: one case is enough to show the gate closes */
#else
    int c = Frama_C_interval(0, 7);
#endif
    /*@ split c; */
    if ((configure(&cfg, c) == IMCBF_OK) &&
        (imcbf_filter_init(&filter, &cfg, plan, (uint32_t)(sizeof plan / sizeof plan[0])) == IMCBF_OK)) {
        int k;
        /* steps from any state and pilot input, finite or not: the certified plan, lambda_next,
         * a plan followed over several segments, rejections of either argument */
        for (k = 0; k < EVA_STEPS; k++) {
            any_state(&x);
            any_input(&pilot);
            (void)imcbf_filter_step(&filter, &x, &pilot, &out, &diag);
        }
        any_state(&x);
        (void)imcbf_filter_evaluate(&filter, &x, &h, &diag);
        domain_state(&x);
        (void)imcbf_filter_predict(&filter, &x, traj, (uint32_t)Frama_C_interval(0, (int)(IMCBF_MAX_STEPS + 1U)));
        (void)imcbf_filter_reset(&filter);
        /* run_eva.sh checks that every case gets here (its configuration and init pass) */
        Frama_C_show_each_case_reached(c);
    }
}

/** Misuse: NULL arguments, an uninitialised instance, a too short plan buffer. */
void eva_filter_misuse(void)
{
    static imcbf_filter_t blank;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot;
    imcbf_quad_input_t out;
    imcbf_diagnostics_t diag;
    imcbf_real_t h;
    imcbf_exact_model_config(&cfg);
    imcbf_exact_model_config(NULL);
    domain_state(&x);
    any_input(&pilot);
    (void)imcbf_validate_config(NULL, NULL);
    (void)imcbf_filter_init(NULL, &cfg, plan, 8U);
    /* every length shorter than the default configuration needs: init fails, blank stays blank */
    (void)imcbf_filter_init(&blank, &cfg, plan,
                            (uint32_t)Frama_C_interval(0, (int)IMCBF_PLAN_BUFFER_LEN(cfg.settings.steps,
                                                                                     IMCBF_QUAD_INPUTS) - 1));
    (void)imcbf_filter_step(&blank, &x, &pilot, &out, &diag);
    (void)imcbf_filter_step(NULL, &x, &pilot, &out, NULL);
    (void)imcbf_filter_step(&blank, NULL, &pilot, NULL, &diag);
    (void)imcbf_filter_evaluate(&blank, &x, &h, &diag);
    (void)imcbf_filter_evaluate(NULL, &x, &h, NULL);
    (void)imcbf_filter_predict(&blank, &x, traj, 4U);
    (void)imcbf_filter_predict(NULL, &x, traj, 4U);
    (void)imcbf_filter_reset(&blank);
    (void)imcbf_filter_reset(NULL);
}

/** Any input in U of the default model (the inputs sent are the filter's outputs, in U; the
 *  predictor integrates them as given). */
static void any_input_in_U(const imcbf_quad_model_t *m, imcbf_quad_input_t *u)
{
    u->throttle = eva_real_interval(m->throttle_min, m->throttle_max);
    u->rate[0] = eva_real_interval(-m->rate_max[0], m->rate_max[0]);
    u->rate[1] = eva_real_interval(-m->rate_max[1], m->rate_max[1]);
    u->rate[2] = eva_real_interval(-m->rate_max[2], m->rate_max[2]);
}

/** A history and a delay of eva_latency's predictions over a delay: the delays, the number of
 *  inputs pushed, their spacing and the time of the prediction after the last push, us. */
typedef struct {
    imcbf_real_t nav_delay_s;
    imcbf_real_t actuation_delay_s;
    uint32_t pushes;
    uint32_t spacing_us;
    uint32_t now_after_last_us;
} eva_delay_case_t;

/** Most inputs a case of eva_latency pushes (more than IMCBF_LATENCY_CAPACITY: the ring wraps). */
#define EVA_LATENCY_MAX_PUSHES 70U

/** Case c (2..7) of eva_latency: the state measured now (each component a value of the box of
 *  domain_state or any non-finite bit pattern: a rejected state is replaced by the fallback
 *  state and integrated all the same), a history of inputs in U pushed over the window (the
 *  clock wrapping in it), and the prediction over the delay. */
static void latency_over_delay(imcbf_latency_t *lat, const imcbf_quad_model_t *model, int c)
{
    static const eva_delay_case_t cases[6] = {
        /* 2: the default delays (25 ms), an input every control period (2.5 ms), the prediction
         *    one period after the last push: 10 inputs of one RK4 sub-step each */
        {IMCBF_LATENCY_DEFAULT_NAV_DELAY_S, IMCBF_LATENCY_DEFAULT_ACTUATION_DELAY_S, 11U, 2500U, 2500U},
        /* 3: the default delays, one input held over the whole window (10 sub-steps) */
        {IMCBF_LATENCY_DEFAULT_NAV_DELAY_S, IMCBF_LATENCY_DEFAULT_ACTUATION_DELAY_S, 1U, 2500U, 25000U},
        /* 4: the longest delay accepted, 60 + 40 ms = IMCBF_LATENCY_MAX_DELAY_S, an input every 2.5 ms */
        {IMCBF_REAL(0.06), IMCBF_REAL(0.04), 41U, 2500U, 2500U},
        /* 5: the longest delay, one input held over it (40 sub-steps, the most of one hold) */
        {IMCBF_REAL(0.06), IMCBF_REAL(0.04), 1U, 2500U, 100000U},
        /* 6: 18.3 + 7.1 ms, an input every 3.7 ms (spans of two shorter sub-steps) and the window
         *    starting inside the oldest input's span */
        {IMCBF_REAL(0.0183), IMCBF_REAL(0.0071), 8U, 3700U, 1000U},
        /* 7: the default delays, an input every 1 ms, 70 of them: the ring full and wrapped, most
         *    entries older than the window */
        {IMCBF_LATENCY_DEFAULT_NAV_DELAY_S, IMCBF_LATENCY_DEFAULT_ACTUATION_DELAY_S, EVA_LATENCY_MAX_PUSHES, 1000U, 1000U},
    };
    const eva_delay_case_t *dc = &cases[c - 2];
    imcbf_quad_state_t x;
    imcbf_quad_state_t x_out;
    imcbf_quad_input_t u;
    const uint32_t t0 = 0xFFFFF000U;
    uint32_t k;
    if (imcbf_latency_init(lat, dc->nav_delay_s, dc->actuation_delay_s) == IMCBF_OK) {
        /*@ loop unroll EVA_LATENCY_MAX_PUSHES; */
        for (k = 0U; k < dc->pushes; k++) {
            any_input_in_U(model, &u);
            (void)imcbf_latency_push(lat, t0 + (k * dc->spacing_us), &u);
        }
        any_state(&x);
        const uint32_t t_now = t0 + ((dc->pushes - 1U) * dc->spacing_us) + dc->now_after_last_us;
        if (imcbf_latency_predict(lat, model, &x, t_now, &x_out) == IMCBF_OK) {
            /* run_eva.sh checks that every case gets here: its history covers the window and
             * the prediction over the delay can succeed */
            Frama_C_show_each_case_reached(c);
        }
    }
}

/** The latency predictor: validation and init of the delays, pushes of any input in U (the clock
 *  wrapping in the window), predictions before any push, over a window the history does
 *  not cover, with no delay from any state (non-finite bit patterns included), and over a
 *  delay (cases 2 to 7, latency_over_delay). */
void eva_latency(void)
{
    static imcbf_latency_t lat;
    imcbf_quad_model_t model;
    imcbf_quad_state_t x;
    imcbf_quad_state_t x_out;
    imcbf_quad_input_t u;
    /* one clock value: Eva does not relate t_now - t_push to the two times (non-relational) */
    uint32_t t = 0xFFFFF000U;
    imcbf_quad_default_model(&model);
    domain_state(&x);
    any_input_in_U(&model, &u);
    (void)imcbf_latency_predict(&lat, &model, &x, t, &x_out); /* not initialised */
    if (imcbf_latency_init_default(&lat) == IMCBF_OK) {
        (void)imcbf_latency_predict(&lat, &model, &x, t, &x_out); /* empty history */
        (void)imcbf_latency_push(&lat, t, &u);
        (void)imcbf_latency_push(&lat, t, &u); /* not after the previous push */
        domain_state(&x);
        /* a window (25 ms) that the one input does not cover */
        (void)imcbf_latency_predict(&lat, &model, &x, t + (uint32_t)Frama_C_unsigned_int_interval(0U, 24000U), &x_out);
        Frama_C_show_each_case_reached(0);
    }
    /* no delay: x_out = x_meas (admitted) or the fallback state */
    if (imcbf_latency_init(&lat, IMCBF_REAL(0.0), IMCBF_REAL(0.0)) == IMCBF_OK) {
        any_state(&x);
        (void)imcbf_latency_push(&lat, t, &u);
        (void)imcbf_latency_predict(&lat, &model, &x, t, &x_out);
        Frama_C_show_each_case_reached(1);
    }
    {
        int c = Frama_C_interval(2, 7);
        /*@ split c; */
        latency_over_delay(&lat, &model, c);
    }
    /* refused delays: negative, too long (any valid pair is not analysed: Eva does not relate
     * the validation's verdict to the values, and would see a negative sum converted) */
    (void)imcbf_latency_init(&lat, eva_real_interval(IMCBF_REAL(-1.0e6), IMCBF_REAL(-1.0e-9)), IMCBF_REAL(0.0));
    (void)imcbf_latency_init(&lat, IMCBF_REAL(0.0), eva_real_interval(IMCBF_REAL(1.0e3), IMCBF_REAL(1.0e6)));
    (void)imcbf_latency_push(NULL, t, &u);
    (void)imcbf_latency_predict(NULL, &model, &x, t, &x_out);
}

/** The model monitor: default configuration, updates over the state domain with any applied
 *  input within +-1e6, measured latencies of any finite value. */
void eva_monitor(void)
{
    static imcbf_monitor_t mon;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t u;
    int k;
    imcbf_exact_model_config(&cfg);
    domain_state(&x);
    u.throttle = IMCBF_REAL(0.5);
    u.rate[0] = IMCBF_REAL(0.0);
    u.rate[1] = IMCBF_REAL(0.0);
    u.rate[2] = IMCBF_REAL(0.0);
    (void)imcbf_monitor_update(&mon, &x, &u); /* not initialised */
    if (imcbf_monitor_init(&mon, &cfg) == IMCBF_OK) {
        for (k = 0; k < EVA_STEPS; k++) {
            domain_state(&x);
            u.throttle = eva_real_interval(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
            u.rate[0] = eva_real_interval(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
            u.rate[1] = eva_real_interval(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
            u.rate[2] = eva_real_interval(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
            (void)imcbf_monitor_update(&mon, &x, &u);
            (void)imcbf_monitor_latency(&mon, eva_real_interval(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6)));
        }
        Frama_C_show_each_case_reached(0);
    }
    (void)imcbf_robust_margin(&cfg, eva_real_interval(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e7)));
    (void)imcbf_monitor_update(NULL, &x, &u);
    (void)imcbf_monitor_latency(NULL, IMCBF_REAL(0.0));
}
