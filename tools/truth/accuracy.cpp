/* SPDX-License-Identifier: Apache-2.0 */
#include "accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "bench_states.h"
#include "truth_plant.hpp"

namespace imcbf::truth {

std::vector<imcbf_quad_state_t> standard_states(int n, uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::vector<imcbf_quad_state_t> out;
    out.reserve(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
        State s;
        s.p = Eigen::Vector3d(-50.0 + 100.0 * u01(rng), -50.0 + 100.0 * u01(rng), 0.5 + 99.5 * u01(rng));
        // uniform in the ball |v| <= 40 m/s and |w| <= 10 rad/s
        auto ball = [&](double r) {
            Eigen::Vector3d d;
            do {
                d = Eigen::Vector3d(2.0 * u01(rng) - 1.0, 2.0 * u01(rng) - 1.0, 2.0 * u01(rng) - 1.0);
            } while (d.norm() > 1.0);
            return Eigen::Vector3d(r * d);
        };
        s.v = ball(40.0);
        s.w = ball(10.0);
        const double tilt = (M_PI / 3.0) * u01(rng), dir = 2.0 * M_PI * u01(rng), yaw = 2.0 * M_PI * u01(rng);
        s.q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(dir), std::sin(dir), 0.0));
        out.push_back(s.to_c());
    }
    return out;
}

std::vector<AccuracyConfig> accuracy_configs()
{
    // One list of configurations for the accuracy table and the benchmark (tools/bench/):
    // bench_config(0) is the library default, listed last here.
    std::vector<AccuracyConfig> c;
    for (uint32_t k = 1; k <= BENCH_CONFIG_COUNT; ++k) {
        const uint32_t i = k % BENCH_CONFIG_COUNT;
        imcbf_config_t cfg;
        if (bench_config(i, &cfg) != IMCBF_OK) throw std::logic_error("accuracy: bench configuration does not build");
        AccuracyConfig a;
        a.name = bench_config_name(i);
        a.settings = cfg.settings;
        c.push_back(a);
    }
    return c;
}

namespace {

double grid_h(const imcbf_fence_t& f, const imcbf_quad_state_t& x)
{
    return static_cast<double>(imcbf_fence_h(&f, x.p, nullptr));
}

}  // namespace

AccuracyRow measure_accuracy(const AccuracyConfig& ac, const std::vector<imcbf_quad_state_t>& states)
{
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    cfg.settings = ac.settings;
    cfg.settings.mode = IMCBF_MODE_PAPER;  // imcbf_filter_evaluate then gives eq. (7) from x0
    std::vector<imcbf_real_t> plan(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS));
    imcbf_filter_t filter;
    const imcbf_error_t e = imcbf_filter_init(&filter, &cfg, plan.data(), static_cast<uint32_t>(plan.size()));
    if (e != IMCBF_OK) throw std::runtime_error("accuracy: configuration '" + ac.name + "': " + imcbf_error_message(e));
    const uint32_t n = cfg.settings.steps;
    std::vector<imcbf_quad_state_t> traj(n + 1);
    TruthPlant ref(PlantParams::from_model(cfg.model), 1e-10, 1e-12);

    AccuracyRow row;
    row.name = ac.name;
    row.settings = ac.settings;
    double sum = 0.0;
    for (const auto& x0 : states) {
        if (imcbf_filter_predict(&filter, &x0, traj.data(), n + 1) != IMCBF_OK) continue;
        imcbf_real_t tight = 0;
        (void)imcbf_filter_evaluate(&filter, &x0, &tight, nullptr);
        // onboard h_I on its grid, untightened
        double on_face = 1e30;
        for (uint32_t i = 0; i <= n; ++i) on_face = std::min(on_face, grid_h(cfg.fence, traj[i]));
        const double on_hb = static_cast<double>(imcbf_backup_set_h(&cfg.fence, &cfg.backup, &traj[n]));
        const double on = std::min(on_face, on_hb);
        // reference: same policy, pi at the reference state at every step start, with the flow's slide
        ref.reset(State::from_c(x0), 0.0);
        double ref_grid = grid_h(cfg.fence, x0);
        double ref_cont = ref_grid;
        double t = 0.0;
        imcbf_backup_slide_t slide;
        (void)imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &x0, &slide);
        for (uint32_t i = 0; i < n; ++i) {
            const imcbf_quad_state_t xs = ref.state().to_c();
            imcbf_quad_input_t u;
            (void)imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &xs, &slide, &u);
            const double dt = (i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt;
            (void)imcbf_backup_slide_advance(&cfg.backup, static_cast<imcbf_real_t>(dt), &slide);
            const int samples = std::max(2, static_cast<int>(std::lround(dt / 0.001)));
            ref.advance(Input::from_c(u), t + dt, samples, [&](double, const State& s) {
                const imcbf_real_t pc[3] = {static_cast<imcbf_real_t>(s.p.x()), static_cast<imcbf_real_t>(s.p.y()),
                                            static_cast<imcbf_real_t>(s.p.z())};
                ref_cont = std::min(ref_cont, static_cast<double>(imcbf_fence_h(&cfg.fence, pc, nullptr)));
            });
            t += dt;
            ref_grid = std::min(ref_grid, grid_h(cfg.fence, ref.state().to_c()));
        }
        const imcbf_quad_state_t xe = ref.state().to_c();
        const double hb = static_cast<double>(imcbf_backup_set_h(&cfg.fence, &cfg.backup, &xe));
        row.max_face_err_m = std::max(row.max_face_err_m, std::fabs(on_face - ref_grid));
        row.max_backup_set_err_m = std::max(row.max_backup_set_err_m, std::fabs(on_hb - hb));
        ref_grid = std::min(ref_grid, hb);
        ref_cont = std::min(ref_cont, hb);
        const double err = std::fabs(on - ref_grid);
        row.max_abs_err_m = std::max(row.max_abs_err_m, err);
        sum += err;
        row.max_between_samples_m = std::max(row.max_between_samples_m, ref_grid - ref_cont);
        // the decision that matters: the onboard tightened h_I certifies a state whose true
        // continuous h_I is negative
        row.overstated += (tight >= 0 && ref_cont < 0.0) ? 1 : 0;
        if (ref_cont >= 0.0) {
            row.max_abs_err_in_si_m = std::max(row.max_abs_err_in_si_m, err);
            ++row.states_in_si;
        }
        ++row.states;
    }
    row.mean_abs_err_m = row.states > 0 ? sum / static_cast<double>(row.states) : 0.0;
    return row;
}

}  // namespace imcbf::truth
