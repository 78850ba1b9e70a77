/* SPDX-License-Identifier: Apache-2.0 */
// The braking reference (tools/truth/braking.cpp): the analytic lower bound of the stopping
// distance against closed forms, and the NLopt multi-start, which can never stop in less.
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "truth_sim.hpp"

// last: cmocka defines a fail() macro that clashes with the C++ standard library
extern "C" {
#include <cmocka.h>
}

using namespace imcbf::truth;

namespace {

imcbf_quad_model_t model()
{
    imcbf_quad_model_t m;
    imcbf_quad_default_model(&m);
    return m;
}

// the body z axis along world direction d (unit), from the upright attitude by the shortest rotation
State tilted_toward(const Eigen::Vector3d& d, const Eigen::Vector3d& v)
{
    State x;
    x.q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d.normalized());
    x.v = v;
    x.p = Eigen::Vector3d(0.0, 0.0, 20.0);
    return x;
}

// a fence without constraints: nothing but the braking face limits the search
imcbf_fence_t no_other_face()
{
    imcbf_fence_t f{};
    return f;
}

void test_aligned_closed_form(void**)
{
    // thrust already pointing away from the wall at +x, no rotation: the stop of a point mass
    // with the full thrust, u0^2 / (2 a_max), minus at most the discretisation's slack
    const imcbf_quad_model_t m = model();
    const PlantParams p = PlantParams::from_model(m);
    const double a_max = p.thrust(m.throttle_max);
    for (double u0 : {5.0, 30.0, 70.0}) {
        const State x = tilted_toward(-Eigen::Vector3d::UnitX(), Eigen::Vector3d(u0, 0.0, 0.0));
        const double exact = u0 * u0 / (2.0 * a_max);
        const double lb = braking_lower_bound(p, m, x, Eigen::Vector3d::UnitX());
        std::printf("aligned u0 %.0f m/s: bound %.6f m, closed form %.6f m\n", u0, lb, exact);
        assert_true(lb <= exact * (1.0 + 1e-12));  // exact here up to rounding
        assert_true(lb >= 0.999 * exact);
    }
}

void test_floor_with_gravity(void**)
{
    // upright and falling onto the floor (outward normal -z): a_max - g is left to brake
    const imcbf_quad_model_t m = model();
    const PlantParams p = PlantParams::from_model(m);
    const double a_net = p.thrust(m.throttle_max) - p.gravity;
    const State x = tilted_toward(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(3.0, 0.0, -20.0));
    const double exact = 20.0 * 20.0 / (2.0 * a_net);
    const double lb = braking_lower_bound(p, m, x, -Eigen::Vector3d::UnitZ());
    std::printf("upright onto the floor at 20 m/s: bound %.6f m, closed form %.6f m\n", lb, exact);
    assert_true(lb <= exact * (1.0 + 1e-12));  // exact here up to rounding
    assert_true(lb >= 0.999 * exact);
}

void test_not_approaching(void**)
{
    const imcbf_quad_model_t m = model();
    const PlantParams p = PlantParams::from_model(m);
    const State away = tilted_toward(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(-5.0, 0.0, 0.0));
    assert_true(braking_lower_bound(p, m, away, Eigen::Vector3d::UnitX()) == 0.0);
    const State rest = tilted_toward(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());
    assert_true(braking_lower_bound(p, m, rest, Eigen::Vector3d::UnitX()) == 0.0);
}

void test_flip_and_drag(void**)
{
    // pitched 45 deg toward the wall the drone must first turn its thrust past 90 deg from the
    // braking direction: the bound adds at least the distance flown at the start speed meanwhile
    const imcbf_quad_model_t m = model();
    PlantParams p = PlantParams::from_model(m);
    const double u0 = 40.0;
    const State aligned = tilted_toward(-Eigen::Vector3d::UnitX(), Eigen::Vector3d(u0, 0.0, 0.0));
    const State forward = tilted_toward(Eigen::Vector3d(1.0, 0.0, 1.0), Eigen::Vector3d(u0, 0.0, 0.0));
    const Eigen::Vector3d n = Eigen::Vector3d::UnitX();
    const double lb_aligned = braking_lower_bound(p, m, aligned, n);
    const double lb_forward = braking_lower_bound(p, m, forward, n);
    // from 135 deg the tilt needs at least (pi/4) / (sqrt(2) rate_max) before any thrust brakes
    const double t_min = (M_PI / 4.0) / (std::sqrt(2.0) * m.rate_max[0]);
    assert_true(lb_forward >= lb_aligned + u0 * t_min * 0.99);
    // drag and wind can only help the braking: the bound does not grow
    p.drag_linear = 0.05;
    p.drag_quadratic = 0.01;
    p.wind = Eigen::Vector3d(2.0, 1.0, 0.0);
    p.gust_amplitude = 1.5;
    const double lb_drag = braking_lower_bound(p, m, forward, n);
    std::printf("u0 40 m/s pitched 45 deg toward the wall: bound %.4f m (aligned %.4f m), with drag %.4f m\n", lb_forward,
                lb_aligned, lb_drag);
    assert_true(lb_drag < lb_forward);
    assert_true(lb_drag > 0.0);
    // a drag far beyond any airframe: refused, not a wrong number
    p.drag_quadratic = 1e3;
    bool refused = false;
    try {
        (void)braking_lower_bound(p, m, forward, n);
    } catch (const std::invalid_argument&) {
        refused = true;
    }
    assert_true(refused);
}

void test_nlopt_multistart_above_bound(void**)
{
    // seeded states (tilt up to ~115 deg from the braking direction, rates up to 8 rad/s, 15 to
    // 60 m/s toward the wall) on the model plant and on the disturbed plant: no start of NLopt
    // stops in less than the bound
    const imcbf_quad_model_t m = model();
    std::mt19937_64 rng(2026);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    int checked = 0;
    for (int disturbed = 0; disturbed < 2; ++disturbed) {
        PlantParams p = PlantParams::from_model(m);
        if (disturbed != 0) {
            p.drag_linear = 0.05;
            p.drag_quadratic = 0.01;
            p.wind = Eigen::Vector3d(2.0, 1.0, 0.0);
            p.gust_amplitude = 1.5;
        }
        for (int k = 0; k < 3; ++k) {
            const double u0 = 37.5 + 22.5 * uni(rng);
            const Eigen::Vector3d d(-0.3 + 1.2 * uni(rng), 0.4 * uni(rng), 1.0);
            State x = tilted_toward(d, Eigen::Vector3d(u0, 5.0 * uni(rng), 3.0 * uni(rng)));
            x.w = Eigen::Vector3d(8.0 * uni(rng), 8.0 * uni(rng), 2.0 * uni(rng));
            const Eigen::Vector3d n = Eigen::Vector3d::UnitX();
            const double lb = braking_lower_bound(p, m, x, n);
            const double best = nlopt_stopping_distance(p, m, x, n, no_other_face(), 2, 1000);
            std::printf("%s state %d: u0 %.1f m/s, bound %.4f m, NLopt best of 2 starts %.4f m (ratio %.3f)\n",
                        disturbed != 0 ? "disturbed" : "model", k, u0, lb, best, best / lb);
            assert_true(lb > 0.0);
            assert_true(best >= lb);
            ++checked;
        }
    }
    assert_int_equal(checked, 6);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_aligned_closed_form),
        cmocka_unit_test(test_floor_with_gravity),
        cmocka_unit_test(test_not_approaching),
        cmocka_unit_test(test_flip_and_drag),
        cmocka_unit_test(test_nlopt_multistart_above_bound),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
