// The robust margins (latency compensation, tube, monitor) on the truth plant.
//   test_robust_truth tube     the robust tube's d_max against the measured model error: from true
//                              states of disturbed runs, the library's backup-flow prediction is
//                              replayed open loop (the certified plan's inputs) on the disturbed
//                              truth plant; the h-lowering error must stay inside
//                              d_max t^2 / 2 + integration_margin with the recommended d_max.
//   test_robust_truth monitor  the monitor on the undisturbed truth plant (no flag) and on one with
//                              heavy drag, far outside the assumed bound (flagged).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "truth_plant.hpp"
#include "truth_sim.hpp"

using namespace imcbf::truth;

namespace {
int failures = 0;
void check(bool ok, const char* what, double value)
{
    std::printf("  %-60s %12.4f  %s\n", what, value, ok ? "ok" : "FAILED");
    failures += ok ? 0 : 1;
}

double fence_h(const imcbf_fence_t& f, const Eigen::Vector3d& p)
{
    const imcbf_real_t pc[3] = {static_cast<imcbf_real_t>(p.x()), static_cast<imcbf_real_t>(p.y()),
                                static_cast<imcbf_real_t>(p.z())};
    return static_cast<double>(imcbf_fence_h(&f, pc, nullptr));
}

std::vector<imcbf_real_t> plan(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS));

struct TubeStats {
    long flows = 0;
    double max_excess_m = -1e30;     // max over samples of (h_model - h_truth) - tube(t)
    double d_required = 0.0;         // smallest d_max with h_model - h_truth <= m_int + d t^2 / 2 (t >= 0.2 s)
    double max_adverse_m = 0.0;      // max of h_model - h_truth
    double max_abs_position_m = 0.0; // max |p_model - p_truth| (isotropic error, for comparison)
};

