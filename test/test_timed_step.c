/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_timed_step.c
 * @brief The safe default and the step with the latency compensation inside:
 *        imcbf_default_config is the default airframe's configuration (imcbf_exact_model_config
 *        the settings without margins); imcbf_filter_step_timed predicts the state over its age
 *        with the filter's own outputs exactly as imcbf_latency_predict does, and rejects a state
 *        whose time stamp is wrong (clock backwards, from the future, too old, no history) or
 *        whose values are not finite with the rejected state's defined output.
 */
#include "test_util.h"

static imcbf_real_t plan_a[TEST_PLAN_LEN];
static imcbf_real_t plan_b[TEST_PLAN_LEN];
static imcbf_filter_t fa;
static imcbf_filter_t fb;

#define PERIOD_US (2500U)
#define AGE_US (25000U)

/* a state inside the default fence moving at 12 m/s along x, climbing slowly, at tick k */
static void flight_state(int k, imcbf_quad_state_t *x)
{
    memset(x, 0, sizeof(*x));
    x->q[0] = 1;
    x->p[0] = (imcbf_real_t)(-20.0 + 0.03 * k);
    x->p[1] = (imcbf_real_t)(2.0 * sin(0.01 * k));
    x->p[2] = (imcbf_real_t)(20.0 + 0.002 * k);
    x->v[0] = (imcbf_real_t)12.0;
    x->v[1] = (imcbf_real_t)(0.02 * cos(0.01 * k));
    x->v[2] = (imcbf_real_t)0.8;
    x->w[1] = (imcbf_real_t)(0.3 * sin(0.05 * k));
}

static void pilot_at(int k, imcbf_quad_input_t *u)
{
    u->throttle = (imcbf_real_t)(0.45 + 0.1 * sin(0.02 * k));
    u->rate[0] = (imcbf_real_t)(0.5 * sin(0.03 * k));
    u->rate[1] = (imcbf_real_t)(1.5 * cos(0.04 * k));
    u->rate[2] = (imcbf_real_t)0.1;
}

static void test_default_is_the_airframe(void **state)
{
    (void)state;
    imcbf_config_t def, af_cfg, exact;
    imcbf_airframe_t af;
    imcbf_real_t delay = 0;
    memset(&def, 0x5A, sizeof def);
    memset(&af_cfg, 0x5A, sizeof af_cfg);
    imcbf_default_config(&def);
    imcbf_default_airframe(&af);
    assert_int_equal(imcbf_airframe_config(&af, &af_cfg, &delay), IMCBF_OK);
    assert_memory_equal(&def, &af_cfg, sizeof def);
    assert_int_equal(imcbf_validate_config(&def, NULL), IMCBF_OK);
    /* the declared latency: 25 ms known to one control period either way */
    assert_true(fabs((double)def.settings.latency_s - 0.025) < 1e-9);
    assert_true(def.settings.latency_uncertainty_s >= def.settings.control_period);
    assert_true(def.settings.thrust_uncertainty > 0 && def.settings.drag_quadratic_max > 0);
    /* the exact-model settings have none of these margins */
    imcbf_exact_model_config(&exact);
    assert_int_equal(imcbf_validate_config(&exact, NULL), IMCBF_OK);
    assert_true(exact.settings.latency_s == 0 && exact.settings.thrust_uncertainty == 0 &&
                exact.settings.drag_quadratic_max == 0 && exact.settings.position_uncertainty == 0);
    assert_true(memcmp(&def, &exact, sizeof def) != 0);
    imcbf_default_config(NULL);
    imcbf_exact_model_config(NULL);
    print_message("  sizeof(imcbf_filter_t) %zu B (history %zu B)\n", sizeof(imcbf_filter_t),
                  sizeof(imcbf_input_history_t));
    /* filter RAM budget 4 KiB (the Cortex-M7 figure is in BENCHMARKS.md; host pointers are wider) */
    assert_true(sizeof(imcbf_filter_t) <= 4096U);
}

