// Invariance campaigns and falsification of the certified filter (host only, C++17).
//
// A campaign flies `runs` closed-loop runs on the library's own model (`Plant::Model`: the RK4
// plant of tools/closedloop at 0.25 ms, h checked at every substep) or on the truth plant
// (`Plant::Truth`: SUNDIALS CVODE with drag, wind, navigation latency and noise). Run i's sample
// (initial state in S_I, pilot, plant mismatch) is a pure function of (seed, i), so a campaign
// sharded over MPI ranks gives exactly the result of one rank; merging is a sum of counts and a
// minimum of robustness with the lowest run index as tie-break.
//
// The falsifier minimises the closed-loop robustness min_t h(x(t)) with NLopt (GN_CRS2_LM, then
// LN_BOBYQA) over the initial state and a piecewise-constant stick attack.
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

// Truth-plant mismatch against the filter's model (ignored on the model plant).
struct Mismatch {
    double drag_linear_per_s = 0.0;
    double drag_quadratic_per_m = 0.0;
    std::array<double, 3> wind_mps{};
    double gust_amplitude_mps = 0.0;
    double latency_s = 0.0;
    double noise_position_m = 0.0;
    double noise_velocity_mps = 0.0;
    double noise_attitude_rad = 0.0;
    double noise_rate_radps = 0.0;
    uint64_t nav_seed = 1;
};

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

// Issue 9 on the truth plant (--margins): latency compensation over the run's latency and the
// recommended robust margins, applied by truth::add_robust_margins (what `imcbf sim --margins`
// applies) with this wind bound. The model plant has no latency, noise or drag: margins there
// are rejected (std::invalid_argument).
struct Margins {
    bool on = false;
    double wind_bound_mps = 0.0;  // |mean wind| + gust amplitude the margins are sized for, m/s
};

// Everything one run needs: the reproducer's content.
struct RunSpec {
    Plant plant = Plant::Model;
    uint64_t seed = 0;      // campaign seed (0 for a falsifier's worst case)
    uint64_t index = 0;     // run index (falsifier: evaluation number)
    double duration_s = 0.5;
    imcbf_quad_state_t initial{};
    PilotParams pilot;
    Mismatch mismatch;
    Margins margins;
};

struct RunResult {
    double min_h = 1e30;          // min of fence h over the plant samples, m
    uint64_t violations = 0;      // plant samples with h < 0
    uint64_t step_errors = 0;     // filter steps that returned an error
    std::array<uint64_t, IMCBF_STATUS_COUNT> status{};
};

struct Options {
    Plant plant = Plant::Model;
    uint64_t seed = 1;
    uint64_t runs = 1000;
    double duration_s = 0.5;      // flight per run, s
    double latency_s = 0.025;     // truth plant: navigation latency
    // truth plant: the mismatch population (defaults: the documented campaign; the harsher
    // population of theory.md section 7 is --latency 0.05 --wind-max 8 --gust-max 3 --noise-scale 2)
    double wind_max_mps = 3.0;    // mean wind speed drawn in [0, wind_max], m/s
    double gust_max_mps = 2.0;    // gust amplitude drawn in [0, gust_max], m/s
    double noise_scale = 1.0;     // factor on the navigation noise levels (0.02 m, 0.05 m/s, ...)
    // truth plant: latency compensation and robust margins sized for wind_max + gust_max (the
    // population's worst wind, what a user knows; the run's own drag). Starts outside the
    // margined filter's S_I are redrawn (counted in Summary::margin_redrawn).
    bool margins = false;
    // Polled before every run: true stops the shard early (the summary then holds the runs done).
    std::function<bool()> stop;
};

// The filter configuration of every run: the library defaults with the envelope fence
// (cl_envelope_fence). Throws std::runtime_error if the library rejects it.
imcbf_config_t run_config();
// Throws std::invalid_argument ("--margins: only with --plant truth ...") for margins on the model plant.
void require_truth_for_margins(Plant plant, bool margins);
// The filter configuration of one run: run_config(), with the robust margins when spec.margins.on.
// Throws std::invalid_argument for margins on the model plant.
imcbf_config_t run_config(const RunSpec& spec);

// h_I of a state under run_config() or under cfg (certified mode: the check of
// imcbf_filter_evaluate); -1e30 if the library rejects the configuration or the state.
double implicit_h(const imcbf_quad_state_t& x);
double implicit_h(const imcbf_quad_state_t& x, const imcbf_config_t& cfg);

// The sample of run `index`: a pure function of (opts, index). Initial states outside S_I are redrawn (at most 4096 draws; then the
// last state is used and the run is counted in the summary as rejected: it claims nothing).
// With opts.margins the start must also lie in the margined filter's S_I; if the first one does
// not, it is redrawn from the run's stream (*redrawn true), the pilot and mismatch are kept.
RunSpec sample_run(const Options& opts, uint64_t index, uint32_t* draws, bool* in_si, bool* redrawn = nullptr);

// Fly one run. Deterministic: the same spec gives the same result bit for bit.
RunResult run(const RunSpec& spec);
// The truth-plant scenario a Plant::Truth run flies (for a per-step log: truth::simulate(sc, true)).
truth::Scenario truth_scenario_of(const RunSpec& spec);

// Reproducer files (format: see reproducer_json in campaign.cpp).
nlohmann::json reproducer_json(const RunSpec& spec, const RunResult& res);
RunSpec reproducer_from_json(const nlohmann::json& j);  // throws std::invalid_argument
void write_reproducer(const std::string& path, const RunSpec& spec, const RunResult& res);

struct Summary {
    uint64_t runs = 0;
    uint64_t violating_runs = 0;
    uint64_t violation_samples = 0;
    uint64_t not_in_si = 0;        // runs whose sampler found no state in S_I (not counted as runs)
    uint64_t draws = 0;            // initial states drawn (acceptance = runs / draws)
    uint64_t step_errors = 0;
    uint64_t margin_redrawn = 0;   // --margins: runs whose start was redrawn into the margined S_I
    double min_h = 1e30;
    uint64_t min_index = UINT64_MAX;  // run attaining min_h (lowest index on ties)
    std::array<uint64_t, IMCBF_STATUS_COUNT> status{};
};

// Runs index = rank, rank + size, ... < opts.runs. on_run is called after every run (progress,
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
    double latency_s = 0.025;
    bool margins = false;          // truth plant: as Options::margins (wind bound: the plant's wind)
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

// The attack of a parameter vector in [0, 1]^n, n = CL_STATE_UNITS + 4 segments.
RunSpec attack_spec(const FalsifyOptions& opts, const std::vector<double>& z);
FalsifyResult falsify(const FalsifyOptions& opts);

}  // namespace imcbf::campaign
