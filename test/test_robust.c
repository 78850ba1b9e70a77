/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_robust.c
 * @brief The robust margins on the library's own model: latency compensation against an exactly delayed
 *        plant, the robust tube against measured errors of a plant with bounded extra
 *        acceleration, the monitor on plants inside and outside the assumed bounds, and the
 *        unhappy paths.
 */
#include "test_util.h"

static imcbf_real_t plan[TEST_PLAN_LEN];

#ifdef IMCBF_USE_FLOAT
#define DELAY_TOL_P (2e-3)
#define DELAY_TOL_V (2e-3)
#define TUBE_ABS_TOL (0.03) /* float rounding of the two 60,000-step reference integrations */
#else
#define DELAY_TOL_P (1e-7)
#define DELAY_TOL_V (1e-7)
#define TUBE_ABS_TOL (1e-9)
#endif

/* ------------------------------------------------------------ reference plant */

/** Library model plus a world-frame extra acceleration a_extra(v) = a_const - k2 |v| v. */
typedef struct {
    imcbf_quad_model_t model;
    double a_const[3]; /* m/s^2 */
    double drag_q;     /* 1/m */
} test_plant_t;

static void plant_deriv(const test_plant_t *pl, const imcbf_quad_state_t *x, const imcbf_quad_input_t *u,
                        imcbf_quad_state_t *d)
{
    assert_int_equal(imcbf_quad_derivative(&pl->model, x, u, d), IMCBF_OK);
    const double sp = sqrt((double)x->v[0] * (double)x->v[0] + (double)x->v[1] * (double)x->v[1] + (double)x->v[2] * (double)x->v[2]);
    for (int i = 0; i < 3; i++) {
        d->v[i] += (imcbf_real_t)(pl->a_const[i] - pl->drag_q * sp * (double)x->v[i]);
    }
}

static void axpy(imcbf_quad_state_t *o, const imcbf_quad_state_t *x, double a, const imcbf_quad_state_t *d)
{
    for (int i = 0; i < 3; i++) {
        o->p[i] = (imcbf_real_t)((double)x->p[i] + a * (double)d->p[i]);
        o->v[i] = (imcbf_real_t)((double)x->v[i] + a * (double)d->v[i]);
        o->w[i] = (imcbf_real_t)((double)x->w[i] + a * (double)d->w[i]);
    }
    for (int i = 0; i < 4; i++) o->q[i] = (imcbf_real_t)((double)x->q[i] + a * (double)d->q[i]);
}

/** Fine RK4 (0.05 ms steps), independent of the library's sub-step choice. */
static void plant_hold(const test_plant_t *pl, imcbf_quad_state_t *x, const imcbf_quad_input_t *u, double dur)
{
    const int n = (int)ceil(dur / 5e-5);
    const double h = dur / n;
    for (int s = 0; s < n; s++) {
        imcbf_quad_state_t k1, k2, k3, k4, t;
        plant_deriv(pl, x, u, &k1);
        axpy(&t, x, h / 2, &k1);
        plant_deriv(pl, &t, u, &k2);
        axpy(&t, x, h / 2, &k2);
        plant_deriv(pl, &t, u, &k3);
        axpy(&t, x, h, &k3);
        plant_deriv(pl, &t, u, &k4);
        for (int i = 0; i < 3; i++) {
            x->p[i] += (imcbf_real_t)(h / 6 * ((double)k1.p[i] + 2 * ((double)k2.p[i] + (double)k3.p[i]) + (double)k4.p[i]));
            x->v[i] += (imcbf_real_t)(h / 6 * ((double)k1.v[i] + 2 * ((double)k2.v[i] + (double)k3.v[i]) + (double)k4.v[i]));
            x->w[i] += (imcbf_real_t)(h / 6 * ((double)k1.w[i] + 2 * ((double)k2.w[i] + (double)k3.w[i]) + (double)k4.w[i]));
        }
        for (int i = 0; i < 4; i++)
            x->q[i] += (imcbf_real_t)(h / 6 * ((double)k1.q[i] + 2 * ((double)k2.q[i] + (double)k3.q[i]) + (double)k4.q[i]));
    }
    double n2 = 0;
    for (int i = 0; i < 4; i++) n2 += (double)x->q[i] * (double)x->q[i];
    for (int i = 0; i < 4; i++) x->q[i] = (imcbf_real_t)((double)x->q[i] / sqrt(n2));
}

static uint64_t rng_state = 0x12345678ULL;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

static void random_input(const imcbf_quad_model_t *m, imcbf_quad_input_t *u)
{
    u->throttle = (imcbf_real_t)(0.15 + 0.6 * urand());
    for (int i = 0; i < 3; i++) u->rate[i] = (imcbf_real_t)((2.0 * urand() - 1.0) * 0.6 * (double)m->rate_max[i]);
}

static void start_state(imcbf_quad_state_t *x)
{
    cl_level_state(x, 0.0, 0.0, 50.0);
    x->v[0] = 30; /* 108 km/h */
    x->v[1] = -5;
}

static double dist3(const imcbf_real_t *a, const imcbf_real_t *b)
{
    double s = 0;
    for (int i = 0; i < 3; i++) s += ((double)a[i] - (double)b[i]) * ((double)a[i] - (double)b[i]);
    return sqrt(s);
}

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

/* ------------------------------------------------------------ robust tube */