/* The timed step is imcbf_latency_predict + imcbf_filter_step + imcbf_latency_push, bit for bit. */
static void run_against_compensator(uint32_t t0_us, uint32_t age_us)
{
    imcbf_config_t cfg;
    imcbf_latency_t lat;
    imcbf_default_config(&cfg);
    assert_int_equal(imcbf_filter_init(&fa, &cfg, plan_a, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_init(&fb, &cfg, plan_b, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)((double)age_us * 1e-6), 0), IMCBF_OK);
    int ok_steps = 0, compensated = 0;
    for (int k = 0; k < 400; k++) {
        const uint32_t now = t0_us + (uint32_t)k * PERIOD_US;
        imcbf_quad_state_t x, xc;
        imcbf_quad_input_t pilot, out_a, out_b;
        imcbf_diagnostics_t da, db;
        flight_state(k, &x);
        pilot_at(k, &pilot);
        const imcbf_error_t ea = imcbf_filter_step_timed(&fa, &x, now - age_us, now, &pilot, &out_a, &da);
        const imcbf_error_t el = imcbf_latency_predict(&lat, &cfg.model, &x, now, &xc);
        imcbf_error_t eb;
        if (el == IMCBF_OK) {
            eb = imcbf_filter_step(&fb, &xc, &pilot, &out_b, &db);
            compensated += (memcmp(&xc, &x, sizeof x) != 0) ? 1 : 0;
        } else {
            /* the documented answer while the history is short: the rejected state's output */
            assert_int_equal(ea, el);
            assert_int_equal(da.status, IMCBF_STATUS_REJECTED_HOLD);
            imcbf_quad_state_t nan_state = x;
            nan_state.p[0] = (imcbf_real_t)NAN;
            eb = imcbf_filter_step(&fb, &nan_state, &pilot, &out_b, &db);
            eb = (eb == IMCBF_ERR_NONFINITE_STATE) ? el : eb;
        }
        assert_int_equal(ea, eb);
        assert_memory_equal(&out_a, &out_b, sizeof out_a);
        assert_true(da.status == db.status && da.lambda == db.lambda);
        assert_true(input_in_bounds(&cfg.model, &out_a));
        assert_int_equal(imcbf_latency_push(&lat, now, &out_b), IMCBF_OK);
        ok_steps += (ea == IMCBF_OK) ? 1 : 0;
    }
    /* the first age / period steps have no history that reaches back; every later one is compensated */
    const int short_steps = (age_us == 0U) ? 0 : (int)(age_us / PERIOD_US);
    assert_int_equal(ok_steps, 400 - short_steps);
    if (age_us > 0U) {
        assert_true(compensated == ok_steps);
    }
}

static void test_timed_matches_the_compensator(void **state)
{
    (void)state;
    run_against_compensator(1000000U, AGE_US);
    run_against_compensator(1000000U, 10000U);
    /* age 0: no compensation, the plain step */
    run_against_compensator(1000000U, 0U);
    /* the microsecond clock wraps during the run */
    run_against_compensator(0xFFFFFFFFU - 300000U, AGE_US);
}

/* Fill the filter's history with n steps from t0; returns the time of the last step. */
static uint32_t fly(imcbf_filter_t *f, uint32_t t0, int n, imcbf_error_t expect_last)
{
    imcbf_error_t e = IMCBF_OK;
    uint32_t now = t0;
    for (int k = 0; k < n; k++) {
        imcbf_quad_state_t x;
        imcbf_quad_input_t pilot, out;
        now = t0 + (uint32_t)k * PERIOD_US;
        flight_state(k, &x);
        pilot_at(k, &pilot);
        e = imcbf_filter_step_timed(f, &x, now - AGE_US, now, &pilot, &out, NULL);
    }
    assert_int_equal(e, expect_last);
    return now;
}

static void expect_rejected(imcbf_filter_t *f, const imcbf_quad_state_t *x, uint32_t t_state, uint32_t t_now,
                            imcbf_error_t expect)
{
    const imcbf_config_t *cfg = &f->cfg;
    imcbf_quad_input_t pilot, out;
    imcbf_diagnostics_t d;
    pilot_at(3, &pilot);
    memset(&out, 0x7F, sizeof out);
    assert_int_equal(imcbf_filter_step_timed(f, x, t_state, t_now, &pilot, &out, &d), expect);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
    assert_int_equal(d.error, expect);
    assert_true(input_in_bounds(&cfg->model, &out));
}

