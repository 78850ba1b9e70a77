/* SPDX-License-Identifier: Apache-2.0 */
#include "truth_sim.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "closedloop.h"

namespace imcbf::truth {

namespace {

std::vector<imcbf_real_t> plan_storage(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS));

Scenario horizontal(const std::string& name, double x0, double v_target)
{
    Scenario sc;
    sc.name = name;
    imcbf_exact_model_config(&sc.filter);
    const imcbf_real_t lo[3] = {-250.0, -50.0, 0.5};
    const imcbf_real_t hi[3] = {120.0, 50.0, 150.0};
    (void)imcbf_fence_set_box(&sc.filter.fence, lo, hi);
    sc.plant = PlantParams::from_model(sc.filter.model);
    sc.initial.p = Eigen::Vector3d(x0, 0.0, 20.0);
    sc.pilot.kind = PilotKind::Velocity;
    sc.pilot.target_velocity = Eigen::Vector3d(v_target, 0.0, 0.0);
    sc.pilot.tilt_max_rad = 1.2;
    sc.duration_s = 16.0;
    return sc;
}

// Replay of stick inputs: CSV with a header, columns t, throttle, roll, pitch, yaw (s, 1, rad/s).
class Replay {
public:
    explicit Replay(const std::string& path)
    {
        std::ifstream in(path);
        if (!in) throw std::runtime_error("replay: cannot open '" + path + "'");
        std::string line;
        long lineno = 0;
        while (std::getline(in, line)) {
            ++lineno;
            if (lineno == 1 || line.empty()) continue;
            std::stringstream ss(line);
            std::array<double, 5> v{};
            char comma = 0;
            for (int i = 0; i < 5; ++i) {
                if (!(ss >> v[i]) || (i < 4 && !(ss >> comma && comma == ','))) {
                    throw std::runtime_error("replay: " + path + ":" + std::to_string(lineno) +
                                             ": expected 5 numbers t,throttle,roll,pitch,yaw");
                }
            }
            if (!rows_.empty() && !(v[0] > rows_.back()[0])) {
                throw std::runtime_error("replay: " + path + ":" + std::to_string(lineno) + ": time must increase");
            }
            rows_.push_back(v);
        }
        if (rows_.empty()) throw std::runtime_error("replay: " + path + ": no data rows");
    }
    imcbf_quad_input_t at(double t) const
    {
        auto it = std::upper_bound(rows_.begin(), rows_.end(), t,
                                   [](double tt, const std::array<double, 5>& r) { return tt < r[0]; });
        const auto& r = (it == rows_.begin()) ? rows_.front() : *(it - 1);
        imcbf_quad_input_t u;
        u.throttle = static_cast<imcbf_real_t>(r[1]);
        for (int i = 0; i < 3; ++i) u.rate[i] = static_cast<imcbf_real_t>(r[2 + i]);
        return u;
    }

private:
    std::vector<std::array<double, 5>> rows_;
};

double fence_h(const imcbf_fence_t& f, const Eigen::Vector3d& p, imcbf_constraint_t* active = nullptr)
{
    const imcbf_real_t pc[3] = {static_cast<imcbf_real_t>(p.x()), static_cast<imcbf_real_t>(p.y()),
                                static_cast<imcbf_real_t>(p.z())};
    return static_cast<double>(imcbf_fence_h(&f, pc, active));
}

State interpolate(const State& a, const State& b, double s)
{
    State r;
    r.p = a.p + s * (b.p - a.p);
    r.v = a.v + s * (b.v - a.v);
    r.w = a.w + s * (b.w - a.w);
    r.q = a.q.slerp(s, b.q);
    return r;
}

double face_distance(const imcbf_halfspace_t& hs, const Eigen::Vector3d& p)
{
    return hs.offset - (hs.normal[0] * p.x() + hs.normal[1] * p.y() + hs.normal[2] * p.z());
}

// The braking manoeuvre is the last stretch of steps with lambda < 0.99 that ends at the
// closest approach of the run: it starts where the filter took authority from the pilot.
void find_braking(const Scenario& sc, SimResult& res)
{
    if (res.log.empty() || sc.filter.fence.form != IMCBF_FENCE_DISTANCE) return;
    size_t k_min = 0;
    for (size_t k = 1; k < res.log.size(); ++k) {
        if (res.log[k].h_true < res.log[k_min].h_true) k_min = k;
    }
    imcbf_constraint_t active{};
    (void)fence_h(sc.filter.fence, res.log[k_min].x.p, &active);
    if (active.kind != IMCBF_CONSTRAINT_HALFSPACE) return;
    size_t k_b = k_min;
    while (k_b > 1 && res.log[k_b - 1].diag.lambda < 0.99) --k_b;
    if (res.log[k_b].diag.lambda >= 0.99) return;  // the filter never took authority
    const auto& hs = sc.filter.fence.halfspaces[active.index];
    const Eigen::Vector3d n_out(hs.normal[0], hs.normal[1], hs.normal[2]);
    double closest = 1e30;
    for (size_t k = k_b; k < res.log.size(); ++k) closest = std::min(closest, face_distance(hs, res.log[k].x.p));
    res.braking_face = static_cast<int>(active.index);
    res.braking_state = res.log[k_b].x;
    res.braking_start_distance_m = face_distance(hs, res.braking_state.p);
    res.braking_start_speed_mps = n_out.dot(res.braking_state.v);
    res.braking_distance_m = res.braking_start_distance_m - std::min(closest, res.min_distance_m);
}

// Held at a face: the steps within held_distance of a side face (a half-space with a horizontal
// normal) that the pilot's target velocity pushes into. The tangential speed there against the
// tangential part of the pilot's target.
void find_slide(const Scenario& sc, SimResult& res)
{
    constexpr double held_distance = 2.0;  // m
    if (res.log.empty() || sc.filter.fence.form != IMCBF_FENCE_DISTANCE || sc.pilot.kind != PilotKind::Velocity) return;
    double sum = 0.0, asked = 0.0;
    long n = 0;
    for (const auto& rec : res.log) {
        imcbf_constraint_t active{};
        (void)fence_h(sc.filter.fence, rec.x.p, &active);
        if (active.kind != IMCBF_CONSTRAINT_HALFSPACE) continue;
        const auto& hs = sc.filter.fence.halfspaces[active.index];
        const Eigen::Vector3d n_out(hs.normal[0], hs.normal[1], hs.normal[2]);
        if (std::fabs(n_out.z()) > 1e-9 || face_distance(hs, rec.x.p) > held_distance ||
            n_out.dot(sc.pilot.target_velocity) <= 0.0) {
            continue;
        }
        Eigen::Vector3d vt = rec.x.v - n_out.dot(rec.x.v) * n_out;
        Eigen::Vector3d at = sc.pilot.target_velocity - n_out.dot(sc.pilot.target_velocity) * n_out;
        vt.z() = 0.0;
        at.z() = 0.0;
        sum += vt.norm();
        asked = at.norm();
        ++n;
    }
    if (n > 0) {
        res.held_time_s = static_cast<double>(n) * static_cast<double>(sc.filter.settings.control_period);
        res.held_tangential_mps = sum / static_cast<double>(n);
        res.held_tangential_asked_mps = asked;
    }
}

}  // namespace

