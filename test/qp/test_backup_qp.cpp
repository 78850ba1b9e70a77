/* SPDX-License-Identifier: Apache-2.0 */
// The backup-set CBF QP baseline: the small QP solver on problems with known solutions, the
// sensitivity equation against finite differences, and the Fig. 4 comparison's regressions.
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <fstream>
#include <string>

#include "backup_qp.hpp"
#include "compare.hpp"

extern "C" {
#include <cmocka.h>  // last: its fail() macro clashes with the C++ library
}

using namespace imcbf::qp;

namespace {

void test_qp_known_solutions(void**)
{
    Vec u;
    // min (u - 2)^2 s.t. u >= 3 -> 3
    Mat A = Mat::Constant(1, 1, 1.0);
    Vec b = Vec::Constant(1, 3.0);
    assert_true(solve_small_qp(A, b, Vec::Constant(1, 2.0), Vec::Constant(1, -10), Vec::Constant(1, 10), 1e-10, 200, u));
    assert_true(std::fabs(u[0] - 3.0) < 1e-7);
    // min |u - (1, 1)|^2 s.t. u1 + u2 <= 1 -> (0.5, 0.5)
    Mat A2(1, 2);
    A2 << -1.0, -1.0;
    Vec b2 = Vec::Constant(1, -1.0);
    assert_true(solve_small_qp(A2, b2, Vec::Constant(2, 1.0), Vec::Constant(2, -10), Vec::Constant(2, 10), 1e-10, 200, u));
    assert_true(std::fabs(u[0] - 0.5) < 1e-6 && std::fabs(u[1] - 0.5) < 1e-6);
    // inactive constraint, active box: u_des = 5 in [-1, 0.2] with u >= -3 -> 0.2
    assert_true(solve_small_qp(A, Vec::Constant(1, -3.0), Vec::Constant(1, 5.0), Vec::Constant(1, -1), Vec::Constant(1, 0.2),
                               1e-10, 200, u));
    assert_true(std::fabs(u[0] - 0.2) < 1e-9);
    // infeasible: u >= 5 with u <= 4
    assert_false(solve_small_qp(A, Vec::Constant(1, 5.0), Vec::Constant(1, 0.0), Vec::Constant(1, -4), Vec::Constant(1, 4),
                                1e-10, 200, u));
}

void test_sensitivity_matches_finite_differences(void**)
{
    const AffineModel m = pendulum_model();
    std::vector<Vec> phi, phip, phim;
    std::vector<Mat> Q, Qd;
    const Vec x0 = (Vec(2) << 0.3, -0.4).finished();
    backup_flow_with_sensitivity(m, x0, 100, 0.02, phi, Q);
    double worst = 0.0, worst_grad = 0.0;
    for (int j = 0; j < 2; ++j) {
        const double e = 1e-6;
        Vec xp = x0, xm = x0;
        xp[j] += e;
        xm[j] -= e;
        backup_flow_with_sensitivity(m, xp, 100, 0.02, phip, Qd);
        backup_flow_with_sensitivity(m, xm, 100, 0.02, phim, Qd);
        for (size_t i = 0; i < phi.size(); ++i) {
            const Vec fd = (phip[i] - phim[i]) / (2.0 * e);
            worst = std::max(worst, (fd - Q[i].col(j)).norm() / std::max(1.0, fd.norm()));
            // the QP's constraint gradient d h(phi_i) / d x0 against finite differences of h
            const double gfd = (m.h(phip[i]) - m.h(phim[i])) / (2.0 * e);
            const double g = m.grad_h(phi[i]).dot(Q[i].col(j));
            worst_grad = std::max(worst_grad, std::fabs(g - gfd));
        }
    }
    assert_true(worst < 1e-5);
    assert_true(worst_grad < 1e-5);
}

void test_qp_keeps_the_pendulum_safe_and_falls_back(void**)
{
    const AffineModel m = pendulum_model();
    QpSettings s;
    s.alpha = 5.0;
    // far inside: the desired input is feasible and returned
    QpResult r = backup_cbf_qp(m, s, (Vec(2) << 0.0, 0.0).finished(), Vec::Constant(1, 0.5));
    assert_true(r.feasible);
    assert_true(std::fabs(r.u[0] - 0.5) < 1e-6);
    assert_int_equal(r.constraints, s.steps + 2);
    // outside S_I (fast toward the boundary): infeasible -> exactly the backup input
    const Vec x = (Vec(2) << 0.95, 1.4).finished();
    r = backup_cbf_qp(m, s, x, Vec::Constant(1, 4.0));
    assert_false(r.feasible);
    assert_true(r.u[0] == m.backup(x)[0]);
    assert_true(std::fabs(r.u[0]) <= 4.0);
}

void test_fig4_regressions(void**)
{
    const std::string out = "compare_test.json";
    assert_int_equal(imcbf::cli::compare_pendulum(out, "", ""), 0);
    std::ifstream in(out);
    const nlohmann::json j = nlohmann::json::parse(in);
    double reg_hi = -1.0, reg_max = -1.0, qp_hi = -1.0;
    for (const auto& c : j["controllers"]) {
        assert_true(c["max_violation"].get<double>() == 0.0);
        assert_true(c["step_time_ns"].get<double>() > 0.0);
        if (c["name"] == "regulation beta=50") reg_hi = c["oscillation"].get<double>();
        if (c["name"] == "regulation beta=500") reg_max = c["oscillation"].get<double>();
        if (c["name"] == "cbf-qp alpha=200") qp_hi = c["oscillation"].get<double>();
    }
    // measured: 0.0002 (beta 50), 174 (beta 500), 479 (alpha 200)
    assert_true(reg_hi >= 0.0 && qp_hi > 100.0 * std::max(reg_hi, 1e-3));
    assert_true(qp_hi > 2.0 * reg_max);
    assert_true(j["time_ratio_qp_over_regulation"].get<double>() > 0.0);
}

void test_quadrotor_regressions(void**)
{
    const std::string out = "compare_quadrotor_test.json";
    assert_int_equal(imcbf::cli::compare_quadrotor(out), 0);
    std::ifstream in(out);
    const nlohmann::json j = nlohmann::json::parse(in);
    double reg_hi = -1.0, qp_hi = -1.0;
    for (const auto& c : j["controllers"]) {
        if (c["kind"] == "regulation") {
            assert_int_equal(c["violations"].get<long>(), 0);
        } else {
            /* measured in double: 0 violations, closest 0.0002 m at alpha 20 (tolerance for float) */
            assert_true(c["max_violation"].get<double>() < 0.05);
        }
        if (c["name"] == "regulation beta=10") reg_hi = c["oscillation"].get<double>();
        if (c["name"] == "cbf-qp alpha=20") qp_hi = c["oscillation"].get<double>();
    }
    /* measured: 50 rad/s (beta 10 1/m, default regulation (10)) against 211 rad/s (alpha 20);
     * with (19) and the earlier gentler backup it was 13 against 178 */
    assert_true(reg_hi >= 0.0 && qp_hi > 3.0 * reg_hi);
}

}  // namespace

int main(int argc, char** argv)
{
    // "quadrotor": the quadrotor comparison alone (minutes under the sanitizers: label slow)
    const bool quadrotor = argc > 1 && std::string(argv[1]) == "quadrotor";
    const struct CMUnitTest pendulum_tests[] = {
        cmocka_unit_test(test_qp_known_solutions),
        cmocka_unit_test(test_sensitivity_matches_finite_differences),
        cmocka_unit_test(test_qp_keeps_the_pendulum_safe_and_falls_back),
        cmocka_unit_test(test_fig4_regressions),
    };
    const struct CMUnitTest quadrotor_tests[] = {
        cmocka_unit_test(test_quadrotor_regressions),
    };
    return quadrotor ? cmocka_run_group_tests(quadrotor_tests, nullptr, nullptr)
                     : cmocka_run_group_tests(pendulum_tests, nullptr, nullptr);
}