static void test_timed_unhappy(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    imcbf_quad_input_t pilot, out;
    imcbf_diagnostics_t d;
    imcbf_default_config(&cfg);
    flight_state(0, &x);
    pilot_at(0, &pilot);
    /* NULL and not initialised: the plain step's answers */
    memset(&fa, 0, sizeof fa);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, 0U, AGE_US, &pilot, &out, &d), IMCBF_ERR_NOT_INITIALISED);
    assert_true(out.throttle == 0 && out.rate[0] == 0 && out.rate[1] == 0 && out.rate[2] == 0);
    assert_int_equal(imcbf_filter_init(&fa, &cfg, plan_a, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_step_timed(NULL, &x, 0U, AGE_US, &pilot, &out, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_step_timed(&fa, NULL, 0U, AGE_US, &pilot, &out, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, 0U, AGE_US, NULL, &out, &d), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, 0U, AGE_US, &pilot, NULL, &d), IMCBF_ERR_NULL_POINTER);
    /* history empty: the first step after init cannot compensate 25 ms; the level-hover input */
    assert_int_equal(imcbf_filter_reset(&fa), IMCBF_OK);
    memset(&out, 0x7F, sizeof out);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, 1000000U - AGE_US, 1000000U, &pilot, &out, &d),
                     IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(d.status, IMCBF_STATUS_REJECTED_HOLD);
    assert_true(out.throttle > 0 && out.rate[0] == 0 && out.rate[1] == 0 && out.rate[2] == 0);
    /* a corrupted history index: the history is forgotten and restarts */
    uint32_t now = fly(&fa, 1002500U, 40, IMCBF_OK);
    fa.sent.head = IMCBF_FILTER_HISTORY_LEN;
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(fa.sent.count, 1U);
    fa.sent.count = IMCBF_FILTER_HISTORY_LEN + 1U;
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(fa.sent.count, 1U);
    /* a full history again: steps accepted */
    now = fly(&fa, now + PERIOD_US, 40, IMCBF_OK);
    /* a state from the future */
    now += PERIOD_US;
    expect_rejected(&fa, &x, now + 1U, now, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    /* too old: one microsecond beyond latency_s + latency_uncertainty_s (27.5 ms), and far beyond */
    const uint32_t max_age = (uint32_t)lround(1e6 * ((double)cfg.settings.latency_s + (double)cfg.settings.latency_uncertainty_s));
    assert_int_equal(fa.sent.max_age_us, max_age);
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - max_age - 1U, now, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - 2000000U, now, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    /* exactly the oldest accepted age */
    now += PERIOD_US;
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, now - max_age, now, &pilot, &out, &d), IMCBF_OK);
    /* non-finite and out-of-domain states */
    imcbf_quad_state_t bad = x;
    bad.v[1] = (imcbf_real_t)NAN;
    now += PERIOD_US;
    expect_rejected(&fa, &bad, now - AGE_US, now, IMCBF_ERR_NONFINITE_STATE);
    bad = x;
    bad.q[0] = (imcbf_real_t)INFINITY;
    now += PERIOD_US;
    expect_rejected(&fa, &bad, now - AGE_US, now, IMCBF_ERR_NONFINITE_STATE);
    bad = x;
    bad.q[0] = (imcbf_real_t)3.0;
    now += PERIOD_US;
    expect_rejected(&fa, &bad, now - AGE_US, now, IMCBF_ERR_STATE_OUT_OF_RANGE);
    /* every rejected step's output was recorded: the history is still contiguous */
    now += PERIOD_US;
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, now - AGE_US, now, &pilot, &out, &d), IMCBF_OK);
    /* the clock stands still, then goes backwards: rejected, the history restarts with that output */
    expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(fa.sent.count, 1U);
    now += PERIOD_US;
    expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(fa.sent.count, 2U);
    expect_rejected(&fa, &x, now - 5000U - AGE_US, now - 5000U, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(fa.sent.count, 1U);
    now -= 5000U;
    /* until the restarted history covers the age: too short, then accepted again */
    for (int k = 1; k < (int)(AGE_US / PERIOD_US); k++) {
        now += PERIOD_US;
        expect_rejected(&fa, &x, now - AGE_US, now, IMCBF_ERR_BUFFER_TOO_SMALL);
    }
    now += PERIOD_US;
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, now - AGE_US, now, &pilot, &out, &d), IMCBF_OK);
    /* a state of age 0 needs no history */
    assert_int_equal(imcbf_filter_reset(&fa), IMCBF_OK);
    assert_int_equal(fa.sent.count, 0U);
    assert_int_equal(imcbf_filter_step_timed(&fa, &x, now, now, &pilot, &out, &d), IMCBF_OK);
    /* the exact-model settings declare 0 +- 2.5 ms: a 25 ms old state is beyond their bound */
    imcbf_exact_model_config(&cfg);
    assert_int_equal(imcbf_filter_init(&fb, &cfg, plan_b, TEST_PLAN_LEN), IMCBF_OK);
    fly(&fb, 1000000U, 40, IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_is_the_airframe),
        cmocka_unit_test(test_timed_matches_the_compensator),
        cmocka_unit_test(test_timed_unhappy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