static void test_tube_settings(void **state)
{
    (void)state;
    imcbf_settings_t s;
    imcbf_default_settings(&s);
    /* default: the latency may be off by one control period, nothing else is assumed */
    assert_true(s.model_error_accel == 0 && s.position_uncertainty == 0 && s.velocity_uncertainty == 0);
    assert_true(s.latency_uncertainty_s == s.control_period && s.latency_s == 0);
    assert_true(s.attitude_uncertainty == 0 && s.rate_uncertainty == 0 && s.thrust_uncertainty == 0);
    assert_true(s.rate_lag_min == 0 && s.rate_lag_max == 0 && s.speed_bound == 0);
    assert_true(s.drag_linear_max == 0 && s.drag_quadratic_max == 0 && s.wind_speed_max == 0);
    /* every bound: negative, NaN, Inf and above its range are rejected, a value inside accepted */
    struct {
        imcbf_real_t *field;
        double above;
        double inside;
    } fields[] = {
        {&s.model_error_accel, 101, 0.5},   {&s.position_uncertainty, 101, 0.5}, {&s.velocity_uncertainty, 101, 0.5},
        {&s.latency_s, 0.11, 0.02},         {&s.latency_uncertainty_s, 0.11, 0.01}, {&s.speed_bound, 1001, 40},
        {&s.attitude_uncertainty, 0.51, 0.01}, {&s.rate_uncertainty, 21, 0.1},  {&s.thrust_uncertainty, 0.51, 0.05},
        {&s.rate_lag_min, 1001, 40},        {&s.rate_lag_max, 1001, 60},        {&s.drag_linear_max, 11, 0.1},
        {&s.drag_quadratic_max, 1.1, 0.02}, {&s.wind_speed_max, 51, 5},
    };
    const imcbf_settings_t s0 = s;
    for (size_t f = 0; f < sizeof(fields) / sizeof(fields[0]); f++) {
        const double bad[] = {-0.1, (double)NAN, (double)INFINITY, fields[f].above};
        for (int b = 0; b < 4; b++) {
            *fields[f].field = (imcbf_real_t)bad[b];
            assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_ERR_INVALID_SETTINGS);
            *fields[f].field = (imcbf_real_t)fields[f].inside;
            assert_int_equal(imcbf_validate_settings(&s, NULL), IMCBF_OK);
        }
        s = s0;
    }
    /* the generic engine has no position and velocity: it rejects the tube */
    imcbf_pendulum_params_t pp;
    imcbf_generic_model_t gm;
    imcbf_generic_filter_t gf;
    static imcbf_real_t gplan[IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, 1U)];
    imcbf_pendulum_default_params(&pp);
    assert_int_equal(imcbf_pendulum_model(&gm, &pp), IMCBF_OK);
    imcbf_generic_default_settings(&s);
    assert_int_equal(imcbf_generic_init(&gf, &gm, &s, gplan, IMCBF_PLAN_BUFFER_LEN(s.steps, 1U)), IMCBF_OK);
    s.velocity_uncertainty = (imcbf_real_t)0.1;
    assert_int_equal(imcbf_generic_init(&gf, &gm, &s, gplan, IMCBF_PLAN_BUFFER_LEN(s.steps, 1U)), IMCBF_ERR_INVALID_SETTINGS);
    /* the margin: distance form and paper box (latency known exactly, so only e_p, e_v, d) */
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    cfg.settings.latency_uncertainty_s = 0;
    cfg.settings.position_uncertainty = (imcbf_real_t)0.1;
    cfg.settings.velocity_uncertainty = (imcbf_real_t)0.2;
    cfg.settings.model_error_accel = (imcbf_real_t)0.5;
    {
        /* the tracked fallback (default): e_v decays at k = 1 / (1/kv + 1/k_att + 1/C), so
         * e(t) = e_p + e_v (1 - e^{-kt}) / k + d (t - (1 - e^{-kt}) / k) / k */
        const double k = 1.0 / (1.0 / (double)cfg.backup.velocity_gain + 1.0 / (double)cfg.backup.attitude_gain +
                                1.0 / (double)cfg.model.rate_lag);
        const double g1 = (1.0 - exp(-2.0 * k)) / k;
        const double want = 0.1 + 0.2 * g1 + 0.5 * (2.0 - g1) / k;
        assert_int_equal(cfg.settings.fallback, IMCBF_FALLBACK_TRACK);
        assert_true(fabs((double)imcbf_robust_margin(&cfg, 2) - want) < 1e2 * TEST_TOL);
        assert_true(want < 0.1 + 0.4 + 1.0); /* tighter than the open-loop tube */
    }
    cfg.settings.fallback = IMCBF_FALLBACK_PLAN; /* the open-loop plan: e_p + e_v t + d t^2 / 2 */
    assert_true(fabs((double)imcbf_robust_margin(&cfg, 2) - (0.1 + 0.4 + 1.0)) < TEST_TOL);
    assert_true(fabs((double)imcbf_robust_margin(&cfg, -1) - 0.1) < TEST_TOL);
    assert_true(fabs((double)imcbf_robust_margin(&cfg, (imcbf_real_t)NAN) - 0.1) < TEST_TOL);
    assert_true(isfinite((double)imcbf_robust_margin(&cfg, (imcbf_real_t)INFINITY)));
    assert_true(imcbf_robust_margin(NULL, 1) == 0);
    {
        imcbf_config_t bad = cfg; /* a configuration whose tube cannot be derived: margin 0 */
        bad.settings.model_error_accel = (imcbf_real_t)NAN;
        assert_true(imcbf_robust_margin(&bad, 2) == 0);
    }
    const imcbf_real_t c[3] = {0, 0, 20};
    const imcbf_real_t r[3] = {10, 20, 15};
    assert_int_equal(imcbf_fence_set_paper_box(&cfg.fence, c, r), IMCBF_OK);
    assert_true(fabs((double)imcbf_robust_margin(&cfg, 2) - (2 * 20 * 1.5 + 1.5 * 1.5)) < 1e3 * TEST_TOL);
}

/* Each bound of the uncertainty model alone, against its rule (imcbf_robust.h) recomputed here
 * from the model's numbers; then all together (the rules add up). */
