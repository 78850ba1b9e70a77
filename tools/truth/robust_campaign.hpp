// Issue 9 evidence: a Monte-Carlo campaign of short approaches on the disturbed truth plant (drag,
// random wind and gusts, 25 ms navigation latency, noise), with the robust margins off or on.
// A stand-in until `imcbf campaign` (issue 4) can run the same population.
#pragma once

#include <cstdint>

#include "truth_sim.hpp"

namespace imcbf::truth {

struct RobustCampaignSpec {
    long runs = 100;
    uint64_t seed = 9;
    bool margins = false;      // latency compensation and the recommended margins (add_robust_margins)
    double duration_s = 6.0;   // per run, s
    bool stress = false;       // a harsher population: 50 ms latency, a low-drag airframe (k1 0.01 1/s,
                               // k2 0.002 1/m), wind to 8 m/s with 3 m/s gusts, twice the noise
};

struct RobustCampaignResult {
    long runs = 0;                         // runs flown (starts inside the filter's certified set)
    long starts_outside = 0;               // drawn starts where the filter's check fails: not flown
    long runs_with_violation = 0;
    long violation_samples = 0;
    long samples = 0;
    double min_distance_m = 1e30;          // over all runs
    double mean_min_distance_m = 0.0;      // mean over runs of each run's closest approach
    long step_errors = 0;
    long runs_monitor_accel_flag = 0;      // runs where the monitor flagged the acceleration bound
    double wall_s = 0.0;
};

// Run i of the campaign (deterministic in seed and i): a scenario approaching a random face of
// the paper-horizontal box at 5-44 m/s (descent 5-25 m/s) under random wind.
Scenario robust_campaign_scenario(const RobustCampaignSpec& spec, long i);
RobustCampaignResult run_robust_campaign(const RobustCampaignSpec& spec);

}  // namespace imcbf::truth
