/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_monitor.c
 * @brief The monitor (lib/imcbf_monitor.c) on plants inside and outside the assumed bounds, and its
 *        unhappy paths.
 */
#include "test_util.h"
#include "test_plant.h"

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
        cmocka_unit_test(test_monitor),
        cmocka_unit_test(test_monitor_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
