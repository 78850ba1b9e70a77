/* SPDX-License-Identifier: Apache-2.0 */
// Accuracy of the onboard h_I against CVODE (rtol 1e-10) integrating the same backup policy:
// pi evaluated by the library at the start of every step of the configuration's schedule, at
// the reference state, and held over the step.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "imcbf/imcbf.h"

namespace imcbf::truth {

struct AccuracyConfig {
    std::string name;
    imcbf_settings_t settings;
};

struct AccuracyRow {
    std::string name;
    imcbf_settings_t settings;
    double max_abs_err_m = 0.0;   // |onboard h_I - reference h_I|, both on the step grid (m)
    double mean_abs_err_m = 0.0;
    double max_face_err_m = 0.0;        // the fence part alone
    double max_backup_set_err_m = 0.0;  // the h_B part alone (weighted, so in m)
    double max_between_samples_m = 0.0; // reference: grid h_I minus continuous h_I (the dip)
    long overstated = 0;          // states that the onboard tightened h_I certifies (>= 0) while the
                                  // reference continuous h_I is negative: safety overstated
    double max_abs_err_in_si_m = 0.0; // the error over the states inside S_I (reference h_I >= 0)
    long states_in_si = 0;
    long states = 0;
};

// The standard state set of the accuracy and benchmark figures: seeded, inside the default fence box
// [-50, 50] x [-50, 50] x [0.5, 100] m, |v| <= 40 m/s, tilt <= 60 deg, |w| <= 10 rad/s.
std::vector<imcbf_quad_state_t> standard_states(int n, uint64_t seed);

std::vector<AccuracyConfig> accuracy_configs();  // the paper's Euler first, the default last

AccuracyRow measure_accuracy(const AccuracyConfig& cfg, const std::vector<imcbf_quad_state_t>& states);

}  // namespace imcbf::truth
