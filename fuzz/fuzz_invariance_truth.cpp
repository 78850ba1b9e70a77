// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the corner population's configuration (the default airframe with 12.5 +- 12.5
// ms of latency, the filter of `imcbf campaign --plant truth --corners`) flown on the truth plant
// (SUNDIALS CVODE, tools/truth/) for 4 s, over the parameter space of `imcbf falsify --corners`:
// the initial state, 8 stick segments and a point of the declared population (drag, wind and
// gusts, latency and its jitter, rate lag, thrust error, noise). The first bytes pick a base point:
// one of the falsifier's corner attacks (full-throttle climbs into the ceiling, sinks to the floor,
// bang-bang rates and full tilt into a side face, each at every corner of the bounds) or the middle
// of every range; each later byte either keeps one parameter of the base (bytes 0..127) or sets it
// anywhere in its range, its ends included (128..255). The empty input is the middle of every
// range: nothing of a corner is given for free. A start outside the certified invariant set S_I
// (h_I < 0) is skipped; a run whose plant samples cross the fence traps (abort), as a violating
// run of the campaign does (h < 0 at any sample of the run).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "campaign.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

using imcbf::campaign::FalsifyOptions;

FalsifyOptions corner_options()
{
    FalsifyOptions o;
    o.plant = imcbf::campaign::Plant::Truth;
    o.seed = 1;
    o.corners = true;
    o.duration_s = 4.0;
    o.population.latency_s = 0.0125;
    o.population.latency_offset_max_s = 0.0125;
    o.population.latency_jitter_max_s = 0.0;
    o.population.validate();
    return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static const FalsifyOptions opts = corner_options();
    static const std::vector<std::vector<double>> attacks = imcbf::campaign::corner_attacks(opts);
    const unsigned dim = imcbf::campaign::attack_dimension(opts);
    size_t pos = 0;
    std::vector<double> z(dim, 0.5);
    if (size >= 2U) {
        // base point: attack k for k < attacks.size(), the middle of every range otherwise
        const size_t k = (static_cast<size_t>(data[0]) | (static_cast<size_t>(data[1]) << 8U)) % (attacks.size() + 1U);
        if (k < attacks.size()) z = attacks[k];
        pos = 2U;
    }
    for (unsigned i = 0; (i < dim) && (pos < size); ++i, ++pos) {
        if (data[pos] >= 128U) z[i] = static_cast<double>(data[pos] - 128U) / 127.0;
    }
    imcbf::campaign::RunSpec spec = imcbf::campaign::attack_spec(opts, z);
    const double h_I = imcbf::campaign::implicit_h(spec.initial, imcbf::campaign::run_config(spec));
    if (!(h_I >= 0.0)) {
        return 0;  // not in the certified invariant set: nothing is claimed
    }
    const imcbf::campaign::RunResult r = imcbf::campaign::run(spec);
    if (r.violations > 0U) {
        std::fprintf(stderr, "fuzz_invariance_truth: the plant crossed the fence (min h %.6f m, %llu samples) from h_I %.6f m\n",
                     r.min_h, static_cast<unsigned long long>(r.violations), h_I);
        std::abort();
    }
    return 0;
}
