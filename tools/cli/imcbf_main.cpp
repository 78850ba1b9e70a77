/* SPDX-License-Identifier: Apache-2.0 */
// The imcbf program: closed-loop simulation on the truth plant and the accuracy study.
//   imcbf sim <scenario|file.json> [--json F] [--csv F] [--plot F.png] [--disturbed] [--mode M]
//   imcbf accuracy [--json F] [--states N] [--seed S]
//   imcbf paper [--out DIR] [--disturbed] [--margins] [--exact-model]   (the main job: the paper's test cases side by side)
//   imcbf compare pendulum|quadrotor [--json F] [--plot F.png]   (the paper's Fig. 4; plot: pendulum)
//   imcbf scenarios
//   imcbf sim --replay FILE [--json F]   (rerun a campaign/falsify reproducer exactly)
//   [mpirun -np N] imcbf campaign [--plant model|truth] [--runs N] [--first-run K] [--seed S] [--duration T]
//                  [--json F] [--reproducers DIR] [--worst FILE] [population options]
//   imcbf falsify [--plant model|truth] [--evaluations N] [--seed S] [--segments K] [--json F] [--worst FILE]
//                 [population options]
//   population options (truth plant; campaign.hpp Population): --latency --latency-offset
//     --latency-jitter --wind-max --gust-max --drag-linear-max --drag-quadratic-max --rate-lag-min
//     --rate-lag-max --thrust-error --noise-scale. The filter gets the one configuration derived
//     from the population's bounds (imcbf_airframe_config).
// Exit codes: see kExitCodes below (printed by --help).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include "accuracy.hpp"
#include "campaign_cmd.hpp"
#include "cli_io.hpp"
#include "compare.hpp"
#include "scenario_file.hpp"
#include "truth_sim.hpp"


using nlohmann::json;
using namespace imcbf;

namespace {

json state_json(const truth::State& s)
{
    return {{"position_m", {s.p.x(), s.p.y(), s.p.z()}},
            {"quaternion_wxyz", {s.q.w(), s.q.x(), s.q.y(), s.q.z()}},
            {"velocity_mps", {s.v.x(), s.v.y(), s.v.z()}},
            {"rates_radps", {s.w.x(), s.w.y(), s.w.z()}}};
}

constexpr const char* kExitCodes =
    "Exit codes (every subcommand; a safety failure outranks a missed target):\n"
    "  0    success\n"
    "  1    safety failure: a run crossed the fence (sim, paper, campaign, sim --replay), an h_I was\n"
    "       overstated (accuracy), min robustness < 0 (falsify)\n"
    "  2    bad usage, bad input (option or file), or an output path that cannot be written\n"
    "       (checked before any work starts)\n"
    "  3    a quality target missed with no safety failure: a paper target (speed, closest approach,\n"
    "       braking efficiency), a reproducer that does not reproduce its min h, a falsification\n"
    "       that found no start in S_I\n"
    "  130  interrupted (SIGINT or SIGTERM; campaign and falsify print a partial summary first)";

// A finite number in [lo, hi] (CLI11's Range lets NaN through).
CLI::Validator finite_in(double lo, double hi)
{
    std::ostringstream desc;
    desc << "FINITE in [" << lo << ", " << hi << "]";
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (text.empty() || end == nullptr || *end != '\0') return "'" + text + "' is not a number";
            if (!std::isfinite(v)) return "'" + text + "' is not finite";
            if (v < lo || v > hi) {
                std::ostringstream m;
                m << text << " is not in [" << lo << ", " << hi << "]";
                return m.str();
            }
            return std::string();
        },
        desc.str());
}

// A whole number written in decimal digits, in [lo, hi] (no sign, no exponent, no wrap-around).
CLI::Validator whole_in(unsigned long long lo, unsigned long long hi)
{
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
                return "'" + text + "' is not a whole number (decimal digits)";
            }
            errno = 0;
            const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
            if (errno == ERANGE || v < lo || v > hi) {
                return text + " is not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
            }
            return std::string();
        },
        "WHOLE in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void write_csv(const std::string& path, const truth::SimResult& r)
{
    std::ostringstream out;
    out << "t,px,py,pz,vx,vy,vz,speed,h,thr_pilot,thr_out,roll_pilot,roll_out,pitch_pilot,pitch_out,yaw_pilot,yaw_out,"
           "lambda,h_implicit,status\n";
    char line[512];
    for (const auto& rec : r.log) {
        std::snprintf(line, sizeof line,
                      "%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d\n",
                      rec.t, rec.x.p.x(), rec.x.p.y(), rec.x.p.z(), rec.x.v.x(), rec.x.v.y(), rec.x.v.z(), rec.x.v.norm(),
                      rec.h_true, static_cast<double>(rec.pilot.throttle), static_cast<double>(rec.applied.throttle),
                      static_cast<double>(rec.pilot.rate[0]), static_cast<double>(rec.applied.rate[0]),
                      static_cast<double>(rec.pilot.rate[1]), static_cast<double>(rec.applied.rate[1]),
                      static_cast<double>(rec.pilot.rate[2]), static_cast<double>(rec.applied.rate[2]),
                      static_cast<double>(rec.diag.lambda), static_cast<double>(rec.diag.h_implicit),
                      static_cast<int>(rec.diag.status));
        out << line;
    }
    cli::write_text(path, out.str());
}

