/* SPDX-License-Identifier: Apache-2.0 */
#include "scenario_file.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli_io.hpp"

namespace imcbf::cli {

using nlohmann::json;

namespace {

struct Ctx {
    std::string file;
    [[noreturn]] void fail(const std::string& where, const std::string& what) const
    {
        throw ScenarioError(file + ": " + where + ": " + what);
    }
};

void only_keys(const Ctx& c, const json& j, const std::string& where, const std::set<std::string>& allowed)
{
    if (!j.is_object()) c.fail(where, "must be an object");
    for (const auto& [k, v] : j.items()) {
        (void)v;
        if (allowed.count(k) == 0) c.fail(where, "unknown field '" + k + "'");
    }
}

double number(const Ctx& c, const json& j, const std::string& where)
{
    if (!j.is_number()) c.fail(where, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) c.fail(where, "must be finite");
    return v;
}

// A finite number in [lo, hi].
double in_range(const Ctx& c, const json& j, const std::string& where, double lo, double hi)
{
    const double v = number(c, j, where);
    if (v < lo || v > hi) {
        char m[96];
        std::snprintf(m, sizeof m, "must be in [%g, %g] (got %g)", lo, hi, v);
        c.fail(where, m);
    }
    return v;
}

// A whole number written as an integer (no fraction, no exponent) in [lo, hi].
uint64_t whole(const Ctx& c, const json& j, const std::string& where, uint64_t lo, uint64_t hi)
{
    if (!j.is_number_integer()) c.fail(where, "must be a whole number (an integer without fraction or exponent)");
    if (!j.is_number_unsigned()) c.fail(where, "must be >= " + std::to_string(lo));
    const uint64_t v = j.get<uint64_t>();
    if (v < lo || v > hi) c.fail(where, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

// A seed: a whole number in [0, 2^64 - 1].
uint64_t seed(const Ctx& c, const json& j, const std::string& where) { return whole(c, j, where, 0U, UINT64_MAX); }

double positive(const Ctx& c, const json& j, const std::string& where)
{
    const double v = number(c, j, where);
    if (!(v > 0.0)) c.fail(where, "must be > 0");
    return v;
}

double nonnegative(const Ctx& c, const json& j, const std::string& where)
{
    const double v = number(c, j, where);
    if (v < 0.0) c.fail(where, "must be >= 0");
    return v;
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const Ctx& c, const json& j, const std::string& where)
{
    if (!j.is_array() || j.size() != static_cast<size_t>(N)) c.fail(where, "must be an array of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = number(c, j[static_cast<size_t>(i)], where + "[" + std::to_string(i) + "]");
    return v;
}

std::string text(const Ctx& c, const json& j, const std::string& where)
{
    if (!j.is_string()) c.fail(where, "must be a string");
    return j.get<std::string>();
}

// Physical bounds of the truth plant's mismatch fields (beyond these the plant is not a drone).
constexpr double kWindMax = 30.0;        // |mean wind|, gust amplitude, m/s
constexpr double kDragLinearMax = 10.0;  // 1/s
constexpr double kDragQuadMax = 1.0;     // 1/m
constexpr double kMotorLagMax = 1.0;     // s

// The start must lie in the model's domain (the filter rejects every state outside it) and strictly
// inside the fence.
void check_start(const Ctx& c, const truth::Scenario& sc)
{
    const imcbf_quad_model_t& m = sc.filter.model;
    const double lim = static_cast<double>(m.position_limit);
    for (int i = 0; i < 3; ++i) {
        if (std::fabs(sc.initial.p[i]) > lim) {
            c.fail("initial.position_m", "outside the model's domain (|p_i| <= " + std::to_string(lim) + " m)");
        }
    }
    const double speed = sc.initial.v.stableNorm();
    if (speed > static_cast<double>(m.speed_limit)) {
        char msg[128];
        std::snprintf(msg, sizeof msg, "speed %g m/s is above the model's speed_limit %g m/s", speed, static_cast<double>(m.speed_limit));
        c.fail("initial.velocity_mps", msg);
    }
    for (int i = 0; i < 3; ++i) {
        if (std::fabs(sc.initial.w[i]) > static_cast<double>(m.body_rate_limit)) {
            c.fail("initial.rates_radps", "above the model's body_rate_limit (" + std::to_string(m.body_rate_limit) + " rad/s)");
        }
    }
    const imcbf_quad_state_t x = sc.initial.to_c();
    const imcbf_error_t e = imcbf_quad_validate_state(&m, &x);
    if (e != IMCBF_OK) c.fail("initial", std::string("rejected by the library: ") + imcbf_error_message(e));
    const double h = static_cast<double>(imcbf_fence_h(&sc.filter.fence, x.p, nullptr));
    if (!(h > 0.0)) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "[%g, %g, %g] is not inside the fence (distance to the fence %g m)", sc.initial.p.x(),
                      sc.initial.p.y(), sc.initial.p.z(), h);
        c.fail("initial.position_m", msg);
    }
}

// The fence: a box and keep-out cylinders.
void read_fence(const Ctx& c, const json& f, truth::Scenario& sc)
{
    only_keys(c, f, "fence", {"box", "cylinders"});
    if (f.contains("box")) {
        only_keys(c, f["box"], "fence.box", {"lo", "hi"});
        if (!f["box"].contains("lo") || !f["box"].contains("hi")) c.fail("fence.box", "needs 'lo' and 'hi'");
        const Eigen::Vector3d lo = vec<3>(c, f["box"]["lo"], "fence.box.lo");
        const Eigen::Vector3d hi = vec<3>(c, f["box"]["hi"], "fence.box.hi");
        const imcbf_real_t l[3] = {static_cast<imcbf_real_t>(lo.x()), static_cast<imcbf_real_t>(lo.y()), static_cast<imcbf_real_t>(lo.z())};
        const imcbf_real_t h[3] = {static_cast<imcbf_real_t>(hi.x()), static_cast<imcbf_real_t>(hi.y()), static_cast<imcbf_real_t>(hi.z())};
        if (imcbf_fence_set_box(&sc.filter.fence, l, h) != IMCBF_OK) c.fail("fence.box", "needs hi > lo on every axis");
    }
    if (f.contains("cylinders")) {
        if (!f["cylinders"].is_array()) c.fail("fence.cylinders", "must be an array");
        for (size_t i = 0; i < f["cylinders"].size(); ++i) {
            const std::string w = "fence.cylinders[" + std::to_string(i) + "]";
            const json& cy = f["cylinders"][i];
            only_keys(c, cy, w, {"center", "radius_m"});
            if (!cy.contains("center") || !cy.contains("radius_m")) c.fail(w, "needs 'center' and 'radius_m'");
            const Eigen::Vector2d ctr = vec<2>(c, cy["center"], w + ".center");
            const imcbf_real_t cc[2] = {static_cast<imcbf_real_t>(ctr.x()), static_cast<imcbf_real_t>(ctr.y())};
            if (imcbf_fence_add_cylinder(&sc.filter.fence, cc, static_cast<imcbf_real_t>(positive(c, cy["radius_m"], w + ".radius_m"))) != IMCBF_OK) {
                c.fail(w, "rejected (more than " + std::to_string(IMCBF_MAX_CYLINDERS) + " cylinders?)");
            }
        }
    }
}

// The initial state.
void read_initial(const Ctx& c, const json& s, truth::Scenario& sc)
{
    only_keys(c, s, "initial", {"position_m", "velocity_mps", "quaternion_wxyz", "rates_radps"});
    if (s.contains("position_m")) sc.initial.p = vec<3>(c, s["position_m"], "initial.position_m");
    if (s.contains("velocity_mps")) sc.initial.v = vec<3>(c, s["velocity_mps"], "initial.velocity_mps");
    if (s.contains("rates_radps")) sc.initial.w = vec<3>(c, s["rates_radps"], "initial.rates_radps");
    if (s.contains("quaternion_wxyz")) {
        const Eigen::Vector4d q = vec<4>(c, s["quaternion_wxyz"], "initial.quaternion_wxyz");
        if (std::fabs(q.norm() - 1.0) > 1e-3) c.fail("initial.quaternion_wxyz", "must be a unit quaternion");
        sc.initial.q = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    }
}

// The pilot: its kind, target, tilt, seed or stick file (relative to the scenario file).
void read_pilot(const Ctx& c, const json& p, truth::Scenario& sc)
{
    const std::string& path = c.file;
    only_keys(c, p, "pilot", {"kind", "target_velocity_mps", "tilt_max_deg", "seed", "file"});
    if (p.contains("kind")) {
        const std::string k = text(c, p["kind"], "pilot.kind");
        if (k == "velocity") sc.pilot.kind = truth::PilotKind::Velocity;
        else if (k == "neutral") sc.pilot.kind = truth::PilotKind::Neutral;
        else if (k == "random") sc.pilot.kind = truth::PilotKind::Random;
        else if (k == "aggressive") sc.pilot.kind = truth::PilotKind::Aggressive;
        else if (k == "replay") sc.pilot.kind = truth::PilotKind::Replay;
        else c.fail("pilot.kind", "unknown kind '" + k + "' (velocity, neutral, random, aggressive, replay)");
    }
    if (p.contains("target_velocity_mps")) {
        sc.pilot.target_velocity = vec<3>(c, p["target_velocity_mps"], "pilot.target_velocity_mps");
        if (sc.pilot.target_velocity.norm() > static_cast<double>(sc.filter.model.speed_limit)) {
            c.fail("pilot.target_velocity_mps", "above the model's speed_limit (" + std::to_string(sc.filter.model.speed_limit) + " m/s)");
        }
    }
    if (p.contains("tilt_max_deg")) {
        const double d = positive(c, p["tilt_max_deg"], "pilot.tilt_max_deg");
        if (d >= 89.0) c.fail("pilot.tilt_max_deg", "must be < 89");
        sc.pilot.tilt_max_rad = d * M_PI / 180.0;
    }
    if (p.contains("seed")) sc.pilot.seed = seed(c, p["seed"], "pilot.seed");
    if (p.contains("file")) {
        // relative paths are relative to the scenario file
        sc.pilot.replay_file = text(c, p["file"], "pilot.file");
        const size_t slash = path.find_last_of('/');
        if (!sc.pilot.replay_file.empty() && sc.pilot.replay_file[0] != '/' && slash != std::string::npos) {
            sc.pilot.replay_file = path.substr(0, slash + 1) + sc.pilot.replay_file;
        }
    }
    if (sc.pilot.kind == truth::PilotKind::Replay && sc.pilot.replay_file.empty()) c.fail("pilot", "kind 'replay' needs 'file'");
    if (sc.pilot.kind == truth::PilotKind::Aggressive) {
        // full authority toward the target direction: speed 100 m/s, tilt up to 85 deg
        const Eigen::Vector3d d = sc.pilot.target_velocity;
        if (d.norm() <= 0.0) c.fail("pilot", "kind 'aggressive' needs a non-zero 'target_velocity_mps' direction");
        sc.pilot.target_velocity = 100.0 * d.normalized();
        sc.pilot.tilt_max_rad = 85.0 * M_PI / 180.0;
        sc.pilot.kind = truth::PilotKind::Velocity;
    }
}

// The truth plant: drag, wind, gusts, motor lag, tolerance.
void read_plant(const Ctx& c, const json& p, truth::Scenario& sc)
{
    only_keys(c, p, "plant", {"drag_linear_per_s", "drag_quadratic_per_m", "wind_mps", "gust_amplitude_mps", "gust_period_s", "motor_lag_s", "rtol"});
    if (p.contains("drag_linear_per_s")) sc.plant.drag_linear = in_range(c, p["drag_linear_per_s"], "plant.drag_linear_per_s", 0.0, kDragLinearMax);
    if (p.contains("drag_quadratic_per_m")) sc.plant.drag_quadratic = in_range(c, p["drag_quadratic_per_m"], "plant.drag_quadratic_per_m", 0.0, kDragQuadMax);
    if (p.contains("wind_mps")) {
        sc.plant.wind = vec<3>(c, p["wind_mps"], "plant.wind_mps");
        if (sc.plant.wind.norm() > kWindMax) c.fail("plant.wind_mps", "|wind| must be <= " + std::to_string(kWindMax) + " m/s");
    }
    if (p.contains("gust_amplitude_mps")) sc.plant.gust_amplitude = in_range(c, p["gust_amplitude_mps"], "plant.gust_amplitude_mps", 0.0, kWindMax);
    if (p.contains("gust_period_s")) sc.plant.gust_period_s = in_range(c, p["gust_period_s"], "plant.gust_period_s", 0.01, 3600.0);
    if (p.contains("motor_lag_s")) sc.plant.motor_lag_s = in_range(c, p["motor_lag_s"], "plant.motor_lag_s", 0.0, kMotorLagMax);
    if (p.contains("rtol")) {
        sc.rtol = positive(c, p["rtol"], "plant.rtol");
        if (sc.rtol > 1e-8) c.fail("plant.rtol", "must be <= 1e-8 (the truth plant is a reference)");
    }
}

// The navigation: latency and noise.
void read_navigation(const Ctx& c, const json& n, truth::Scenario& sc)
{
    only_keys(c, n, "navigation", {"latency_s", "noise_position_m", "noise_velocity_mps", "noise_attitude_rad", "noise_rate_radps", "seed"});
    if (n.contains("latency_s")) {
        sc.nav.latency_s = nonnegative(c, n["latency_s"], "navigation.latency_s");
        if (sc.nav.latency_s > 0.1) c.fail("navigation.latency_s", "must be <= 0.1");
    }
    if (n.contains("noise_position_m")) sc.nav.noise_position_m = in_range(c, n["noise_position_m"], "navigation.noise_position_m", 0.0, 10.0);
    if (n.contains("noise_velocity_mps")) sc.nav.noise_velocity_mps = in_range(c, n["noise_velocity_mps"], "navigation.noise_velocity_mps", 0.0, 10.0);
    if (n.contains("noise_attitude_rad")) sc.nav.noise_attitude_rad = in_range(c, n["noise_attitude_rad"], "navigation.noise_attitude_rad", 0.0, 1.0);
    if (n.contains("noise_rate_radps")) sc.nav.noise_rate_radps = in_range(c, n["noise_rate_radps"], "navigation.noise_rate_radps", 0.0, 10.0);
    if (n.contains("seed")) sc.nav.seed = seed(c, n["seed"], "navigation.seed");
}

// The airframe: the whole filter configuration and the latency compensation from imcbf_airframe_config;
// "filter" and "backup" still override single settings.
void read_airframe(const Ctx& c, const json& a, truth::Scenario& sc)
{
    const std::string& path = c.file;
    std::set<std::string> keys;
    for (const auto& [name, field] : truth::airframe_fields()) keys.emplace(name);
    only_keys(c, a, "airframe", keys);
    imcbf_airframe_t af;
    imcbf_default_airframe(&af);
    for (const auto& [name, field] : truth::airframe_fields()) {
        if (a.contains(name)) af.*field = static_cast<imcbf_real_t>(nonnegative(c, a[name], std::string("airframe.") + name));
    }
    imcbf_validation_t report;
    if (imcbf_airframe_validate_report(&af, &report) != IMCBF_OK) throw ScenarioError(path + ": " + validation_text(report));
    truth::apply_airframe(sc, af);
}

// Single settings of the filter, its robust margins and the latency compensation.
void read_filter(const Ctx& c, const json& f, truth::Scenario& sc)
{
    imcbf_settings_t& s = sc.filter.settings;
    only_keys(c, f, "filter", {"mode", "regulation", "integrator", "steps", "fine_steps", "fine_step_dt_s", "step_dt_s", "beta", "integration_margin_m",
                             "position_uncertainty_m", "velocity_uncertainty_mps", "model_error_accel_mps2", "latency_compensation_s"});
    if (f.contains("mode")) {
        const std::string m = text(c, f["mode"], "filter.mode");
        if (m == "certified") s.mode = IMCBF_MODE_CERTIFIED;
        else if (m == "paper") s.mode = IMCBF_MODE_PAPER;
        else c.fail("filter.mode", "unknown mode '" + m + "' (certified, paper)");
    }
    if (f.contains("regulation")) {
        const std::string m = text(c, f["regulation"], "filter.regulation");
        if (m == "exp") s.regulation = IMCBF_REGULATION_EXP;
        else if (m == "exp-vperp") s.regulation = IMCBF_REGULATION_EXP_VPERP;
        else c.fail("filter.regulation", "unknown regulation '" + m + "' (exp = eq. (10), exp-vperp = eq. (19))");
    }
    if (f.contains("integrator")) {
        const std::string m = text(c, f["integrator"], "filter.integrator");
        if (m == "euler") s.integrator = IMCBF_INTEGRATOR_EULER;
        else if (m == "rk4") s.integrator = IMCBF_INTEGRATOR_RK4;
        else if (m == "lag-exact") s.integrator = IMCBF_INTEGRATOR_LAG_EXACT;
        else c.fail("filter.integrator", "unknown integrator '" + m + "' (euler, rk4, lag-exact)");
    }
    if (f.contains("steps")) s.steps = static_cast<uint32_t>(whole(c, f["steps"], "filter.steps", 1U, IMCBF_MAX_STEPS));
    if (f.contains("fine_steps")) s.fine_steps = static_cast<uint32_t>(whole(c, f["fine_steps"], "filter.fine_steps", 0U, IMCBF_MAX_STEPS));
    if (f.contains("fine_step_dt_s")) s.fine_step_dt = static_cast<imcbf_real_t>(positive(c, f["fine_step_dt_s"], "filter.fine_step_dt_s"));
    if (f.contains("step_dt_s")) s.step_dt = static_cast<imcbf_real_t>(positive(c, f["step_dt_s"], "filter.step_dt_s"));
    if (f.contains("beta")) s.beta = static_cast<imcbf_real_t>(positive(c, f["beta"], "filter.beta"));
    if (f.contains("integration_margin_m")) s.integration_margin = static_cast<imcbf_real_t>(nonnegative(c, f["integration_margin_m"], "filter.integration_margin_m"));
    // robust margins and latency compensation
    if (f.contains("position_uncertainty_m")) s.position_uncertainty = static_cast<imcbf_real_t>(nonnegative(c, f["position_uncertainty_m"], "filter.position_uncertainty_m"));
    if (f.contains("velocity_uncertainty_mps")) s.velocity_uncertainty = static_cast<imcbf_real_t>(nonnegative(c, f["velocity_uncertainty_mps"], "filter.velocity_uncertainty_mps"));
    if (f.contains("model_error_accel_mps2")) s.model_error_accel = static_cast<imcbf_real_t>(nonnegative(c, f["model_error_accel_mps2"], "filter.model_error_accel_mps2"));
    if (f.contains("latency_compensation_s")) {
        sc.robust.nav_delay_s = nonnegative(c, f["latency_compensation_s"], "filter.latency_compensation_s");
        sc.robust.compensate_latency = sc.robust.nav_delay_s > 0.0;
    }
}

// The backup controller.
void read_backup(const Ctx& c, const json& b, truth::Scenario& sc)
{
    imcbf_backup_config_t& bc = sc.filter.backup;
    only_keys(c, b, "backup", {"velocity_gain_per_s", "attitude_gain", "tilt_max_deg", "push_distance_m", "push_gain_per_s",
                               "push_speed_max_mps", "eps_mps", "backup_set_weight_s", "slide_decel_mps2", "slide_time_s"});
    if (b.contains("velocity_gain_per_s")) bc.velocity_gain = static_cast<imcbf_real_t>(positive(c, b["velocity_gain_per_s"], "backup.velocity_gain_per_s"));
    if (b.contains("attitude_gain")) bc.attitude_gain = static_cast<imcbf_real_t>(positive(c, b["attitude_gain"], "backup.attitude_gain"));
    if (b.contains("tilt_max_deg")) bc.tilt_max = static_cast<imcbf_real_t>(positive(c, b["tilt_max_deg"], "backup.tilt_max_deg") * M_PI / 180.0);
    if (b.contains("push_distance_m")) bc.push_distance = static_cast<imcbf_real_t>(positive(c, b["push_distance_m"], "backup.push_distance_m"));
    if (b.contains("push_gain_per_s")) bc.push_gain = static_cast<imcbf_real_t>(positive(c, b["push_gain_per_s"], "backup.push_gain_per_s"));
    if (b.contains("push_speed_max_mps")) bc.push_speed_max = static_cast<imcbf_real_t>(positive(c, b["push_speed_max_mps"], "backup.push_speed_max_mps"));
    if (b.contains("eps_mps")) bc.eps = static_cast<imcbf_real_t>(positive(c, b["eps_mps"], "backup.eps_mps"));
    if (b.contains("backup_set_weight_s")) bc.backup_set_weight = static_cast<imcbf_real_t>(positive(c, b["backup_set_weight_s"], "backup.backup_set_weight_s"));
    if (b.contains("slide_decel_mps2")) bc.slide_decel = static_cast<imcbf_real_t>(nonnegative(c, b["slide_decel_mps2"], "backup.slide_decel_mps2"));
    if (b.contains("slide_time_s")) bc.slide_time = static_cast<imcbf_real_t>(positive(c, b["slide_time_s"], "backup.slide_time_s"));
}

}  // namespace

truth::Scenario load_scenario_file(const std::string& path)
{
    Ctx c{path};
    std::ifstream in(path);
    if (!in) throw ScenarioError(path + ": cannot open the file");
    json j;
    try {
        j = parse_json_strict(in, path);
    } catch (const std::invalid_argument& e) {
        throw ScenarioError(e.what());
    }
    only_keys(c, j, "top level", {"name", "base", "duration_s", "fence", "initial", "pilot", "plant", "navigation", "airframe", "filter", "backup"});
    if (!j.contains("name")) c.fail("top level", "missing required field 'name'");
    truth::Scenario sc = truth::builtin_scenario(j.contains("base") ? text(c, j["base"], "base") : "paper-freefall");
    sc.name = text(c, j["name"], "name");
    if (sc.name.empty()) c.fail("name", "must not be empty");
    if (j.contains("duration_s")) {
        sc.duration_s = positive(c, j["duration_s"], "duration_s");
        if (sc.duration_s > 600.0) c.fail("duration_s", "must be <= 600");
    }
    if (j.contains("fence")) read_fence(c, j["fence"], sc);
    if (j.contains("initial")) read_initial(c, j["initial"], sc);
    if (j.contains("pilot")) read_pilot(c, j["pilot"], sc);
    if (j.contains("plant")) read_plant(c, j["plant"], sc);
    if (j.contains("navigation")) read_navigation(c, j["navigation"], sc);
    if (j.contains("airframe")) read_airframe(c, j["airframe"], sc);
    if (j.contains("filter")) read_filter(c, j["filter"], sc);
    if (j.contains("backup")) read_backup(c, j["backup"], sc);
    // The paper mode needs the paper's backup (IMCBF_MODE_PAPER): no slide unless the file asks.
    if (sc.filter.settings.mode == IMCBF_MODE_PAPER && !(j.contains("backup") && j["backup"].contains("slide_decel_mps2"))) {
        sc.filter.backup.slide_decel = 0.0;
    }
    imcbf_validation_t report;
    if (imcbf_validate_config(&sc.filter, &report) != IMCBF_OK) {
        // "file: settings.step_dt: must be an integer multiple of settings.control_period (0.0025 s)"
        throw ScenarioError(path + ": " + validation_text(report));
    }
    check_start(c, sc);
    return sc;
}

std::string validation_text(const imcbf_validation_t& report)
{
    std::array<char, 160> msg{};
    (void)imcbf_validation_message(&report, msg.data(), static_cast<uint32_t>(msg.size()));
    std::ostringstream why;
    why << msg.data();
    const std::string unit = report.unit[0] != '\0' ? std::string(" ") + report.unit : std::string();
    if (report.limits == IMCBF_LIMITS_RANGE)
        why << " [" << report.limit_lo << ", " << report.limit_hi << "]" << unit << ", is " << report.value;
    else if (report.limits == IMCBF_LIMITS_BOUND)
        why << " (" << report.limit_lo << unit << ")";
    // the error code's text speaks of the filter's parts; an airframe's report is complete without it
    if (report.part != IMCBF_PART_AIRFRAME) why << " (" << imcbf_error_message(report.error) << ")";
    return why.str();
}

truth::Scenario resolve_scenario(const std::string& name_or_file)
{
    const bool is_file = name_or_file.size() > 5 && name_or_file.substr(name_or_file.size() - 5) == ".json";
    return is_file ? load_scenario_file(name_or_file) : truth::builtin_scenario(name_or_file);
}

}  // namespace imcbf::cli
