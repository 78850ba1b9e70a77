/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_latency.c
 * @brief Latency compensation (lib/imcbf_latency.c) on the library's own model: against an exactly
 *        delayed plant, and its unhappy paths.
 */
#include "test_util.h"
#include "test_plant.h"

#ifdef IMCBF_USE_FLOAT
#define DELAY_TOL_P (2e-3)
#define DELAY_TOL_V (2e-3)
#else
#define DELAY_TOL_P (1e-7)
#define DELAY_TOL_V (1e-7)
#endif

/* ------------------------------------------------------------ latency */

#define TICK_US 2500U
#define TICKS 400

/* Plant with a 25 ms navigation delay and an actuation delay of `act_ticks` control periods;
 * the compensated state must match the plant at the time the next input takes effect. */
static void run_delayed_plant(uint32_t act_ticks, uint32_t t0_us)
{
    static imcbf_quad_state_t X[TICKS + 8];
    static imcbf_quad_input_t U[TICKS + 8];
    test_plant_t pl;
    memset(&pl, 0, sizeof(pl));
    imcbf_quad_default_model(&pl.model);
    const uint32_t nav_ticks = 10U; /* 25 ms */
    imcbf_latency_t lat;
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)0.025, (imcbf_real_t)(0.0025 * act_ticks)), IMCBF_OK);
    start_state(&X[0]);
    imcbf_quad_input_t hover = {(imcbf_real_t)0.315, {0, 0, 0}};
    for (int k = 0; k < TICKS + 4; k++) {
        random_input(&pl.model, &U[k]);
        /* the input in effect on [k, k+1] was sent at k - act_ticks */
        const imcbf_quad_input_t *eff = (k >= (int)act_ticks) ? &U[k - (int)act_ticks] : &hover;
        X[k + 1] = X[k];
        plant_hold(&pl, &X[k + 1], eff, 0.0025);
    }
    /* the hover inputs in effect before k = act_ticks were "sent" before t0 */
    double worst_p = 0, worst_v = 0, worst_raw = 0;
    int compared = 0;
    for (int k = 0; k < TICKS - 4; k++) {
        const uint32_t now = t0_us + (uint32_t)k * TICK_US;
        if (k >= (int)(nav_ticks + act_ticks)) {
            imcbf_quad_state_t xc;
            const imcbf_quad_state_t *nav = &X[k - (int)nav_ticks];
            assert_int_equal(imcbf_latency_predict(&lat, &pl.model, nav, now, &xc), IMCBF_OK);
            const imcbf_quad_state_t *truth = &X[k + (int)act_ticks];
            worst_p = fmax(worst_p, dist3(xc.p, truth->p));
            worst_v = fmax(worst_v, dist3(xc.v, truth->v));
            worst_raw = fmax(worst_raw, dist3(nav->p, truth->p));
            compared++;
        }
        assert_int_equal(imcbf_latency_push(&lat, now, &U[k]), IMCBF_OK);
    }
    print_message("  delayed plant (act %u ticks, t0 %u us): %d states, compensated |dp| max %.3g m, |dv| max %.3g m/s; raw %.3g m\n",
                  act_ticks, t0_us, compared, worst_p, worst_v, worst_raw);
    assert_true(compared > 300);
    assert_true(worst_p < DELAY_TOL_P);
    assert_true(worst_v < DELAY_TOL_V);
    assert_true(worst_raw > 0.5); /* without compensation the error is metres: the test can fail */
}

static void test_latency_exact_delayed_plant(void **state)
{
    (void)state;
    run_delayed_plant(0U, 1000000U);
    run_delayed_plant(2U, 1000000U);
    /* the microsecond clock wraps during the run */
    run_delayed_plant(0U, 0xFFFFFFFFU - 200000U);
}

