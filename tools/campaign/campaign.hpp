/* SPDX-License-Identifier: Apache-2.0 */
// Invariance campaigns and falsification of the certified filter (host only, C++17).
//
// A campaign flies `runs` closed-loop runs on the library's own model (`Plant::Model`: the RK4
// plant of testkit/closedloop.c at 0.25 ms, h checked at every substep) or on the truth plant
// (`Plant::Truth`: SUNDIALS CVODE, each run's plant drawn from a Population: drag, wind and gusts,
// latency with jitter, rate lag, thrust-curve error, navigation noise). Run i's sample (initial
// state in S_I, pilot, plant draw) is a pure function of (seed, i), so a campaign sharded over MPI
// ranks or over run-index ranges (--first-run) gives exactly the result of one rank; merging is a
// sum of counts and a minimum of robustness with the lowest run index as tie-break.
//
// The falsifier minimises the closed-loop robustness min_t h(x(t)) with NLopt (GN_CRS2_LM, then
// LN_BOBYQA) over the initial state, a piecewise-constant stick attack and (truth plant) the
// population's parameters.
//
// Every run can be written as a reproducer (JSON) that `imcbf sim --replay FILE` reruns.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "closedloop.h"
#include "truth_sim.hpp"
#include "imcbf/imcbf.h"

