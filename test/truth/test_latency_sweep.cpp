/* SPDX-License-Identifier: Apache-2.0 */
// The latency sweep: the filter is configured ONCE, for a latency of 12.5 +- 12.5 ms (the default
// airframe otherwise, imcbf_airframe_config, latency compensation over 12.5 ms), and flown on the
// disturbed truth plant (drag, wind and gusts, navigation noise) whose true latency runs from 0 to
// 25 ms in steps of 0.5 ms (so between the control periods as well as on them), by aggressive
// pilots (full authority toward six faces and two diagonals), random pilots (eight seeds) and
// bang-bang body-rate pilots (four seeds: each rate at -max, 0 or +max, throttle 0 or 1), in the
// campaign's envelope box. Gate: no crossing at any latency, and no lock-out: every aggressive
// pilot gets to within 2 m of the face it pushes into (a filter that never lets the pilot near a
// face passes the first condition trivially; the open-loop tube held them 14.5 m off). The design
// target is 1 m: printed as met or missed, not gated. Printed per latency: runs, crossing runs,
// min h (from the end of the first control period), the aggressive pilots' farthest closest
// approach and the share of periods in full backup.
//
//   test_latency_sweep [SHARD SHARDS]   the latencies i * 0.5 ms with i = SHARD (mod SHARDS)
//                                       (default: all of them)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "campaign.hpp"
#include "closedloop.h"
#include "truth_sim.hpp"

using namespace imcbf::truth;

namespace {

Scenario base(double true_latency_s)
{
    Scenario sc;
    sc.name = "latency-sweep";
    imcbf_exact_model_config(&sc.filter);
    if (cl_envelope_fence(&sc.filter.fence) != IMCBF_OK) throw std::runtime_error("envelope fence rejected");
    imcbf_airframe_t af;
    imcbf_default_airframe(&af);
    af.latency_s = 0.0125;
    af.latency_bound_s = 0.0125;
    apply_airframe(sc, af);
    sc.plant = PlantParams::from_model(sc.filter.model);
    add_disturbances(sc);           // drag, wind, gusts, 25 ms latency, noise
    sc.nav.latency_s = true_latency_s;
    sc.initial.p = Eigen::Vector3d(0.0, 0.0, 15.0);
    sc.duration_s = 8.0;
    return sc;
}

}  // namespace

int main(int argc, char** argv)
{
    constexpr int kSteps = 50;          // 0 .. 25 ms in 0.5 ms
    constexpr double kStepS = 0.0005;
    int shard = 0, shards = 1;
    if (argc == 3) {
        shard = std::atoi(argv[1]);
        shards = std::atoi(argv[2]);
    }
    if ((argc != 1 && argc != 3) || shards < 1 || shard < 0 || shard >= shards) {
        std::fprintf(stderr, "usage: test_latency_sweep [SHARD SHARDS] (0 <= SHARD < SHARDS)\n");
        return 2;
    }
    const std::vector<Eigen::Vector3d> directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1},
                                                     {0, 0, -1}, {1, 1, 0}, {1, 0, -1}};
    constexpr double kApproachM = 2.0;       // lock-out gate
    constexpr double kApproachTargetM = 1.0; // design target, reported
    long total_crossing = 0, locked_out = 0, total_runs = 0;
    double farthest = 0.0;
    std::printf("%-12s %6s %10s %12s %18s %14s\n", "latency ms", "runs", "crossing", "min h m", "aggr. closest m",
                "backup share");
    for (int i = shard; i <= kSteps; i += shards) {
        const double lat = kStepS * i;
        long runs = 0, crossing = 0, backup = 0, steps = 0;
        double min_h = 1e30, worst_approach = 0.0;
        auto fly = [&](Scenario sc) {
            const SimResult r = simulate(sc, false);
            if (sc.pilot.kind == PilotKind::Velocity) {
                worst_approach = std::max(worst_approach, r.min_distance_m);
                locked_out += (r.min_distance_m > kApproachM) ? 1 : 0;
                farthest = std::max(farthest, r.min_distance_m);
            }
            ++runs;
            crossing += (r.violations > 0) ? 1 : 0;
            min_h = std::min(min_h, r.min_distance_m);
            backup += r.status_count[IMCBF_STATUS_BACKUP];
            for (long c : r.status_count) steps += c;
            if (r.step_errors != 0) {
                std::printf("  step errors in a run: %ld\n", r.step_errors);
                ++crossing;
            }
        };
        for (const auto& d : directions) {
            Scenario sc = base(lat);
            sc.pilot.kind = PilotKind::Velocity;  // the scenario files' "aggressive" pilot
            sc.pilot.target_velocity = 100.0 * d.normalized();
            sc.pilot.tilt_max_rad = 85.0 * M_PI / 180.0;
            fly(sc);
        }
        for (uint64_t seed = 1; seed <= 8; ++seed) {
            Scenario sc = base(lat);
            sc.pilot.kind = PilotKind::Random;
            sc.pilot.seed = seed;
            sc.nav.seed = seed;
            fly(sc);
        }
        for (uint64_t seed = 1; seed <= 4; ++seed) {
            Scenario sc = base(lat);
            uint64_t rng = seed * 0x9E3779B97F4A7C15ULL + 1ULL;
            imcbf::campaign::PilotParams p;
            imcbf::campaign::bang_bang_pilot(&rng, sc.filter.model, sc.duration_s,
                                             static_cast<double>(sc.filter.settings.control_period), &p);
            sc.pilot.kind = PilotKind::Segments;
            sc.pilot.segments = p.segments;
            sc.pilot.segment_steps = p.segment_steps;
            sc.nav.seed = 100U + seed;
            fly(sc);
        }
        std::printf("%-12.1f %6ld %10ld %12.4f %18.4f %13.1f%%\n", 1e3 * lat, runs, crossing, min_h, worst_approach,
                    steps > 0 ? 100.0 * static_cast<double>(backup) / static_cast<double>(steps) : 0.0);
        std::fflush(stdout);
        total_crossing += crossing;
        total_runs += runs;
    }
    std::printf("latency sweep (filter for 12.5 +- 12.5 ms, shard %d of %d): %ld runs, %ld crossing runs in total, "
                "%ld aggressive runs held farther than %.1f m from the face (lock-out)\n",
                shard, shards, total_runs, total_crossing, locked_out, kApproachM);
    std::printf("aggressive pilots' farthest closest approach %.4f m, target <= %.1f m: %s\n", farthest, kApproachTargetM,
                (farthest <= kApproachTargetM) ? "ok" : "MISSED");
    return (total_crossing == 0 && locked_out == 0) ? 0 : 1;
}
