/**
 * @file eva_filter.c
 * @brief Frama-C Eva entry points for the quadrotor filter: configuration defaults,
 *        validation and init, then imcbf_filter_step, _evaluate, _predict and _reset over the
 *        documented state domain and any finite pilot input, for every mode, integrator and
 *        fence form (each case analysed on its own by a split), plus the misuse paths.
 *
 * Analysed only by proofs/eva/run_eva.sh; not part of any build.
 */
#include <stdint.h>
#include <string.h>
#include "__fc_builtin.h"
#include "imcbf/imcbf_filter.h"

static imcbf_real_t plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS)];
static imcbf_quad_state_t traj[IMCBF_MAX_STEPS + 1U];
static imcbf_filter_t filter;

static imcbf_real_t any_in(imcbf_real_t lo, imcbf_real_t hi)
{
    return Frama_C_double_interval(lo, hi);
}

/** The state domain D of the default model around the default fence: every component in its
 *  box (|q_i| <= 1.1, so |q| covers [0, 2.2], out-of-domain norms included). */
static void domain_state(imcbf_quad_state_t *x)
{
    uint32_t i;
    for (i = 0U; i < 3U; i++) {
        x->p[i] = any_in(IMCBF_REAL(-60.0), IMCBF_REAL(110.0));
        x->v[i] = any_in(IMCBF_REAL(-60.0), IMCBF_REAL(60.0));
        x->w[i] = any_in(IMCBF_REAL(-40.0), IMCBF_REAL(40.0));
    }
    for (i = 0U; i < 4U; i++) {
        x->q[i] = any_in(IMCBF_REAL(-1.1), IMCBF_REAL(1.1));
    }
}

/** Any pilot input within +-1e6 (out of U included: it is clamped). */
static void any_input(imcbf_quad_input_t *u)
{
    u->throttle = any_in(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
    u->rate[0] = any_in(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
    u->rate[1] = any_in(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
    u->rate[2] = any_in(IMCBF_REAL(-1.0e6), IMCBF_REAL(1.0e6));
}

/** Case c: bit 0 mode (certified, paper), c / 2 integrator (LAG_EXACT, RK4, EULER),
 *  c >= 6: the paper box fence (6) or a fence with a keep-out cylinder (7), LAG_EXACT. */
static imcbf_error_t configure(imcbf_config_t *cfg, int c)
{
    imcbf_error_t err = IMCBF_OK;
    imcbf_default_config(cfg);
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
        domain_state(&x);
        any_input(&pilot);
        (void)imcbf_filter_step(&filter, &x, &pilot, &out, &diag);
        /* a second step from another state: the certified plan / lambda_next path */
        domain_state(&x);
        (void)imcbf_filter_step(&filter, &x, &pilot, &out, &diag);
        (void)imcbf_filter_evaluate(&filter, &x, &h, &diag);
        (void)imcbf_filter_predict(&filter, &x, traj, (uint32_t)Frama_C_interval(0, (int)(IMCBF_MAX_STEPS + 1U)));
        (void)imcbf_filter_reset(&filter);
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
    imcbf_default_config(&cfg);
    imcbf_default_config(NULL);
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