/* Settings that are not validated (a NaN bound, a zero rate lag) give an error and an all-zero tube. */
static void test_tube_derive_unhappy(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_robust_tube_t t;
    imcbf_exact_model_config(&cfg);
    cfg.settings.position_uncertainty = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_INVALID_SETTINGS);
    assert_true(t.position_m == 0 && t.accel_mps2 == 0 && t.feedback_rate_per_s == 0);
    imcbf_exact_model_config(&cfg);
    cfg.settings.velocity_uncertainty = (imcbf_real_t)INFINITY;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_exact_model_config(&cfg);
    cfg.settings.drag_quadratic_max = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_INVALID_SETTINGS);
    imcbf_exact_model_config(&cfg);
    cfg.model.rate_lag = 0;
    cfg.settings.rate_lag_min = 0;
    assert_int_equal(imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_INVALID_SETTINGS);
    assert_int_equal(imcbf_robust_tube_derive(NULL, &cfg.backup, &cfg.settings, &t), IMCBF_ERR_NULL_POINTER);
}

static void test_tube_derive(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_robust_tube_t t;
    imcbf_exact_model_config(&cfg);
    const imcbf_quad_model_t *m = &cfg.model;
    const double a_max = (double)imcbf_quad_thrust_accel(m, m->throttle_max);
    const double a_p = a_max + (double)m->gravity;
    const double w_r = fmax((double)m->rate_max[0], (double)m->rate_max[1]);
    const double c = (double)m->rate_lag;
    const double tol = 1e3 * TEST_TOL;
    imcbf_settings_t zero = cfg.settings;
    zero.latency_uncertainty_s = 0;
    /* nothing assumed: no tube */
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &zero, &t), IMCBF_OK);
    assert_true(t.position_m == 0 && t.velocity_mps == 0 && t.accel_mps2 == 0 && t.attitude_rad == 0);
    assert_true(t.rate_lag_lo == m->rate_lag && t.rate_lag_hi == m->rate_lag && t.speed_bound_mps == m->speed_limit);
    /* latency: one control period by default; position v_b dL + a dL^2 / 2, velocity a dL, tilt sqrt 2 w_r dL */
    const double dl = 0.0025;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &cfg.settings, &t), IMCBF_OK);
    const double th_l = sqrt(2.0) * w_r * dl;
    print_message("  default tube: e_p %.4f m, e_v %.4f m/s, d %.3f m/s^2 (tilt %.4f rad)\n", (double)t.position_m,
                  (double)t.velocity_mps, (double)t.accel_mps2, (double)t.attitude_rad);
    assert_true(fabs((double)t.position_m - ((double)m->speed_limit * dl + 0.5 * a_p * dl * dl)) < tol);
    assert_true(fabs((double)t.velocity_mps - a_p * dl) < tol);
    assert_true(fabs((double)t.attitude_rad - th_l) < tol);
    assert_true(fabs((double)t.accel_mps2 - a_max * th_l) < tol);
    imcbf_settings_t s = cfg.settings;
    s.speed_bound = 40;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.position_m - (40 * dl + 0.5 * a_p * dl * dl)) < tol);
    /* attitude error: a_max theta */
    s = zero;
    s.attitude_uncertainty = (imcbf_real_t)0.01;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.accel_mps2 - a_max * 0.01) < tol && t.position_m == 0 && t.velocity_mps == 0);
    /* the tracked tube: an attitude estimate error is a bias the feedback flies, persistent, not removed */
    assert_true(fabs((double)t.attitude_persistent_rad - 0.01) < tol && t.attitude_transient_rad == 0 &&
                fabs((double)t.track_accel_per_thrust - 0.01) < tol && t.attitude_static_rad == 0);
    /* the chord bound saturates: a tilt error beyond 2 rad costs at most 2 a_max */
    s.attitude_uncertainty = (imcbf_real_t)0.5;
    s.rate_uncertainty = 20;
    s.rate_lag_min = (imcbf_real_t)1.0;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(t.attitude_rad > 2 && fabs((double)t.accel_mps2 - 2 * a_max) < tol);
    /* body-rate error: rate_uncertainty / C_lo of tilt */
    s = zero;
    s.rate_uncertainty = (imcbf_real_t)0.2;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.attitude_rad - 0.2 / c) < tol);
    /* rate-lag range: sqrt 2 2 w_r max |1/C - 1/C'|, the range widened to contain C */
    s = zero;
    s.rate_lag_min = 40;
    s.rate_lag_max = 45; /* below C = 50: the range used is [40, 50] */
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(t.rate_lag_lo == 40 && t.rate_lag_hi == m->rate_lag);
    assert_true(fabs((double)t.attitude_rad - sqrt(2.0) * 2 * w_r * (1.0 / 40 - 1.0 / c)) < tol);
    s.rate_lag_max = 70;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.attitude_rad - sqrt(2.0) * 2 * w_r * fmax(1.0 / 40 - 1.0 / c, 1.0 / c - 1.0 / 70)) < tol);
    /* thrust curve: f a_max */
    s = zero;
    s.thrust_uncertainty = (imcbf_real_t)0.05;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    assert_true(fabs((double)t.accel_mps2 - 0.05 * a_max) < tol);
    /* drag and wind: k1 (W + v_push) + k2 (W + v_push)^2 */
    s = zero;
    s.drag_linear_max = (imcbf_real_t)0.05;
    s.drag_quadratic_max = (imcbf_real_t)0.01;
    s.wind_speed_max = 4;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    const double air = 4 + (double)cfg.backup.push_speed_max;
    assert_true(fabs((double)t.accel_mps2 - (0.05 * air + 0.01 * air * air)) < tol);
    /* all together: the terms add (tilt scaled by 1 + f) */
    s = cfg.settings;
    s.position_uncertainty = (imcbf_real_t)0.06;
    s.velocity_uncertainty = (imcbf_real_t)0.15;
    s.attitude_uncertainty = (imcbf_real_t)0.01;
    s.thrust_uncertainty = (imcbf_real_t)0.05;
    s.drag_linear_max = (imcbf_real_t)0.05;
    s.model_error_accel = (imcbf_real_t)0.3;
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, &t), IMCBF_OK);
    const double th = 0.01 + th_l;
    const double d_all = 0.3 + 0.05 * (double)cfg.backup.push_speed_max + 0.05 * a_max + 1.05 * a_max * th;
    assert_true(fabs((double)t.accel_mps2 - d_all) < tol);
    assert_true(fabs((double)t.accel_const_mps2 - (0.3 + 0.05 * (double)cfg.backup.push_speed_max)) < tol);
    assert_true(fabs((double)t.accel_per_thrust - (0.05 + 1.05 * th)) < tol);
    assert_true(fabs((double)t.position_m - (0.06 + (double)m->speed_limit * dl + 0.5 * a_p * dl * dl)) < tol);
    assert_true(fabs((double)t.velocity_mps - (0.15 + a_p * dl)) < tol);
    /* unhappy paths: NULL arguments zero the tube */
    t.position_m = 1;
    assert_int_equal(imcbf_robust_tube_derive(NULL, &cfg.backup, &s, &t), IMCBF_ERR_NULL_POINTER);
    assert_true(t.position_m == 0);
    assert_int_equal(imcbf_robust_tube_derive(m, NULL, &s, &t), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, NULL, &t), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_robust_tube_derive(m, &cfg.backup, &s, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_default_uncertainty(NULL);
}

