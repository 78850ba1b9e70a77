/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_engine.c
 * @brief The step shared by every model (lib/imcbf_engine.c): the quadrotor filter and the
 *        generic engine (here with the pendulum) are held to one unhappy-path contract. Each
 *        case runs on both and its observable outcome (return value, status, diag.error, which
 *        output was written, h_I, the clamp flag) must be the expected one for both.
 */
#include "test_util.h"
#include "imcbf_model_ops.h"

/** The unhappy (and one happy) paths of a step. */
typedef enum {
    CASE_OK = 0,           /* nominal state, pilot input inside U */
    CASE_NULL_FILTER,      /* filter NULL */
    CASE_UNINITIALISED,    /* an instance that never passed init */
    CASE_NULL_STATE,       /* state NULL */
    CASE_NULL_PILOT,       /* pilot input NULL */
    CASE_NAN_STATE,        /* a NaN in the state */
    CASE_INF_STATE,        /* an infinity in the state */
    CASE_FAR_STATE,        /* finite, outside the model's domain */
    CASE_NAN_PILOT,        /* a NaN in the pilot input */
    CASE_HUGE_PILOT,       /* finite but far beyond U (1e35): clamped, not rejected */
    CASE_COUNT
} step_case_t;

/** What a case shows from outside. */
typedef struct {
    imcbf_error_t err;
    imcbf_status_t status;
    imcbf_error_t diag_error;
    int out_in_u;       /* the output is finite and inside U */
    int out_is_rest;    /* the output is the rest input (hover / middle of U) */
    int out_is_zero;    /* the output is all zeros */
    int h_invalid;      /* diag.h_implicit and diag.h are the invalid marker */
    uint32_t clamped;   /* diag.pilot_clamped */
} outcome_t;

static const imcbf_real_t invalid_h = (imcbf_real_t)-1.0e30;

/* ------------------------------------------------------------------ quadrotor */

static imcbf_filter_t quad_filter;
static imcbf_real_t quad_plan[TEST_PLAN_LEN];

static void quad_run(step_case_t c, outcome_t *o)
{
    imcbf_config_t cfg;
    imcbf_filter_t blank;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot = {(imcbf_real_t)0.4, {(imcbf_real_t)0.1, (imcbf_real_t)-0.2, (imcbf_real_t)0.0}};
    imcbf_quad_input_t out;
    imcbf_diagnostics_t d;
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&quad_filter, &cfg, quad_plan, TEST_PLAN_LEN), IMCBF_OK);
    memset(&blank, 0, sizeof blank);
    cl_level_state(&x, 0.0, 0.0, 10.0);
    if (c == CASE_NAN_STATE) x.v[1] = (imcbf_real_t)NAN;
    if (c == CASE_INF_STATE) x.w[0] = (imcbf_real_t)INFINITY;
    if (c == CASE_FAR_STATE) x.p[0] = (imcbf_real_t)1.0e6;
    if (c == CASE_NAN_PILOT) pilot.rate[2] = (imcbf_real_t)NAN;
    if (c == CASE_HUGE_PILOT) pilot.rate[0] = (imcbf_real_t)1.0e35;
    memset(&out, 0x5A, sizeof out); /* a pattern no path writes */
    o->err = imcbf_filter_step((c == CASE_NULL_FILTER) ? NULL : ((c == CASE_UNINITIALISED) ? &blank : &quad_filter),
                               (c == CASE_NULL_STATE) ? NULL : &x, (c == CASE_NULL_PILOT) ? NULL : &pilot, &out, &d);
    o->status = d.status;
    o->diag_error = d.error;
    o->out_in_u = input_in_bounds(&cfg.model, &out);
    o->out_is_rest = (out.throttle == quad_filter.hover_throttle) && (out.rate[0] == 0) && (out.rate[1] == 0) &&
                     (out.rate[2] == 0);
    o->out_is_zero = (out.throttle == 0) && (out.rate[0] == 0) && (out.rate[1] == 0) && (out.rate[2] == 0);
    o->h_invalid = (d.h_implicit == invalid_h) && (d.h == invalid_h);
    o->clamped = d.pilot_clamped;
}

/* ------------------------------------------------------------------ generic engine (pendulum) */

static imcbf_generic_filter_t gen_filter;
static imcbf_pendulum_params_t gen_params;
static imcbf_real_t gen_plan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, 1U)];

