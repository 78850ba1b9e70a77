/* SPDX-License-Identifier: Apache-2.0 */
// The README's firmware example, compiled exactly as written there (cmake/extract_readme_example.cmake
// writes its ```c block to readme_example.c), flown on the truth plant against hostile pilots:
// the paper's drone (the library's thrust curve and rate lag, an independent rigid-body plant) with
// drag, wind and gusts, navigation noise and 25 ms of navigation latency, in the README's fence.
// Pilots: full authority toward each face and two diagonals (aggressive, 85 degrees of tilt),
// random sticks, and bang-bang sticks (throttle and body rates at their limits, switched every
// 0.1 s, and after a full-throttle dash to 140-170 km/h every 20 ms). Gates: no plant sample
// outside the fence in any run, every output inside U, and no lock-out: every aggressive pilot
// gets within 2 m of the face it pushes into (the lock-out gate of test_latency_sweep; the design
// target of 1 m is printed with its verdict).
//   test_readme_example latency   the time stamp given to safety_step is exact
//   test_readme_example timing    the latency estimate is off by one control period either way
//                                 (the time stamp 2.5 ms early and 2.5 ms late)
//   test_readme_example MODE S    the same with the plant's thrust scaled by S (a measurement
//                                 inside the default airframe's thrust bound, 0.95..1.05; not a ctest)
// Beside the gate, a negative control that shows the pilots have teeth: the same aggressive pilots
// against the exact-model settings (imcbf_exact_model_config) stepped without latency
// compensation must cross at least once.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "truth_sim.hpp"

extern "C" {
int safety_init(void);
void safety_step(const imcbf_quad_state_t* nav, uint32_t t_nav_us, uint32_t t_now_us, const imcbf_quad_input_t* pilot,
                 imcbf_quad_input_t* to_fc);
const imcbf_filter_t* readme_example_filter(void);
}

using namespace imcbf::truth;

namespace {

constexpr double kLatencyS = 0.025;
constexpr uint32_t kT0Us = 1000000U;

// Lock-out gate: every aggressive pilot gets this close to the face it pushes into (a filter that
// holds the drone away from every face passes the crossing gate trivially), m.
constexpr double kApproachM = 2.0;        // lock-out gate, as test_latency_sweep's
constexpr double kApproachTargetM = 1.0;  // design target, reported

struct Tally {
    long runs = 0, crossing = 0, out_of_u = 0, locked_out = 0;
    double min_h = 1e30, farthest_aggressive = 0.0;
};

std::vector<imcbf_quad_input_t> bang_bang(uint64_t seed, const imcbf_quad_model_t& m)
{
    uint64_t s = seed * 0x9E3779B97F4A7C15ULL + 7ULL;
    auto bit = [&s]() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        return (s >> 11) & 1ULL;
    };
    std::vector<imcbf_quad_input_t> seg(80);
    for (auto& u : seg) {
        u.throttle = bit() ? m.throttle_max : static_cast<imcbf_real_t>(0.3);
        for (int i = 0; i < 3; ++i) u.rate[i] = (bit() ? 1 : -1) * m.rate_max[i];
    }
    return seg;
}