static void test_latency_unhappy(void **state)
{
    (void)state;
    imcbf_latency_t lat;
    imcbf_quad_model_t m;
    imcbf_quad_state_t x, out;
    imcbf_quad_input_t u = {(imcbf_real_t)0.3, {0, 0, 0}};
    imcbf_quad_default_model(&m);
    start_state(&x);
    /* init: delay range, NaN, NULL */
    assert_int_equal(imcbf_latency_init(NULL, (imcbf_real_t)0.025, 0), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)-0.001, 0), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_latency_init(&lat, 0, (imcbf_real_t)-0.001), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)NAN, 0), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)INFINITY, 0), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)0.11, 0), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_latency_init(&lat, (imcbf_real_t)0.06, (imcbf_real_t)0.06), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    /* not initialised */
    memset(&lat, 0, sizeof(lat));
    assert_int_equal(imcbf_latency_push(&lat, 10U, &u), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 10U, &out), IMCBF_ERR_NOT_INITIALISED);
    assert_true(dist3(out.p, x.p) == 0.0); /* valid measurement passed through */
    /* zero delay: identity, no history needed */
    assert_int_equal(imcbf_latency_init(&lat, 0, 0), IMCBF_OK);
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 10U, &out), IMCBF_OK);
    assert_memory_equal(&out, &x, sizeof(x));
    /* default delay, empty history */
    assert_int_equal(imcbf_latency_init_default(NULL), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_latency_init_default(&lat), IMCBF_OK);
    assert_int_equal(lat.delay_us, 25000U);
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 100000U, &out), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_memory_equal(&out, &x, sizeof(x));
    /* push: NULL, NaN, time not advancing */
    assert_int_equal(imcbf_latency_push(NULL, 1U, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_latency_push(&lat, 1U, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_quad_input_t bad = u;
    bad.rate[1] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_latency_push(&lat, 1000U, &bad), IMCBF_ERR_NONFINITE_INPUT);
    assert_int_equal(lat.count, 0U);
    assert_int_equal(imcbf_latency_push(&lat, 1000U, &u), IMCBF_OK);
    assert_int_equal(imcbf_latency_push(&lat, 1000U, &u), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_latency_push(&lat, 999U, &u), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(lat.count, 1U);
    /* history shorter than the delay */
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 1000U + 24999U, &out), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 1000U + 25000U, &out), IMCBF_OK);
    /* now before the newest push */
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 999U, &out), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_memory_equal(&out, &x, sizeof(x));
    /* full ring: 64 pushes 100 us apart hold 6.4 ms, not 25 ms; the oldest are overwritten */
    for (uint32_t i = 1U; i <= 2U * IMCBF_LATENCY_CAPACITY; i++) {
        assert_int_equal(imcbf_latency_push(&lat, 1000U + 100U * i, &u), IMCBF_OK);
    }
    assert_int_equal(lat.count, IMCBF_LATENCY_CAPACITY);
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 1000U + 100U * 128U + 10U, &out), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 1000U + 100U * 65U + 25000U, &out), IMCBF_OK);
    /* bad state and model: error, a finite output */
    imcbf_quad_state_t xn = x;
    xn.v[0] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_latency_predict(&lat, &m, &xn, 40000U, &out), IMCBF_ERR_NONFINITE_STATE);
    for (int i = 0; i < 3; i++) assert_true(isfinite((double)out.p[i]) && isfinite((double)out.v[i]));
    assert_true(out.q[0] == 1);
    /* a rejected state is reported before a history error, and with zero delay */
    assert_int_equal(imcbf_latency_predict(&lat, &m, &xn, 1000U + 100U * 128U + 10U, &out), IMCBF_ERR_NONFINITE_STATE);
    assert_true(out.q[0] == 1);
    imcbf_latency_t lat0;
    assert_int_equal(imcbf_latency_init(&lat0, 0, 0), IMCBF_OK);
    assert_int_equal(imcbf_latency_predict(&lat0, &m, &xn, 10U, &out), IMCBF_ERR_NONFINITE_STATE);
    assert_true(out.q[0] == 1 && out.v[0] == 0);
    /* a measured state inside the domain whose prediction leaves it (climbing at the speed
     * limit on full throttle): the prediction is refused, the measurement is passed through */
    {
        imcbf_latency_t lf;
        imcbf_quad_state_t xs;
        const imcbf_quad_input_t full = {m.throttle_max, {0, 0, 0}};
        cl_level_state(&xs, 0.0, 0.0, 50.0);
        xs.v[2] = m.speed_limit;
        assert_int_equal(imcbf_quad_validate_state(&m, &xs), IMCBF_OK);
        assert_int_equal(imcbf_latency_init_default(&lf), IMCBF_OK);
        assert_int_equal(imcbf_latency_push(&lf, 1000U, &full), IMCBF_OK);
        assert_int_equal(imcbf_latency_predict(&lf, &m, &xs, 1000U + 25000U, &out), IMCBF_ERR_STATE_OUT_OF_RANGE);
        assert_memory_equal(&out, &xs, sizeof(xs));
        /* the same climb below the limit is predicted */
        xs.v[2] = (imcbf_real_t)(0.5 * (double)m.speed_limit);
        assert_int_equal(imcbf_latency_predict(&lf, &m, &xs, 1000U + 25000U, &out), IMCBF_OK);
        assert_true(out.v[2] > xs.v[2] && out.p[2] > xs.p[2]);
    }
    imcbf_quad_model_t mb = m;
    mb.rate_lag = (imcbf_real_t)-1;
    assert_int_equal(imcbf_latency_predict(&lat, &mb, &x, 40000U, &out), IMCBF_ERR_INVALID_MODEL);
    assert_int_equal(imcbf_latency_predict(NULL, &m, &x, 40000U, &out), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_latency_predict(&lat, &m, NULL, 40000U, &out), IMCBF_ERR_NULL_POINTER);
    assert_true(out.q[0] == 1);
    assert_int_equal(imcbf_latency_predict(&lat, &m, &x, 40000U, NULL), IMCBF_ERR_NULL_POINTER);
    /* predict_held */
    assert_int_equal(imcbf_quad_predict_held(&m, &x, &u, (imcbf_real_t)-0.001, &out), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_memory_equal(&out, &x, sizeof(x));
    assert_int_equal(imcbf_quad_predict_held(&m, &x, &u, (imcbf_real_t)NAN, &out), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_quad_predict_held(&m, &x, &u, (imcbf_real_t)0.2, &out), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_quad_predict_held(NULL, &x, &u, (imcbf_real_t)0.01, &out), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_predict_held(&m, &x, &u, 0, &out), IMCBF_OK);
    assert_memory_equal(&out, &x, sizeof(x));
    /* the held prediction's quaternion is a unit one, each component in [-1, 1], after the
     * longest hold at the largest rates; a non-finite component is not bounded into a finite
     * value (it stays non-finite, for the caller's validation to reject) */
    {
        imcbf_quad_state_t xq = x;
        const imcbf_quad_input_t spin = {(imcbf_real_t)1.0, {m.rate_max[0], -m.rate_max[1], m.rate_max[2]}};
        uint32_t i;
        xq.w[0] = m.body_rate_limit;
        xq.w[1] = m.body_rate_limit;
        xq.w[2] = -m.body_rate_limit;
        assert_int_equal(imcbf_quad_predict_held(&m, &xq, &spin, IMCBF_QUAD_HOLD_MAX_S, &out), IMCBF_OK);
        double n2 = 0.0;
        for (i = 0U; i < 4U; i++) {
            assert_true((out.q[i] >= (imcbf_real_t)-1.0) && (out.q[i] <= (imcbf_real_t)1.0));
            n2 += (double)out.q[i] * (double)out.q[i];
        }
        assert_true(fabs(n2 - 1.0) < 1e-5);
        xq.q[1] = (imcbf_real_t)NAN;
        assert_int_equal(imcbf_quad_predict_held(&m, &xq, &spin, (imcbf_real_t)0.01, &out), IMCBF_OK);
        for (i = 0U; i < 4U; i++) {
            assert_false(isfinite(out.q[i]));
        }
    }
    /* each pointer NULL on its own (MC/DC of the argument checks) */
    assert_int_equal(imcbf_quad_predict_held(&m, NULL, &u, (imcbf_real_t)0.01, &out), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_predict_held(&m, &x, NULL, (imcbf_real_t)0.01, &out), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_quad_predict_held(&m, &x, &u, (imcbf_real_t)0.01, NULL), IMCBF_ERR_NULL_POINTER);
    out.p[0] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_latency_predict(&lat, NULL, &x, 40000U, &out), IMCBF_ERR_NULL_POINTER);
    assert_true((out.p[0] == 0) && (out.v[0] == 0) && (out.q[0] == 1)); /* no model: at rest at the origin */
    /* a corrupted ring (head or count beyond the capacity) is treated as not initialised */
    imcbf_latency_t broken = lat;
    broken.head = IMCBF_LATENCY_CAPACITY;
    assert_int_equal(imcbf_latency_push(&broken, 90000U, &u), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_latency_predict(&broken, &m, &x, 90000U, &out), IMCBF_ERR_NOT_INITIALISED);
    assert_memory_equal(&out, &x, sizeof(x));
    broken = lat;
    broken.count = IMCBF_LATENCY_CAPACITY + 1U;
    assert_int_equal(imcbf_latency_push(&broken, 90000U, &u), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_latency_predict(&broken, &m, &x, 90000U, &out), IMCBF_ERR_NOT_INITIALISED);
    assert_memory_equal(&out, &x, sizeof(x));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_latency_exact_delayed_plant),
        cmocka_unit_test(test_latency_unhappy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
