/* SPDX-License-Identifier: Apache-2.0 */
#include "compare.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "backup_qp.hpp"
#include "cli_io.hpp"
#include "truth_sim.hpp"
#include "imcbf/imcbf.h"

namespace imcbf::cli {

using nlohmann::json;

namespace {

constexpr double kDuration = 5.0;   // s
constexpr double kPeriod = 0.01;    // s, 100 Hz (the generic engine's default control period)
constexpr int kSubsteps = 10;       // plant RK4 substeps per period
constexpr double kDesired = 2.0;    // rad/s^2, the paper's constant desired input

struct Trace {
    std::string name, kind;
    double gain;
    std::vector<double> t, theta, omega, u;
    std::vector<double> step_ns, flow_ns, solve_ns;
    long infeasible = 0;
};

void plant_step(double& th, double& om, double u, double dt)
{
    auto f = [&](double a, double b, double& da, double& db) {
        da = b;
        db = std::sin(a) + u;
    };
    double k1a, k1b, k2a, k2b, k3a, k3b, k4a, k4b;
    f(th, om, k1a, k1b);
    f(th + 0.5 * dt * k1a, om + 0.5 * dt * k1b, k2a, k2b);
    f(th + 0.5 * dt * k2a, om + 0.5 * dt * k2b, k3a, k3b);
    f(th + dt * k3a, om + dt * k3b, k4a, k4b);
    th += dt / 6.0 * (k1a + 2.0 * (k2a + k3a) + k4a);
    om += dt / 6.0 * (k1b + 2.0 * (k2b + k3b) + k4b);
}

double median(std::vector<double> v)
{
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

template <typename Controller>
Trace run(const std::string& name, const std::string& kind, double gain, Controller&& ctrl)
{
    Trace tr;
    tr.name = name;
    tr.kind = kind;
    tr.gain = gain;
    double th = 0.0, om = 0.0;
    const int n = static_cast<int>(std::lround(kDuration / kPeriod));
    for (int k = 0; k < n; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const double u = ctrl(th, om, tr);
        const auto t1 = std::chrono::steady_clock::now();
        tr.step_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
        tr.t.push_back(k * kPeriod);
        tr.theta.push_back(th);
        tr.omega.push_back(om);
        tr.u.push_back(u);
        for (int s = 0; s < kSubsteps; ++s) plant_step(th, om, u, kPeriod / kSubsteps);
    }
    return tr;
}

json metrics(const Trace& tr)
{
    double min_h = 1e30, dev = 0.0, tv = 0.0;
    const size_t n = tr.t.size();
    const size_t last = n - static_cast<size_t>(std::lround(1.0 / kPeriod));
    for (size_t k = 0; k < n; ++k) {
        min_h = std::min(min_h, std::min(1.0 - tr.theta[k] * tr.theta[k], 2.0 - tr.omega[k] * tr.omega[k]));
        dev += std::fabs(tr.u[k] - kDesired);
        if (k > last) tv += std::fabs(tr.u[k] - tr.u[k - 1]);
    }
    json j = {{"name", tr.name},
              {"kind", tr.kind},
              {"gain", tr.gain},
              {"step_time_ns", median(tr.step_ns)},
              {"max_violation", std::max(0.0, -min_h)},
              {"min_h", min_h},
              {"oscillation", tv},
              {"mean_abs_deviation_from_desired", dev / static_cast<double>(n)},
              {"final_theta_rad", tr.theta.back()}};
    if (tr.kind == "qp") {
        j["flow_and_sensitivity_ns"] = median(tr.flow_ns);
        j["qp_solve_ns"] = median(tr.solve_ns);
        j["infeasible_steps"] = tr.infeasible;
    }
    return j;
}

}  // namespace

int compare_pendulum(const std::string& json_path, const std::string& plot_path, const std::string& plot_script)
{
    imcbf_pendulum_params_t params;
    imcbf_pendulum_default_params(&params);
    imcbf_generic_model_t model;
    if (imcbf_pendulum_model(&model, &params) != IMCBF_OK) throw std::runtime_error("pendulum model rejected");
    std::vector<Trace> traces;
    // The regulation filter of (9), (10) in the paper's mode, through the library's generic engine.
    for (const double beta : {5.0, 50.0, 500.0}) {
        imcbf_settings_t s;
        imcbf_generic_default_settings(&s);
        s.mode = IMCBF_MODE_PAPER;
        s.beta = static_cast<imcbf_real_t>(beta);
        std::vector<imcbf_real_t> plan(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, 1U));
        imcbf_generic_filter_t f;
        if (imcbf_generic_init(&f, &model, &s, plan.data(), static_cast<uint32_t>(plan.size())) != IMCBF_OK) {
            throw std::runtime_error("generic filter rejected");
        }
        traces.push_back(run("regulation beta=" + std::to_string(static_cast<int>(beta)), "regulation", beta,
                             [&](double th, double om, Trace&) {
                                 const imcbf_real_t x[2] = {static_cast<imcbf_real_t>(th), static_cast<imcbf_real_t>(om)};
                                 const imcbf_real_t ud[1] = {static_cast<imcbf_real_t>(kDesired)};
                                 imcbf_real_t uo[1] = {0};
                                 (void)imcbf_generic_step(&f, x, ud, uo, (uint32_t)(sizeof uo / sizeof uo[0]), nullptr);
                                 return static_cast<double>(uo[0]);
                             }));
    }
    // The backup-set CBF QP with the same backup controller, horizon and sampling.
    const qp::AffineModel pm = qp::pendulum_model();
    for (const double alpha : {1.0, 50.0, 200.0, 400.0}) {
        qp::QpSettings qs;
        qs.alpha = alpha;
        traces.push_back(run("cbf-qp alpha=" + std::to_string(static_cast<int>(alpha)), "qp", alpha,
                             [&](double th, double om, Trace& tr) {
                                 const qp::Vec x = (qp::Vec(2) << th, om).finished();
                                 const qp::Vec ud = qp::Vec::Constant(1, kDesired);
                                 const qp::QpResult r = qp::backup_cbf_qp(pm, qs, x, ud);
                                 tr.flow_ns.push_back(r.flow_ns);
                                 tr.solve_ns.push_back(r.solve_ns);
                                 tr.infeasible += r.feasible ? 0 : 1;
                                 return r.u[0];
                             }));
    }
    json rows = json::array();
    std::vector<double> reg_ns, qp_ns;
    std::printf("%-22s %14s %14s %12s %14s %10s\n", "controller", "step_time_ns", "max_violation", "oscillation",
                "mean|u-u_des|", "min_h");
    for (const auto& tr : traces) {
        const json m = metrics(tr);
        rows.push_back(m);
        (tr.kind == "qp" ? qp_ns : reg_ns).insert((tr.kind == "qp" ? qp_ns : reg_ns).end(), tr.step_ns.begin(), tr.step_ns.end());
        std::printf("%-22s %14.0f %14.5f %12.4f %14.4f %10.4f\n", tr.name.c_str(), m["step_time_ns"].get<double>(),
                    m["max_violation"].get<double>(), m["oscillation"].get<double>(),
                    m["mean_abs_deviation_from_desired"].get<double>(), m["min_h"].get<double>());
    }
    const double ratio = median(qp_ns) / std::max(1.0, median(reg_ns));
    std::printf("time_ratio_qp_over_regulation (medians over all steps) = %.1f\n", ratio);
    std::printf("oscillation = total variation of the applied input over the last second, rad/s^2\n");
    const json j = {{"model", "pendulum"}, {"duration_s", kDuration}, {"control_period_s", kPeriod},
                    {"desired_input", kDesired}, {"controllers", rows}, {"time_ratio_qp_over_regulation", ratio}};
    if (!json_path.empty()) write_text(json_path, j.dump(2) + "\n");
    if (!plot_path.empty()) {
        const TempFile tmp(".csv");  // the traces the plot is drawn from, removed afterwards
        const std::string& csv = tmp.path();
        std::ostringstream out;
        out << "controller,t,theta,omega,u\n";
        for (const auto& tr : traces) {
            for (size_t k = 0; k < tr.t.size(); ++k) {
                out << tr.name << "," << tr.t[k] << "," << tr.theta[k] << "," << tr.omega[k] << "," << tr.u[k] << "\n";
            }
        }
        write_text(csv, out.str());
        const int rc = run_program({"/usr/bin/python3", plot_script, csv, plot_path});
        if (rc != 0) {
            std::fprintf(stderr, "imcbf compare: plotting '%s' failed (plot_compare.py exit %d)\n", plot_path.c_str(), rc);
            return kExitUsage;
        }
    }
    return 0;
}

namespace {

// One controller's run of the quadrotor comparison: its log and its step times.
struct QuadRow {
    std::string name, kind;
    double gain;
    truth::SimResult r;
    std::vector<double> ns;
    long infeasible = 0;
};

// The regulation filter with gain beta.
QuadRow fly_regulation(const truth::Scenario& sc, double beta)
{
    QuadRow row{"regulation beta=" + std::to_string(static_cast<int>(beta)), "regulation", beta, {}, {}, 0};
    truth::Scenario s = sc;
    s.filter.settings.beta = static_cast<imcbf_real_t>(beta);
    std::vector<imcbf_real_t> plan(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS));
    imcbf_filter_t f;
    if (imcbf_filter_init(&f, &s.filter, plan.data(), static_cast<uint32_t>(plan.size())) != IMCBF_OK) {
        throw std::runtime_error("filter rejected");
    }
    const truth::ExternalFilter ext = [&](const imcbf_quad_state_t& nav, const imcbf_quad_input_t& pilot) {
        imcbf_quad_input_t out;
        const auto t0 = std::chrono::steady_clock::now();
        (void)imcbf_filter_step(&f, &nav, &pilot, &out, nullptr);
        row.ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
        return out;
    };
    row.r = truth::simulate(s, true, &ext);
    return row;
}

// The backup-set CBF QP with class-K gain alpha.
QuadRow fly_qp(const truth::Scenario& sc, const qp::AffineModel& qm, double alpha)
{
    QuadRow row{"cbf-qp alpha=" + std::to_string(static_cast<int>(alpha)), "qp", alpha, {}, {}, 0};
    qp::QpSettings qs;
    qs.alpha = alpha;
    qs.steps = 100;
    qs.dt = 0.03;  // 3 s; C dt = 1.5 keeps RK4 on the rate lag well inside its stability region
    const truth::ExternalFilter ext = [&](const imcbf_quad_state_t& nav, const imcbf_quad_input_t& pilot) {
        const auto t0 = std::chrono::steady_clock::now();
        const qp::Vec ud = (qp::Vec(4) << imcbf_quad_thrust_accel(&sc.filter.model, pilot.throttle), pilot.rate[0],
                            pilot.rate[1], pilot.rate[2]).finished();
        const qp::QpResult r = qp::backup_cbf_qp(qm, qs, qp::from_quad_state(nav), ud);
        imcbf_quad_input_t out;
        out.throttle = static_cast<imcbf_real_t>(qp::throttle_for(sc.filter.model, r.u[0]));
        for (int i = 0; i < 3; ++i) out.rate[i] = static_cast<imcbf_real_t>(r.u[1 + i]);
        row.infeasible += r.feasible ? 0 : 1;
        row.ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
        return out;
    };
    row.r = truth::simulate(sc, true, &ext);
    return row;
}

}  // namespace