/* gen_filter: the pendulum model with the generic engine's default settings (m and s as used). */
static void init_default_pendulum(imcbf_generic_model_t *m, imcbf_settings_t *s)
{
    imcbf_pendulum_default_params(&gen_params);
    assert_int_equal(imcbf_pendulum_model(m, &gen_params), IMCBF_OK);
    imcbf_generic_default_settings(s);
    assert_int_equal(imcbf_generic_init(&gen_filter, m, s, gen_plan, (uint32_t)(sizeof gen_plan / sizeof gen_plan[0])),
                     IMCBF_OK);
}

static void generic_run(step_case_t c, outcome_t *o)
{
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_generic_filter_t blank;
    imcbf_real_t x[2] = {(imcbf_real_t)0.1, (imcbf_real_t)0.0};
    imcbf_real_t ud[1] = {(imcbf_real_t)1.0};
    imcbf_real_t uo[1];
    imcbf_diagnostics_t d;
    init_default_pendulum(&m, &s);
    memset(&blank, 0, sizeof blank);
    if (c == CASE_NAN_STATE) x[1] = (imcbf_real_t)NAN;
    if (c == CASE_INF_STATE) x[0] = (imcbf_real_t)INFINITY;
    if (c == CASE_FAR_STATE) x[0] = (imcbf_real_t)1.0e6;
    if (c == CASE_NAN_PILOT) ud[0] = (imcbf_real_t)NAN;
    if (c == CASE_HUGE_PILOT) ud[0] = (imcbf_real_t)1.0e35;
    memset(uo, 0x5A, sizeof uo);
    o->err = imcbf_generic_step((c == CASE_NULL_FILTER) ? NULL : ((c == CASE_UNINITIALISED) ? &blank : &gen_filter),
                                (c == CASE_NULL_STATE) ? NULL : x, (c == CASE_NULL_PILOT) ? NULL : ud, uo, 1U, &d);
    o->status = d.status;
    o->diag_error = d.error;
    o->out_in_u = isfinite((double)uo[0]) && (uo[0] >= m.u_min[0]) && (uo[0] <= m.u_max[0]);
    o->out_is_rest = (uo[0] == (imcbf_real_t)0.5 * (m.u_min[0] + m.u_max[0]));
    o->out_is_zero = (uo[0] == 0);
    o->h_invalid = (d.h_implicit == invalid_h) && (d.h == invalid_h);
    o->clamped = d.pilot_clamped;
}

/* ------------------------------------------------------------------ the contract */

typedef struct {
    imcbf_error_t err;
    imcbf_status_t status; /* IMCBF_STATUS_COUNT: any status of a passed step */
    int out_rest_or_zero;  /* 1: rest input, 2: zeros, 0: any output in U */
    int h_invalid;
    uint32_t clamped;
} expect_t;

static const expect_t contract[CASE_COUNT] = {
    [CASE_OK] = {IMCBF_OK, IMCBF_STATUS_COUNT, 0, 0, 0U},
    [CASE_NULL_FILTER] = {IMCBF_ERR_NULL_POINTER, IMCBF_STATUS_REJECTED_HOLD, 2, 1, 0U},
    [CASE_UNINITIALISED] = {IMCBF_ERR_NOT_INITIALISED, IMCBF_STATUS_REJECTED_HOLD, 2, 1, 0U},
    [CASE_NULL_STATE] = {IMCBF_ERR_NULL_POINTER, IMCBF_STATUS_REJECTED_HOLD, 1, 1, 0U},
    [CASE_NULL_PILOT] = {IMCBF_ERR_NULL_POINTER, IMCBF_STATUS_REJECTED_HOLD, 1, 1, 0U},
    [CASE_NAN_STATE] = {IMCBF_ERR_NONFINITE_STATE, IMCBF_STATUS_REJECTED_HOLD, 0, 1, 0U},
    [CASE_INF_STATE] = {IMCBF_ERR_NONFINITE_STATE, IMCBF_STATUS_REJECTED_HOLD, 0, 1, 0U},
    [CASE_FAR_STATE] = {IMCBF_ERR_STATE_OUT_OF_RANGE, IMCBF_STATUS_REJECTED_HOLD, 0, 1, 0U},
    [CASE_NAN_PILOT] = {IMCBF_ERR_NONFINITE_INPUT, IMCBF_STATUS_REJECTED_BACKUP, 0, 0, 0U},
    [CASE_HUGE_PILOT] = {IMCBF_OK, IMCBF_STATUS_COUNT, 0, 0, 1U},
};

