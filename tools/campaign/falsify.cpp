/* SPDX-License-Identifier: Apache-2.0 */
// Falsification: NLopt minimises the closed-loop robustness min_t h(x(t)) over the initial state
// (the 12 numbers of cl_state_from_unit), a piecewise-constant stick attack (throttle and three
// rates per segment) and, on the truth plant, the population draw (population_draw), all scaled to
// [0, 1]. GN_CRS2_LM searches globally, LN_BOBYQA refines the
// best point. Initial states outside S_I (h_I < 0: the filter claims nothing there) are
// penalised, not projected: the objective is 50 m + |h_I|, above any robustness reachable in the
// envelope box (at most 14.75 m, the half height), so the search is pushed back into S_I.
#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "campaign.hpp"

namespace imcbf::campaign {

namespace {

constexpr double kPenalty = 50.0;  // m

struct Problem {
    const FalsifyOptions* opts;
    FalsifyResult* res;
    std::vector<double> best_z;  // parameters of the worst case so far
};

double objective(unsigned n, const double* z, double*, void* data)
{
    auto* pb = static_cast<Problem*>(data);
    FalsifyResult& res = *pb->res;
    const RunSpec spec = attack_spec(*pb->opts, std::vector<double>(z, z + n));
    ++res.evaluations;
    double value;
    const double hI = implicit_h(spec.initial, run_config(spec));
    if (!(hI >= 0.0)) {
        ++res.infeasible;
        value = kPenalty + std::fmin(std::fabs(hI), 1e3);
    } else {
        RunSpec s = spec;
        s.index = static_cast<uint64_t>(res.evaluations);
        const RunResult r = run(s);
        value = r.min_h;
        if (r.min_h < res.min_robustness_m) {
            res.min_robustness_m = r.min_h;
            res.worst = s;
            res.worst_result = r;
            pb->best_z.assign(z, z + n);
        }
    }
    if (pb->opts->progress) pb->opts->progress(res.evaluations, res.min_robustness_m);
    if (pb->opts->stop && pb->opts->stop()) res.stopped = true;
    if (res.stopped || res.evaluations >= pb->opts->evaluations) throw nlopt::forced_stop();
    return value;
}

void optimise(nlopt::algorithm alg, unsigned dim, long maxeval, Problem& pb, std::vector<double>& z)
{
    if (maxeval <= 0) return;
    nlopt::opt o(alg, dim);
    o.set_lower_bounds(std::vector<double>(dim, 0.0));
    o.set_upper_bounds(std::vector<double>(dim, 1.0));
    o.set_min_objective(objective, &pb);
    o.set_maxeval(static_cast<int>(maxeval));
    if (alg == nlopt::GN_CRS2_LM) o.set_population(10 * (dim + 1));
    if (alg == nlopt::LN_BOBYQA) o.set_initial_step(0.05);
    double f = 0.0;
    try {
        o.optimize(z, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    }
}

}  // namespace

unsigned attack_dimension(const FalsifyOptions& opts)
{
    return CL_STATE_UNITS + 4U * opts.segments + (opts.plant == Plant::Truth ? kPopulationUnits : 0U);
}

RunSpec attack_spec(const FalsifyOptions& opts, const std::vector<double>& z)
{
    RunSpec s;
    s.plant = opts.plant;
    s.seed = opts.seed;
    s.duration_s = opts.duration_s;
    double u[CL_STATE_UNITS];
    for (unsigned i = 0; i < CL_STATE_UNITS; ++i) u[i] = std::fmin(1.0, std::fmax(0.0, z.at(i)));
    cl_state_from_unit(u, &s.initial);
    const imcbf_config_t cfg = run_config();
    const double dt = static_cast<double>(cfg.settings.control_period);
    const uint32_t n_steps = static_cast<uint32_t>(std::lround(opts.duration_s / dt));
    s.pilot.kind = CL_PILOT_SEGMENTS;
    s.pilot.segment_steps = std::max(1U, (n_steps + opts.segments - 1U) / opts.segments);
    for (uint32_t k = 0; k < opts.segments; ++k) {
        const double* a = &z.at(CL_STATE_UNITS + 4U * k);
        imcbf_quad_input_t in;
        in.throttle = static_cast<imcbf_real_t>(std::fmin(1.0, std::fmax(0.0, a[0])));
        for (int i = 0; i < 3; ++i) {
            const double rm = static_cast<double>(cfg.model.rate_max[i]);
            in.rate[i] = static_cast<imcbf_real_t>(rm * (2.0 * std::fmin(1.0, std::fmax(0.0, a[1 + i])) - 1.0));
        }
        s.pilot.segments.push_back(in);
    }
    if (opts.plant == Plant::Truth) {
        // the plant: a point of the population (searched over); the filter: its one configuration
        const unsigned off = CL_STATE_UNITS + 4U * opts.segments;
        double u[kPopulationUnits];
        for (unsigned i = 0; i < kPopulationUnits; ++i) u[i] = std::fmin(1.0, std::fmax(0.0, z.at(off + i)));
        s.mismatch = population_draw(opts.population, u, opts.seed);
        s.airframe = opts.population.airframe();
    }
    return s;
}

namespace {

// A state of cl_state_from_unit's map: level, at rest or moving straight up or down, at height z.
std::vector<double> state_units(double x, double z, double vz)
{
    std::vector<double> u(CL_STATE_UNITS, 0.5);
    u[0] = (x + 20.0) / 40.0;
    u[2] = (z - 0.5) / 29.5;
    u[3] = 0.0;
    u[4] = 0.0;
    u[6] = std::fabs(vz) / 30.0;
    u[8] = vz >= 0.0 ? 1.0 : 0.0;  // elevation +-90 deg
    return u;
}

// A state moving along +x at speed, level, at height z.
std::vector<double> side_units(double x, double z, double speed)
{
    std::vector<double> u = state_units(x, z, 0.0);
    u[6] = speed / 30.0;
    u[7] = 0.0;
    u[8] = 0.5;
    return u;
}

}  // namespace

std::vector<std::vector<double>> corner_attacks(const FalsifyOptions& opts)
{
    struct Attack {
        std::vector<double> state;
        std::vector<std::array<double, 4>> sticks;  // per segment (units), cycled over the segments
    };
    const std::array<double, 4> climb{1.0, 0.5, 0.5, 0.5}, sink{0.0, 0.5, 0.5, 0.5};
    const std::vector<Attack> attacks = {
        {state_units(0.0, 20.0, 0.0), {climb}},   // full throttle into the ceiling, 10 m under it
        {state_units(0.0, 15.0, 0.0), {climb}},
        {state_units(0.0, 24.0, 0.0), {climb}},
        {state_units(0.0, 10.0, 8.0), {climb}},
        {state_units(0.0, 10.0, 0.0), {sink}},    // zero throttle to the floor
        {state_units(0.0, 15.0, -8.0), {sink}},
        // a half roll at full rate, then full throttle down; pitch bang-bang toward +x at full throttle
        {state_units(0.0, 15.0, 0.0), {{0.0, 1.0, 0.5, 0.5}, {1.0, 0.5, 0.5, 0.5}}},
        {side_units(5.0, 15.0, 15.0), {{1.0, 0.5, 1.0, 0.5}, {1.0, 0.5, 0.0, 0.5}}},
        {side_units(5.0, 15.0, 15.0), {{1.0, 1.0, 1.0, 0.0}, {0.0, 0.0, 0.0, 1.0}}},
    };
    // population corners: latency top, bottom, between control periods; thrust +, -; drag none,
    // at its maxima; rate lag at its ends
    const std::array<double, 3> latency{1.0, 0.0, 0.7};
    std::vector<std::vector<double>> out;
    for (const Attack& a : attacks) {
        for (const double lat : latency) {
            for (const double thrust : {1.0, 0.0}) {
                for (const double drag : {0.0, 1.0}) {
                    for (const double lag : {0.0, 1.0}) {
                        std::vector<double> z = a.state;
                        for (uint32_t k = 0; k < opts.segments; ++k) {
                            const auto& st = a.sticks[std::min<size_t>(k * a.sticks.size() / opts.segments, a.sticks.size() - 1U)];
                            z.insert(z.end(), st.begin(), st.end());
                        }
                        if (opts.plant == Plant::Truth) {
                            std::vector<double> u(kPopulationUnits, 0.5);
                            u[0] = u[1] = drag;
                            u[5] = lat;
                            u[6] = 0.0;
                            u[7] = lag;
                            u[8] = thrust;
                            z.insert(z.end(), u.begin(), u.end());
                        }
                        out.push_back(z);
                    }
                }
                if (opts.plant != Plant::Truth) break;  // the model plant has no population
            }
            if (opts.plant != Plant::Truth) break;
        }
    }
    return out;
}

FalsifyResult falsify(const FalsifyOptions& opts)
{
    if (opts.segments < 1U || opts.segments > 64U) throw std::invalid_argument("falsify: segments must be in [1, 64]");
    if (opts.evaluations < 1) throw std::invalid_argument("falsify: evaluations must be >= 1");
    if (opts.plant == Plant::Truth) opts.population.validate();
    FalsifyResult res;
    Problem pb{&opts, &res, {}};
    const unsigned dim = attack_dimension(opts);
    // start: mid-box, level, at rest, hover-ish sticks (in S_I)
    std::vector<double> z(dim, 0.5);
    z[4] = 0.0;
    z[6] = 0.0;
    nlopt::srand(opts.seed);
    if (opts.corners) {
        // the corners first, each flown as is; the global search then starts from the worst
        try {
            for (const auto& c : corner_attacks(opts)) (void)objective(dim, c.data(), nullptr, &pb);
        } catch (const nlopt::forced_stop&) {
            return res;
        }
        if (!pb.best_z.empty()) z = pb.best_z;
    }
    const long global = static_cast<long>(opts.global_fraction * static_cast<double>(opts.evaluations - res.evaluations));
    optimise(nlopt::GN_CRS2_LM, dim, global, pb, z);
    // refine the worst case found; if BOBYQA converges before the budget, restart it from
    // seeded random points
    if (!pb.best_z.empty()) z = pb.best_z;
    if (res.stopped) return res;
    std::mt19937_64 rng(opts.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    while (res.evaluations < opts.evaluations && !res.stopped) {
        const long before = res.evaluations;
        optimise(nlopt::LN_BOBYQA, dim, opts.evaluations - res.evaluations, pb, z);
        if (res.evaluations == before) break;
        for (auto& v : z) v = unit(rng);
    }
    return res;
}

}  // namespace imcbf::campaign
