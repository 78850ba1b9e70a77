/* SPDX-License-Identifier: Apache-2.0 */
// Closed loop on the truth plant: the filter (through the library's public C API) runs at its
// control period with zero-order hold; navigation is the plant state delayed by a latency and
// corrupted by noise; the pilot sees the true state (the human sees the drone, not the estimate).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "imcbf/imcbf.h"
#include "truth_plant.hpp"

namespace imcbf::truth {

enum class PilotKind { Velocity, Neutral, Random, Aggressive, Replay, Segments };

struct PilotSpec {
    PilotKind kind = PilotKind::Neutral;
    Eigen::Vector3d target_velocity = Eigen::Vector3d::Zero();  // m/s, world (Velocity, Aggressive)
    double tilt_max_rad = 1.2;                                   // Velocity, Aggressive
    uint64_t seed = 1;                                           // Random
    std::string replay_file;                                     // Replay: CSV t,throttle,roll,pitch,yaw
    std::vector<imcbf_quad_input_t> segments;                    // Segments: held segment_steps periods each
    uint32_t segment_steps = 1;                                  // Segments: control periods per segment
};

struct NavSpec {
    double latency_s = 0.0;        // delay of the navigation solution, s (0..0.1)
    double latency_jitter_s = 0.0; // each step's delay is latency_s + U(-jitter, jitter), clamped to [0, 0.1]
    double noise_position_m = 0.0; // 1-sigma, per axis
    double noise_velocity_mps = 0.0;
    double noise_attitude_rad = 0.0;
    double noise_rate_radps = 0.0;
    uint64_t seed = 1;
};

// On the filter's side of the link: latency compensation (imcbf_latency.h) of the navigation
// state before the filter step, with the inputs already sent.
struct RobustSpec {
    bool compensate_latency = false;
    double nav_delay_s = IMCBF_LATENCY_DEFAULT_NAV_DELAY_S;  // delay the compensation assumes, s
};

struct Scenario {
    std::string name;
    imcbf_config_t filter{};
    PlantParams plant;
    State initial;
    PilotSpec pilot;
    NavSpec nav;
    double duration_s = 10.0;
    double rtol = 1e-8;           // CVODE relative tolerance (absolute 1e-9)
    int samples_per_step = 4;     // plant samples per control period for the fence checks
    RobustSpec robust;            // latency compensation (the margins are in filter.settings)
};

struct Record {
    double t;
    State x;                 // true state at the step
    imcbf_quad_input_t pilot;
    imcbf_quad_input_t applied;
    imcbf_diagnostics_t diag;
    double h_true;           // fence h at the true position
};

struct SimResult {
    double top_speed_kmh = 0.0;
    double peak_descent_kmh = 0.0;
    double min_distance_m = 1e30;      // closest approach: min of fence h over the plant samples from the
                                       // end of the first control period on (the filter has acted once)
    double start_distance_m = 1e30;    // fence h at the start state (the sampler's, not the filter's)
    double first_period_min_distance_m = 1e30; // min of fence h over the first control period's samples
    double min_lambda = 1.0;           // over steps after the first
    long violations = 0;               // plant samples with h < 0 (the whole run, first period included)
    long samples = 0;
    double braking_start_distance_m = -1.0; // distance to the braking face when lambda first < 0.99
    double braking_start_speed_mps = 0.0;   // speed toward that face then
    double braking_distance_m = -1.0;       // travel toward the face from braking start to the stop
    double braking_efficiency = -1.0;       // braking distance / braking_lower_bound_m (if computed)
    double braking_lower_bound_m = -1.0;    // analytic lower bound of the stopping distance (braking_lower_bound)
    double nlopt_stopping_distance_m = -1.0; // best stopping distance of the NLopt multi-start (a check: >= the bound)
    double braking_efficiency_nlopt = -1.0; // braking distance / nlopt_stopping_distance_m
    int braking_face = -1;                  // half-space index (distance form)
    double held_time_s = 0.0;               // time within 2 m of a side face the pilot pushes into
    double held_tangential_mps = -1.0;      // mean horizontal speed along that face then
    double held_tangential_asked_mps = -1.0; // the tangential part of the pilot's target velocity
    State braking_state;                    // true state at braking start
    State final_state;
    long step_errors = 0;
    long status_count[IMCBF_STATUS_COUNT] = {};
    // the online monitor (imcbf_monitor.h) on the state given to the filter
    long monitor_comparisons = 0;
    long monitor_exceedances = 0;            // steps with any monitor flag
    long monitor_accel_flags = 0;            // steps with IMCBF_MONITOR_ACCELERATION
    long monitor_latency_flags = 0;          // steps whose true latency is outside latency_s +- its bound
    uint32_t monitor_flags_seen = 0;         // union of the IMCBF_MONITOR_* flags over the run
    double monitor_rate_lag_fit_min = 1e30;  // range of the monitor's fitted rate lag, 1/s
    double monitor_rate_lag_fit_max = -1e30;
    double monitor_position_error_max_m = 0.0;
    double monitor_velocity_error_max_mps = 0.0;
    double monitor_accel_residual_max_mps2 = 0.0;
    std::vector<Record> log;
};

// Built-in scenarios: paper-horizontal, horizontal-150, paper-freefall, wall-slide. Throws
// std::invalid_argument for an unknown name (the message lists the known ones).
Scenario builtin_scenario(const std::string& name);
std::vector<std::string> builtin_names();
// Drag, 25 ms latency and navigation noise (the --disturbed variant of a scenario).
void add_disturbances(Scenario& sc);
// The filter configuration derived from an airframe by imcbf_airframe_config (the scenario's
// fence kept) and latency compensation over the airframe's nominal latency: the one way a
// scenario, `imcbf sim --margins` (the default airframe) and the campaigns configure the robust
// layer. Throws std::invalid_argument if the library rejects the airframe.
void apply_airframe(Scenario& sc, const imcbf_airframe_t& af);
// The fields of imcbf_airframe_t by their JSON names (scenario files, reproducers): the C field
// names; units as documented in imcbf_airframe.h.
using AirframeField = std::pair<const char*, imcbf_real_t imcbf_airframe_t::*>;
const std::array<AirframeField, 13>& airframe_fields();

// A replacement for the library's filter (the CBF-QP baseline of `imcbf compare`): the applied
// input from the navigation state and the pilot's input.
using ExternalFilter = std::function<imcbf_quad_input_t(const imcbf_quad_state_t& nav, const imcbf_quad_input_t& pilot)>;

// Run the closed loop. Throws std::runtime_error on a configuration the library rejects.
// With `external`, it replaces imcbf_filter_step (diagnostics are then zero and min_lambda -1).
SimResult simulate(const Scenario& sc, bool keep_log, const ExternalFilter* external = nullptr);

// A lower bound of the distance travelled toward the face of outward normal `toward` (any length)
// until the approach speed toward it first reaches 0, from x0, over every input with throttle in
// [throttle_min, throttle_max] and |roll rate|, |pitch rate| <= rate_max (any yaw rate) of
// `bounds`, on `plant` (thrust curve and scale, rate lag, gravity, linear and quadratic drag, mean
// wind and gusts, motor lag from a thrust inside the curve's range). The other faces of the fence
// do not enter (vertical and lateral motion are free): a relaxation, so it bounds the fenced
// problem too. Derivation: proofs/theory.md section 8. 0 if x0 does not approach. Throws
// std::invalid_argument for a drag so large that the evaluation's step is not monotone.
double braking_lower_bound(const PlantParams& plant, const imcbf_quad_model_t& bounds, const State& x0,
                           const Eigen::Vector3d& toward);
// The best stopping distance found by NLopt (GN_CRS2_LM then LN_BOBYQA, `evaluations` per start)
// from `starts` starts, without crossing `others` (the fence without the braking face).
double nlopt_stopping_distance(const PlantParams& plant, const imcbf_quad_model_t& bounds, const State& x0,
                               const Eigen::Vector3d& toward, const imcbf_fence_t& others, int starts, int evaluations);
// From braking_state: braking_lower_bound_m and braking_efficiency (the filter's braking distance
// over the bound); with starts > 0 also nlopt_stopping_distance_m and braking_efficiency_nlopt.
void compute_braking_efficiency(const Scenario& sc, SimResult& res, int starts = 4, int evaluations = 3000);

}  // namespace imcbf::truth