/* The tube e_p + e_v t + d t^2 / 2 against the measured position error of a plant whose extra
 * acceleration is bounded by d (constant, and quadratic drag capped by d on the run), under
 * the same open-loop inputs, from a start state off by e_p and e_v. */
static void test_tube_bound_vs_measured(void **state)
{
    (void)state;
    const double ep = 0.05, ev = 0.2, d = 1.5;
    double worst_ratio = 0, final_ratio = 0, worst_excess = -1e30;
    for (int trial = 0; trial < 40; trial++) {
        test_plant_t model_pl, plant;
        memset(&model_pl, 0, sizeof(model_pl));
        imcbf_quad_default_model(&model_pl.model);
        plant = model_pl;
        /* random direction; half the trials constant, half drag (capped speed keeps |a| <= d) */
        double dir[3] = {urand() - 0.5, urand() - 0.5, urand() - 0.5};
        const double n = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        imcbf_quad_state_t xm, xp;
        start_state(&xm);
        xm.v[0] = (imcbf_real_t)(trial % 2 == 0 ? 12.0 : 3.0);
        if (trial % 2 == 0) {
            for (int i = 0; i < 3; i++) plant.a_const[i] = d * dir[i] / n;
        } else {
            plant.drag_q = d / (6.0 * 6.0); /* |drag| <= d while |v| <= 6 m/s (checked below) */
        }
        xp = xm;
        for (int i = 0; i < 3; i++) {
            xp.p[i] += (imcbf_real_t)(ep * dir[i] / n);
            xp.v[i] += (imcbf_real_t)(ev * dir[i] / n);
        }
        double t = 0;
        for (int k = 0; k < 60; k++) { /* 3 s in 50 ms segments of random inputs, near hover */
            imcbf_quad_input_t u;
            u.throttle = (imcbf_real_t)(0.28 + 0.07 * urand());
            for (int i = 0; i < 3; i++) u.rate[i] = (imcbf_real_t)((urand() - 0.5) * 0.4);
            plant_hold(&model_pl, &xm, &u, 0.05);
            plant_hold(&plant, &xp, &u, 0.05);
            t += 0.05;
            if (trial % 2 == 1) assert_true(dist3(xp.v, (imcbf_real_t[3]){0, 0, 0}) <= 6.0);
            const double err = dist3(xm.p, xp.p);
            const double tube = ep + ev * t + 0.5 * d * t * t;
            worst_ratio = fmax(worst_ratio, err / tube);
            worst_excess = fmax(worst_excess, err - tube);
            if (k == 59 && trial % 2 == 0) final_ratio = fmax(final_ratio, err / tube);
        }
    }
    print_message("  tube vs measured: worst error / tube %.4f (error - tube at most %.2g m), constant-acceleration trials at 3 s up to %.4f\n",
                  worst_ratio, worst_excess, final_ratio);
    assert_true(worst_excess <= TUBE_ABS_TOL);
    assert_true(final_ratio > 0.99); /* tight for the aligned constant case */
}

/* The filter subtracts the tube: h_I falls by e_p exactly for a position uncertainty alone, and
 * by the tube at the time of the minimum for d_max. */
static void test_tube_in_filter(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_filter_t f;
    imcbf_diagnostics_t d0, d1, d2;
    imcbf_real_t h0, h1, h2;
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t lo[3] = {-200, -50, (imcbf_real_t)0.5};
    const imcbf_real_t hi[3] = {100, 50, 150};
    assert_int_equal(imcbf_fence_set_box(&cfg.fence, lo, hi), IMCBF_OK);
    imcbf_quad_state_t x;
    memset(&x, 0, sizeof(x));
    x.q[0] = 1;
    x.p[2] = 20;
    x.p[0] = 97;
    x.v[0] = 6; /* 3 m from the wall at 6 m/s: the face attains h_I, not the backup set */
    cfg.settings.latency_uncertainty_s = 0; /* one bound at a time */
    cfg.settings.fallback = IMCBF_FALLBACK_PLAN; /* the open-loop tube; the tracked one below */
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h0, &d0), IMCBF_OK);
    cfg.settings.position_uncertainty = (imcbf_real_t)0.3;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h1, &d1), IMCBF_OK);
    assert_int_equal(d0.active.kind, IMCBF_CONSTRAINT_HALFSPACE);
    assert_true(fabs((double)(h0 - h1) - 0.3) < 1e3 * TEST_TOL);
    cfg.settings.position_uncertainty = 0;
    cfg.settings.model_error_accel = (imcbf_real_t)0.5;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h2, &d2), IMCBF_OK);
    const double tm = (double)d2.time_of_min_s;
    const double lo_t = 0.25 * (tm - 0.04) * (tm - 0.04), hi_t = 0.25 * (tm + 0.04) * (tm + 0.04);
    print_message("  h_I %.4f, with e_p 0.3: %.4f, with d_max 0.5: %.4f (min at %.3f s)\n", (double)h0, (double)h1,
                  (double)h2, tm);
    assert_true(tm > 0.1);
    assert_int_equal(d2.active.kind, IMCBF_CONSTRAINT_HALFSPACE);
    assert_true((double)(h0 - h2) >= lo_t - 1e-3 && (double)(h0 - h2) <= hi_t + 1e-3);
    /* the tracked tube along the prediction: d (t - g1) / k at the time of the minimum (thrust-
     * independent here: model_error_accel is the only term) */
    cfg.settings.fallback = IMCBF_FALLBACK_TRACK;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    assert_int_equal(imcbf_filter_evaluate(&f, &x, &h2, &d2), IMCBF_OK);
    {
        const double k = 1.0 / (1.0 / (double)cfg.backup.velocity_gain + 1.0 / (double)cfg.backup.attitude_gain +
                                1.0 / (double)cfg.model.rate_lag);
        const double t2 = (double)d2.time_of_min_s;
        /* the candidate's period (tc) grows the tube open loop, the backup flow after it contracts
         * it where the backup has the authority: at least the full feedback's tube, at most the
         * open loop's (this flow brakes at the tilt limit, where the feedback is clipped) */
        const double tc = (double)cfg.settings.control_period;
        const double d = 0.5;
        const double v1 = d * tc, p1 = 0.5 * d * tc * tc;
        const double tr = (t2 - 0.04) - tc;
        const double lo2 = p1 + v1 * (1.0 - exp(-k * tr)) / k + d * (tr - (1.0 - exp(-k * tr)) / k) / k;
        const double hi2 = 0.5 * d * (t2 + 0.04) * (t2 + 0.04);
        print_message("  tracked tube: h_I with d_max 0.5: %.4f (min at %.3f s), tube %.4f in [%.4f, %.4f]\n", (double)h2,
                      t2, (double)(h0 - h2), lo2, hi2);
        assert_true((double)(h0 - h2) >= lo2 - 1e-3 && (double)(h0 - h2) <= hi2 + 1e-3);
    }
}

