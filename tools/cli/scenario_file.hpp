/* SPDX-License-Identifier: Apache-2.0 */
// Scenario files: JSON, parsed with nlohmann-json. Format (every field optional except where
// noted; units in the names; unknown fields are errors):
// {
//   "name": "my-test",                          (required)
//   "base": "paper-horizontal",                 built-in to start from (default: paper-freefall's setup)
//   "duration_s": 16,
//   "fence": {"box": {"lo": [x,y,z], "hi": [x,y,z]},
//             "cylinders": [{"center": [x,y], "radius_m": r}]},
//   "initial": {"position_m": [x,y,z], "velocity_mps": [x,y,z], "quaternion_wxyz": [w,x,y,z],
//               "rates_radps": [x,y,z]},
//   "pilot": {"kind": "velocity|neutral|random|aggressive|replay", "target_velocity_mps": [x,y,z],
//             "tilt_max_deg": 69, "seed": 1, "file": "sticks.csv"},
//             (replay CSV: header line, then t_s,throttle,roll,pitch,yaw rows with increasing t;
//              the file path is relative to the scenario file)
//   "plant": {"drag_linear_per_s": 0, "drag_quadratic_per_m": 0, "wind_mps": [x,y,z],
//             "gust_amplitude_mps": 0, "gust_period_s": 4, "motor_lag_s": 0, "rtol": 1e-8},
//   "navigation": {"latency_s": 0, "noise_position_m": 0, "noise_velocity_mps": 0,
//                  "noise_attitude_rad": 0, "noise_rate_radps": 0, "seed": 1},
//   "filter": {"mode": "certified|paper", "regulation": "exp|exp-vperp", "integrator": "euler|rk4|lag-exact", "steps": 60,
//              "fine_steps": 0, "fine_step_dt_s": 0.03, "step_dt_s": 0.03, "beta": 2,
//              "integration_margin_m": 0.02, "position_uncertainty_m": 0, "velocity_uncertainty_mps": 0,
//              "model_error_accel_mps2": 0, "latency_compensation_s": 0},
//   "airframe": {"latency_s": 0.025, "latency_bound_s": 0.0025, "drag_linear_max": 0.06,
//                "drag_quadratic_max": 0.012, "wind_max_mps": 5, "position_3sigma_m": 0.06,
//                "velocity_3sigma_mps": 0.15, "attitude_3sigma_rad": 0.015, "rate_3sigma_radps": 0.06,
//                "thrust_error": 0.05, "rate_lag_min": 45, "rate_lag_max": 55, "speed_max_mps": 45},
//              (imcbf_airframe_t, units in imcbf_airframe.h; missing fields: imcbf_default_airframe.
//               The filter configuration and the latency compensation are derived from it by
//               imcbf_airframe_config, the fence kept; "filter" and "backup" then override single
//               settings)
//   "backup": {"velocity_gain_per_s": 8, "attitude_gain": 18, "tilt_max_deg": 85, "push_distance_m": 1,
//              "push_gain_per_s": 1, "push_speed_max_mps": 1, "eps_mps": 0.1, "backup_set_weight_s": 50,
//              "slide_decel_mps2": 30, "slide_time_s": 1}
//   (the values shown are the library's defaults, imcbf_defaults.h)
// }
#pragma once

#include <stdexcept>
#include <string>

#include "truth_sim.hpp"

namespace imcbf::cli {

struct ScenarioError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Load a scenario file; throws ScenarioError with "file: field: problem" messages.
truth::Scenario load_scenario_file(const std::string& path);

// A validation report as a message: "part.field[index]: rule related", then the limits and the
// value the library reports, "[lo, hi] unit, is v" or "(bound unit)", then (but for an airframe's
// report) the error code's text in parentheses.
std::string validation_text(const imcbf_validation_t& report);

// A built-in name or a path ending in .json.
truth::Scenario resolve_scenario(const std::string& name_or_file);

}  // namespace imcbf::cli