void measure_flows(const Scenario& sc, TubeStats& st)
{
    Scenario run = sc;
    SimResult r = simulate(run, true);
    imcbf_filter_t f;
    imcbf_config_t cfg = sc.filter;
    if (imcbf_filter_init(&f, &cfg, plan.data(), static_cast<uint32_t>(plan.size())) != IMCBF_OK) {
        check(false, "filter init", 0.0);
        return;
    }
    const uint32_t n = cfg.settings.steps;
    std::vector<imcbf_quad_state_t> traj(n + 1U);
    const double d = cfg.settings.model_error_accel;
    const double m_int = cfg.settings.integration_margin;
    for (size_t k = 40; k < r.log.size(); k += 40) {  // every 0.1 s of flight
        const imcbf_quad_state_t x0 = r.log[k].x.to_c();
        if (imcbf_filter_predict(&f, &x0, traj.data(), n + 1U) != IMCBF_OK) continue;
        TruthPlant plant(sc.plant, 1e-8, 1e-9);
        plant.reset(r.log[k].x, r.log[k].t);
        double t = 0.0;
        for (uint32_t i = 0; i < n; ++i) {
            imcbf_quad_input_t u;
            (void)imcbf_backup_control(&cfg.model, &cfg.fence, &cfg.backup, &traj[i], &u);
            const double dt = (i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt;
            t += dt;
            plant.advance(Input::from_c(u), r.log[k].t + t, 1);
            const State xt = plant.state();
            const State xm = State::from_c(traj[i + 1U]);
            const double adverse = fence_h(cfg.fence, xm.p) - fence_h(cfg.fence, xt.p);
            st.max_adverse_m = std::max(st.max_adverse_m, adverse);
            st.max_abs_position_m = std::max(st.max_abs_position_m, (xm.p - xt.p).norm());
            st.max_excess_m = std::max(st.max_excess_m, adverse - (m_int + 0.5 * d * t * t));
            if (t >= 0.2) st.d_required = std::max(st.d_required, 2.0 * (adverse - m_int) / (t * t));
        }
        ++st.flows;
    }
}

int run_tube()
{
    TubeStats st;
    double d_max = 0.0;
    for (const std::string name : {"paper-horizontal", "horizontal-150", "paper-freefall"}) {
        Scenario sc = builtin_scenario(name);
        add_disturbances(sc);
        // the worst wind of the campaign population: straight at the wall the pilot flies to
        sc.plant.wind = Eigen::Vector3d(4.0, 0.0, 0.0);
        sc.plant.gust_amplitude = 2.0;
        add_robust_margins(sc);
        d_max = sc.filter.settings.model_error_accel;
        measure_flows(sc, st);
    }
    std::printf("truth-plant model error along %ld backup flows (drag, 4 m/s wind + 2 m/s gusts), d_max %.3f m/s^2\n",
                st.flows, d_max);
    std::printf("  max |p_model - p_truth| %.3f m (isotropic), max h-lowering error %.3f m, d_max needed %.3f m/s^2\n",
                st.max_abs_position_m, st.max_adverse_m, st.d_required);
    check(st.flows > 300, "flows compared > 300", static_cast<double>(st.flows));
    check(st.max_excess_m <= 0.0, "h error - (m_int + d_max t^2/2) <= 0 (the tube holds)", st.max_excess_m);
    check(st.max_adverse_m > 0.05, "the disturbance is felt: h error > 5 cm (test can fail)", st.max_adverse_m);
    return failures == 0 ? 0 : 1;
}

SimResult monitored(double drag_q, double noise_scale)
{
    Scenario sc = builtin_scenario("paper-horizontal");
    sc.duration_s = 6.0;
    sc.plant.drag_quadratic = drag_q;
    sc.nav.noise_position_m = 0.02 * noise_scale;
    sc.nav.noise_velocity_mps = 0.05 * noise_scale;
    // the monitor assumes what the margins assume: 3 sigma of the noise and d_max 1 m/s^2
    sc.filter.settings.position_uncertainty = static_cast<imcbf_real_t>(0.06 * noise_scale);
    sc.filter.settings.velocity_uncertainty = static_cast<imcbf_real_t>(0.15 * noise_scale);
    sc.filter.settings.model_error_accel = 1.0;
    return simulate(sc, false);
}

int run_monitor()
{
    const SimResult a = monitored(0.0, 0.0);
    std::printf("undisturbed truth plant: %ld comparisons, max |dp| %.2e m, |dv| %.2e m/s, max accel residual %.3f m/s^2\n",
                a.monitor_comparisons, a.monitor_position_error_max_m, a.monitor_velocity_error_max_mps,
                a.monitor_accel_residual_max_mps2);
    check(a.monitor_comparisons > 2000, "comparisons", static_cast<double>(a.monitor_comparisons));
    check(a.monitor_exceedances == 0, "no flag on the model plant", static_cast<double>(a.monitor_exceedances));
    const SimResult n = monitored(0.0, 1.0);
    check(n.monitor_accel_flags == 0, "noise within the assumed bounds: no acceleration flag", static_cast<double>(n.monitor_accel_flags));
    const SimResult b = monitored(0.05, 1.0);  // 0.05 1/m: 45 m/s^2 of drag at 30 m/s
    std::printf("heavy drag: %ld of %ld periods flagged, acceleration flagged in %ld, max averaged residual %.2f m/s^2\n",
                b.monitor_exceedances, b.monitor_comparisons, b.monitor_accel_flags, b.monitor_accel_residual_max_mps2);
    check(b.monitor_accel_flags > 500, "heavy drag: acceleration flag raised", static_cast<double>(b.monitor_accel_flags));
    check(b.monitor_accel_residual_max_mps2 > 5.0, "heavy drag: averaged residual > 5 m/s^2", b.monitor_accel_residual_max_mps2);
    return failures == 0 ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv)
{
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "tube") return run_tube();
    if (mode == "monitor") return run_monitor();
    std::fprintf(stderr, "usage: test_robust_truth tube|monitor\n");
    return 2;
}