/** The tube along a prediction, from imcbf_filter_predict_tube, in the two regimes of the tracked
 *  fallback (proofs/theory.md section 7.2, saturation). */
static void test_tube_saturation(void **state)
{
    (void)state;
    static imcbf_real_t plan[TEST_PLAN_LEN];
    static imcbf_filter_t f;
    static imcbf_quad_state_t traj[IMCBF_MAX_STEPS + 1U];
    static imcbf_real_t tube[IMCBF_MAX_STEPS + 1U];
    imcbf_config_t cfg;
    imcbf_quad_state_t x;
    const double d = 0.5, e_v0 = 0.2, e_p0 = 0.1;
    imcbf_exact_model_config(&cfg);
    const imcbf_real_t lo[3] = {-100, -100, (imcbf_real_t)0.5};
    const imcbf_real_t hi[3] = {100, 100, 150};
    assert_int_equal(imcbf_fence_set_box(&cfg.fence, lo, hi), IMCBF_OK);
    cfg.settings.latency_uncertainty_s = 0; /* the three terms below alone */
    cfg.settings.position_uncertainty = (imcbf_real_t)e_p0;
    cfg.settings.velocity_uncertainty = (imcbf_real_t)e_v0;
    cfg.settings.model_error_accel = (imcbf_real_t)d;
    assert_int_equal(imcbf_filter_init(&f, &cfg, plan, TEST_PLAN_LEN), IMCBF_OK);
    const double k = 1.0 / (1.0 / (double)cfg.backup.velocity_gain + 1.0 / (double)cfg.backup.attitude_gain +
                            1.0 / (double)cfg.model.rate_lag);
    const uint32_t n = cfg.settings.steps;
    /* unhappy paths: a short buffer, a NULL filter; the tube may be NULL */
    memset(&x, 0, sizeof(x));
    x.q[0] = 1;
    x.p[2] = 50;
    assert_int_equal(imcbf_filter_predict_tube(&f, &x, traj, tube, n), IMCBF_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(imcbf_filter_predict_tube(NULL, &x, traj, tube, n + 1U), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_filter_predict_tube(&f, &x, traj, NULL, n + 1U), IMCBF_OK);
    /* hovering in the middle: the backup keeps its authority, the tube is the full feedback's
     * closed form e_p0 + e_v0 g1 + d (t - g1) / k at every sample */
    assert_int_equal(imcbf_filter_predict_tube(&f, &x, traj, tube, n + 1U), IMCBF_OK);
    {
        double t = 0.0, worst = 0.0;
        for (uint32_t i = 0; i <= n; i++) {
            const double g1 = (1.0 - exp(-k * t)) / k;
            worst = fmax(worst, fabs((double)tube[i] - (e_p0 + e_v0 * g1 + d * (t - g1) / k)));
            t += (double)((i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt);
        }
        print_message("  hover: tube at the horizon %.4f m, largest difference to the closed form %.2e m\n",
                      (double)tube[n], worst);
        assert_true(worst < 1e2 * TEST_TOL);
    }
    /* climbing at 25 m/s: the vertical demand g - kv 25 is below min_vertical_accel, the backup's
     * command is at a limit and the tube grows open loop, e_p0 + e_v0 t + d t^2 / 2, until the climb
     * is braked to where the feedback has room again */
    x.v[2] = 25;
    assert_int_equal(imcbf_filter_predict_tube(&f, &x, traj, tube, n + 1U), IMCBF_OK);
    {
        double t = 0.0, worst = 0.0, t_open = 0.0;
        for (uint32_t i = 0; i <= n && (double)traj[i].v[2] > 3.0; i++) {
            worst = fmax(worst, fabs((double)tube[i] - (e_p0 + e_v0 * t + 0.5 * d * t * t)));
            t_open = t;
            t += (double)((i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt);
        }
        const double g1 = (1.0 - exp(-k * t_open)) / k;
        const double closed = e_p0 + e_v0 * g1 + d * (t_open - g1) / k;
        const uint32_t i_open = (uint32_t)(t_open / (double)cfg.settings.step_dt + 0.5);
        print_message("  climb: open-loop growth for %.2f s, largest difference %.2e m; tube %.4f m there, the full "
                      "feedback's %.4f m\n",
                      t_open, worst, (double)tube[i_open], closed);
        assert_true(t_open > 1.0);
        assert_true(worst < 1e2 * TEST_TOL);
        assert_true((double)tube[n] > closed + 0.1); /* the contraction that the saturation forbids */
    }
}

/* ------------------------------------------------------------ monitor */

static void run_monitor(const test_plant_t *plant, const imcbf_config_t *cfg, int steps, imcbf_monitor_t *mon,
                        uint32_t *flag_union, uint32_t *late_accel_flags)
{
    imcbf_quad_state_t x;
    memset(&x, 0, sizeof(x));
    x.q[0] = 1;
    x.p[2] = 50;
    x.v[0] = 20;
    assert_int_equal(imcbf_monitor_init(mon, cfg), IMCBF_OK);
    *flag_union = 0U;
    *late_accel_flags = 0U;
    for (int k = 0; k < steps; k++) {
        imcbf_quad_input_t u;
        u.throttle = (imcbf_real_t)(0.3 + 0.05 * sin(0.01 * k));
        u.rate[0] = (imcbf_real_t)(0.3 * sin(0.013 * k));
        u.rate[1] = (imcbf_real_t)(0.3 * cos(0.011 * k));
        u.rate[2] = 0;
        assert_int_equal(imcbf_monitor_update(mon, &x, &u), IMCBF_OK);
        *flag_union |= mon->flags;
        if (k > steps / 2 && (mon->flags & IMCBF_MONITOR_ACCELERATION) != 0U) (*late_accel_flags)++;
        plant_hold(plant, &x, &u, (double)cfg->settings.control_period);
    }
}

static void test_monitor(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_monitor_t mon;
    test_plant_t pl;
    uint32_t fu, late;
    imcbf_exact_model_config(&cfg);
    cfg.settings.latency_uncertainty_s = 0; /* margins off */
    memset(&pl, 0, sizeof(pl));
    pl.model = cfg.model;
    /* the model itself, margins off: no flag, errors at rounding level */
    run_monitor(&pl, &cfg, 800, &mon, &fu, &late);
    print_message("  exact plant: max |dp| %.3g m, |dv| %.3g m/s, flags %u\n", (double)mon.position_error_max_m,
                  (double)mon.velocity_error_max_mps, fu);
    assert_int_equal(fu, 0U);
    assert_int_equal(mon.comparisons, 799U);
    assert_int_equal(mon.exceedances, 0U);
    assert_true((double)mon.velocity_error_max_mps < 1e-3);
    /* a constant 1 m/s^2 push inside d_max = 2: no acceleration flag; outside d_max = 0.5: flagged */
    pl.a_const[1] = 1.0;
    cfg.settings.model_error_accel = 2;
    run_monitor(&pl, &cfg, 800, &mon, &fu, &late);
    assert_int_equal(fu & IMCBF_MONITOR_ACCELERATION, 0U);
    assert_true(fabs((double)mon.accel_residual_mps2 - 1.0) < 0.05);
    cfg.settings.model_error_accel = (imcbf_real_t)0.5;
    run_monitor(&pl, &cfg, 800, &mon, &fu, &late);
    assert_true(late > 350U);
    /* heavy quadratic drag (0.05 1/m: 20 m/s^2 at 20 m/s) far outside d_max = 1 */
    pl.a_const[1] = 0;
    pl.drag_q = 0.05;
    cfg.settings.model_error_accel = 1;
    cfg.settings.velocity_uncertainty = (imcbf_real_t)0.05;
    run_monitor(&pl, &cfg, 800, &mon, &fu, &late);
    print_message("  heavy drag: averaged residual %.2f m/s^2 (bound %.2f), exceedances %u of %u\n",
                  (double)mon.accel_residual_mps2, (double)mon.accel_bound_mps2, mon.exceedances, mon.comparisons);
    assert_true((fu & IMCBF_MONITOR_ACCELERATION) != 0U);
    assert_true(late > 350U);
    assert_true(mon.accel_residual_mps2 > mon.accel_bound_mps2);
    /* unhappy paths */
    imcbf_quad_state_t x;
    imcbf_quad_input_t u = {(imcbf_real_t)0.3, {0, 0, 0}};
    start_state(&x);
    assert_int_equal(imcbf_monitor_init(NULL, &cfg), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_monitor_init(&mon, NULL), IMCBF_ERR_NULL_POINTER);
    imcbf_config_t bad = cfg;
    bad.settings.model_error_accel = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_monitor_init(&mon, &bad), IMCBF_ERR_INVALID_SETTINGS);
    /* a valid configuration whose control period (0.2 s) is longer than the one-period
     * prediction allows (IMCBF_LATENCY_MAX_DELAY_S) */
    imcbf_config_t slow = cfg;
    slow.settings.control_period = (imcbf_real_t)0.2;
    slow.settings.step_dt = (imcbf_real_t)0.2;
    slow.settings.fine_step_dt = (imcbf_real_t)0.2;
    slow.settings.fine_steps = 0U;
    slow.settings.steps = 15U;
    slow.model.body_rate_limit = (imcbf_real_t)10.0;
    assert_int_equal(imcbf_validate_config(&slow, NULL), IMCBF_OK);
    assert_int_equal(imcbf_monitor_init(&mon, &slow), IMCBF_ERR_INVALID_SETTINGS);
    memset(&mon, 0, sizeof(mon));
    assert_int_equal(imcbf_monitor_update(&mon, &x, &u), IMCBF_ERR_NOT_INITIALISED);
    assert_int_equal(imcbf_monitor_init(&mon, &cfg), IMCBF_OK);
    assert_int_equal(imcbf_monitor_update(&mon, &x, &u), IMCBF_OK);
    assert_int_equal(mon.has_prediction, 1U);
    imcbf_quad_state_t xn = x;
    xn.p[0] = (imcbf_real_t)NAN;
    assert_int_equal(imcbf_monitor_update(&mon, &xn, &u), IMCBF_ERR_NONFINITE_STATE);
    assert_int_equal(mon.has_prediction, 0U);
    assert_int_equal(mon.flags, 0U);
    assert_int_equal(mon.comparisons, 0U);
    imcbf_quad_input_t ub = u;
    ub.throttle = (imcbf_real_t)INFINITY;
    assert_int_equal(imcbf_monitor_update(&mon, &x, &ub), IMCBF_ERR_NONFINITE_INPUT);
    assert_int_equal(imcbf_monitor_update(NULL, &x, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_monitor_update(&mon, NULL, &u), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_monitor_update(&mon, &x, NULL), IMCBF_ERR_NULL_POINTER);
    /* a jump of the state is flagged at once */
    assert_int_equal(imcbf_monitor_update(&mon, &x, &u), IMCBF_OK);
    x.p[0] += 1;
    assert_int_equal(imcbf_monitor_update(&mon, &x, &u), IMCBF_OK);
    assert_true((mon.flags & IMCBF_MONITOR_POSITION) != 0U);
    for (int i = 0; i < 3; i++) assert_true(isfinite((double)mon.accel_residual[i]));
}

/* Square-wave rate commands (+-2 rad/s roll and pitch, 0.1 s half period) on a plant; returns the
 * union of the monitor's flags over the second half of the run. */
static uint32_t run_monitor_square(const test_plant_t *plant, const imcbf_config_t *cfg, int steps, imcbf_monitor_t *mon)
{
    imcbf_quad_state_t x;
    uint32_t late = 0U;
    memset(&x, 0, sizeof(x));
    x.q[0] = 1;
    x.p[2] = 50;
    x.v[0] = 5;
    assert_int_equal(imcbf_monitor_init(mon, cfg), IMCBF_OK);
    for (int k = 0; k < steps; k++) {
        imcbf_quad_input_t u;
        const double sq = ((k / 40) % 2 == 0) ? 2.0 : -2.0;
        u.throttle = (imcbf_real_t)0.32;
        u.rate[0] = (imcbf_real_t)sq;
        u.rate[1] = (imcbf_real_t)(-sq);
        u.rate[2] = 0;
        assert_int_equal(imcbf_monitor_update(mon, &x, &u), IMCBF_OK);
        if (k > steps / 2) late |= mon->flags;
        plant_hold(plant, &x, &u, (double)cfg->settings.control_period);
    }
    return late;
}

/* Each bound of the uncertainty model is checked online: a plant or a state inside the bound
 * raises no flag, one outside it raises the bound's flag. */
static void test_monitor_bounds(void **state)
{
    (void)state;
    imcbf_config_t cfg;
    imcbf_monitor_t mon;
    test_plant_t pl;
    imcbf_exact_model_config(&cfg);
    memset(&pl, 0, sizeof(pl));
    pl.model = cfg.model;
    /* the exact plant with the default (latency) bounds: no flag, the fitted lag is the model's */
    assert_int_equal(run_monitor_square(&pl, &cfg, 800, &mon), 0U);
    print_message("  exact plant: fitted rate lag %.3f 1/s (model %.1f)\n", (double)mon.rate_lag_fit, (double)cfg.model.rate_lag);
    assert_true(fabs((double)mon.rate_lag_fit - (double)cfg.model.rate_lag) < 0.5);
    /* rate lag 30 1/s against the model's 50: outside the default range [50, 50] -> RATE_LAG
     * (and the rate residual); inside a declared range [25, 55] -> no RATE_LAG flag */
    pl.model.rate_lag = 30;
    uint32_t late = run_monitor_square(&pl, &cfg, 800, &mon);
    print_message("  plant C = 30: fitted %.2f 1/s, flags 0x%x\n", (double)mon.rate_lag_fit, late);
    assert_true((late & IMCBF_MONITOR_RATE_LAG) != 0U);
    assert_true(fabs((double)mon.rate_lag_fit - 30.0) < 3.0);
    cfg.settings.rate_lag_min = 25;
    cfg.settings.rate_lag_max = 55;
    late = run_monitor_square(&pl, &cfg, 800, &mon);
    assert_int_equal(late & (IMCBF_MONITOR_RATE_LAG | IMCBF_MONITOR_RATE | IMCBF_MONITOR_ATTITUDE), 0U);
    cfg.settings.rate_lag_min = 0;
    cfg.settings.rate_lag_max = 0;
    /* rate lag 70 1/s: above the default range [50, 50] -> RATE_LAG */
    pl.model.rate_lag = 70;
    late = run_monitor_square(&pl, &cfg, 800, &mon);
    print_message("  plant C = 70: fitted %.2f 1/s, flags 0x%x\n", (double)mon.rate_lag_fit, late);
    assert_true((late & IMCBF_MONITOR_RATE_LAG) != 0U);
    assert_true(fabs((double)mon.rate_lag_fit - 70.0) < 7.0);
    pl.model.rate_lag = cfg.model.rate_lag;
    /* thrust 10 % above the model's curve: flagged with f = 0, not with f = 0.15 (latency exact:
     * the velocity term of the latency would hide 1 m/s^2 in the averaged residual) */
    cfg.settings.latency_uncertainty_s = 0;
    for (int i = 0; i < 3; i++) pl.model.thrust_coeff[i] = (imcbf_real_t)(1.1 * (double)cfg.model.thrust_coeff[i]);
    late = run_monitor_square(&pl, &cfg, 800, &mon);
    print_message("  thrust +10 %%: averaged residual along b3 %.2f m/s^2 (bound %.2f)\n", (double)mon.thrust_residual_mps2,
                  (double)mon.thrust_bound_mps2);
    assert_true((late & IMCBF_MONITOR_THRUST) != 0U);
    cfg.settings.thrust_uncertainty = (imcbf_real_t)0.15;
    late = run_monitor_square(&pl, &cfg, 800, &mon);
    assert_int_equal(late & IMCBF_MONITOR_THRUST, 0U);
    cfg.settings.thrust_uncertainty = 0;
    cfg.settings.latency_uncertainty_s = cfg.settings.control_period;
    pl.model = cfg.model;
    /* a tilt jump of 0.1 rad and a rate jump of 1 rad/s are flagged at once; inside declared
     * bounds they are not */
    imcbf_quad_state_t x;
    imcbf_quad_input_t u = {(imcbf_real_t)0.315, {0, 0, 0}};
    start_state(&x);
    for (int pass = 0; pass < 2; pass++) {
        imcbf_config_t c = cfg;
        c.settings.latency_uncertainty_s = 0; /* the latency term alone allows 2 C w_r dL of rate error */
        if (pass == 1) {
            c.settings.attitude_uncertainty = (imcbf_real_t)0.06;
            c.settings.rate_uncertainty = (imcbf_real_t)0.6;
        }
        assert_int_equal(imcbf_monitor_init(&mon, &c), IMCBF_OK);
        assert_int_equal(imcbf_monitor_update(&mon, &x, &u), IMCBF_OK);
        imcbf_quad_state_t xt;
        assert_int_equal(imcbf_quad_predict_held(&c.model, &x, &u, c.settings.control_period, &xt), IMCBF_OK);
        const double h = 0.05; /* rotate by 0.1 rad about the body x axis */
        const double q0 = (double)xt.q[0], q1 = (double)xt.q[1], q2 = (double)xt.q[2], q3 = (double)xt.q[3];
        const double cw = cos(h), sw = sin(h);
        xt.q[0] = (imcbf_real_t)(q0 * cw - q1 * sw);
        xt.q[1] = (imcbf_real_t)(q1 * cw + q0 * sw);
        xt.q[2] = (imcbf_real_t)(q2 * cw + q3 * sw);
        xt.q[3] = (imcbf_real_t)(q3 * cw - q2 * sw);
        xt.w[1] += 1;
        assert_int_equal(imcbf_monitor_update(&mon, &xt, &u), IMCBF_OK);
        print_message("  jump: tilt %.4f (bound %.4f), rate %.3f rad/s (bound %.3f)\n", (double)mon.attitude_error_rad,
                      (double)mon.attitude_bound_rad, (double)mon.rate_error_radps, (double)mon.rate_bound_radps);
        const uint32_t want = (pass == 0) ? (IMCBF_MONITOR_ATTITUDE | IMCBF_MONITOR_RATE) : 0U;
        assert_int_equal(mon.flags & (IMCBF_MONITOR_ATTITUDE | IMCBF_MONITOR_RATE), want);
    }
    /* speed above the speed bound of the latency term */
    cfg.settings.speed_bound = 10;
    assert_int_equal(imcbf_monitor_init(&mon, &cfg), IMCBF_OK);
    x.v[0] = 12;
    assert_int_equal(imcbf_monitor_update(&mon, &x, &u), IMCBF_OK);
    assert_int_equal(imcbf_monitor_update(&mon, &x, &u), IMCBF_OK);
    assert_true((mon.flags & IMCBF_MONITOR_SPEED) != 0U);
    assert_int_equal(mon.exceedances, 1U);
    /* the count of exceedances saturates instead of wrapping */
    mon.exceedances = UINT32_MAX;
    assert_int_equal(imcbf_monitor_update(&mon, &x, &u), IMCBF_OK);
    assert_true((mon.flags & IMCBF_MONITOR_SPEED) != 0U);
    assert_int_equal(mon.exceedances, UINT32_MAX);
    assert_int_equal(mon.comparisons, 2U);
    /* a measured latency outside latency_s +- latency_uncertainty_s */
    cfg.settings.latency_s = (imcbf_real_t)0.02;
    cfg.settings.latency_uncertainty_s = (imcbf_real_t)0.0025;
    assert_int_equal(imcbf_monitor_init(&mon, &cfg), IMCBF_OK);
    assert_int_equal(imcbf_monitor_latency(&mon, (imcbf_real_t)0.022), IMCBF_OK);
    assert_int_equal(mon.flags & IMCBF_MONITOR_LATENCY, 0U);
    assert_int_equal(imcbf_monitor_latency(&mon, (imcbf_real_t)0.0174), IMCBF_OK);
    assert_true((mon.flags & IMCBF_MONITOR_LATENCY) != 0U);
    assert_int_equal(mon.exceedances, 1U);
    mon.flags = 0U;
    assert_int_equal(imcbf_monitor_latency(&mon, (imcbf_real_t)NAN), IMCBF_OK);
    assert_true((mon.flags & IMCBF_MONITOR_LATENCY) != 0U);
    assert_int_equal(mon.exceedances, 2U);
    /* a period already flagged is not counted again */
    assert_int_equal(imcbf_monitor_latency(&mon, (imcbf_real_t)0.0174), IMCBF_OK);
    assert_int_equal(mon.exceedances, 2U);
    /* the count saturates instead of wrapping */
    mon.flags = 0U;
    mon.exceedances = UINT32_MAX;
    assert_int_equal(imcbf_monitor_latency(&mon, (imcbf_real_t)0.0174), IMCBF_OK);
    assert_true((mon.flags & IMCBF_MONITOR_LATENCY) != 0U);
    assert_int_equal(mon.exceedances, UINT32_MAX);
    assert_int_equal(imcbf_monitor_latency(NULL, 0), IMCBF_ERR_NULL_POINTER);
    memset(&mon, 0, sizeof(mon));
    assert_int_equal(imcbf_monitor_latency(&mon, 0), IMCBF_ERR_NOT_INITIALISED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_latency_exact_delayed_plant),
        cmocka_unit_test(test_latency_unhappy),
        cmocka_unit_test(test_tube_settings),
        cmocka_unit_test(test_tube_derive),
        cmocka_unit_test(test_tube_derive_unhappy),
        cmocka_unit_test(test_tube_bound_vs_measured),
        cmocka_unit_test(test_tube_in_filter),
        cmocka_unit_test(test_tube_saturation),
        cmocka_unit_test(test_monitor),
        cmocka_unit_test(test_monitor_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