// The fence as plot_sim.py and readers take it: faces {normal . p <= offset_m} and keep-out cylinders.
json fence_json(const imcbf_fence_t& f)
{
    json hs = json::array(), cy = json::array();
    for (uint32_t i = 0; i < f.n_halfspaces; ++i) {
        const imcbf_halfspace_t& h = f.halfspaces[i];
        hs.push_back({{"normal", {h.normal[0], h.normal[1], h.normal[2]}}, {"offset_m", h.offset}});
    }
    for (uint32_t i = 0; i < f.n_cylinders; ++i) {
        const imcbf_cylinder_t& c = f.cylinders[i];
        cy.push_back({{"center_m", {c.center[0], c.center[1]}}, {"radius_m", c.radius}});
    }
    return {{"form", f.form == IMCBF_FENCE_PAPER_BOX ? "paper_box" : "distance"}, {"halfspaces", hs}, {"cylinders", cy}};
}

json sim_json(const truth::Scenario& sc, const truth::SimResult& r, double wall_s)
{
    json j = {{"scenario", sc.name},
              {"top_speed_kmh", r.top_speed_kmh},
              {"peak_descent_kmh", r.peak_descent_kmh},
              {"min_distance_m", r.min_distance_m},
              {"start_distance_m", r.start_distance_m},
              {"first_period_min_distance_m", r.first_period_min_distance_m},
              {"min_lambda", r.min_lambda},
              {"violations", r.violations},
              {"samples", r.samples},
              {"braking_start_distance_m", r.braking_start_distance_m},
              {"braking_start_speed_kmh", 3.6 * r.braking_start_speed_mps},
              {"braking_distance_m", r.braking_distance_m},
              {"braking_lower_bound_m", r.braking_lower_bound_m},
              {"nlopt_stopping_distance_m", r.nlopt_stopping_distance_m},
              {"braking_efficiency", r.braking_efficiency},
              {"held_at_face_s", r.held_time_s},
              {"held_tangential_mps", r.held_tangential_mps},
              {"held_tangential_asked_mps", r.held_tangential_asked_mps},
              {"braking_efficiency_nlopt", r.braking_efficiency_nlopt},
              {"step_errors", r.step_errors},
              {"final_state", state_json(r.final_state)},
              {"mode", sc.filter.settings.mode == IMCBF_MODE_CERTIFIED ? "certified" : "paper"},
              {"plant", {{"drag_linear_per_s", sc.plant.drag_linear},
                         {"drag_quadratic_per_m", sc.plant.drag_quadratic},
                         {"latency_s", sc.nav.latency_s},
                         {"noise_position_m", sc.nav.noise_position_m},
                         {"rtol", sc.rtol}}},
              {"fence", fence_json(sc.filter.fence)},
              {"wall_time_s", wall_s}};
    j["status_counts"] = cli::status_counts_json(r.status_count);
    // the robust margins the filter used (its uncertainty model and the derived tube) and what
    // the monitor saw
    imcbf_robust_tube_t tube{};
    (void)imcbf_robust_tube_derive(&sc.filter.model, &sc.filter.backup, &sc.filter.settings, &tube);
    j["robust"] = {{"latency_compensation_s", sc.robust.compensate_latency ? sc.robust.nav_delay_s : 0.0},
                   {"position_uncertainty_m", sc.filter.settings.position_uncertainty},
                   {"velocity_uncertainty_mps", sc.filter.settings.velocity_uncertainty},
                   {"model_error_accel_mps2", sc.filter.settings.model_error_accel},
                   {"latency_uncertainty_s", sc.filter.settings.latency_uncertainty_s},
                   {"tube_position_m", tube.position_m},
                   {"tube_velocity_mps", tube.velocity_mps},
                   {"tube_accel_mps2", tube.accel_mps2},
                   {"tube_attitude_rad", tube.attitude_rad},
                   {"monitor_comparisons", r.monitor_comparisons},
                   {"monitor_exceedances", r.monitor_exceedances},
                   {"monitor_accel_flags", r.monitor_accel_flags},
                   {"monitor_latency_flags", r.monitor_latency_flags},
                   {"monitor_flags_seen", r.monitor_flags_seen},
                   {"monitor_rate_lag_fit_min", r.monitor_rate_lag_fit_min},
                   {"monitor_rate_lag_fit_max", r.monitor_rate_lag_fit_max},
                   {"monitor_position_error_max_m", r.monitor_position_error_max_m},
                   {"monitor_velocity_error_max_mps", r.monitor_velocity_error_max_mps},
                   {"monitor_accel_residual_max_mps2", r.monitor_accel_residual_max_mps2}};
    return j;
}

// --margins: the filter and the latency compensation of the default airframe (imcbf_airframe.h),
// on a plant that has the latency compensated (a plant without navigation latency gets the
// airframe's nominal latency; --disturbed already gives it).
void apply_default_airframe(truth::Scenario& sc)
{
    imcbf_airframe_t af;
    imcbf_default_airframe(&af);
    truth::apply_airframe(sc, af);
    if (sc.nav.latency_s <= 0.0) sc.nav.latency_s = static_cast<double>(af.latency_s);
    sc.name += "+margins";
}