namespace imcbf::campaign {

enum class Plant { Model, Truth };
const char* plant_name(Plant p);
Plant parse_plant(const std::string& s);  // "model" | "truth"; throws std::invalid_argument

// Truth-plant mismatch against the filter's model (ignored on the model plant): one run's draw
// from the Population.
struct Mismatch {
    double drag_linear_per_s = 0.0;
    double drag_quadratic_per_m = 0.0;
    std::array<double, 3> wind_mps{};
    double gust_amplitude_mps = 0.0;
    double latency_s = 0.0;          // mean navigation latency, s
    double latency_jitter_s = 0.0;   // each step's latency is latency_s + U(-jitter, jitter), s
    double rate_lag_per_s = 50.0;    // the plant's rate lag C, 1/s
    double thrust_scale = 1.0;       // the plant's thrust / the model's a_T, 1
    double noise_position_m = 0.0;
    double noise_velocity_mps = 0.0;
    double noise_attitude_rad = 0.0;
    double noise_rate_radps = 0.0;
    uint64_t nav_seed = 1;
};

// The truth-plant population. Each run draws, independently and uniformly:
//   drag k1 in [0, drag_linear_max] (1/s), k2 in [0, drag_quadratic_max] (1/m);
//   mean wind speed in [0, wind_max_mps], horizontal direction in [0, 2 pi); gust amplitude in
//   [0, gust_max_mps] (horizontal sinusoids, period 4 s);
//   mean latency in latency_s +- latency_offset_max_s, jitter amplitude in [0, latency_jitter_max_s]
//   (each control period's latency is the mean + U(-jitter, jitter));
//   rate lag C in [rate_lag_min, rate_lag_max] (1/s); thrust scale 1 + [-thrust_error_max, thrust_error_max];
//   navigation noise (Gaussian, per axis) with each sigma in [0.5, 1] x its maximum: 0.02 m,
//   0.05 m/s, 0.005 rad, 0.02 rad/s times noise_scale.
// The filter gets ONE configuration for the whole population: airframe() (its bounds) through
// imcbf_airframe_config, with the envelope fence; nothing of a run's draw reaches the filter.
struct Population {
    double drag_linear_max = 0.1;
    double drag_quadratic_max = 0.02;
    double wind_max_mps = 3.0;
    double gust_max_mps = 2.0;
    double latency_s = 0.025;
    double latency_offset_max_s = 0.00125;
    double latency_jitter_max_s = 0.00125;
    double rate_lag_min = 45.0;
    double rate_lag_max = 55.0;
    double thrust_error_max = 0.05;
    double noise_scale = 1.0;
    // The airframe of the population's bounds: latency latency_s +- (offset + jitter), the drag
    // maxima, wind wind_max + gust_max, 3 sigma of the largest noise, the thrust and rate-lag
    // ranges; the top speed of imcbf_default_airframe.
    imcbf_airframe_t airframe() const;
    // Throws std::invalid_argument for a bound out of range (the message names it).
    void validate() const;
};
// Units a draw needs (the falsifier searches over them, the campaign draws them uniformly).
constexpr unsigned kPopulationUnits = 12;
// The draw of a unit vector u in [0, 1]^kPopulationUnits (the mapping documented above).
Mismatch population_draw(const Population& pop, const double u[kPopulationUnits], uint64_t nav_seed);
nlohmann::json population_json(const Population& pop);

// Pilot of one run: random sticks (seed), velocity tracking (target, tilt limit), radio loss
// (neutral) or a piecewise-constant stick sequence (segments).
struct PilotParams {
    cl_pilot_kind_t kind = CL_PILOT_NEUTRAL;
    std::array<double, 3> target_velocity_mps{};
    double tilt_max_rad = 1.0;
    uint64_t seed = 1;
    uint32_t segment_steps = 1;
    std::vector<imcbf_quad_input_t> segments;
};

// A bang-bang body-rate pilot (stick segments): each rate at -max, 0 or +max of m.rate_max (0.4,
// 0.4, 0.2), throttle 0 or 1, each segment held 4-40 control periods of dt s, for duration_s;
// drawn from the xorshift stream rng.
void bang_bang_pilot(uint64_t* rng, const imcbf_quad_model_t& m, double duration_s, double dt, PilotParams* p);

// Everything one run needs: the reproducer's content.
struct RunSpec {
    Plant plant = Plant::Model;
    uint64_t seed = 0;      // campaign seed (0 for a falsifier's worst case)
    uint64_t index = 0;     // run index (falsifier: evaluation number)
    double duration_s = 0.5;
    imcbf_quad_state_t initial{};
    PilotParams pilot;
    Mismatch mismatch;          // truth plant: the run's draw
    imcbf_airframe_t airframe{}; // truth plant: what the filter is configured from (the population's)
};

struct RunResult {
    double min_h = 1e30;          // closest approach: min of fence h over the plant samples from the end
                                  // of the first control period on, m
    double start_h = 1e30;        // fence h at the start state (the sampler's distance), m
    double first_period_min_h = 1e30; // min of fence h over the first control period, m
    uint64_t violations = 0;      // plant samples with h < 0 (the whole run)
    uint64_t step_errors = 0;     // filter steps that returned an error
    std::array<uint64_t, IMCBF_STATUS_COUNT> status{};
    imcbf_quad_state_t final_state{};  // the plant state at the end of the run
};

// The corners of the declared bounds (Options::corners, FalsifyOptions::corners). A corner run
// starts 3-15 m from one face of the envelope box (the ceiling 3 in 10, the floor 2 in 10, a side
// face the rest; the other coordinates 2 m inside the box), moving toward it at up to 15 m/s (and
// up to 5 m/s along it), tilted at most 20 deg, rates within 2 rad/s, in S_I; its pilot pushes into
// that face at full authority: half the runs bang-bang body rates (each rate at -max, 0 or +max
// of the model's rate limits, throttle 0 or 1, held 4-40 control periods), the other half a climb
// at full throttle (ceiling), a sink at zero throttle (floor) or a velocity target of 20-40 m/s
// into the face with a tilt limit of 60-85 deg (side faces). On the truth plant the population's
// units of drag k1, k2, mean latency, jitter, rate lag and thrust error are each at the lower
// end of their bound, at the upper end or uniform between (a third each: latency between the
// ends is continuous, not a multiple of the control period).
constexpr double kCornerShare = 1.0 / 3.0;

struct Options {
    Plant plant = Plant::Model;
    uint64_t seed = 1;
    uint64_t first_run = 0;       // run indices first_run .. first_run + runs - 1
    uint64_t runs = 1000;
    double duration_s = 0.5;      // flight per run, s
    bool corners = false;         // starts, pilots and population draws at the corners (see above)
    Population population;        // truth plant
    // Polled before every run: true stops the shard early (the summary then holds the runs done).
    std::function<bool()> stop;
};

// The filter configuration of the model plant's runs: the library defaults with the envelope
// fence (cl_envelope_fence). Throws std::runtime_error if the library rejects it.
imcbf_config_t run_config();
// The filter configuration of one run: run_config() on the model plant; on the truth plant
// imcbf_airframe_config(spec.airframe) with the envelope fence. Throws std::runtime_error if the
// library rejects it.
imcbf_config_t run_config(const RunSpec& spec);
// The truth plant's configuration of a population (the same for every run).
imcbf_config_t population_config(const Population& pop);

// h_I of a state under run_config() or under cfg (certified mode: the check of
// imcbf_filter_evaluate); -1e30 if the library rejects the configuration or the state.
double implicit_h(const imcbf_quad_state_t& x);
double implicit_h(const imcbf_quad_state_t& x, const imcbf_config_t& cfg);

// The sample of run `index`: a pure function of (opts, index), whatever the shard or first_run.
// Initial states outside S_I of the run's filter configuration are redrawn (at most 4096 draws;
// then the last state is used and the run is counted in the summary as rejected: it claims nothing).
RunSpec sample_run(const Options& opts, uint64_t index, uint32_t* draws, bool* in_si);

// Fly one run. Deterministic: the same spec gives the same result bit for bit.
RunResult run(const RunSpec& spec);
// The truth-plant scenario a Plant::Truth run flies (for a per-step log: truth::simulate(sc, true)).
truth::Scenario truth_scenario_of(const RunSpec& spec);

// Reproducer files (format: see reproducer_json in campaign.cpp).
nlohmann::json reproducer_json(const RunSpec& spec, const RunResult& res);
RunSpec reproducer_from_json(const nlohmann::json& j);  // throws std::invalid_argument
void write_reproducer(const std::string& path, const RunSpec& spec, const RunResult& res);
// What a replay's result differs in from the result a reproducer file records: the closest
// approach, the start's and the first period's distances, violations, step errors, the status
// counts and the final state, compared exactly (a run is deterministic bit for bit); a field the
// file does not record is a difference. Empty: reproduced.
std::vector<std::string> reproducer_differences(const nlohmann::json& j, const RunResult& res);

// A run "reached a face" when the filter took full authority at least once (status BACKUP): the
// run pushed the drone to the edge of what the filter certifies, which
// is where the guarantee is tested (how far from the face that edge lies is the filter's standoff,
// reported by the closest approach).

struct Summary {
    uint64_t runs = 0;
    uint64_t violating_runs = 0;
    uint64_t violation_samples = 0;
    uint64_t not_in_si = 0;        // runs whose sampler found no state in S_I (not counted as runs)
    uint64_t draws = 0;            // initial states drawn (acceptance = runs / draws)
    uint64_t step_errors = 0;
    double min_h = 1e30;              // smallest closest approach (from the end of the first period), m
    uint64_t min_index = UINT64_MAX;  // run attaining min_h (lowest index on ties)
    double min_start_h = 1e30;        // smallest start distance of the runs (the sampler's), m
    double min_first_period_h = 1e30; // smallest h over the runs' first control periods, m
    uint64_t reached_face = 0;        // runs in which the filter took full authority (a BACKUP step)
    std::array<uint64_t, IMCBF_STATUS_COUNT> status{};
};

// Runs index = first_run + rank, first_run + rank + size, ... < first_run + runs. on_run is called after every run (progress,
// reproducers).
Summary run_shard(const Options& opts, int rank, int size,
                  const std::function<void(const RunSpec&, const RunResult&)>& on_run);

// Merge the shards of all MPI ranks into every rank's summary (no-op without MPI or with one
// rank). Deterministic: integer sums, the min of min_h, the lowest index attaining it.
void merge_ranks(Summary& s);
// MPI rank and size (0 and 1 without MPI); init/finalize are no-ops without MPI.
void mpi_init(int* argc, char*** argv);
void mpi_finalize();
int mpi_rank();
int mpi_size();
bool mpi_available();

struct FalsifyOptions {
    Plant plant = Plant::Model;
    uint64_t seed = 1;
    long evaluations = 10000;
    double global_fraction = 0.7;  // share of the evaluations for GN_CRS2_LM, the rest LN_BOBYQA
    uint32_t segments = 8;         // stick segments of the attack
    double duration_s = 1.0;
    Population population;         // truth plant: searched over (the filter gets its one configuration)
    // Search from the corners: first the attacks of corner_attacks() (full-throttle climbs into the
    // ceiling, sinks to the floor, bang-bang rates and full tilt into a side face, each at every
    // corner of latency, thrust error, drag and rate lag), then GN_CRS2_LM from the worst of them,
    // then LN_BOBYQA.
    bool corners = false;
    std::function<void(long done, double best)> progress;
    // Polled after every evaluation: true ends the search early (FalsifyResult::stopped).
    std::function<bool()> stop;
};

struct FalsifyResult {
    long evaluations = 0;
    long infeasible = 0;           // evaluations whose initial state had h_I < 0 (penalised)
    double min_robustness_m = 1e30;
    bool stopped = false;          // FalsifyOptions::stop ended the search before the budget
    RunSpec worst;
    RunResult worst_result;
};

// The attack of a parameter vector in [0, 1]^n, n = attack_dimension(opts): CL_STATE_UNITS, then
// 4 per stick segment, then (truth plant) kPopulationUnits of the population draw.
unsigned attack_dimension(const FalsifyOptions& opts);
// The corner attacks as parameter vectors (in this order; the first: level at rest 10 m under the
// ceiling, full throttle, the latency at the top of its bound, the thrust at +thrust_error_max,
// no drag, the slowest rate lag).
std::vector<std::vector<double>> corner_attacks(const FalsifyOptions& opts);
RunSpec attack_spec(const FalsifyOptions& opts, const std::vector<double>& z);
FalsifyResult falsify(const FalsifyOptions& opts);

}  // namespace imcbf::campaign