std::vector<std::string> builtin_names() { return {"paper-horizontal", "horizontal-150", "paper-freefall", "wall-slide"}; }

Scenario builtin_scenario(const std::string& name)
{
    if (name == "paper-horizontal") {
        // Accelerate toward the wall at x = 120 m past 107 km/h and keep pushing (paper Fig. 5a).
        return horizontal(name, -200.0, 32.0);
    }
    if (name == "horizontal-150") {
        return horizontal(name, -240.0, 44.0);
    }
    if (name == "wall-slide") {
        // 45 degrees into the face x = 50 m at 20 m/s, and keep pushing: the face is 100 m ahead,
        // 400 m of it to slide along.
        Scenario sc = horizontal(name, 0.0, 0.0);
        const imcbf_real_t lo[3] = {-100.0, -250.0, 0.5};
        const imcbf_real_t hi[3] = {50.0, 250.0, 150.0};
        (void)imcbf_fence_set_box(&sc.filter.fence, lo, hi);
        sc.initial.p = Eigen::Vector3d(-50.0, -200.0, 20.0);
        sc.pilot.target_velocity = Eigen::Vector3d(20.0 * M_SQRT1_2, 20.0 * M_SQRT1_2, 0.0);
        sc.duration_s = 16.0;
        return sc;
    }
    if (name == "paper-freefall") {
        // Radio loss at 70 m: no commands; the barrier is 0.5 m above the ground (paper Fig. 5b).
        Scenario sc = horizontal(name, 0.0, 0.0);
        sc.initial.p = Eigen::Vector3d(0.0, 0.0, 70.0);
        sc.pilot.kind = PilotKind::Neutral;
        sc.duration_s = 10.0;
        return sc;
    }
    std::string known;
    for (const auto& n : builtin_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown scenario '" + name + "' (built-in: " + known + ", or a .json file)");
}

void add_disturbances(Scenario& sc)
{
    sc.plant.drag_linear = 0.05;      // 1/s
    sc.plant.drag_quadratic = 0.01;   // 1/m: 9 m/s^2 of drag at 30 m/s
    sc.plant.wind = Eigen::Vector3d(2.0, 1.0, 0.0);
    sc.plant.gust_amplitude = 1.5;
    sc.nav.latency_s = 0.025;         // the paper's 25 ms
    sc.nav.noise_position_m = 0.02;
    sc.nav.noise_velocity_mps = 0.05;
    sc.nav.noise_attitude_rad = 0.005;
    sc.nav.noise_rate_radps = 0.02;
    sc.name += "+disturbed";
}

void apply_airframe(Scenario& sc, const imcbf_airframe_t& af)
{
    const imcbf_fence_t fence = sc.filter.fence;
    imcbf_real_t nav_delay = 0;
    const imcbf_error_t err = imcbf_airframe_config(&af, &sc.filter, &nav_delay);
    if (err != IMCBF_OK) throw std::invalid_argument(std::string("airframe rejected: ") + imcbf_error_message(err));
    sc.filter.fence = fence;
    sc.robust.compensate_latency = true;
    sc.robust.nav_delay_s = static_cast<double>(nav_delay);
}

const std::array<AirframeField, 13>& airframe_fields()
{
    static const std::array<AirframeField, 13> f{{
        {"latency_s", &imcbf_airframe_t::latency_s},
        {"latency_bound_s", &imcbf_airframe_t::latency_bound_s},
        {"drag_linear_max", &imcbf_airframe_t::drag_linear_max},
        {"drag_quadratic_max", &imcbf_airframe_t::drag_quadratic_max},
        {"wind_max_mps", &imcbf_airframe_t::wind_max_mps},
        {"position_3sigma_m", &imcbf_airframe_t::position_3sigma_m},
        {"velocity_3sigma_mps", &imcbf_airframe_t::velocity_3sigma_mps},
        {"attitude_3sigma_rad", &imcbf_airframe_t::attitude_3sigma_rad},
        {"rate_3sigma_radps", &imcbf_airframe_t::rate_3sigma_radps},
        {"thrust_error", &imcbf_airframe_t::thrust_error},
        {"rate_lag_min", &imcbf_airframe_t::rate_lag_min},
        {"rate_lag_max", &imcbf_airframe_t::rate_lag_max},
        {"speed_max_mps", &imcbf_airframe_t::speed_max_mps},
    }};
    return f;
}

SimResult simulate(const Scenario& sc, bool keep_log, const ExternalFilter* external)
{
    imcbf_filter_t filter;
    const imcbf_error_t err = imcbf_filter_init(&filter, &sc.filter, plan_storage.data(),
                                                static_cast<uint32_t>(plan_storage.size()));
    if (err != IMCBF_OK) {
        throw std::runtime_error(std::string("filter configuration rejected: ") + imcbf_error_message(err));
    }
    const double dt = sc.filter.settings.control_period;
    const long n_steps = std::lround(sc.duration_s / dt);
    // latency compensation and the monitor
    imcbf_latency_t latency;
    imcbf_monitor_t monitor;
    if (imcbf_latency_init(&latency, static_cast<imcbf_real_t>(sc.robust.compensate_latency ? sc.robust.nav_delay_s : 0.0),
                           0) != IMCBF_OK ||
        imcbf_monitor_init(&monitor, &sc.filter) != IMCBF_OK) {
        throw std::runtime_error("latency compensation or monitor configuration rejected");
    }
    const uint32_t dt_us = static_cast<uint32_t>(std::lround(dt * 1e6));
    TruthPlant plant(sc.plant, sc.rtol, 1e-9);
    plant.reset(sc.initial, 0.0);

    std::unique_ptr<Replay> replay;
    if (sc.pilot.kind == PilotKind::Replay) replay = std::make_unique<Replay>(sc.pilot.replay_file);
    cl_pilot_t cpilot{};
    cpilot.kind = (sc.pilot.kind == PilotKind::Random) ? CL_PILOT_RANDOM
                : (sc.pilot.kind == PilotKind::Neutral) ? CL_PILOT_NEUTRAL
                : (sc.pilot.kind == PilotKind::Segments) ? CL_PILOT_SEGMENTS : CL_PILOT_VELOCITY;
    cpilot.segments = sc.pilot.segments.data();
    cpilot.n_segments = static_cast<uint32_t>(sc.pilot.segments.size());
    cpilot.segment_steps = sc.pilot.segment_steps;
    cpilot.rng = sc.pilot.seed * 0x9E3779B97F4A7C15ULL + 1ULL;
    for (int i = 0; i < 3; ++i) cpilot.v_target[i] = static_cast<imcbf_real_t>(sc.pilot.target_velocity[i]);
    cpilot.tilt_max = static_cast<imcbf_real_t>(sc.pilot.tilt_max_rad);

    std::mt19937_64 rng(sc.nav.seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const double max_delay = std::clamp(sc.nav.latency_s + std::abs(sc.nav.latency_jitter_s), 0.0, 0.1);
    const size_t history_len = static_cast<size_t>(std::floor(max_delay / dt)) + 2U;
    std::uniform_real_distribution<double> jitter(-1.0, 1.0);
    std::deque<State> history;  // true states at past ticks, newest at the back

    SimResult res;
    State x = sc.initial;
    res.start_distance_m = fence_h(sc.filter.fence, x.p);
    for (long k = 0; k < n_steps; ++k) {
        const double t = k * dt;
        history.push_back(x);
        if (history.size() > history_len) history.pop_front();
        // navigation: the state latency ago (linear/slerp between ticks), plus noise; the jitter
        // is drawn only when it is on, so a run without it keeps its noise sequence
        const double nav_latency = (sc.nav.latency_jitter_s > 0.0)
                                   ? std::clamp(sc.nav.latency_s + sc.nav.latency_jitter_s * jitter(rng), 0.0, 0.1)
                                   : sc.nav.latency_s;
        const int delay_ticks = static_cast<int>(std::floor(nav_latency / dt));
        const double delay_frac = nav_latency / dt - delay_ticks;
        State nav;
        {
            const long hn = static_cast<long>(history.size());
            const long i_new = hn - 1 - delay_ticks;
            const State& newer = history[static_cast<size_t>(std::max(0L, i_new))];
            const State& older = history[static_cast<size_t>(std::max(0L, i_new - 1))];
            nav = (i_new >= 1) ? interpolate(newer, older, delay_frac) : history.front();
        }
        for (int i = 0; i < 3; ++i) {
            nav.p[i] += sc.nav.noise_position_m * gauss(rng);
            nav.v[i] += sc.nav.noise_velocity_mps * gauss(rng);
            nav.w[i] += sc.nav.noise_rate_radps * gauss(rng);
        }
        if (sc.nav.noise_attitude_rad > 0.0) {
            const Eigen::Vector3d e(gauss(rng), gauss(rng), gauss(rng));
            const Eigen::Vector3d th = sc.nav.noise_attitude_rad * e;
            nav.q = (nav.q * Eigen::Quaterniond(Eigen::AngleAxisd(th.norm(), th.normalized()))).normalized();
        }
        const imcbf_quad_state_t xc = x.to_c();
        imcbf_quad_state_t navc = nav.to_c();
        const uint32_t t_us = static_cast<uint32_t>(k) * dt_us;
        if (sc.robust.compensate_latency) {
            imcbf_quad_state_t comp;
            if (imcbf_latency_predict(&latency, &sc.filter.model, &navc, t_us, &comp) == IMCBF_OK) navc = comp;
        }
        Record rec{};
        rec.t = t;
        rec.x = x;
        if (replay) {
            rec.pilot = replay->at(t);
        } else {
            cl_pilot_input(&cpilot, &sc.filter.model, &xc, &rec.pilot);
        }
        if (external != nullptr) {
            rec.applied = (*external)(navc, rec.pilot);
        } else if (imcbf_filter_step(&filter, &navc, &rec.pilot, &rec.applied, &rec.diag) != IMCBF_OK) {
            ++res.step_errors;
        }
        (void)imcbf_latency_push(&latency, t_us, &rec.applied);
        // the latency check: the simulator knows this period's true latency (a drone measures it
        // from the navigation solution's timestamp)
        if (imcbf_monitor_update(&monitor, &navc, &rec.applied) == IMCBF_OK &&
            imcbf_monitor_latency(&monitor, static_cast<imcbf_real_t>(nav_latency)) == IMCBF_OK && monitor.comparisons > 0) {
            res.monitor_latency_flags += (monitor.flags & IMCBF_MONITOR_LATENCY) != 0U ? 1 : 0;
            res.monitor_flags_seen |= monitor.flags;
            res.monitor_rate_lag_fit_min = std::min(res.monitor_rate_lag_fit_min, static_cast<double>(monitor.rate_lag_fit));
            res.monitor_rate_lag_fit_max = std::max(res.monitor_rate_lag_fit_max, static_cast<double>(monitor.rate_lag_fit));
            res.monitor_comparisons = monitor.comparisons;
            res.monitor_exceedances = monitor.exceedances;
            res.monitor_accel_flags += (monitor.flags & IMCBF_MONITOR_ACCELERATION) != 0U ? 1 : 0;
            res.monitor_position_error_max_m = monitor.position_error_max_m;
            res.monitor_velocity_error_max_mps = monitor.velocity_error_max_mps;
            res.monitor_accel_residual_max_mps2 = std::max(res.monitor_accel_residual_max_mps2,
                                                           static_cast<double>(monitor.accel_residual_mps2));
        }
        if (static_cast<unsigned>(rec.diag.status) < IMCBF_STATUS_COUNT) ++res.status_count[rec.diag.status];
        if (k > 0) res.min_lambda = std::min(res.min_lambda, static_cast<double>(rec.diag.lambda));
        imcbf_constraint_t active{};
        rec.h_true = fence_h(sc.filter.fence, x.p, &active);

        res.log.push_back(rec);

        int sample_no = 0;
        plant.advance(Input::from_c(rec.applied), t + dt, sc.samples_per_step, [&](double, const State& s) {
            const double h = fence_h(sc.filter.fence, s.p);
            // the first period's samples are reported apart; its last (t = dt) opens the closest approach
            if (k == 0) res.first_period_min_distance_m = std::min(res.first_period_min_distance_m, h);
            ++sample_no;
            if (k > 0 || sample_no == std::max(sc.samples_per_step, 1)) res.min_distance_m = std::min(res.min_distance_m, h);
            res.violations += (h < 0.0) ? 1 : 0;
            ++res.samples;
            res.top_speed_kmh = std::max(res.top_speed_kmh, 3.6 * s.v.norm());
            res.peak_descent_kmh = std::max(res.peak_descent_kmh, -3.6 * s.v.z());
        });
        x = plant.state();
    }
    res.final_state = x;
    if (external != nullptr) {
        res.min_lambda = -1.0;  // not applicable
    } else {
        find_braking(sc, res);
        find_slide(sc, res);
    }
    if (!keep_log) res.log.clear();
    return res;
}

}  // namespace imcbf::truth
