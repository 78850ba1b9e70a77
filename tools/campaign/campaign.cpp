/* SPDX-License-Identifier: Apache-2.0 */
// Campaign engine: per-run sampling, the two plants, reproducers, shards (see campaign.hpp).
#include "campaign.hpp"

#include "bench_states.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "truth_sim.hpp"

using nlohmann::json;

namespace imcbf::campaign {

namespace {

std::vector<imcbf_real_t>& plan_storage()
{
    static std::vector<imcbf_real_t> plan(IMCBF_PLAN_BUFFER_LEN(IMCBF_MAX_STEPS, IMCBF_QUAD_INPUTS));
    return plan;
}

uint64_t splitmix64(uint64_t x) { return bench_splitmix64(x); }

// The random stream of run `index`: a hash of (seed, index), never zero (xorshift).
uint64_t run_stream(uint64_t seed, uint64_t index)
{
    const uint64_t s = splitmix64(splitmix64(seed) ^ index);
    return (s == 0U) ? 1U : s;
}

uint64_t draw_u64(uint64_t* rng)
{
    (void)cl_uniform(rng);
    return splitmix64(*rng);
}

json state_json(const imcbf_quad_state_t& x)
{
    auto arr = [](const imcbf_real_t* v, int n) {
        json a = json::array();
        for (int i = 0; i < n; ++i) a.push_back(static_cast<double>(v[i]));
        return a;
    };
    return {{"position_m", arr(x.p, 3)}, {"quaternion_wxyz", arr(x.q, 4)}, {"velocity_mps", arr(x.v, 3)},
            {"rates_radps", arr(x.w, 3)}};
}

void read_array(const json& j, const char* key, imcbf_real_t* out, size_t n)
{
    if (!j.contains(key) || !j.at(key).is_array() || j.at(key).size() != n) {
        throw std::invalid_argument(std::string("reproducer: '") + key + "' must be an array of " + std::to_string(n) +
                                    " numbers");
    }
    for (size_t i = 0; i < n; ++i) {
        if (!j.at(key)[i].is_number()) throw std::invalid_argument(std::string("reproducer: '") + key + "' must hold numbers");
        out[i] = static_cast<imcbf_real_t>(j.at(key)[i].get<double>());
    }
}

template <typename T>
T need(const json& j, const char* key)
{
    if (!j.contains(key)) throw std::invalid_argument(std::string("reproducer: missing field '") + key + "'");
    try {
        return j.at(key).get<T>();
    } catch (const json::exception&) {
        throw std::invalid_argument(std::string("reproducer: field '") + key + "' has the wrong type");
    }
}

const char* pilot_kind_name(cl_pilot_kind_t k)
{
    switch (k) {
    case CL_PILOT_VELOCITY: return "velocity";
    case CL_PILOT_RANDOM: return "random";
    case CL_PILOT_SEGMENTS: return "segments";
    case CL_PILOT_NEUTRAL:
    default: return "neutral";
    }
}

RunResult run_model(const RunSpec& spec)
{
    const imcbf_config_t cfg = run_config(spec);
    imcbf_filter_t f;
    if (imcbf_filter_init(&f, &cfg, plan_storage().data(), static_cast<uint32_t>(plan_storage().size())) != IMCBF_OK) {
        throw std::runtime_error("campaign: filter configuration rejected");
    }
    cl_pilot_t pilot{};
    pilot.kind = spec.pilot.kind;
    for (int i = 0; i < 3; ++i) pilot.v_target[i] = static_cast<imcbf_real_t>(spec.pilot.target_velocity_mps[i]);
    pilot.tilt_max = static_cast<imcbf_real_t>(spec.pilot.tilt_max_rad);
    pilot.rng = spec.pilot.seed * 0x9E3779B97F4A7C15ULL + 1ULL;  // as truth::simulate seeds it
    pilot.segments = spec.pilot.segments.data();
    pilot.n_segments = static_cast<uint32_t>(spec.pilot.segments.size());
    pilot.segment_steps = spec.pilot.segment_steps;
    cl_result_t r;
    cl_run(&f, &spec.initial, &pilot, spec.duration_s, nullptr, nullptr, &r);
    RunResult out;
    out.min_h = r.min_h;
    out.start_h = r.start_h;
    out.first_period_min_h = r.first_period_min_h;
    out.violations = r.violations;
    out.step_errors = r.errors;
    for (size_t k = 0; k < out.status.size(); ++k) out.status[k] = r.status_count[k];
    out.final_state = r.final_state;
    return out;
}

// The truth-plant scenario of a run: the plant of its draw, the filter and the latency
// compensation of its airframe (truth::apply_airframe, as `imcbf sim --margins`).
truth::Scenario truth_scenario(const RunSpec& spec)
{
    truth::Scenario sc;
    sc.name = "campaign";
    sc.filter = run_config();
    truth::apply_airframe(sc, spec.airframe);
    sc.plant = truth::PlantParams::from_model(sc.filter.model);
    const Mismatch& m = spec.mismatch;
    sc.plant.drag_linear = m.drag_linear_per_s;
    sc.plant.drag_quadratic = m.drag_quadratic_per_m;
    sc.plant.wind = Eigen::Vector3d(m.wind_mps[0], m.wind_mps[1], m.wind_mps[2]);
    sc.plant.gust_amplitude = m.gust_amplitude_mps;
    sc.plant.rate_lag = m.rate_lag_per_s;
    sc.plant.thrust_scale = m.thrust_scale;
    sc.nav.latency_s = m.latency_s;
    sc.nav.latency_jitter_s = m.latency_jitter_s;
    sc.nav.noise_position_m = m.noise_position_m;
    sc.nav.noise_velocity_mps = m.noise_velocity_mps;
    sc.nav.noise_attitude_rad = m.noise_attitude_rad;
    sc.nav.noise_rate_radps = m.noise_rate_radps;
    sc.nav.seed = m.nav_seed;
    sc.initial = truth::State::from_c(spec.initial);
    sc.duration_s = spec.duration_s;
    switch (spec.pilot.kind) {
    case CL_PILOT_VELOCITY: sc.pilot.kind = truth::PilotKind::Velocity; break;
    case CL_PILOT_RANDOM: sc.pilot.kind = truth::PilotKind::Random; break;
    case CL_PILOT_SEGMENTS: sc.pilot.kind = truth::PilotKind::Segments; break;
    case CL_PILOT_NEUTRAL:
    default: sc.pilot.kind = truth::PilotKind::Neutral; break;
    }
    sc.pilot.target_velocity = Eigen::Vector3d(spec.pilot.target_velocity_mps[0], spec.pilot.target_velocity_mps[1],
                                               spec.pilot.target_velocity_mps[2]);
    sc.pilot.tilt_max_rad = spec.pilot.tilt_max_rad;
    sc.pilot.seed = spec.pilot.seed;
    sc.pilot.segments = spec.pilot.segments;
    sc.pilot.segment_steps = spec.pilot.segment_steps;
    return sc;
}

RunResult run_truth(const RunSpec& spec)
{
    const truth::Scenario sc = truth_scenario(spec);
    const truth::SimResult r = truth::simulate(sc, false);
    RunResult out;
    out.min_h = r.min_distance_m;
    out.start_h = r.start_distance_m;
    out.first_period_min_h = r.first_period_min_distance_m;
    out.violations = static_cast<uint64_t>(r.violations);
    out.step_errors = static_cast<uint64_t>(r.step_errors);
    for (size_t k = 0; k < out.status.size(); ++k) out.status[k] = static_cast<uint64_t>(r.status_count[k]);
    out.final_state = r.final_state.to_c();
    return out;
}

}  // namespace

const char* plant_name(Plant p) { return p == Plant::Truth ? "truth" : "model"; }

truth::Scenario truth_scenario_of(const RunSpec& spec) { return truth_scenario(spec); }

Plant parse_plant(const std::string& s)
{
    if (s == "model") return Plant::Model;
    if (s == "truth") return Plant::Truth;
    throw std::invalid_argument("unknown plant '" + s + "' (model or truth)");
}

imcbf_config_t run_config()
{
    imcbf_config_t cfg;
    imcbf_exact_model_config(&cfg);
    if (cl_envelope_fence(&cfg.fence) != IMCBF_OK) throw std::runtime_error("campaign: envelope fence rejected");
    return cfg;
}

imcbf_config_t run_config(const RunSpec& spec)
{
    return spec.plant == Plant::Truth ? truth_scenario(spec).filter : run_config();
}

imcbf_config_t population_config(const Population& pop)
{
    RunSpec s;
    s.plant = Plant::Truth;
    s.airframe = pop.airframe();
    return run_config(s);
}

imcbf_airframe_t Population::airframe() const
{
    imcbf_airframe_t af;
    imcbf_default_airframe(&af);
    af.latency_s = static_cast<imcbf_real_t>(latency_s);
    af.latency_bound_s = static_cast<imcbf_real_t>(latency_offset_max_s + latency_jitter_max_s);
    af.drag_linear_max = static_cast<imcbf_real_t>(drag_linear_max);
    af.drag_quadratic_max = static_cast<imcbf_real_t>(drag_quadratic_max);
    af.wind_max_mps = static_cast<imcbf_real_t>(wind_max_mps + gust_max_mps);
    af.position_3sigma_m = static_cast<imcbf_real_t>(3.0 * 0.02 * noise_scale);
    af.velocity_3sigma_mps = static_cast<imcbf_real_t>(3.0 * 0.05 * noise_scale);
    af.attitude_3sigma_rad = static_cast<imcbf_real_t>(3.0 * 0.005 * noise_scale);
    af.rate_3sigma_radps = static_cast<imcbf_real_t>(3.0 * 0.02 * noise_scale);
    af.thrust_error = static_cast<imcbf_real_t>(thrust_error_max);
    af.rate_lag_min = static_cast<imcbf_real_t>(rate_lag_min);
    af.rate_lag_max = static_cast<imcbf_real_t>(rate_lag_max);
    return af;
}

void Population::validate() const
{
    auto check = [](bool ok, const char* what) {
        if (!ok) throw std::invalid_argument(std::string("population: ") + what);
    };
    check(drag_linear_max >= 0.0 && drag_quadratic_max >= 0.0, "drag bounds must be >= 0");
    check(wind_max_mps >= 0.0 && gust_max_mps >= 0.0, "wind and gust must be >= 0");
    check(latency_offset_max_s >= 0.0 && latency_jitter_max_s >= 0.0, "latency offset and jitter must be >= 0");
    check(latency_s - latency_offset_max_s - latency_jitter_max_s >= 0.0 &&
              latency_s + latency_offset_max_s + latency_jitter_max_s <= 0.1,
          "latency +- (offset + jitter) must stay in [0, 0.1] s");
    check(rate_lag_min > 0.0 && rate_lag_min <= rate_lag_max, "rate lag range must satisfy 0 < min <= max");
    check(thrust_error_max >= 0.0 && thrust_error_max < 0.5, "thrust error must be in [0, 0.5)");
    check(noise_scale >= 0.0, "noise scale must be >= 0");
    const imcbf_airframe_t af = airframe();
    check(imcbf_airframe_validate(&af) == IMCBF_OK, "its airframe is out of the ranges of imcbf_airframe.h");
}

Mismatch population_draw(const Population& pop, const double u[kPopulationUnits], uint64_t nav_seed)
{
    Mismatch m;
    m.drag_linear_per_s = pop.drag_linear_max * u[0];
    m.drag_quadratic_per_m = pop.drag_quadratic_max * u[1];
    const double ws = pop.wind_max_mps * u[2], wd = 2.0 * M_PI * u[3];
    m.wind_mps = {ws * std::cos(wd), ws * std::sin(wd), 0.0};
    m.gust_amplitude_mps = pop.gust_max_mps * u[4];
    m.latency_s = pop.latency_s + pop.latency_offset_max_s * (2.0 * u[5] - 1.0);
    m.latency_jitter_s = pop.latency_jitter_max_s * u[6];
    m.rate_lag_per_s = pop.rate_lag_min + (pop.rate_lag_max - pop.rate_lag_min) * u[7];
    m.thrust_scale = 1.0 + pop.thrust_error_max * (2.0 * u[8] - 1.0);
    const double noise = pop.noise_scale * (0.5 + 0.5 * u[9]);
    const double rot = pop.noise_scale * (0.5 + 0.5 * u[10]);
    m.noise_position_m = 0.02 * noise;
    m.noise_velocity_mps = 0.05 * noise;
    m.noise_attitude_rad = 0.005 * rot;
    m.noise_rate_radps = 0.02 * (pop.noise_scale * (0.5 + 0.5 * u[11]));
    m.nav_seed = nav_seed;
    return m;
}

nlohmann::json population_json(const Population& p)
{
    return {{"drag_linear_max", p.drag_linear_max}, {"drag_quadratic_max", p.drag_quadratic_max},
            {"wind_max_mps", p.wind_max_mps}, {"gust_max_mps", p.gust_max_mps}, {"latency_s", p.latency_s},
            {"latency_offset_max_s", p.latency_offset_max_s}, {"latency_jitter_max_s", p.latency_jitter_max_s},
            {"rate_lag_min", p.rate_lag_min}, {"rate_lag_max", p.rate_lag_max},
            {"thrust_error_max", p.thrust_error_max}, {"noise_scale", p.noise_scale}};
}

double implicit_h(const imcbf_quad_state_t& x) { return implicit_h(x, run_config()); }

double implicit_h(const imcbf_quad_state_t& x, const imcbf_config_t& cfg)
{
    imcbf_filter_t f;
    imcbf_real_t h = 0;
    if (imcbf_filter_init(&f, &cfg, plan_storage().data(), static_cast<uint32_t>(plan_storage().size())) != IMCBF_OK ||
        imcbf_filter_evaluate(&f, &x, &h, nullptr) != IMCBF_OK) {
        return -1e30;
    }
    return static_cast<double>(h);
}

namespace {

// One unit of a corner draw: the lower end, the upper end or uniform between (a third each).
double corner_unit(uint64_t* rng)
{
    const double r = cl_uniform(rng);
    const double u = cl_uniform(rng);
    return (r < kCornerShare) ? 0.0 : ((r < 2.0 * kCornerShare) ? 1.0 : u);
}

// The envelope box of cl_envelope_fence.
constexpr double kBoxLo[3] = {-20.0, -20.0, 0.5};
constexpr double kBoxHi[3] = {20.0, 20.0, 30.0};

// A corner start (see Options::corners): the face (axis, +1 for the upper face) and the state.
void corner_state(uint64_t* rng, int* axis, int* side, imcbf_quad_state_t* x)
{
    const double f = cl_uniform(rng);
    if (f < 0.3) {
        *axis = 2;
        *side = 1;
    } else if (f < 0.5) {
        *axis = 2;
        *side = -1;
    } else {
        *axis = (cl_uniform(rng) < 0.5) ? 0 : 1;
        *side = (cl_uniform(rng) < 0.5) ? -1 : 1;
    }
    double p[3];
    for (int i = 0; i < 3; ++i) p[i] = kBoxLo[i] + 2.0 + (kBoxHi[i] - kBoxLo[i] - 4.0) * cl_uniform(rng);
    const double d = 3.0 + 12.0 * cl_uniform(rng);
    p[*axis] = (*side > 0) ? kBoxHi[*axis] - d : kBoxLo[*axis] + d;
    cl_level_state(x, p[0], p[1], p[2]);
    cl_random_attitude(rng, 20.0 * M_PI / 180.0, x->q);
    const double toward = 15.0 * cl_uniform(rng);
    for (int i = 0; i < 3; ++i) {
        const double along = (i == *axis) ? static_cast<double>(*side) * toward : 5.0 * (2.0 * cl_uniform(rng) - 1.0);
        x->v[i] = static_cast<imcbf_real_t>(along);
        x->w[i] = static_cast<imcbf_real_t>(2.0 * (2.0 * cl_uniform(rng) - 1.0));
    }
}

}  // namespace

void bang_bang_pilot(uint64_t* rng, const imcbf_quad_model_t& m, double duration_s, double dt, PilotParams* p)
{
    const uint32_t n_steps = static_cast<uint32_t>(std::lround(duration_s / dt));
    p->kind = CL_PILOT_SEGMENTS;
    p->segment_steps = 4U + static_cast<uint32_t>(36.0 * cl_uniform(rng));
    const uint32_t n = std::max(1U, (n_steps + p->segment_steps - 1U) / p->segment_steps);
    p->segments.clear();
    for (uint32_t k = 0; k < n; ++k) {
        imcbf_quad_input_t u;
        u.throttle = static_cast<imcbf_real_t>((cl_uniform(rng) < 0.5) ? 0.0 : 1.0);
        for (int i = 0; i < 3; ++i) {
            const double r = cl_uniform(rng);
            u.rate[i] = static_cast<imcbf_real_t>((r < 0.4) ? -1.0 : ((r < 0.8) ? 1.0 : 0.0)) * m.rate_max[i];
        }
        p->segments.push_back(u);
    }
}

namespace {

// One stick input held for the whole run.
void held_pilot(double throttle, PilotParams* p)
{
    p->kind = CL_PILOT_SEGMENTS;
    p->segment_steps = 1U;
    imcbf_quad_input_t u{};
    u.throttle = static_cast<imcbf_real_t>(throttle);
    p->segments.assign(1U, u);
}

void corner_pilot(uint64_t* rng, const imcbf_config_t& cfg, double duration_s, int axis, int side, PilotParams* p)
{
    if (cl_uniform(rng) < 0.5) {
        bang_bang_pilot(rng, cfg.model, duration_s, static_cast<double>(cfg.settings.control_period), p);
    } else if (axis == 2) {
        held_pilot(side > 0 ? 1.0 : 0.0, p);  // full-throttle climb into the ceiling, sink to the floor
    } else {
        const double sp = 20.0 + 20.0 * cl_uniform(rng);
        p->kind = CL_PILOT_VELOCITY;
        p->target_velocity_mps = {0.0, 0.0, 0.0};
        p->target_velocity_mps[static_cast<size_t>(axis)] = static_cast<double>(side) * sp;
        p->tilt_max_rad = (60.0 + 25.0 * cl_uniform(rng)) * M_PI / 180.0;
    }
}

}  // namespace

RunSpec sample_run(const Options& opts, uint64_t index, uint32_t* draws, bool* in_si)
{
    constexpr uint32_t kMaxDraws = 4096;
    uint64_t rng = run_stream(opts.seed, index);
    RunSpec s;
    s.plant = opts.plant;
    s.seed = opts.seed;
    s.index = index;
    s.duration_s = opts.duration_s;
    if (opts.plant == Plant::Truth) s.airframe = opts.population.airframe();
    const imcbf_config_t cfg = run_config(s);
    uint32_t n = 0;
    bool ok = false;
    int axis = 2, side = 1;  // corners: the face the start is near and the pilot pushes into
    while (!ok && n < kMaxDraws) {
        if (opts.corners) {
            corner_state(&rng, &axis, &side, &s.initial);
        } else {
            cl_sample_state(&rng, &s.initial);
        }
        ++n;
        ok = implicit_h(s.initial, cfg) >= 0.0;
    }
    if (draws != nullptr) *draws = n;
    if (in_si != nullptr) *in_si = ok;
    if (opts.corners) {
        corner_pilot(&rng, cfg, opts.duration_s, axis, side, &s.pilot);
    } else {
        // pilot: 60 % random full-stick sticks, 30 % velocity tracking (up to 35 m/s, any direction), 10 % radio loss
        const double r = cl_uniform(&rng);
        if (r < 0.6) {
            s.pilot.kind = CL_PILOT_RANDOM;
            s.pilot.seed = draw_u64(&rng);
        } else if (r < 0.9) {
            const double sp = 5.0 + 30.0 * cl_uniform(&rng), az = 2.0 * M_PI * cl_uniform(&rng);
            const double el = std::asin(2.0 * cl_uniform(&rng) - 1.0);
            s.pilot.kind = CL_PILOT_VELOCITY;
            s.pilot.target_velocity_mps = {sp * std::cos(el) * std::cos(az), sp * std::cos(el) * std::sin(az),
                                           sp * std::sin(el)};
            s.pilot.tilt_max_rad = 0.5 + 0.7 * cl_uniform(&rng);
        } else {
            s.pilot.kind = CL_PILOT_NEUTRAL;
        }
    }
    if (opts.plant == Plant::Truth) {
        double u[kPopulationUnits];
        for (double& v : u) v = cl_uniform(&rng);
        if (opts.corners) {
            for (const unsigned k : {0U, 1U, 5U, 6U, 7U, 8U}) u[k] = corner_unit(&rng);  // drag, latency, jitter, lag, thrust
        }
        s.mismatch = population_draw(opts.population, u, draw_u64(&rng));
    }
    return s;
}

RunResult run(const RunSpec& spec) { return spec.plant == Plant::Truth ? run_truth(spec) : run_model(spec); }

// Reproducer format (version 1): everything to rerun one run; doubles round-trip exactly.
// {"imcbf_reproducer": 1, "plant": "model|truth", "seed": S, "index": I, "duration_s": D,
//  "config": {"mode": "certified", "fence": "envelope box [-20,20]x[-20,20]x[0.5,30] m", ...},
//  "initial": {"position_m", "quaternion_wxyz", "velocity_mps", "rates_radps"},
//  "pilot": {"kind": "random|velocity|neutral|segments", "seed", "target_velocity_mps",
//            "tilt_max_rad", "segment_steps", "segments": [[throttle, roll, pitch, yaw], ...]},
//  "mismatch": {...} (truth plant: the run's population draw),
//  "airframe": {...} (truth plant: the fields of imcbf_airframe_t the filter is configured from),
//  "min_robustness_m": the closest approach (from the end of the first control period),
//  "start_h_m": h at the start, "first_period_min_h_m": min h over the first period,
//  "violations": samples, "step_errors", "status_counts": steps per status in the order of
//  imcbf_status_t, "final_state": the plant state at the end (as "initial")}
json reproducer_json(const RunSpec& spec, const RunResult& res)
{
    json pilot = {{"kind", pilot_kind_name(spec.pilot.kind)}};
    if (spec.pilot.kind == CL_PILOT_RANDOM) pilot["seed"] = spec.pilot.seed;
    if (spec.pilot.kind == CL_PILOT_VELOCITY) {
        pilot["target_velocity_mps"] = spec.pilot.target_velocity_mps;
        pilot["tilt_max_rad"] = spec.pilot.tilt_max_rad;
    }
    if (spec.pilot.kind == CL_PILOT_SEGMENTS) {
        pilot["segment_steps"] = spec.pilot.segment_steps;
        json segs = json::array();
        for (const auto& u : spec.pilot.segments) {
            segs.push_back({static_cast<double>(u.throttle), static_cast<double>(u.rate[0]), static_cast<double>(u.rate[1]),
                            static_cast<double>(u.rate[2])});
        }
        pilot["segments"] = segs;
    }
    const imcbf_config_t cfg = run_config(spec);
    json j = {{"imcbf_reproducer", 1},
              {"plant", plant_name(spec.plant)},
              {"seed", spec.seed},
              {"index", spec.index},
              {"duration_s", spec.duration_s},
              {"config", {{"mode", "certified"},
                          {"fence", "envelope box x,y in [-20,20] m, z in [0.5,30] m (cl_envelope_fence)"},
                          {"control_period_s", static_cast<double>(cfg.settings.control_period)},
                          {"library_defaults", spec.plant != Plant::Truth},
                          {"real_type", sizeof(imcbf_real_t) == sizeof(float) ? "float" : "double"},
                          // informational (recomputed from "airframe" on replay)
                          {"rate_lag_per_s", static_cast<double>(cfg.model.rate_lag)},
                          {"latency_s", static_cast<double>(cfg.settings.latency_s)},
                          {"latency_uncertainty_s", static_cast<double>(cfg.settings.latency_uncertainty_s)},
                          {"tube_position_m", static_cast<double>(imcbf_robust_margin(&cfg, 0))},
                          {"tube_at_horizon_m", static_cast<double>(imcbf_robust_margin(&cfg, static_cast<imcbf_real_t>(
                                                    static_cast<double>(cfg.settings.steps) *
                                                    static_cast<double>(cfg.settings.step_dt))))}}},
              {"initial", state_json(spec.initial)},
              {"pilot", pilot},
              {"min_robustness_m", res.min_h},
              {"start_h_m", res.start_h},
              {"first_period_min_h_m", res.first_period_min_h},
              {"violations", res.violations},
              {"step_errors", res.step_errors},
              {"status_counts", res.status},
              {"final_state", state_json(res.final_state)}};
    if (spec.plant == Plant::Truth) {
        const Mismatch& m = spec.mismatch;
        j["mismatch"] = {{"drag_linear_per_s", m.drag_linear_per_s}, {"drag_quadratic_per_m", m.drag_quadratic_per_m},
                         {"wind_mps", m.wind_mps}, {"gust_amplitude_mps", m.gust_amplitude_mps},
                         {"latency_s", m.latency_s}, {"latency_jitter_s", m.latency_jitter_s},
                         {"rate_lag_per_s", m.rate_lag_per_s}, {"thrust_scale", m.thrust_scale},
                         {"noise_position_m", m.noise_position_m},
                         {"noise_velocity_mps", m.noise_velocity_mps}, {"noise_attitude_rad", m.noise_attitude_rad},
                         {"noise_rate_radps", m.noise_rate_radps}, {"nav_seed", m.nav_seed}};
    }
    if (spec.plant == Plant::Truth) {
        json af = json::object();
        for (const auto& [name, field] : truth::airframe_fields()) af[name] = static_cast<double>(spec.airframe.*field);
        j["airframe"] = af;
    }
    return j;
}

RunSpec reproducer_from_json(const json& j)
{
    if (!j.is_object() || !j.contains("imcbf_reproducer") || j.at("imcbf_reproducer") != 1) {
        throw std::invalid_argument("reproducer: not an imcbf reproducer file (field 'imcbf_reproducer': 1 missing)");
    }
    RunSpec s;
    s.plant = parse_plant(need<std::string>(j, "plant"));
    s.seed = need<uint64_t>(j, "seed");
    s.index = need<uint64_t>(j, "index");
    s.duration_s = need<double>(j, "duration_s");
    if (!(s.duration_s > 0.0 && s.duration_s <= 600.0)) throw std::invalid_argument("reproducer: duration_s out of (0, 600]");
    const json ini = need<json>(j, "initial");
    read_array(ini, "position_m", s.initial.p, 3);
    read_array(ini, "quaternion_wxyz", s.initial.q, 4);
    read_array(ini, "velocity_mps", s.initial.v, 3);
    read_array(ini, "rates_radps", s.initial.w, 3);
    const json p = need<json>(j, "pilot");
    const std::string kind = need<std::string>(p, "kind");
    if (kind == "random") {
        s.pilot.kind = CL_PILOT_RANDOM;
        s.pilot.seed = need<uint64_t>(p, "seed");
    } else if (kind == "velocity") {
        s.pilot.kind = CL_PILOT_VELOCITY;
        s.pilot.target_velocity_mps = need<std::array<double, 3>>(p, "target_velocity_mps");
        s.pilot.tilt_max_rad = need<double>(p, "tilt_max_rad");
    } else if (kind == "neutral") {
        s.pilot.kind = CL_PILOT_NEUTRAL;
    } else if (kind == "segments") {
        s.pilot.kind = CL_PILOT_SEGMENTS;
        s.pilot.segment_steps = need<uint32_t>(p, "segment_steps");
        const auto segs = need<std::vector<std::array<double, 4>>>(p, "segments");
        if (segs.empty() || s.pilot.segment_steps == 0U) throw std::invalid_argument("reproducer: empty stick segments");
        for (const auto& a : segs) {
            imcbf_quad_input_t u;
            u.throttle = static_cast<imcbf_real_t>(a[0]);
            for (int i = 0; i < 3; ++i) u.rate[i] = static_cast<imcbf_real_t>(a[1 + i]);
            s.pilot.segments.push_back(u);
        }
    } else {
        throw std::invalid_argument("reproducer: unknown pilot kind '" + kind + "'");
    }
    if (s.plant == Plant::Truth) {
        const json m = need<json>(j, "mismatch");
        Mismatch& o = s.mismatch;
        o.drag_linear_per_s = need<double>(m, "drag_linear_per_s");
        o.drag_quadratic_per_m = need<double>(m, "drag_quadratic_per_m");
        o.wind_mps = need<std::array<double, 3>>(m, "wind_mps");
        o.gust_amplitude_mps = need<double>(m, "gust_amplitude_mps");
        o.latency_s = need<double>(m, "latency_s");
        o.latency_jitter_s = need<double>(m, "latency_jitter_s");
        o.rate_lag_per_s = need<double>(m, "rate_lag_per_s");
        o.thrust_scale = need<double>(m, "thrust_scale");
        o.noise_position_m = need<double>(m, "noise_position_m");
        o.noise_velocity_mps = need<double>(m, "noise_velocity_mps");
        o.noise_attitude_rad = need<double>(m, "noise_attitude_rad");
        o.noise_rate_radps = need<double>(m, "noise_rate_radps");
        o.nav_seed = need<uint64_t>(m, "nav_seed");
        if (!(o.latency_s >= 0.0 && o.latency_s <= 0.1)) throw std::invalid_argument("reproducer: latency_s out of [0, 0.1]");
        if (!(o.latency_jitter_s >= 0.0 && o.latency_jitter_s <= 0.1)) {
            throw std::invalid_argument("reproducer: latency_jitter_s out of [0, 0.1]");
        }
        if (!(o.rate_lag_per_s >= 0.1 && o.rate_lag_per_s <= 1000.0)) {
            throw std::invalid_argument("reproducer: rate_lag_per_s out of [0.1, 1000]");
        }
        if (!(o.thrust_scale >= 0.5 && o.thrust_scale <= 1.5)) throw std::invalid_argument("reproducer: thrust_scale out of [0.5, 1.5]");
        const json af = need<json>(j, "airframe");
        for (const auto& [name, field] : truth::airframe_fields()) s.airframe.*field = static_cast<imcbf_real_t>(need<double>(af, name));
        if (imcbf_airframe_validate(&s.airframe) != IMCBF_OK) throw std::invalid_argument("reproducer: airframe out of range");
    } else if (j.contains("airframe")) {
        throw std::invalid_argument("reproducer: 'airframe' only with plant 'truth'");
    }
    const json cfg = need<json>(j, "config");
    if (need<std::string>(cfg, "real_type") != (sizeof(imcbf_real_t) == sizeof(float) ? "float" : "double")) {
        throw std::invalid_argument("reproducer: written by a build with another real type (imcbf_real_t)");
    }
    return s;
}

std::vector<std::string> reproducer_differences(const nlohmann::json& j, const RunResult& res)
{
    std::vector<std::string> d;
    auto num = [&](const char* key, double now) {
        if (!j.contains(key) || !j.at(key).is_number()) {
            d.push_back(std::string("the file records no '") + key + "'");
        } else if (j.at(key).get<double>() != now) {
            char b[160];
            std::snprintf(b, sizeof b, "%s: recorded %.17g, replayed %.17g", key, j.at(key).get<double>(), now);
            d.emplace_back(b);
        }
    };
    num("min_robustness_m", res.min_h);
    num("start_h_m", res.start_h);
    num("first_period_min_h_m", res.first_period_min_h);
    num("violations", static_cast<double>(res.violations));
    num("step_errors", static_cast<double>(res.step_errors));
    if (!j.contains("status_counts") || !j.at("status_counts").is_array() ||
        j.at("status_counts").size() != res.status.size()) {
        d.push_back("the file records no 'status_counts' (" + std::to_string(res.status.size()) + " counts)");
    } else {
        for (size_t k = 0; k < res.status.size(); ++k) {
            const json& v = j.at("status_counts")[k];
            if (!v.is_number_unsigned() || v.get<uint64_t>() != res.status[k]) {
                d.push_back("status_counts[" + std::to_string(k) + "]: recorded " + v.dump() + ", replayed " +
                            std::to_string(res.status[k]));
            }
        }
    }
    if (!j.contains("final_state") || !j.at("final_state").is_object()) {
        d.push_back("the file records no 'final_state'");
    } else {
        const json now = state_json(res.final_state);
        for (const auto& [key, value] : now.items()) {
            if (!j.at("final_state").contains(key) || j.at("final_state").at(key) != value) {
                d.push_back("final_state." + key + ": recorded " +
                            (j.at("final_state").contains(key) ? j.at("final_state").at(key).dump() : std::string("nothing")) +
                            ", replayed " + value.dump());
            }
        }
    }
    return d;
}

void write_reproducer(const std::string& path, const RunSpec& spec, const RunResult& res)
{
    std::ofstream out(path);
    if (!out) throw std::runtime_error("cannot write '" + path + "'");
    out << reproducer_json(spec, res).dump(2) << "\n";
}

Summary run_shard(const Options& opts, int rank, int size,
                  const std::function<void(const RunSpec&, const RunResult&)>& on_run)
{
    if (opts.plant == Plant::Truth) opts.population.validate();
    if (opts.first_run > UINT64_MAX - opts.runs) throw std::invalid_argument("campaign: first run + runs overflows");
    Summary s;
    const uint64_t step = static_cast<uint64_t>(size > 0 ? size : 1);
    const uint64_t end = opts.first_run + opts.runs;
    for (uint64_t i = opts.first_run + static_cast<uint64_t>(rank); i < end; i += step) {
        if (opts.stop && opts.stop()) break;
        uint32_t draws = 0;
        bool in_si = false;
        const RunSpec spec = sample_run(opts, i, &draws, &in_si);
        s.draws += draws;
        if (!in_si) {
            ++s.not_in_si;
            continue;
        }
        const RunResult r = run(spec);
        ++s.runs;
        s.violating_runs += (r.violations > 0U) ? 1U : 0U;
        s.violation_samples += r.violations;
        s.step_errors += r.step_errors;
        for (size_t k = 0; k < s.status.size(); ++k) s.status[k] += r.status[k];
        s.min_start_h = std::min(s.min_start_h, r.start_h);
        s.min_first_period_h = std::min(s.min_first_period_h, r.first_period_min_h);
        s.reached_face += (r.status[IMCBF_STATUS_BACKUP] > 0U) ? 1U : 0U;
        if (r.min_h < s.min_h || (r.min_h == s.min_h && i < s.min_index)) {
            s.min_h = r.min_h;
            s.min_index = i;
        }
        if (on_run) on_run(spec, r);
    }
    return s;
}

}  // namespace imcbf::campaign