// The configuration a run flies: a disturbed plant (a real drone: drag, 25 ms of latency, noise)
// is flown with the safe default (imcbf_default_config: the default airframe, and the latency
// compensation), unless --exact-model asks for the exact-model settings or a scenario file
// configures its own latency compensation (its airframe or robust section); --margins flies the
// default airframe on any plant.
void choose_filter(truth::Scenario& sc, bool disturbed, bool margins, bool exact_model)
{
    if (disturbed) truth::add_disturbances(sc);
    if (margins || (disturbed && !exact_model && !sc.robust.compensate_latency)) apply_default_airframe(sc);
    if (exact_model) sc.name += "+exact-model";
}

int run_plot(const std::string& csv, const std::string& png, const truth::Scenario& sc)
{
    return cli::run_program({"/usr/bin/python3", cli::plot_script("plot_sim.py"), csv, png, sc.name, fence_json(sc.filter.fence).dump()});
}

// The per-step CSV (csv_out) and the plot (drawn from csv_out, or from a temporary CSV that is
// removed afterwards); 0, or 2 when the plot failed (the script's own message is above).
int write_log_and_plot(const truth::Scenario& sc, const truth::SimResult& r, const std::string& csv_out,
                       const std::string& plot_out, const char* who)
{
    if (!csv_out.empty()) write_csv(csv_out, r);
    if (plot_out.empty()) return cli::kExitOk;
    std::unique_ptr<cli::TempFile> tmp;
    std::string csv = csv_out;
    if (csv.empty()) {
        tmp = std::make_unique<cli::TempFile>(".csv");
        csv = tmp->path();
        write_csv(csv, r);
    }
    const int rc = run_plot(csv, plot_out, sc);
    if (rc != 0) {
        std::cerr << who << ": plotting '" << plot_out << "' failed (plot_sim.py exit " << rc << ")\n";
        return cli::kExitUsage;
    }
    return cli::kExitOk;
}

// imcbf scenarios: each built-in scenario with what it flies.
void list_scenarios()
{
    const std::vector<std::pair<std::string, std::string>> what = {
        {"paper-horizontal", "the paper's Fig. 5a: accelerate toward the wall at x = 120 m past 107 km/h and keep pushing"},
        {"horizontal-150", "the same approach toward the wall past 150 km/h"},
        {"paper-freefall", "the paper's Fig. 5b: radio loss at 70 m, no commands; the barrier is 0.5 m above the ground"},
        {"wall-slide", "45 degrees into the face x = 50 m at 20 m/s, pushing on: the filter holds at the face and slides along it"},
    };
    for (const auto& n : truth::builtin_names()) {
        const truth::Scenario sc = truth::builtin_scenario(n);
        std::string desc;
        for (const auto& w : what) {
            if (w.first == n) desc = w.second;
        }
        std::printf("%-18s %s\n%-18s start [%.0f, %.0f, %.0f] m at %.1f m/s, %.1f s of flight\n", n.c_str(), desc.c_str(), "",
                    sc.initial.p.x(), sc.initial.p.y(), sc.initial.p.z(), sc.initial.v.norm(), sc.duration_s);
    }
}

struct PaperRow {
    std::string metric, paper, target;
    double value;
    bool ok;
};

