/* SPDX-License-Identifier: Apache-2.0 */
// The CVODE truth plant against analytic solutions, against the C library's model, and the
// accuracy study's default-configuration regression.
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cstdint>

#include "accuracy.hpp"
#include "closedloop.h"
#include "truth_plant.hpp"

// last: cmocka defines a fail() macro that clashes with the C++ standard library
extern "C" {
#include <cmocka.h>
}

using namespace imcbf::truth;

namespace {

PlantParams model_plant()
{
    imcbf_quad_model_t m;
    imcbf_quad_default_model(&m);
    return PlantParams::from_model(m);
}

double hover_throttle(const PlantParams& p)
{
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (p.thrust(mid) < p.gravity ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

void test_free_fall(void**)
{
    const PlantParams p = model_plant();
    TruthPlant plant(p);
    State x0;
    x0.p = Eigen::Vector3d(1.0, 2.0, 70.0);
    plant.reset(x0, 0.0);
    Input u;  // throttle 0, zero rates
    plant.advance(u, 2.0, 4);
    const double a = p.thrust(0.0) - p.gravity;
    const State x = plant.state();
    assert_true(std::fabs(x.p.z() - (70.0 + 0.5 * a * 4.0)) < 1e-6);
    assert_true(std::fabs(x.v.z() - a * 2.0) < 1e-7);
    assert_true(std::fabs(x.p.x() - 1.0) < 1e-9);
}

void test_hover(void**)
{
    const PlantParams p = model_plant();
    TruthPlant plant(p);
    State x0;
    x0.p = Eigen::Vector3d(0.0, 0.0, 20.0);
    plant.reset(x0, 0.0);
    Input u;
    u.throttle = hover_throttle(p);
    for (int k = 1; k <= 10; ++k) plant.advance(u, 0.5 * k, 2);
    assert_true((plant.state().p - x0.p).norm() < 1e-6);
}

void test_constant_rate_spin(void**)
{
    const PlantParams p = model_plant();
    TruthPlant plant(p);
    State x0;
    x0.p = Eigen::Vector3d(0.0, 0.0, 20.0);
    x0.w = Eigen::Vector3d(0.0, 0.0, 3.0);  // already at the commanded rate: no lag transient
    plant.reset(x0, 0.0);
    Input u;
    u.throttle = hover_throttle(p);
    u.rate = Eigen::Vector3d(0.0, 0.0, 3.0);
    plant.advance(u, 1.7, 8);
    const State x = plant.state();
    const Eigen::Quaterniond expect(std::cos(1.5 * 1.7), 0.0, 0.0, std::sin(1.5 * 1.7));
    assert_true(std::fabs(std::fabs(x.q.dot(expect)) - 1.0) < 1e-8);
    assert_true((x.p - x0.p).norm() < 1e-6); /* yaw does not move the thrust axis */
}

void test_rate_lag_step(void**)
{
    const PlantParams p = model_plant();
    TruthPlant plant(p);
    State x0;
    x0.p = Eigen::Vector3d(0.0, 0.0, 50.0);
    plant.reset(x0, 0.0);
    Input u;
    u.throttle = hover_throttle(p);
    u.rate = Eigen::Vector3d(2.0, 0.0, 0.0);
    plant.advance(u, 0.04, 2);
    /* w(t) = w_des (1 - e^{-C t}) */
    assert_true(std::fabs(plant.state().w.x() - 2.0 * (1.0 - std::exp(-p.rate_lag * 0.04))) < 1e-7);
}

void test_quadratic_drag_terminal_speed(void**)
{
    PlantParams p = model_plant();
    p.drag_quadratic = 0.02;
    TruthPlant plant(p);
    State x0;
    x0.p = Eigen::Vector3d(0.0, 0.0, 1000.0);
    plant.reset(x0, 0.0);
    Input u;
    plant.advance(u, 30.0, 10);
    const double vt = std::sqrt((p.gravity - p.thrust(0.0)) / p.drag_quadratic);
    assert_true(std::fabs(-plant.state().v.z() - vt) < 1e-3);
}

void test_matches_c_model(void**)
{
    /* Eigen/CVODE plant and the C library's model (RK4 at 0.25 ms) on the same held inputs. */
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    const PlantParams p = PlantParams::from_model(cfg.model);
    uint64_t rng = 99U;
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
        imcbf_quad_state_t xc;
        cl_level_state(&xc, 0.0, 0.0, 50.0);
        for (int i = 0; i < 3; ++i) {
            xc.v[i] = static_cast<imcbf_real_t>(20.0 * cl_uniform(&rng) - 10.0);
            xc.w[i] = static_cast<imcbf_real_t>(6.0 * cl_uniform(&rng) - 3.0);
        }
        TruthPlant plant(p, 1e-10, 1e-12);
        plant.reset(State::from_c(xc), 0.0);
        double min_h = 1e30;
        uint32_t viol = 0;
        for (int k = 0; k < 400; ++k) {
            imcbf_quad_input_t u;
            u.throttle = static_cast<imcbf_real_t>(cl_uniform(&rng));
            for (int i = 0; i < 3; ++i) u.rate[i] = static_cast<imcbf_real_t>(10.0 * cl_uniform(&rng) - 5.0);
            cl_plant_advance(&cfg, &xc, &u, 0.0025, &min_h, &viol);
            plant.advance(Input::from_c(u), 0.0025 * (k + 1), 1);
        }
        const State a = State::from_c(xc);
        const State b = plant.state();
        worst = std::max(worst, (a.p - b.p).norm() + (a.v - b.v).norm());
    }
#ifdef IMCBF_USE_FLOAT
    assert_true(worst < 1e-2); /* the C model is evaluated in single precision */
#else
    assert_true(worst < 1e-6);
#endif
}

void test_accuracy_default_regression(void**)
{
    /* 60 states of the standard set: the default configuration certifies no unsafe state and
     * stays within 1 cm over the states in S_I (measured 2.7 mm on 1,000 states); the paper's
     * Euler is worse by orders of magnitude. Over all states the largest error (0.075 m on
     * 1,000 states) is in the h_B term: a velocity error of ~1.5 mm/s at the end of the horizon
     * times the 50 s weight, for states that leave the fence anyway (fence part: 1.5 mm). */
    const auto states = standard_states(60, 2022);
    const auto cfgs = accuracy_configs();
    const AccuracyRow paper = measure_accuracy(cfgs.front(), states);
    const AccuracyRow def = measure_accuracy(cfgs.back(), states);
    assert_string_equal(def.name.c_str(), "default");
    assert_int_equal(def.states, 60);
    assert_int_equal(def.overstated, 0);
    assert_true(def.states_in_si > 5);
    assert_true(def.max_abs_err_in_si_m <= 0.01);
    assert_true(def.max_abs_err_m <= 0.1);
    assert_true(paper.max_abs_err_m > 10.0 * def.max_abs_err_m);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_fall),
        cmocka_unit_test(test_hover),
        cmocka_unit_test(test_constant_rate_spin),
        cmocka_unit_test(test_rate_lag_step),
        cmocka_unit_test(test_quadratic_drag_terminal_speed),
        cmocka_unit_test(test_matches_c_model),
        cmocka_unit_test(test_accuracy_default_regression),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