static void check(const char *who, step_case_t c, const outcome_t *o)
{
    const expect_t *e = &contract[c];
    if (o->err != e->err || o->diag_error != o->err || !o->out_in_u ||
        (e->status != IMCBF_STATUS_COUNT && o->status != e->status) ||
        (e->status == IMCBF_STATUS_COUNT && o->status > IMCBF_STATUS_BACKUP) ||
        (e->out_rest_or_zero == 1 && !o->out_is_rest) || (e->out_rest_or_zero == 2 && !o->out_is_zero) ||
        o->h_invalid != e->h_invalid || o->clamped != e->clamped) {
        print_error("%s, case %d: err %d (diag %d) status %d in_U %d rest %d zero %d h_invalid %d clamped %u\n", who,
                    (int)c, (int)o->err, (int)o->diag_error, (int)o->status, o->out_in_u, o->out_is_rest,
                    o->out_is_zero, o->h_invalid, o->clamped);
        fail();
    }
}

static void test_one_contract_for_both_filters(void **state)
{
    (void)state;
    for (int c = 0; c < (int)CASE_COUNT; c++) {
        outcome_t q;
        outcome_t g;
        quad_run((step_case_t)c, &q);
        generic_run((step_case_t)c, &g);
        check("quadrotor", (step_case_t)c, &q);
        check("generic", (step_case_t)c, &g);
    }
}