int run_paper(const std::string& out_dir, bool disturbed, bool margins, bool exact_model, bool tty)
{
    cli::make_directories(out_dir);
    json all = json::array();
    bool all_ok = true, safe = true;
    std::printf("%-26s %-26s %-18s %12s  %-12s %s\n", "scenario", "figure", "paper (sim)", "imcbf", "target", "");
    for (const std::string name : {"paper-horizontal", "paper-freefall", "horizontal-150", "wall-slide"}) {
        truth::Scenario sc = truth::builtin_scenario(name);
        choose_filter(sc, disturbed, margins, exact_model);
        const bool robust = sc.robust.compensate_latency;
        if (tty) std::cerr << "imcbf paper: " << sc.name << "...\n";
        const auto t0 = std::chrono::steady_clock::now();
        truth::SimResult r = truth::simulate(sc, true);
        if (name != "paper-freefall" && name != "wall-slide") truth::compute_braking_efficiency(sc, r);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::string base = out_dir + "/" + sc.name;
        write_csv(base + ".csv", r);
        json j = sim_json(sc, r, wall);
        cli::write_text(base + ".json", j.dump(2) + "\n");
        all.push_back(j);
        std::vector<PaperRow> rows;
        const bool clear = r.min_distance_m > 0.0 && r.violations == 0;
        if (name == "wall-slide") {
            // beyond the paper, whose single blend weight stops all motion at a wall
            const double half = 0.5 * r.held_tangential_asked_mps;
            rows.push_back({"held at the face s", "-", "> 0", r.held_time_s, r.held_time_s > 0.0});
            rows.push_back({"tangential speed m/s", "-", ">= " + std::to_string(half).substr(0, 4), r.held_tangential_mps,
                            r.held_time_s > 0.0 && r.held_tangential_mps >= half});
            rows.push_back({"closest approach m", "-", "> 0", r.min_distance_m, clear});
        } else if (name == "paper-freefall") {
            rows.push_back({"peak descent km/h", "70", ">= 60", r.peak_descent_kmh, r.peak_descent_kmh >= 60.0});
            rows.push_back({"stop above barrier m", "1.2", "(0, 2]", r.min_distance_m, clear && r.min_distance_m <= 2.0});
        } else {
            const double top = name == "paper-horizontal" ? 107.0 : 150.0;
            rows.push_back({"top speed km/h", name == "paper-horizontal" ? "107" : "-", ">= " + std::to_string(static_cast<int>(top)),
                            r.top_speed_kmh, r.top_speed_kmh >= top});
            const double closest_max = robust ? 1.0 : 0.5;  // the margins may cost up to 1 m
            rows.push_back({"closest approach m", name == "paper-horizontal" ? "0.12" : "-", robust ? "(0, 1.0]" : "(0, 0.5]",
                            r.min_distance_m, clear && r.min_distance_m <= closest_max});
            rows.push_back({"braking start m", name == "paper-horizontal" ? "15 (hardware)" : "-", "-", r.braking_start_distance_m, true});
            // against the analytic lower bound of the stopping distance (proofs/theory.md section 8)
            rows.push_back({"braking efficiency", "1.4-1.5 (est.)", "<= 1.25", r.braking_efficiency,
                            r.braking_efficiency >= 1.0 && r.braking_efficiency <= 1.25});
            // against the NLopt multi-start, whose best stop is never shorter than the bound
            rows.push_back({"braking eff. vs NLopt", "-", "<= 1.2", r.braking_efficiency_nlopt,
                            r.nlopt_stopping_distance_m >= r.braking_lower_bound_m && r.braking_efficiency_nlopt <= 1.2});
        }
        rows.push_back({"min lambda", "> 0 (hardware)", "> 0", r.min_lambda, r.min_lambda > 0.0});
        rows.push_back({"violations", "0", "0", static_cast<double>(r.violations), r.violations == 0});
        safe = safe && clear;
        for (const auto& row : rows) {
            // "min lambda > 0" is the one target the default gives up on purpose: the sharp
            // regulation (10) hands the flip to the backup (lambda = 0) to brake near the
            // time-optimal distance (docs/user-guide.md section 8); it is printed, not gated.
            const bool gated = row.metric != "min lambda";
            std::printf("%-26s %-26s %-18s %12.3f  %-12s %s\n", sc.name.c_str(), row.metric.c_str(), row.paper.c_str(),
                        row.value, row.target.c_str(), row.ok ? "ok" : (gated ? "MISSED" : "not gated"));
            all_ok = all_ok && (row.ok || !gated);
        }
        const int plot_rc = run_plot(base + ".csv", base + ".png", sc);
        if (plot_rc != 0) {
            std::cerr << "imcbf paper: plotting '" << base << ".png' failed (plot_sim.py exit " << plot_rc << ")\n";
            return cli::kExitUsage;
        }
    }
    cli::write_text(out_dir + "/summary.json", all.dump(2) + "\n");
    std::printf("braking efficiency = braking distance (from lambda < 0.99 to the stop) / analytic lower bound of the "
                "stopping distance (proofs/theory.md section 8); vs NLopt = the same over the best of 4 NLopt "
                "starts, which is never below the bound\n");
    std::printf("min lambda = 0 by design of the default regulation ((10) with beta 2 1/m sharpened by the approach "
                "speed): the backup takes the flip; (19) with beta 2 keeps lambda > 0 at a braking efficiency of 3.4 "
                "(user guide section 8)\n");
    if (!safe) return cli::kExitSafety;
    return all_ok ? cli::kExitOk : cli::kExitTarget;
}

// ---------------------------------------------------------------- the subcommands
// Each subcommand: its options (a struct), add_<name> declares them on the program, run_<name>
// checks its output paths before any work and runs it.

// --progress / --no-progress as two plain flags (a negated flag's help would show "{false}")
void add_progress_flags(CLI::App* sub, bool& progress)
{
    sub->add_flag_callback("--progress", [&progress] { progress = true; },
                           "progress bar on stderr (default: when stderr is a terminal)");
    sub->add_flag_callback("--no-progress", [&progress] { progress = false; }, "no progress bar");
}

