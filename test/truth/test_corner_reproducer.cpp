// SPDX-License-Identifier: Apache-2.0
// A committed reproducer of the saturation class (a full-throttle climb into the ceiling with the
// thrust 5 % strong, the state 25 ms old and the slowest rate lag: the crossing the tube missed
// while it contracted where the backup's inputs saturate) replayed on the truth plant twice:
//   default   the filter the reproducer names (the corner population's airframe, with latency
//             compensation): no sample outside the fence, closest approach after the first
//             control period >= 0;
//   negative  the same run with the exact-model settings (imcbf_exact_model_config on the same
//             fence, no latency compensation): it must cross, which shows the reproducer has teeth.
// Usage: test_corner_reproducer REPRODUCER.json. Exit 0 when both hold, 1 otherwise, 2 on bad usage.
#include <cstdio>
#include <exception>
#include <fstream>

#include <nlohmann/json.hpp>

#include "campaign.hpp"
#include "truth_sim.hpp"

namespace {

void print(const char* what, const imcbf::truth::SimResult& r)
{
    std::printf("%s: %d samples outside the fence, closest approach after the first period %+.4f m (start %.4f m)\n",
                what, r.violations, r.min_distance_m, r.start_distance_m);
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: test_corner_reproducer REPRODUCER.json\n");
        return 2;
    }
    imcbf::campaign::RunSpec spec;
    try {
        std::ifstream in(argv[1]);
        if (!in) throw std::runtime_error("cannot open it");
        spec = imcbf::campaign::reproducer_from_json(nlohmann::json::parse(in));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "test_corner_reproducer: %s: %s\n", argv[1], e.what());
        return 2;
    }
    if (spec.plant != imcbf::campaign::Plant::Truth) {
        std::fprintf(stderr, "test_corner_reproducer: %s: not a truth-plant reproducer\n", argv[1]);
        return 2;
    }
    const imcbf::truth::Scenario named = imcbf::campaign::truth_scenario_of(spec);
    const imcbf::truth::SimResult held = imcbf::truth::simulate(named, false);
    print("default (the reproducer's airframe, latency compensation)", held);
    imcbf::truth::Scenario exact = named;
    exact.filter = imcbf::campaign::run_config();  // imcbf_exact_model_config on the same fence
    exact.robust = imcbf::truth::RobustSpec{};      // no latency compensation
    const imcbf::truth::SimResult crossed = imcbf::truth::simulate(exact, false);
    print("negative control (exact-model settings, no compensation)", crossed);
    const bool held_ok = (held.violations == 0) && (held.min_distance_m >= 0.0) && (held.step_errors == 0);
    const bool has_teeth = crossed.violations > 0;
    std::printf("corner reproducer: default %s, negative control %s\n", held_ok ? "holds" : "FAILED (crossed)",
                has_teeth ? "crosses" : "FAILED (did not cross: the reproducer has no teeth)");
    return (held_ok && has_teeth) ? 0 : 1;
}