// The scenarios: the README's configuration (its fence), the disturbed truth plant, one pilot each.
std::vector<Scenario> hostile_scenarios(const imcbf_config_t& readme_cfg, double thrust_scale)
{
    std::vector<Scenario> out;
    auto base = [&readme_cfg, thrust_scale]() {
        Scenario sc;
        sc.name = "readme-example";
        sc.filter = readme_cfg;
        imcbf_config_t exact;
        imcbf_exact_model_config(&exact);
        sc.plant = PlantParams::from_model(exact.model);  // the drone: the paper's thrust curve, C = 50 1/s
        sc.plant.thrust_scale = thrust_scale;
        add_disturbances(sc);                              // drag, wind, gusts, noise, 25 ms of latency
        sc.nav.latency_s = kLatencyS;
        sc.initial.p = Eigen::Vector3d(0.0, 0.0, 20.0);
        sc.duration_s = 8.0;
        return sc;
    };
    const std::vector<Eigen::Vector3d> directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1},
                                                     {0, 0, -1}, {1, 1, 0}, {1, 0, -1}};
    for (const auto& d : directions) {
        Scenario sc = base();
        sc.pilot.kind = PilotKind::Velocity;
        sc.pilot.target_velocity = 100.0 * d.normalized();
        sc.pilot.tilt_max_rad = 85.0 * M_PI / 180.0;
        out.push_back(sc);
    }
    for (uint64_t seed = 1; seed <= 12; ++seed) {
        Scenario sc = base();
        sc.pilot.kind = PilotKind::Random;
        sc.pilot.seed = seed;
        sc.nav.seed = seed;
        out.push_back(sc);
    }
    for (uint64_t seed = 1; seed <= 12; ++seed) {
        Scenario sc = base();
        sc.pilot.kind = PilotKind::Segments;
        sc.pilot.seed = seed;
        sc.pilot.segments = bang_bang(seed, readme_cfg.model);
        sc.pilot.segment_steps = 40;  // 0.1 s
        sc.nav.seed = 100 + seed;
        out.push_back(sc);
    }
    // fast bang-bang: tilt forward at full rate, full throttle until 140-170 km/h toward +x, then
    // throttle and body rates switched between their limits every 20 ms
    for (uint64_t seed = 1; seed <= 4; ++seed) {
        Scenario sc = base();
        sc.pilot.kind = PilotKind::Segments;
        sc.pilot.seed = 100 + seed;
        const imcbf_quad_model_t& m = readme_cfg.model;
        std::vector<imcbf_quad_input_t> seg;
        imcbf_quad_input_t u{};
        u.throttle = m.throttle_max;
        u.rate[1] = m.rate_max[1];
        for (int i = 0; i < 6; ++i) seg.push_back(u);
        u.rate[1] = 0;
        for (int i = 0; i < 30 + 5 * static_cast<int>(seed); ++i) seg.push_back(u);
        const std::vector<imcbf_quad_input_t> bb = bang_bang(seed + 50, m);
        seg.insert(seg.end(), bb.begin(), bb.end());
        sc.pilot.segments = seg;
        sc.pilot.segment_steps = 8;
        sc.initial.p = Eigen::Vector3d(-40.0, 0.0, 30.0);
        sc.nav.seed = 200 + seed;
        out.push_back(sc);
    }
    return out;
}

const char* pilot_name(PilotKind k)
{
    return k == PilotKind::Velocity ? "aggressive" : k == PilotKind::Random ? "random" : "bang-bang";
}

// Fly every scenario through the README's safety_step, the time stamp given as now - true latency +
// stamp_error_us (positive: the state is believed older than it is).
Tally fly_readme(const std::vector<Scenario>& scenarios, int32_t stamp_error_us)
{
    Tally t;
    for (const Scenario& sc : scenarios) {
        if (safety_init() != 0) {
            std::printf("  safety_init failed\n");
            ++t.crossing;
            continue;
        }
        const uint32_t period_us = static_cast<uint32_t>(std::lround(sc.filter.settings.control_period * 1e6));
        const uint32_t latency_us = static_cast<uint32_t>(std::lround(kLatencyS * 1e6));
        uint32_t k = 0;
        long out_of_u = 0;
        const ExternalFilter readme = [&](const imcbf_quad_state_t& nav, const imcbf_quad_input_t& pilot) {
            const uint32_t now = kT0Us + k * period_us;
            ++k;
            imcbf_quad_input_t to_fc;
            std::memset(&to_fc, 0xFF, sizeof to_fc);
            safety_step(&nav, now - latency_us - static_cast<uint32_t>(stamp_error_us), now, &pilot, &to_fc);
            const imcbf_quad_model_t& m = sc.filter.model;
            bool in_u = std::isfinite(to_fc.throttle) && to_fc.throttle >= m.throttle_min && to_fc.throttle <= m.throttle_max;
            for (int i = 0; i < 3; ++i) in_u = in_u && std::isfinite(to_fc.rate[i]) && std::fabs(to_fc.rate[i]) <= m.rate_max[i];
            out_of_u += in_u ? 0 : 1;
            return to_fc;
        };
        const SimResult r = simulate(sc, false, &readme);
        ++t.runs;
        t.crossing += (r.violations > 0) ? 1 : 0;
        t.out_of_u += out_of_u;
        t.min_h = std::min(t.min_h, r.min_distance_m);
        if (sc.pilot.kind == PilotKind::Velocity) {
            t.farthest_aggressive = std::max(t.farthest_aggressive, r.min_distance_m);
            t.locked_out += (r.min_distance_m > kApproachM) ? 1 : 0;
        }
        std::printf("  %-10s target (%6.1f %6.1f %6.1f) seed %2llu: top %6.1f km/h, closest %8.4f m, violations %ld\n",
                    pilot_name(sc.pilot.kind), sc.pilot.target_velocity.x(), sc.pilot.target_velocity.y(),
                    sc.pilot.target_velocity.z(), static_cast<unsigned long long>(sc.pilot.seed), r.top_speed_kmh,
                    r.min_distance_m, r.violations);
    }
    return t;
}