// The truth-plant population of campaign and falsify (campaign.hpp Population).
void add_population_options(CLI::App* sub, campaign::Population& pop)
{
    sub->add_option("--latency", pop.latency_s, "truth plant: nominal navigation latency, s")->check(finite_in(0.0, 0.1));
    sub->add_option("--latency-offset", pop.latency_offset_max_s, "truth plant: a run's mean latency within nominal +- this, s")
        ->check(finite_in(0.0, 0.05));
    sub->add_option("--latency-jitter", pop.latency_jitter_max_s, "truth plant: jitter amplitude drawn up to this, s")
        ->check(finite_in(0.0, 0.05));
    sub->add_option("--wind-max", pop.wind_max_mps, "truth plant: mean wind drawn up to this, m/s")->check(finite_in(0.0, 30.0));
    sub->add_option("--gust-max", pop.gust_max_mps, "truth plant: gust amplitude drawn up to this, m/s")->check(finite_in(0.0, 30.0));
    sub->add_option("--drag-linear-max", pop.drag_linear_max, "truth plant: k1 drawn up to this, 1/s")->check(finite_in(0.0, 10.0));
    sub->add_option("--drag-quadratic-max", pop.drag_quadratic_max, "truth plant: k2 drawn up to this, 1/m")->check(finite_in(0.0, 1.0));
    sub->add_option("--rate-lag-min", pop.rate_lag_min, "truth plant: rate lag C drawn from this, 1/s")->check(finite_in(0.1, 1000.0));
    sub->add_option("--rate-lag-max", pop.rate_lag_max, "truth plant: ... up to this, 1/s")->check(finite_in(0.1, 1000.0));
    sub->add_option("--thrust-error", pop.thrust_error_max, "truth plant: thrust scale drawn in 1 +- this")->check(finite_in(0.0, 0.49));
    sub->add_option("--noise-scale", pop.noise_scale, "truth plant: factor on the navigation noise levels")->check(finite_in(0.0, 10.0));
}

// The --json, --csv and --plot paths of sim, accuracy and compare, checked before any work.
void check_outputs(const std::string& json_out, const std::string& csv_out, const std::string& plot_out)
{
    if (!json_out.empty()) cli::check_output_file("--json", json_out);
    if (!csv_out.empty()) cli::check_output_file("--csv", csv_out);
    if (!plot_out.empty()) cli::check_plot_file("--plot", plot_out);
}

// ------------------------------------------------ imcbf sim
struct SimCmd {
    CLI::App* app = nullptr;
    std::string scenario, replay_file, json_out, csv_out, plot_out, mode;
    bool disturbed = false, margins = false, exact_model = false, no_opt = false;
    double beta = 0.0;
};

void add_sim(CLI::App& app, SimCmd& c)
{
    auto* sim = c.app = app.add_subcommand("sim", "closed-loop run of a built-in scenario or a JSON scenario file");
    sim->add_option("scenario", c.scenario, "paper-horizontal, horizontal-150, paper-freefall, wall-slide, or FILE.json");
    sim->add_option("--replay", c.replay_file, "rerun a reproducer written by imcbf campaign or imcbf falsify (with --json; "
                                               "--csv and --plot for truth-plant reproducers)")
        ->excludes("scenario");
    sim->add_option("--json", c.json_out, "write the summary as JSON");
    sim->add_option("--csv", c.csv_out, "write the per-step log as CSV");
    sim->add_option("--plot", c.plot_out, "write a PNG plot (needs /usr/bin/python3 with matplotlib)");
    sim->add_flag("--disturbed", c.disturbed, "add drag, wind, 25 ms navigation latency and noise, flown with the safe default "
                                               "(the default airframe and latency compensation)");
    sim->add_flag("--margins", c.margins, "the default airframe (imcbf_airframe.h): the filter it derives and latency compensation");
    sim->add_flag("--exact-model", c.exact_model, "fly the exact-model settings (imcbf_exact_model_config: no margins, no latency "
                                                  "compensation), with --disturbed too")
        ->excludes("--margins");
    sim->add_option("--mode", c.mode, "override the filter mode (paper: with the paper's backup, no slide)")
        ->check(CLI::IsMember({"certified", "paper"}));
    sim->add_flag("--no-braking-optimum", c.no_opt, "skip the NLopt multi-start check of the braking reference (the analytic "
                                                      "lower bound is always computed)");
    sim->add_option("--beta", c.beta, "override the regulation gain beta: 1/m for (10) on a distance-form fence, 1/m^2 on the "
                                      "paper form, 1/s for (19)")->default_str("the scenario's")->check(finite_in(1e-6, 1e6));
}

// imcbf sim --replay FILE: rerun a reproducer of imcbf campaign or imcbf falsify.
int run_sim_replay(const SimCmd& c)
{
    if (c.disturbed || c.margins || c.exact_model || !c.mode.empty() || c.beta > 0.0) {
        throw std::invalid_argument("sim --replay: only --json, --csv and --plot apply (a reproducer fixes the plant, "
                                    "the margins and the filter)");
    }
    json file;
    const campaign::RunSpec spec = cli::read_reproducer(c.replay_file, &file);
    const bool logged = !c.csv_out.empty() || !c.plot_out.empty();
    if (logged && spec.plant != campaign::Plant::Truth) {
        throw std::invalid_argument("sim --replay: --csv and --plot need a truth-plant reproducer (the model plant "
                                    "keeps no per-step log)");
    }
    const int rc = cli::run_replay(spec, file, c.replay_file, c.json_out);
    if (logged) {
        truth::Scenario sc = campaign::truth_scenario_of(spec);
        sc.name = "replay-" + std::string(campaign::plant_name(spec.plant)) + "-s" + std::to_string(spec.seed) + "-i" +
                  std::to_string(spec.index);
        const truth::SimResult r = truth::simulate(sc, true);
        const int plot_rc = write_log_and_plot(sc, r, c.csv_out, c.plot_out, "imcbf sim --replay");
        if (plot_rc != 0) return plot_rc;
    }
    return rc;
}

