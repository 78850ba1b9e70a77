/* SPDX-License-Identifier: Apache-2.0 */
// The robust layer on the truth plant.
//   test_robust_truth terms    every model-mismatch term of the uncertainty model alone (attitude
//                              error, body-rate error, latency, rate-lag range, thrust-curve
//                              error): from true states of a run, the backup-flow prediction from
//                              the state the filter would see is replayed open loop on the truth
//                              plant with that mismatch at its bound; the h-lowering error must stay
//                              inside integration_margin + the tube imcbf_robust_tube_derive gives
//                              for that bound alone, and must be felt (the test can fail).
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
#include <functional>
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
    imcbf_robust_tube_t tube;
    (void)imcbf_robust_tube_derive(&cfg.model, &cfg.backup, &cfg.settings, &tube);
    const double d = tube.accel_mps2;
    const double m_int = cfg.settings.integration_margin;
    for (size_t k = 40; k < r.log.size(); k += 40) {  // every 0.1 s of flight
        const imcbf_quad_state_t x0 = r.log[k].x.to_c();
        if (imcbf_filter_predict(&f, &x0, traj.data(), n + 1U) != IMCBF_OK) continue;
        TruthPlant plant(sc.plant, 1e-8, 1e-9);
        plant.reset(r.log[k].x, r.log[k].t);
        double t = 0.0;
        imcbf_backup_slide_t slide;
        (void)imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &traj[0], &slide);
        for (uint32_t i = 0; i < n; ++i) {
            imcbf_quad_input_t u;
            (void)imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &traj[i], &slide, &u);
            const double dt = (i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt;
            (void)imcbf_backup_slide_advance(&cfg.backup, static_cast<imcbf_real_t>(dt), &slide);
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
        // the drag and wind term of the uncertainty model alone (the flows start from true states,
        // so latency and estimation error do not enter): k1, k2 of this plant, wind 4 + 2 m/s
        imcbf_settings_t& s = sc.filter.settings;
        s.latency_uncertainty_s = 0;
        s.drag_linear_max = static_cast<imcbf_real_t>(sc.plant.drag_linear);
        s.drag_quadratic_max = static_cast<imcbf_real_t>(sc.plant.drag_quadratic);
        s.wind_speed_max = 6;
        imcbf_robust_tube_t tube;
        if (imcbf_robust_tube_derive(&sc.filter.model, &sc.filter.backup, &s, &tube) != IMCBF_OK) {
            check(false, "tube derivation", 0.0);
            return 1;
        }
        d_max = tube.accel_mps2;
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

// One term of the uncertainty model at its bound: what the filter is told (settings), how the
// plant differs (params) and how the state the filter sees differs from the plant's (seen).
struct Term {
    const char* name;
    std::function<void(imcbf_settings_t&)> settings;
    std::function<void(PlantParams&, const imcbf_quad_model_t&)> plant;
    std::function<State(const State&, const imcbf_quad_state_t&)> seen;  // (true state, true state as C)
};

Eigen::Quaterniond tilt(double angle, const Eigen::Vector3d& axis)
{
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

// The same flows flown as the tracked fallback flies a followed plan: every control period
// u = clamp(u_plan + pi(x_seen, sigma) - pi(x_plan, sigma)), x_plan advanced one period with u_plan
// held, the plan's slide sigma the same for both, x_seen what the filter is given (the term's
// error). The h-lowering error is held to the tube the filter subtracts along that very prediction
// (imcbf_filter_predict_tube: each interval's thrust, contracting through the share of the feedback
// that the backup's limits leave and growing open loop where its command is at a limit; e_p is
// nondecreasing, so its value at a segment's end bounds the segment), which checks the saturation
// rule, the contraction rate k and the assumption A7 of proofs/theory.md section 7.2 on the truth
// plant.
void run_tracked(const Term& term, imcbf_config_t cfg, const PlantParams& prm, const SimResult& run)
{
    cfg.settings.fallback = IMCBF_FALLBACK_TRACK;
    imcbf_filter_t f;
    if (imcbf_filter_init(&f, &cfg, plan.data(), static_cast<uint32_t>(plan.size())) != IMCBF_OK) {
        check(false, "filter init (tracked)", 0.0);
        return;
    }
    const uint32_t n = cfg.settings.steps;
    const double period = cfg.settings.control_period;
    const double m_int = cfg.settings.integration_margin;
    std::vector<imcbf_quad_state_t> traj(n + 1U);
    std::vector<imcbf_real_t> tube_h(n + 1U);
    double max_excess = -1e30, max_adverse = 0.0, tube_T = 0.0, max_adverse_open = 0.0, max_tube = 0.0;
    long flows = 0;
    const bool latency = std::strncmp(term.name, "latency", 7) == 0;
    for (size_t k = 40; k + 1 < run.log.size(); k += 40) {
        const State& xt0 = run.log[k].x;
        State seen0 = term.seen ? term.seen(xt0, xt0.to_c()) : xt0;
        if (latency) seen0 = run.log[k - 1].x;
        const imcbf_quad_state_t x0 = seen0.to_c();
        if (imcbf_filter_predict_tube(&f, &x0, traj.data(), tube_h.data(), n + 1U) != IMCBF_OK) continue;
        TruthPlant plant(prm, 1e-8, 1e-9);
        plant.reset(xt0, run.log[k].t);
        TruthPlant open(prm, 1e-8, 1e-9);  // the same plan open loop, for comparison
        open.reset(xt0, run.log[k].t);
        imcbf_backup_slide_t slide_step, slide;
        (void)imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &traj[0], &slide_step);
        slide = slide_step;
        imcbf_quad_state_t xp = traj[0];
        State prev = xt0;  // the latency term sees the state one period old
        double t = 0.0;
        bool ok = true;
        for (uint32_t i = 0; i < n && ok; ++i) {
            const double dt = (i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt;
            imcbf_quad_input_t up;
            (void)imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &traj[i], &slide_step, &up);
            (void)imcbf_backup_slide_advance(&cfg.backup, static_cast<imcbf_real_t>(dt), &slide_step);
            const long periods = std::lround(dt / period);
            for (long j = 0; j < periods; ++j) {
                const State xt = plant.state();
                State seen = term.seen ? term.seen(xt, xt.to_c()) : xt;
                if (latency) seen = prev;
                prev = xt;
                const imcbf_quad_state_t xs = seen.to_c();
                imcbf_quad_input_t pi_now, pi_plan, u;
                if (imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &xs, &slide, &pi_now) != IMCBF_OK ||
                    imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &xp, &slide, &pi_plan) != IMCBF_OK) {
                    ok = false;
                    break;
                }
                u.throttle = std::clamp(up.throttle + (pi_now.throttle - pi_plan.throttle), cfg.model.throttle_min,
                                        cfg.model.throttle_max);
                for (int a = 0; a < 3; ++a) {
                    u.rate[a] = std::clamp(up.rate[a] + (pi_now.rate[a] - pi_plan.rate[a]), -cfg.model.rate_max[a],
                                           cfg.model.rate_max[a]);
                }
                t += period;
                plant.advance(Input::from_c(u), run.log[k].t + t, 1);
                open.advance(Input::from_c(up), run.log[k].t + t, 1);
                (void)imcbf_quad_predict_held(&cfg.model, &xp, &up, static_cast<imcbf_real_t>(period), &xp);
                (void)imcbf_backup_slide_advance(&cfg.backup, static_cast<imcbf_real_t>(period), &slide);
                const double adverse = fence_h(cfg.fence, State::from_c(xp).p) - fence_h(cfg.fence, plant.state().p);
                const double tube = static_cast<double>(tube_h[i + 1U]);
                max_adverse = std::max(max_adverse, adverse);
                max_tube = std::max(max_tube, tube);
                max_adverse_open = std::max(max_adverse_open,
                                            fence_h(cfg.fence, State::from_c(xp).p) - fence_h(cfg.fence, open.state().p));
                max_excess = std::max(max_excess, adverse - (m_int + tube));
                tube_T = tube;
            }
        }
        flows += ok ? 1 : 0;
    }
    std::printf("%s, tracked: %ld flows, largest h-lowering error %.3f m (open loop %.3f m), largest tube %.3f m, "
                "last flow's tube at the horizon %.3f m\n",
                term.name, flows, max_adverse, max_adverse_open, max_tube, tube_T);
    check(flows > 50, "tracked flows compared > 50", static_cast<double>(flows));
    check(max_excess <= 0.0, "h error - (m_int + tracked tube(t)) <= 0 (the term's tracked tube holds)", max_excess);
}