int compare_quadrotor(const std::string& json_path)
{
    // The approach of paper-horizontal: 60 m from the wall at 115 km/h, the pilot keeps pushing.
    truth::Scenario sc = truth::builtin_scenario("paper-horizontal");
    sc.initial.p = Eigen::Vector3d(60.0, 0.0, 20.0);
    sc.initial.v = Eigen::Vector3d(32.0, 0.0, 0.0);
    sc.duration_s = 5.0;
    std::vector<QuadRow> rows;
    for (const double beta : {2.0, 10.0}) rows.push_back(fly_regulation(sc, beta));
    const qp::AffineModel qm = qp::quadrotor_model(sc.filter);
    for (const double alpha : {1.0, 20.0}) rows.push_back(fly_qp(sc, qm, alpha));
    json out = json::array();
    std::vector<double> reg_ns, qp_ns;
    std::printf("%-22s %14s %14s %12s %16s %12s %10s\n", "controller", "step_time_ns", "max_violation", "oscillation",
                "mean|w-w_des|", "closest_m", "infeasible");
    for (const auto& row : rows) {
        const auto& log = row.r.log;
        const size_t n = log.size();
        const size_t last = n - static_cast<size_t>(std::lround(1.0 / sc.filter.settings.control_period));
        double tv = 0.0, dev = 0.0;
        for (size_t k = 0; k < n; ++k) {
            Eigen::Vector3d d;
            for (int i = 0; i < 3; ++i) d[i] = log[k].applied.rate[i] - log[k].pilot.rate[i];
            dev += d.norm();
            if (k > last) tv += std::fabs(static_cast<double>(log[k].applied.rate[1] - log[k - 1].applied.rate[1]));
        }
        const json m = {{"name", row.name}, {"kind", row.kind}, {"gain", row.gain}, {"step_time_ns", median(row.ns)},
                        {"max_violation", std::max(0.0, -row.r.min_distance_m)}, {"min_distance_m", row.r.min_distance_m},
                        {"violations", row.r.violations}, {"oscillation", tv},
                        {"mean_abs_deviation_from_desired", dev / static_cast<double>(n)}, {"infeasible_steps", row.infeasible}};
        out.push_back(m);
        (row.kind == "qp" ? qp_ns : reg_ns).insert((row.kind == "qp" ? qp_ns : reg_ns).end(), row.ns.begin(), row.ns.end());
        std::printf("%-22s %14.0f %14.5f %12.3f %16.4f %12.4f %10ld\n", row.name.c_str(), median(row.ns),
                    std::max(0.0, -row.r.min_distance_m), tv, dev / static_cast<double>(n), row.r.min_distance_m, row.infeasible);
    }
    const double ratio = median(qp_ns) / std::max(1.0, median(reg_ns));
    std::printf("time_ratio_qp_over_regulation (medians over all steps) = %.1f\n", ratio);
    std::printf("oscillation = total variation of the applied pitch rate over the last second, rad/s; deviation in rad/s\n");
    const json j = {{"model", "quadrotor"}, {"scenario", "paper-horizontal approach (60 m, 115 km/h)"},
                    {"controllers", out}, {"time_ratio_qp_over_regulation", ratio}};
    if (!json_path.empty()) write_text(json_path, j.dump(2) + "\n");
    return 0;
}

}  // namespace imcbf::cli