int run_sim(const SimCmd& c, bool tty)
{
    check_outputs(c.json_out, c.csv_out, c.plot_out);
    if (!c.replay_file.empty()) return run_sim_replay(c);
    if (c.scenario.empty()) throw std::invalid_argument("sim: give a scenario or --replay FILE");
    truth::Scenario sc = cli::resolve_scenario(c.scenario);
    choose_filter(sc, c.disturbed, c.margins, c.exact_model);
    if (c.beta > 0.0) sc.filter.settings.beta = static_cast<imcbf_real_t>(c.beta);
    if (!c.mode.empty()) sc.filter.settings.mode = (c.mode == "paper") ? IMCBF_MODE_PAPER : IMCBF_MODE_CERTIFIED;
    if (c.mode == "paper") sc.filter.backup.slide_decel = 0.0;  // the paper mode needs the paper's backup
    imcbf_validation_t report;
    if (imcbf_validate_config(&sc.filter, &report) != IMCBF_OK) {
        throw std::invalid_argument("sim: the configuration with --beta/--mode is rejected by the library: " +
                                    cli::validation_text(report));
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (tty) std::cerr << "imcbf sim: " << sc.name << " (" << sc.duration_s << " s of flight)...\n";
    truth::SimResult r = truth::simulate(sc, !c.csv_out.empty() || !c.plot_out.empty());
    if (tty && !c.no_opt) std::cerr << "imcbf sim: braking reference (lower bound, NLopt multi-start)...\n";
    truth::compute_braking_efficiency(sc, r, c.no_opt ? 0 : 4);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const json j = sim_json(sc, r, wall);
    std::cout << j.dump(2) << "\n";
    if (!c.json_out.empty()) cli::write_text(c.json_out, j.dump(2) + "\n");
    const int plot_rc = write_log_and_plot(sc, r, c.csv_out, c.plot_out, "imcbf sim");
    if (plot_rc != 0) return plot_rc;
    return r.violations == 0 ? cli::kExitOk : cli::kExitSafety;
}

// ------------------------------------------------ imcbf accuracy
struct AccuracyCmd {
    CLI::App* app = nullptr;
    std::string json_out, only_config;
    int n_states = 1000;
    uint64_t seed = 2022;
};

void add_accuracy(CLI::App& app, AccuracyCmd& c)
{
    auto* acc = c.app = app.add_subcommand("accuracy", "h_I of each onboard integrator against CVODE (rtol 1e-10)");
    acc->add_option("--json", c.json_out, "write the table as JSON");
    acc->add_option("--states", c.n_states, "size of the standard state set")->check(whole_in(1, 1000000));
    acc->add_option("--seed", c.seed, "seed of the standard state set")->check(whole_in(0, UINT64_MAX));
    acc->add_option("--config", c.only_config, "measure only the configuration of this name (see the table)");
}

// One row of the accuracy table: printed, and returned as its JSON object.
json accuracy_row(const truth::AccuracyRow& r, const truth::AccuracyConfig& cfg)
{
    const char* integ = cfg.settings.integrator == IMCBF_INTEGRATOR_EULER ? "euler"
                      : cfg.settings.integrator == IMCBF_INTEGRATOR_RK4 ? "rk4" : "lag-exact";
    std::printf("%-26s %5u %7.4f %13.5f %14.5f %12.5f %12.5f %10.5f %10ld\n", r.name.c_str(), r.settings.steps,
                static_cast<double>(r.settings.step_dt), r.max_abs_err_m, r.mean_abs_err_m,
                r.max_abs_err_in_si_m, r.max_face_err_m, r.max_between_samples_m, r.overstated);
    return {{"name", r.name},
            {"integrator", integ},
            {"steps", r.settings.steps},
            {"fine_steps", r.settings.fine_steps},
            {"fine_step_dt_s", r.settings.fine_step_dt},
            {"dt_s", r.settings.step_dt},
            {"max_abs_err_m", r.max_abs_err_m},
            {"mean_abs_err_m", r.mean_abs_err_m},
            {"max_between_samples_m", r.max_between_samples_m},
            {"max_face_err_m", r.max_face_err_m},
            {"max_backup_set_err_m", r.max_backup_set_err_m},
            {"max_abs_err_in_si_m", r.max_abs_err_in_si_m},
            {"states_in_si", r.states_in_si},
            {"overstated", r.overstated},
            {"states", r.states}};
}

int run_accuracy(const AccuracyCmd& c, bool tty)
{
    check_outputs(c.json_out, "", "");
    const auto configs = truth::accuracy_configs();
    if (!c.only_config.empty() && std::none_of(configs.begin(), configs.end(), [&](const auto& cfg) {
            return cfg.name == c.only_config;
        })) {
        std::string known;
        for (const auto& cfg : configs) known += (known.empty() ? "" : ", ") + cfg.name;
        std::cerr << "imcbf accuracy: --config: unknown configuration '" << c.only_config << "' (known: " << known << ")\n";
        return cli::kExitUsage;
    }
    const auto states = truth::standard_states(c.n_states, c.seed);
    json rows = json::array();
    json def;
    long overstated = 0;
    std::printf("%-26s %5s %7s %13s %14s %12s %12s %10s %10s\n", "integrator", "steps", "dt_s", "max_abs_err_m",
                "mean_abs_err_m", "max_err_S_I", "face_err_m", "dip_max_m", "overstated");
    for (const auto& cfg : configs) {
        if (!c.only_config.empty() && cfg.name != c.only_config) continue;
        if (tty) std::cerr << "imcbf accuracy: " << cfg.name << " on " << c.n_states << " states...\n";
        const truth::AccuracyRow r = truth::measure_accuracy(cfg, states);
        const json jr = accuracy_row(r, cfg);
        if (r.name == "default") {
            def = jr;
            overstated = r.overstated;
        }
        rows.push_back(jr);
    }
    const json j = {{"states", c.n_states}, {"seed", c.seed}, {"reference", "CVODE BDF rtol 1e-10 atol 1e-12"},
                    {"integrators", rows}, {"default", def}};
    if (!c.json_out.empty()) cli::write_text(c.json_out, j.dump(2) + "\n");
    return overstated == 0 ? cli::kExitOk : cli::kExitSafety;
}

// ------------------------------------------------ imcbf compare
struct CompareCmd {
    CLI::App* app = nullptr;
    std::string model, json_out, plot_out;
};

void add_compare(CLI::App& app, CompareCmd& c)
{
    auto* cmp = c.app = app.add_subcommand("compare", "regulation filter against the backup-set CBF QP (paper Fig. 4)");
    cmp->add_option("model", c.model, "pendulum or quadrotor")->required()->check(CLI::IsMember({"pendulum", "quadrotor"}));
    cmp->add_option("--json", c.json_out, "write the metrics as JSON");
    cmp->add_option("--plot", c.plot_out, "write a PNG plot");
}

int run_compare(const CompareCmd& c)
{
    check_outputs(c.json_out, "", c.plot_out);
    return (c.model == "quadrotor") ? cli::compare_quadrotor(c.json_out)
                                    : cli::compare_pendulum(c.json_out, c.plot_out, cli::plot_script("plot_compare.py"));
}

// ------------------------------------------------ imcbf paper
struct PaperCmd {
    CLI::App* app = nullptr;
    std::string out_dir = "out";
    bool disturbed = false, margins = false, exact_model = false;
};

void add_paper(CLI::App& app, PaperCmd& c)
{
    auto* paper = c.app = app.add_subcommand("paper", "the paper's two test cases (and horizontal-150, wall-slide): table against the paper, plots");
    paper->add_option("--out", c.out_dir, "directory for the JSON, CSV and PNG files");
    paper->add_flag("--disturbed", c.disturbed, "add drag, wind, 25 ms navigation latency and noise, flown with the safe default "
                                                 "(the default airframe and latency compensation)");
    paper->add_flag("--margins", c.margins, "the default airframe (imcbf_airframe.h): the filter it derives and latency compensation");
    paper->add_flag("--exact-model", c.exact_model, "fly the exact-model settings (imcbf_exact_model_config: no margins, no latency "
                                                    "compensation), with --disturbed too")
        ->excludes("--margins");
}

int run_paper_cmd(const PaperCmd& c, bool tty)
{
    cli::check_output_dir("--out", c.out_dir);
    return run_paper(c.out_dir, c.disturbed, c.margins, c.exact_model, tty);
}

// ------------------------------------------------ imcbf campaign
struct CampaignCmd {
    CLI::App* app = nullptr;
    cli::CampaignArgs args;
    std::string plant = "model";
};

void add_campaign(CLI::App& app, CampaignCmd& c)
{
    auto* cam = c.app = app.add_subcommand("campaign", "invariance campaign: seeded runs over the envelope (mpirun -np N shards them)");
    cli::CampaignArgs& a = c.args;
    cam->add_option("--plant", c.plant, "model (the filter's own model) or truth (SUNDIALS plant with mismatch)")
        ->check(CLI::IsMember({"model", "truth"}));
    cam->add_option("--runs", a.opts.runs, "number of runs (run indices K..K+N-1, K of --first-run)")->check(whole_in(1, 1ULL << 40));
    cam->add_option("--first-run", a.opts.first_run,
                    "index of the first run (shards by run-index range merge exactly: a run is a pure function of seed and index)")
        ->check(whole_in(0, 1000000000000000ULL));
    cam->add_option("--seed", a.opts.seed, "campaign seed")->check(whole_in(0, UINT64_MAX));
    cam->add_option("--duration", a.opts.duration_s, "flight per run, s")->check(finite_in(0.0025, 60.0));
    add_population_options(cam, a.opts.population);
    cam->add_flag("--corners", a.opts.corners,
                  "starts 3-15 m from a face moving toward it, pilots pushing into it at full authority (bang-bang rates, "
                  "full-throttle climbs, sinks, full tilt), drag, latency, jitter, rate lag and thrust error at the ends "
                  "of their bounds or between");
    cam->add_option("--json", a.json_out, "write the merged summary as JSON");
    cam->add_option("--reproducers", a.reproducer_dir, "write each violating run as a reproducer into DIR");
    cam->add_option("--max-reproducers", a.max_reproducers, "at most this many reproducers per rank")->check(whole_in(0, 1000000000));
    cam->add_option("--worst", a.worst_out, "write the run with the smallest min h as a reproducer");
    add_progress_flags(cam, a.progress);
}

int run_campaign_cmd(CampaignCmd& c, int& argc, char**& argv)
{
    cli::CampaignArgs& a = c.args;
    if (!a.json_out.empty()) cli::check_output_file("--json", a.json_out);
    if (!a.worst_out.empty()) cli::check_output_file("--worst", a.worst_out);
    if (!a.reproducer_dir.empty()) cli::check_output_dir("--reproducers", a.reproducer_dir);
    a.opts.plant = campaign::parse_plant(c.plant);
    campaign::mpi_init(&argc, &argv);
    int rc = 2;
    try {
        rc = cli::run_campaign(a);
    } catch (...) {
        campaign::mpi_finalize();
        throw;
    }
    campaign::mpi_finalize();
    return rc;
}

// ------------------------------------------------ imcbf falsify
struct FalsifyCmd {
    CLI::App* app = nullptr;
    cli::FalsifyArgs args;
    std::string plant = "model";
};

void add_falsify(CLI::App& app, FalsifyCmd& c)
{
    auto* fz = c.app = app.add_subcommand("falsify", "NLopt (GN_CRS2_LM then LN_BOBYQA) minimises min_t h over initial state and stick attack");
    cli::FalsifyArgs& a = c.args;
    fz->add_option("--plant", c.plant, "model or truth (with drag, wind, latency and noise)")->check(CLI::IsMember({"model", "truth"}));
    fz->add_option("--evaluations", a.opts.evaluations, "closed-loop runs to spend")->check(whole_in(1, 100000000));
    fz->add_option("--seed", a.opts.seed, "seed of NLopt's random search")->check(whole_in(0, UINT64_MAX));
    fz->add_option("--segments", a.opts.segments, "stick segments of the attack")->check(whole_in(1, 64));
    fz->add_option("--duration", a.opts.duration_s, "flight per evaluation, s")->check(finite_in(0.0025, 60.0));
    add_population_options(fz, a.opts.population);
    fz->add_flag("--corners", a.opts.corners,
                 "search from the corners: first the corner attacks (climbs into the ceiling, sinks to the floor, bang-bang "
                 "rates, full tilt into a side face) at every corner of latency, thrust error, drag and rate lag, then the "
                 "global search from the worst");
    fz->add_option("--json", a.json_out, "write the result as JSON");
    fz->add_option("--worst", a.worst_out, "write the worst case as a reproducer (worst_case_file)");
    add_progress_flags(fz, a.progress);
}

int run_falsify_cmd(FalsifyCmd& c)
{
    cli::FalsifyArgs& a = c.args;
    if (!a.json_out.empty()) cli::check_output_file("--json", a.json_out);
    if (!a.worst_out.empty()) cli::check_output_file("--worst", a.worst_out);
    a.opts.plant = campaign::parse_plant(c.plant);
    return cli::run_falsify(a);
}

// ------------------------------------------------ the program
// A first argument that is no option must name a subcommand: say which ones there are.
bool is_known_command(const CLI::App& app, int argc, char** argv)
{
    if (argc < 2 || argv[1][0] == '-') return true;
    std::string known;
    bool is_command = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
        known += (known.empty() ? "" : ", ") + sub->get_name();
        is_command = is_command || sub->get_name() == argv[1];
    }
    if (!is_command) std::cerr << "imcbf: unknown command '" << argv[1] << "' (commands: " << known << "; imcbf --help)\n";
    return is_command;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"imcbf: the implicit-CBF geofence filter on the truth plant"};
    app.require_subcommand(1);
    app.option_defaults()->always_capture_default();
    app.footer(kExitCodes);
    SimCmd sim;
    AccuracyCmd acc;
    CompareCmd cmp;
    PaperCmd paper;
    CampaignCmd cam;
    FalsifyCmd fz;
    add_sim(app, sim);
    add_accuracy(app, acc);
    auto* list = app.add_subcommand("scenarios", "list the built-in scenarios");
    add_compare(app, cmp);
    add_paper(app, paper);
    add_campaign(app, cam);
    add_falsify(app, fz);
    cam.args.progress = fz.args.progress = isatty(fileno(stderr)) != 0;
    if (!is_known_command(app, argc, argv)) return cli::kExitUsage;
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version exit 0; every usage error is exit code 2 (CLI11's own codes are not used)
        return app.exit(e) == 0 ? cli::kExitOk : cli::kExitUsage;
    }
    const bool tty = isatty(fileno(stderr)) != 0;
    try {
        if (*list) {
            list_scenarios();
            return cli::kExitOk;
        }
        if (*cam.app) return run_campaign_cmd(cam, argc, argv);
        if (*fz.app) return run_falsify_cmd(fz);
        if (*sim.app) return run_sim(sim, tty);
        if (*cmp.app) return run_compare(cmp);
        if (*paper.app) return run_paper_cmd(paper, tty);
        if (*acc.app) return run_accuracy(acc, tty);
    } catch (const std::exception& e) {  // ScenarioError, invalid_argument, OutputError, ...
        std::cerr << "imcbf: " << e.what() << "\n";
        return cli::kExitUsage;
    }
    return cli::kExitOk;
}