/* The generic step's output length is part of its contract (the quadrotor's is fixed). */
static void test_generic_output_length(void **state)
{
    (void)state;
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_real_t x[2] = {(imcbf_real_t)0.1, (imcbf_real_t)0.0};
    imcbf_real_t ud[1] = {(imcbf_real_t)1.0};
    imcbf_real_t uo[2] = {(imcbf_real_t)7.0, (imcbf_real_t)7.0};
    imcbf_diagnostics_t d;
    init_default_pendulum(&m, &s);
    assert_int_equal(imcbf_generic_step(&gen_filter, x, ud, uo, 0U, &d), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(d.error, IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_true(uo[0] == (imcbf_real_t)7.0); /* nothing is written beyond the stated length */
    /* an error before admission on an initialised instance: the rest input over n_inputs, zeros
     * over the rest of the stated length */
    uo[0] = uo[1] = (imcbf_real_t)7.0;
    assert_int_equal(imcbf_generic_step(&gen_filter, NULL, ud, uo, 2U, &d), IMCBF_ERR_NULL_POINTER);
    assert_true(uo[0] == (imcbf_real_t)0.5 * (m.u_min[0] + m.u_max[0]) && uo[1] == (imcbf_real_t)0.0);
    uo[1] = (imcbf_real_t)7.0;
    /* an uninitialised instance writes zeros over exactly the stated length */
    imcbf_generic_filter_t blank;
    memset(&blank, 0, sizeof blank);
    assert_int_equal(imcbf_generic_step(&blank, x, ud, uo, 1U, &d), IMCBF_ERR_NOT_INITIALISED);
    assert_true(uo[0] == (imcbf_real_t)0.0 && uo[1] == (imcbf_real_t)7.0);
}

/* Evaluate has the same diagnostics contract for both: error and diag.error agree, h_I invalid on error. */
/* A terminal set h_B that a user model may return: -Inf, or a finite but very negative value. */
static imcbf_real_t backup_set_value;
static imcbf_real_t fixed_backup_set(void *ctx, const imcbf_real_t *x)
{
    (void)ctx;
    (void)x;
    return backup_set_value;
}

static void test_evaluate_diagnostics(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t xq;
    imcbf_diagnostics_t d;
    imcbf_real_t h;
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&quad_filter, &cfg, quad_plan, TEST_PLAN_LEN), IMCBF_OK);
    cl_level_state(&xq, 0.0, 0.0, 10.0);
    assert_int_equal(imcbf_filter_evaluate(&quad_filter, &xq, &h, &d), IMCBF_OK);
    assert_int_equal(d.error, IMCBF_OK);
    assert_true(d.h_implicit == h && h > (imcbf_real_t)0.0);
    xq.v[0] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_filter_evaluate(&quad_filter, &xq, &h, &d), IMCBF_ERR_NONFINITE_STATE);
    assert_int_equal(d.error, IMCBF_ERR_NONFINITE_STATE);
    assert_true(h == invalid_h && d.h_implicit == invalid_h);

    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_real_t x[2] = {(imcbf_real_t)0.1, (imcbf_real_t)0.0};
    init_default_pendulum(&m, &s);
    assert_int_equal(imcbf_generic_evaluate(&gen_filter, x, &h, &d), IMCBF_OK);
    assert_int_equal(d.error, IMCBF_OK);
    assert_true(d.h_implicit == h && h > (imcbf_real_t)0.0);
    assert_true(d.lambda >= (imcbf_real_t)0.0 && d.lambda <= (imcbf_real_t)1.0);
    x[1] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_generic_evaluate(&gen_filter, x, &h, &d), IMCBF_ERR_NONFINITE_STATE);
    assert_int_equal(d.error, IMCBF_ERR_NONFINITE_STATE);
    assert_true(h == invalid_h && d.h_implicit == invalid_h);
    assert_int_equal(imcbf_generic_evaluate(NULL, x, &h, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(d.error, IMCBF_ERR_NULL_POINTER);
    /* a model whose h_B is -Inf: the prediction is not trusted (h_I = -1, limit_hit), never
     * a non-finite h; a finite h_B, however negative, is reported as it is */
    {
        imcbf_generic_model_t mb = m;
        imcbf_real_t xb[2] = {(imcbf_real_t)0.1, (imcbf_real_t)0.0};
        mb.backup_set = fixed_backup_set;
        backup_set_value = (imcbf_real_t)-INFINITY;
        assert_int_equal(imcbf_generic_init(&gen_filter, &mb, &s, gen_plan,
                                            (uint32_t)(sizeof gen_plan / sizeof gen_plan[0])), IMCBF_OK);
        assert_int_equal(imcbf_generic_evaluate(&gen_filter, xb, &h, &d), IMCBF_OK);
        assert_true(h == (imcbf_real_t)-1.0 && d.h_implicit == h);
        assert_int_equal(d.limit_hit, 1U);
        assert_true(d.lambda == (imcbf_real_t)0.0);
        backup_set_value = (imcbf_real_t)-1.0e20;
        assert_int_equal(imcbf_generic_evaluate(&gen_filter, xb, &h, &d), IMCBF_OK);
        assert_true(h == (imcbf_real_t)-1.0e20);
        assert_int_equal(d.limit_hit, 0U);
        assert_true(d.lambda == (imcbf_real_t)0.0);
    }
    /* the quadrotor's evaluate: NULL arguments and an instance that never passed init */
    imcbf_filter_t blank;
    memset(&blank, 0, sizeof blank);
    assert_int_equal(imcbf_filter_evaluate(&quad_filter, NULL, &h, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_evaluate(&quad_filter, &xq, NULL, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_evaluate(&blank, &xq, &h, &d), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(d.error, IMCBF_ERR_NOT_INITIALISED);
    assert_true(h == invalid_h);
}

/* ------------------------------------------------------------------ following a plan */

/** A pendulum closed loop with a hostile pilot (bang-bang +-4 rad/s^2, seeded); the plant is the
 *  engine's own integrator over one control period (so x = x_plan exactly) plus a constant extra
 *  acceleration `push` (rad/s^2) on the rate. Returns the number of steps that followed a stored
 *  plan; writes the outputs and the smallest h of the run. */
static unsigned pendulum_run(imcbf_fallback_t fallback, double push, imcbf_real_t *outputs, unsigned n_steps,
                             double *min_h)
{
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_real_t x[2] = {(imcbf_real_t)0.0, (imcbf_real_t)0.5};
    imcbf_real_t ud[1] = {(imcbf_real_t)4.0};
    unsigned followed = 0;
    uint64_t rng = 12345U;
    unsigned hold = 0U;
    imcbf_pendulum_default_params(&gen_params);
    assert_int_equal(imcbf_pendulum_model(&m, &gen_params), IMCBF_OK);
    imcbf_generic_default_settings(&s);
    s.fallback = fallback;
    s.beta = (imcbf_real_t)1.0e4; /* a sharp regulation: the pilot keeps authority until checks fail */
    assert_int_equal(imcbf_generic_init(&gen_filter, &m, &s, gen_plan, (uint32_t)(sizeof gen_plan / sizeof gen_plan[0])),
                     IMCBF_OK);
    *min_h = 1e30;
    for (unsigned k = 0; k < n_steps; k++) {
        imcbf_real_t uo[1];
        imcbf_diagnostics_t d;
        if (hold == 0U) { /* bang-bang sticks held 5..65 periods: checks fail after each switch */
            const double r = cl_uniform(&rng);
            ud[0] = (imcbf_real_t)((r < 0.5) ? 4.0 : -4.0);
            hold = 5U + (unsigned)(cl_uniform(&rng) * 60.0);
        }
        hold--;
        assert_int_equal(imcbf_generic_step(&gen_filter, x, ud, uo, 1U, &d), IMCBF_OK);
        outputs[k] = uo[0];
        followed += (d.status == IMCBF_STATUS_BACKUP && d.certified == 1U) ? 1U : 0U;
        assert_int_equal(imcbf_generic_integrate(&m, s.integrator, x, uo, s.control_period, x), IMCBF_OK);
        x[1] += (imcbf_real_t)(push * (double)s.control_period);
        const double h = fmin(1.0 - (double)(x[0] * x[0]), 2.0 - (double)(x[1] * x[1]));
        *min_h = fmin(*min_h, h);
    }
    return followed;
}

/* On the engine's own model the tracked plan is the plan, bit for bit, step for step: the
 * feedback pi(x) - pi(x_plan) is exactly 0 when the plant is the prediction. */
static void test_tracking_is_the_plan_on_the_model(void **state)
{
    (void)state;
    enum { N = 400 };
    imcbf_real_t track[N];
    imcbf_real_t plan[N];
    double h_track;
    double h_plan;
    const unsigned f_track = pendulum_run(IMCBF_FALLBACK_TRACK, 0.0, track, N, &h_track);
    const unsigned f_plan = pendulum_run(IMCBF_FALLBACK_PLAN, 0.0, plan, N, &h_plan);
    assert_true(f_track > 10U); /* the run does follow plans */
    assert_int_equal(f_track, f_plan);
    assert_memory_equal(track, plan, sizeof track);
    assert_true(h_track >= 0.0);
}

/* Off the model the feedback keeps the pendulum on its plan where the open-loop plan drifts. Every
 * check fails from step 20 on (the safe-set callback reports "unsafe" to every prediction), so
 * the filter follows the plan committed at step 19 for the rest of the run; the plant has an
 * extra constant acceleration of 0.6 rad/s^2 that the model does not have. The reference is the
 * same run without the extra acceleration, where tracking and the plan coincide. */
static imcbf_generic_scalar_fn pend_safe_set;
static int checks_fail;
static imcbf_real_t safe_set_or_fail(void *ctx, const imcbf_real_t *x)
{
    return checks_fail ? (imcbf_real_t)-1.0 : pend_safe_set(ctx, x);
}

static double follow_error(imcbf_fallback_t fallback, double push, imcbf_real_t traj[][2], unsigned n_steps,
                           const imcbf_real_t ref[][2])
{
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_real_t x[2] = {(imcbf_real_t)0.0, (imcbf_real_t)0.0};
    imcbf_real_t ud[1] = {(imcbf_real_t)2.0};
    double worst = 0.0;
    imcbf_pendulum_default_params(&gen_params);
    assert_int_equal(imcbf_pendulum_model(&m, &gen_params), IMCBF_OK);
    pend_safe_set = m.safe_set;
    m.safe_set = safe_set_or_fail;
    imcbf_generic_default_settings(&s);
    s.fallback = fallback;
    assert_int_equal(imcbf_generic_init(&gen_filter, &m, &s, gen_plan, (uint32_t)(sizeof gen_plan / sizeof gen_plan[0])),
                     IMCBF_OK);
    for (unsigned k = 0; k < n_steps; k++) {
        imcbf_real_t uo[1];
        imcbf_diagnostics_t d;
        checks_fail = (k >= 20U);
        assert_int_equal(imcbf_generic_step(&gen_filter, x, ud, uo, 1U, &d), IMCBF_OK);
        if (k >= 20U) { /* the plan of step 19 is followed: 100 steps of 0.02 s, 2 s */
            if (d.status != IMCBF_STATUS_BACKUP || d.certified != 1U) {
                print_error("step %u: status %d certified %u\n", k, (int)d.status, d.certified);
                fail();
            }
        }
        assert_int_equal(imcbf_generic_integrate(&m, s.integrator, x, uo, s.control_period, x), IMCBF_OK);
        x[1] += (imcbf_real_t)(push * (double)s.control_period);
        traj[k][0] = x[0];
        traj[k][1] = x[1];
        if (ref != NULL) {
            worst = fmax(worst, fmax(fabs((double)(x[0] - ref[k][0])), fabs((double)(x[1] - ref[k][1]))));
        }
    }
    checks_fail = 0;
    return worst;
}

static void test_tracking_rejects_a_disturbance(void **state)
{
    (void)state;
    enum { N = 190 };
    static imcbf_real_t ref[N][2];
    static imcbf_real_t run[N][2];
    (void)follow_error(IMCBF_FALLBACK_PLAN, 0.0, ref, N, NULL);
    const double e_track_exact = follow_error(IMCBF_FALLBACK_TRACK, 0.0, run, N, ref);
    const double e_plan = follow_error(IMCBF_FALLBACK_PLAN, 0.6, run, N, ref);
    const double e_track = follow_error(IMCBF_FALLBACK_TRACK, 0.6, run, N, ref);
    print_message("largest state error against the undisturbed run while following: open-loop plan %.4f, "
                  "tracked plan %.4f (exact model: %.2g)\n", e_plan, e_track, e_track_exact);
    assert_true(e_track_exact == 0.0);
    assert_true(e_plan > 0.1);           /* the push matters open loop */
    assert_true(e_track < 0.5 * e_plan); /* and the feedback takes most of it out */
}

/* The fallback is a validated setting. */
static void test_fallback_setting_validated(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_default_settings(&s);
    assert_int_equal(s.fallback, IMCBF_FALLBACK_TRACK);
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_OK);
    s.fallback = IMCBF_FALLBACK_PLAN;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_OK);
    s.fallback = (imcbf_fallback_t)7;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    /* the speed sharpening of the regulation: 0 (off) or at least 0.01 m/s */
    imcbf_default_settings(&s);
    s.beta_speed_ref = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_OK);
    s.beta_speed_ref = (imcbf_real_t)0.005;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    s.beta_speed_ref = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
}

/* The pendulum's h shifted down by safe_shift: with a large shift every candidate fails. */
static imcbf_generic_scalar_fn pendulum_safe_set;
static imcbf_real_t safe_shift;
static imcbf_real_t shifted_safe_set(void *ctx, const imcbf_real_t *x)
{
    return pendulum_safe_set(ctx, x) - safe_shift;
}

/* The certified plan is followed for exactly its horizon (steps x periods per step) when every
 * later candidate fails; then it has run out and the output is a fresh backup (not certified). */
static void test_plan_runs_out(void **state)
{
    (void)state;
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_diagnostics_t d;
    const imcbf_real_t x[2] = {(imcbf_real_t)0.1, (imcbf_real_t)0.0};
    const imcbf_real_t u_des[1] = {(imcbf_real_t)0.0};
    imcbf_real_t u[1];
    imcbf_pendulum_default_params(&gen_params);
    assert_int_equal(imcbf_pendulum_model(&m, &gen_params), IMCBF_OK);
    pendulum_safe_set = m.safe_set;
    m.safe_set = shifted_safe_set;
    imcbf_generic_default_settings(&s);
    s.steps = 20U;
    assert_int_equal(imcbf_generic_init(&gen_filter, &m, &s, gen_plan, (uint32_t)(sizeof gen_plan / sizeof gen_plan[0])),
                     IMCBF_OK);
    const uint32_t periods = s.steps * (uint32_t)lround((double)s.step_dt / (double)s.control_period);
    assert_true(periods > s.steps);
    safe_shift = (imcbf_real_t)0.0;
    assert_int_equal(imcbf_generic_step(&gen_filter, x, u_des, u, 1U, &d), IMCBF_OK);
    assert_int_equal(d.certified, 1U); /* no plan yet: the candidate passed and its plan is stored */
    safe_shift = (imcbf_real_t)1.0e3;
    uint32_t followed = 0U;
    for (uint32_t k = 0U; k < periods + 3U; k++) {
        assert_int_equal(imcbf_generic_step(&gen_filter, x, u_des, u, 1U, &d), IMCBF_OK);
        assert_true(d.lambda == (imcbf_real_t)0.0);
        assert_true(isfinite((double)u[0]) && u[0] >= m.u_min[0] && u[0] <= m.u_max[0]);
        if (k < periods) {
            assert_int_equal(d.certified, 1U);
            followed++;
        } else {
            assert_int_equal(d.certified, 0U);
        }
    }
    assert_int_equal(followed, periods);
}

/* The generic engine's prediction writes its plan only where plan_out_len holds all of it (the
 * operation's contract, lib/imcbf_model_ops.h), and the buffer does not change the prediction. */
static void test_generic_predict_plan_length(void **state)
{
    static const imcbf_real_t sentinel = (imcbf_real_t)12345.0;
    static imcbf_real_t plan[IMCBF_MAX_STEPS + 1U];
    imcbf_generic_model_t m;
    imcbf_settings_t s;
    imcbf_real_t x[2] = {(imcbf_real_t)0.1, (imcbf_real_t)0.0};
    const imcbf_real_t first[1] = {(imcbf_real_t)0.0};
    imcbf_real_t backup[IMCBF_GENERIC_MAX_INPUTS];
    generic_step_ctx_t gc;
    imcbf_step_ctx_t ctx;
    imcbf_prediction_t short_buffer;
    imcbf_prediction_t full_buffer;
    uint32_t need;
    uint32_t written = 0U;
    uint32_t i;
    (void)state;
    init_default_pendulum(&m, &s);
    memset(&gc, 0, sizeof gc);
    gc.filter = &gen_filter;
    gc.state = x;
    ctx.quad = NULL;
    ctx.generic = &gc;
    assert_int_equal(imcbf_generic_op_prepare(&ctx, backup), IMCBF_OK);
    need = gen_filter.settings.steps * m.n_inputs;
    assert_true((need >= 1U) && (need <= IMCBF_MAX_STEPS));
    for (i = 0U; i <= IMCBF_MAX_STEPS; i++) plan[i] = sentinel;
    imcbf_generic_op_predict(&ctx, first, plan, need - 1U, &short_buffer);
    for (i = 0U; i <= IMCBF_MAX_STEPS; i++) assert_true(plan[i] == sentinel);
    imcbf_generic_op_predict(&ctx, first, plan, need, &full_buffer);
    for (i = 0U; i < need; i++) written += (plan[i] != sentinel) ? 1U : 0U;
    assert_true(written > 0U);
    for (i = need; i <= IMCBF_MAX_STEPS; i++) assert_true(plan[i] == sentinel);
    assert_true(short_buffer.tail.value == full_buffer.tail.value);
    assert_true(short_buffer.first.value == full_buffer.first.value);
    assert_true(short_buffer.lambda == full_buffer.lambda);
}

/* ------------------------------------------------------------ settings, regulation */

static void test_settings(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_default_settings(&s);
    imcbf_default_settings(NULL);
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_OK);
    assert_int_equal(imcbf_validate_settings(NULL, NULL), IMCBF_ERR_NULL_POINTER);
    /* 1.8 s horizon (60 x 30 ms) */
    assert_true(fabs((double)s.fine_step_dt * s.fine_steps + (double)s.step_dt * (s.steps - s.fine_steps) - 1.8) < 1e-6);
    assert_true(s.regulation == IMCBF_REGULATION_EXP);
    s.fine_steps = s.steps + 1U;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.fine_step_dt = (imcbf_real_t)0.004; /* not a multiple of 2.5 ms */
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.steps = 0U;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.steps = IMCBF_MAX_STEPS + 1U;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.step_dt = (imcbf_real_t)0.041; /* not a multiple of 2.5 ms */
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.beta = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.v_perp_min = (imcbf_real_t)100.0; /* above v_perp_max */
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.mode = (imcbf_mode_t)9;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.integrator = (imcbf_integrator_t)9;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_default_settings(&s);
    s.passthrough_tol = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_contract_for_both_filters),
        cmocka_unit_test(test_generic_output_length),
        cmocka_unit_test(test_evaluate_diagnostics),
        cmocka_unit_test(test_tracking_is_the_plan_on_the_model),
        cmocka_unit_test(test_tracking_rejects_a_disturbance),
        cmocka_unit_test(test_fallback_setting_validated),
        cmocka_unit_test(test_plan_runs_out),
        cmocka_unit_test(test_generic_predict_plan_length),
        cmocka_unit_test(test_settings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