// The negative control: the aggressive pilots against the exact-model settings in the README's
// fence, stepped on the navigation state as it arrives (no latency compensation).
long exact_model_crossings(const std::vector<Scenario>& scenarios)
{
    long crossing = 0;
    double min_h = 1e30;
    for (Scenario sc : scenarios) {
        if (sc.pilot.kind != PilotKind::Velocity) continue;
        const imcbf_fence_t fence = sc.filter.fence;
        imcbf_exact_model_config(&sc.filter);
        sc.filter.fence = fence;
        sc.robust.compensate_latency = false;
        const SimResult r = simulate(sc, false);
        crossing += (r.violations > 0) ? 1 : 0;
        min_h = std::min(min_h, r.min_distance_m);
    }
    std::printf("negative control (exact-model settings, no compensation, aggressive pilots): %ld crossing runs, "
                "min h %.4f m\n", crossing, min_h);
    return crossing;
}

}  // namespace

int main(int argc, char** argv)
{
    const std::string mode = (argc > 1) ? argv[1] : "";
    const double thrust_scale = (argc > 2) ? std::atof(argv[2]) : 1.0;
    if ((mode != "latency" && mode != "timing") || !(thrust_scale >= 0.5 && thrust_scale <= 1.5)) {
        std::fprintf(stderr, "usage: test_readme_example latency|timing [thrust_scale in 0.5..1.5]\n");
        return 2;
    }
    if (safety_init() != 0) {
        std::printf("the README's safety_init failed\n");
        return 1;
    }
    const imcbf_config_t cfg = readme_example_filter()->cfg;
    const std::vector<Scenario> scenarios = hostile_scenarios(cfg, thrust_scale);
    const int32_t period_us = static_cast<int32_t>(std::lround(cfg.settings.control_period * 1e6));
    std::vector<int32_t> errors = (mode == "latency") ? std::vector<int32_t>{0} : std::vector<int32_t>{-period_us, period_us};
    long crossing = 0, out_of_u = 0, locked_out = 0;
    for (const int32_t e : errors) {
        std::printf("README example, true latency %.1f ms, time stamp error %+.1f ms:\n", 1e3 * kLatencyS, 1e-3 * e);
        const Tally t = fly_readme(scenarios, e);
        std::printf("  %ld runs, %ld crossing, min h %.4f m, %ld outputs outside U, aggressive pilots' farthest closest "
                    "approach %.4f m (%ld beyond %.1f m)\n",
                    t.runs, t.crossing, t.min_h, t.out_of_u, t.farthest_aggressive, t.locked_out, kApproachM);
        std::printf("  aggressive pilots' farthest closest approach %.4f m, target <= %.1f m: %s\n", t.farthest_aggressive,
                    kApproachTargetM, t.farthest_aggressive <= kApproachTargetM ? "ok" : "MISSED");
        crossing += t.crossing;
        out_of_u += t.out_of_u;
        locked_out += t.locked_out;
    }
    long control = 1;
    if (mode == "latency") control = exact_model_crossings(scenarios);
    const bool ok = crossing == 0 && out_of_u == 0 && locked_out == 0 && control > 0;
    std::printf("%s: %ld crossing runs (gate 0), %ld outputs outside U (gate 0), %ld aggressive runs held farther "
                "than %.1f m from the face (gate 0), negative control %s\n",
                ok ? "PASSED" : "FAILED", crossing, out_of_u, locked_out, kApproachM,
                mode == "latency" ? (control > 0 ? "crosses (the pilots have teeth)" : "does NOT cross: the test has no teeth")
                                  : "run by the latency mode");
    return ok ? 0 : 1;
}