int run_terms()
{
    // true states every 0.1 s of an undisturbed paper-horizontal run (flip and stop at the wall)
    Scenario sc = builtin_scenario("paper-horizontal");
    sc.duration_s = 12.0;
    imcbf_exact_model_config(&sc.filter);
    const imcbf_real_t lo[3] = {-250.0, -50.0, 0.5};
    const imcbf_real_t hi[3] = {120.0, 50.0, 150.0};
    (void)imcbf_fence_set_box(&sc.filter.fence, lo, hi);
    const SimResult run = simulate(sc, true);
    const double dl = 0.0025;
    const std::vector<Term> terms = {
        {"attitude error 0.02 rad", [](imcbf_settings_t& s) { s.attitude_uncertainty = 0.02; },
         [](PlantParams&, const imcbf_quad_model_t&) {},
         [](const State& x, const imcbf_quad_state_t&) {
             State y = x;  // the filter sees the attitude tilted by 0.02 rad about a horizontal axis
             y.q = (x.q * tilt(0.02, Eigen::Vector3d(0.0, 1.0, 0.0))).normalized();
             return y;
         }},
        {"body-rate error 1 rad/s", [](imcbf_settings_t& s) { s.rate_uncertainty = 1.0; },
         [](PlantParams&, const imcbf_quad_model_t&) {},
         [](const State& x, const imcbf_quad_state_t&) {
             State y = x;
             y.w.y() += 1.0;
             return y;
         }},
        {"latency error 2.5 ms", [dl](imcbf_settings_t& s) { s.latency_uncertainty_s = static_cast<imcbf_real_t>(dl); },
         [](PlantParams&, const imcbf_quad_model_t&) {}, nullptr},
        {"rate lag 40 1/s against 50", [](imcbf_settings_t& s) { s.rate_lag_min = 40; },
         [](PlantParams& p, const imcbf_quad_model_t&) { p.rate_lag = 40.0; }, nullptr},
        {"rate lag 62.5 1/s against 50", [](imcbf_settings_t& s) { s.rate_lag_max = 62.5; },
         [](PlantParams& p, const imcbf_quad_model_t&) { p.rate_lag = 62.5; }, nullptr},
        {"thrust 5 % low", [](imcbf_settings_t& s) { s.thrust_uncertainty = 0.05; },
         [](PlantParams& p, const imcbf_quad_model_t&) { p.thrust_scale = 0.95; }, nullptr},
        {"thrust 5 % high", [](imcbf_settings_t& s) { s.thrust_uncertainty = 0.05; },
         [](PlantParams& p, const imcbf_quad_model_t&) { p.thrust_scale = 1.05; }, nullptr},
    };
    for (const Term& term : terms) {
        imcbf_config_t cfg = sc.filter;
        cfg.settings.latency_uncertainty_s = 0;  // each term alone
        // the flows are replayed open loop, so they are held to the open-loop fallback's tube
        cfg.settings.fallback = IMCBF_FALLBACK_PLAN;
        term.settings(cfg.settings);
        PlantParams prm = PlantParams::from_model(cfg.model);
        term.plant(prm, cfg.model);
        imcbf_filter_t f;
        if (imcbf_filter_init(&f, &cfg, plan.data(), static_cast<uint32_t>(plan.size())) != IMCBF_OK) {
            check(false, "filter init", 0.0);
            continue;
        }
        const uint32_t n = cfg.settings.steps;
        std::vector<imcbf_quad_state_t> traj(n + 1U);
        const double m_int = cfg.settings.integration_margin;
        double max_excess = -1e30, max_adverse = 0.0, tube_T = 0.0;
        long flows = 0;
        for (size_t k = 40; k + 1 < run.log.size(); k += 40) {
            const State& xt0 = run.log[k].x;
            State seen = term.seen ? term.seen(xt0, xt0.to_c()) : xt0;
            if (std::strncmp(term.name, "latency", 7) == 0) seen = run.log[k - 1].x;  // one period old
            const imcbf_quad_state_t x0 = seen.to_c();
            if (imcbf_filter_predict(&f, &x0, traj.data(), n + 1U) != IMCBF_OK) continue;
            TruthPlant plant(prm, 1e-8, 1e-9);
            plant.reset(xt0, run.log[k].t);
            double t = 0.0;
            imcbf_backup_slide_t slide;
            (void)imcbf_backup_slide_start(&cfg.fence, &cfg.backup, &traj[0], &slide);
            for (uint32_t i = 0; i < n; ++i) {
                imcbf_quad_input_t u;
                (void)imcbf_backup_control_slide(&cfg.model, &cfg.fence, &cfg.backup, &traj[i], &slide, &u);
                const double dt = (i < cfg.settings.fine_steps) ? cfg.settings.fine_step_dt : cfg.settings.step_dt;
                (void)imcbf_backup_slide_advance(&cfg.backup, static_cast<imcbf_real_t>(dt), &slide);
                t += dt;
                plant.advance(Input::from_c(u), run.log[k].t + t, 1);
                const State xm = State::from_c(traj[i + 1U]);
                const double adverse = fence_h(cfg.fence, xm.p) - fence_h(cfg.fence, plant.state().p);
                const double tube = static_cast<double>(imcbf_robust_margin(&cfg, static_cast<imcbf_real_t>(t)));
                max_adverse = std::max(max_adverse, adverse);
                max_excess = std::max(max_excess, adverse - (m_int + tube));
                tube_T = tube;
            }
            ++flows;
        }
        std::printf("%s: %ld flows, largest h-lowering error %.3f m, tube at the horizon %.3f m\n", term.name, flows,
                    max_adverse, tube_T);
        check(flows > 50, "flows compared > 50", static_cast<double>(flows));
        check(max_excess <= 0.0, "h error - (m_int + tube(t)) <= 0 (the term's tube holds)", max_excess);
        check(max_adverse > 0.02, "the mismatch is felt: h error > 2 cm (test can fail)", max_adverse);
        run_tracked(term, cfg, prm, run);
    }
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
    if (mode == "terms") return run_terms();
    std::fprintf(stderr, "usage: test_robust_truth tube|monitor|terms\n");
    return 2;
}
