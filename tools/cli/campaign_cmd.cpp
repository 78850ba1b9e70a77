/* SPDX-License-Identifier: Apache-2.0 */
#include "campaign_cmd.hpp"

#include <nlohmann/json.hpp>

#include "build_id.hpp"
#include "cli_io.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <signal.h>

using nlohmann::json;

namespace imcbf::cli {

namespace {

using Clock = std::chrono::steady_clock;

// A duration for people: "45 s", "12 min", "3.4 h", "2.1 days", "130 years".
std::string human_duration(double s)
{
    char b[48];
    if (s < 90.0) std::snprintf(b, sizeof b, "%.0f s", s);
    else if (s < 5400.0) std::snprintf(b, sizeof b, "%.0f min", s / 60.0);
    else if (s < 172800.0) std::snprintf(b, sizeof b, "%.1f h", s / 3600.0);
    else if (s < 3.0 * 365.25 * 86400.0) std::snprintf(b, sizeof b, "%.1f days", s / 86400.0);
    else std::snprintf(b, sizeof b, "%.0f years", s / (365.25 * 86400.0));
    return b;
}

constexpr double kLongRunWarning_s = 3600.0;

// Progress of a long job on stderr: "[#########       ]  45% 45000/100000 runs 1234/s ETA 44 s ...",
// at most every 0.25 s while on and the final line once. On or off, one warning as soon as the
// estimated run time (after 2 s or 1 % of the work) is above an hour.
class Progress {
public:
    Progress(bool bar, uint64_t total, const char* what, const char* command)
        : bar_(bar), total_(total), what_(what), command_(command), t0_(Clock::now())
    {
    }
    void update(uint64_t done, const std::string& extra = "")
    {
        const auto now = Clock::now();
        const double el = std::chrono::duration<double>(now - t0_).count();
        const double rate = el > 0.0 ? static_cast<double>(done) / el : 0.0;
        if (!warned_ && done > 0U && (el >= 2.0 || 100U * done >= total_)) {
            warned_ = true;
            const double estimate = el * static_cast<double>(total_) / static_cast<double>(done);
            if (estimate > kLongRunWarning_s) {
                std::fprintf(stderr, "%simcbf %s: warning: estimated run time %s (%llu %s at %.1f/s); Ctrl-C stops it "
                             "with a partial summary\n", drawn_ ? "\n" : "", command_, human_duration(estimate).c_str(),
                             static_cast<unsigned long long>(total_), what_, rate);
            }
        }
        if (!bar_ || finished_) return;
        if (done < total_ && now - last_ < std::chrono::milliseconds(250)) return;
        last_ = now;
        const double frac = total_ > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total_)) : 1.0;
        const int width = 30, fill = static_cast<int>(frac * width + 0.5);
        const std::string eta = (done >= total_) ? "done" : (rate > 0.0 ? "ETA " + human_duration(static_cast<double>(total_ - done) / rate) : "ETA -");
        std::fprintf(stderr, "\r[%.*s%*s] %3d%% %llu/%llu %s %.0f/s %s%s", fill, "##############################", width - fill, "",
                     static_cast<int>(100.0 * frac), static_cast<unsigned long long>(done),
                     static_cast<unsigned long long>(total_), what_, rate, eta.c_str(), extra.c_str());
        drawn_ = true;
        if (done >= total_) finish();
        std::fflush(stderr);
    }
    // End the bar's line (once).
    void finish()
    {
        if (bar_ && drawn_ && !finished_) std::fprintf(stderr, "\n");
        finished_ = true;
    }

private:
    bool bar_;
    uint64_t total_;
    const char* what_;
    const char* command_;
    Clock::time_point t0_, last_{};
    bool drawn_ = false, finished_ = false, warned_ = false;
};

// SIGINT and SIGTERM ask the running campaign or falsification to stop; a second one ends the
// program at once (SA_RESETHAND).
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_stop_signal(int sig) { g_signal = sig; }

class StopOnSignal {
public:
    StopOnSignal()
    {
        g_signal = 0;
        struct sigaction sa {};
        sa.sa_handler = on_stop_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        (void)sigaction(SIGINT, &sa, &old_int_);
        (void)sigaction(SIGTERM, &sa, &old_term_);
    }
    ~StopOnSignal()
    {
        (void)sigaction(SIGINT, &old_int_, nullptr);
        (void)sigaction(SIGTERM, &old_term_, nullptr);
    }
    StopOnSignal(const StopOnSignal&) = delete;
    StopOnSignal& operator=(const StopOnSignal&) = delete;
    static bool requested() { return g_signal != 0; }
    static const char* name() { return g_signal == SIGTERM ? "SIGTERM" : "SIGINT"; }

private:
    struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

const char* status_key(imcbf_status_t s)
{
    switch (s) {
    case IMCBF_STATUS_PASSIVE: return "passive";
    case IMCBF_STATUS_BLENDED: return "blended";
    case IMCBF_STATUS_BACKUP: return "backup";
    case IMCBF_STATUS_REJECTED_BACKUP: return "rejected_backup";
    case IMCBF_STATUS_REJECTED_HOLD: return "rejected_hold";
    default: return "unknown";
    }
}

namespace {

// The merged summary of a campaign as JSON (rank 0): wall is rank 0's wall time, rps its runs/s.
json campaign_json(const CampaignArgs& a, const campaign::Summary& s, bool partial, int size, double wall, double rps,
                   uint64_t local_runs, const std::string& worst_file)
{
    return {{"build", build::identity_json()},
              {"runs", s.runs},
              {"partial", partial},
              {"interrupted_by", partial ? json(StopOnSignal::name()) : json(nullptr)},
              {"violations", s.violating_runs},
              {"violation_samples", s.violation_samples},
              {"min_robustness_m", s.min_h},
              {"min_robustness_index", s.min_index == UINT64_MAX ? json(nullptr) : json(s.min_index)},
              {"runs_requested", a.opts.runs},
              {"not_in_si", s.not_in_si},
              {"initial_draws", s.draws},
              {"step_errors", s.step_errors},
              {"status_counts", status_counts_json(s.status)},
              {"seed", a.opts.seed},
              {"plant", campaign::plant_name(a.opts.plant)},
              {"duration_s", a.opts.duration_s},
              {"corners", a.opts.corners},
              {"min_start_h_m", s.min_start_h},
              {"min_first_period_h_m", s.min_first_period_h},
              {"reached_face_runs", s.reached_face},
              {"first_run", a.opts.first_run},
              {"population", a.opts.plant == campaign::Plant::Truth ? campaign::population_json(a.opts.population) : json(nullptr)},
              {"ranks", size},
              {"wall_time_s", wall},
              {"runs_per_s", rps},
              {"runs_per_s_per_rank", size > 0 ? rps / size : rps},
              {"rank0_runs", local_runs},
              {"worst_case_file", worst_file.empty() ? json(nullptr) : json(worst_file)},
              {"reproducer_dir", a.reproducer_dir.empty() ? json(nullptr) : json(a.reproducer_dir)}};
}

// The worst run: its owner flies it again (a determinism check) and writes the reproducer; the
// name of the file, empty without --worst or without a run.
std::string write_worst_run(const CampaignArgs& a, const campaign::Summary& s, int rank, int size)
{
    if (!a.worst_out.empty() && s.min_index != UINT64_MAX) {
        if ((s.min_index - a.opts.first_run) % static_cast<uint64_t>(size) == static_cast<uint64_t>(rank)) {
            const campaign::RunSpec spec = campaign::sample_run(a.opts, s.min_index, nullptr, nullptr);
            const campaign::RunResult r = campaign::run(spec);
            if (r.min_h != s.min_h) throw std::runtime_error("campaign: rerun of the worst run is not deterministic");
            campaign::write_reproducer(a.worst_out, spec, r);
        }
    }
    return (!a.worst_out.empty() && s.min_index != UINT64_MAX) ? a.worst_out : std::string();
}

}  // namespace

int run_campaign(const CampaignArgs& a)
{
    const int rank = campaign::mpi_rank(), size = campaign::mpi_size();
    if (a.opts.runs > (1ULL << 40)) throw std::invalid_argument("--runs: at most 2^40");
    if (!a.reproducer_dir.empty()) {  // every rank: a rank may find a violation before rank 0 gets here
        make_directories(a.reproducer_dir);
    }
    const uint64_t mine = a.opts.runs > static_cast<uint64_t>(rank)
                              ? (a.opts.runs - static_cast<uint64_t>(rank) + static_cast<uint64_t>(size) - 1U) / static_cast<uint64_t>(size)
                              : 0U;
    Progress bar(a.progress && rank == 0, mine, size > 1 ? "runs (rank 0)" : "runs", rank == 0 ? "campaign" : nullptr);
    uint64_t done = 0, violating = 0;
    long written = 0;
    const StopOnSignal stop;
    campaign::Options opts = a.opts;
    opts.stop = &StopOnSignal::requested;
    const auto t0 = Clock::now();
    campaign::Summary s = campaign::run_shard(opts, rank, size, [&](const campaign::RunSpec& spec, const campaign::RunResult& r) {
        ++done;
        if (r.violations > 0U) {
            ++violating;
            if (!a.reproducer_dir.empty() && written < a.max_reproducers) {
                campaign::write_reproducer(a.reproducer_dir + "/violation-" + campaign::plant_name(spec.plant) + "-s" +
                                               std::to_string(spec.seed) + "-i" + std::to_string(spec.index) + ".json",
                                           spec, r);
                ++written;
            }
        }
        bar.update(done, violating > 0 ? "  violating runs: " + std::to_string(violating) : "");
    });
    const bool partial = StopOnSignal::requested();
    if (partial) {
        bar.finish();
    } else {
        bar.update(mine);
    }
    const double wall_local = std::chrono::duration<double>(Clock::now() - t0).count();
    const uint64_t local_runs = s.runs;
    campaign::merge_ranks(s);
    const std::string worst_file = write_worst_run(a, s, rank, size);
    if (rank != 0) return partial ? kExitInterrupted : (s.violating_runs == 0 ? kExitOk : kExitSafety);
    const double wall = wall_local;  // rank 0's wall time (the ranks run in parallel)
    const double rps = wall > 0 ? static_cast<double>(s.runs) / wall : 0.0;
    const json j = campaign_json(a, s, partial, size, wall, rps, local_runs, worst_file);
    if (partial) {
        std::printf("campaign %s: interrupted by %s: partial summary of the runs completed\n", campaign::plant_name(a.opts.plant),
                    StopOnSignal::name());
    }
    std::printf("campaign %s: %llu runs (seed %llu, %d rank%s), violations %llu, min robustness %.6f m (run %lld) "
                "after the first period, closest start %.6f m, %llu runs reached a face (the filter took over), "
                "%.1f runs/s (%.1f per rank), %.1f s\n",
                campaign::plant_name(a.opts.plant), static_cast<unsigned long long>(s.runs),
                static_cast<unsigned long long>(a.opts.seed), size, size == 1 ? "" : "s",
                static_cast<unsigned long long>(s.violating_runs), s.min_h,
                s.min_index == UINT64_MAX ? -1LL : static_cast<long long>(s.min_index), s.min_start_h,
                static_cast<unsigned long long>(s.reached_face), rps, rps / size, wall);
    std::fflush(stdout);
    if (!a.json_out.empty()) write_text(a.json_out, j.dump(2) + "\n");
    if (partial) return kExitInterrupted;
    return s.violating_runs == 0 ? kExitOk : kExitSafety;
}

int run_falsify(FalsifyArgs a)
{
    Progress bar(a.progress, static_cast<uint64_t>(a.opts.evaluations), "evaluations", "falsify");
    const StopOnSignal stop;
    a.opts.stop = &StopOnSignal::requested;
    a.opts.progress = [&bar](long done, double best) {
        char extra[64];
        std::snprintf(extra, sizeof extra, "  min robustness %.4f m", best);
        bar.update(static_cast<uint64_t>(done), extra);
    };
    const auto t0 = Clock::now();
    const campaign::FalsifyResult r = campaign::falsify(a.opts);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (r.stopped) {
        bar.finish();
    } else {
        bar.update(static_cast<uint64_t>(a.opts.evaluations));
    }
    const bool found = r.min_robustness_m < 1e29;
    if (!a.worst_out.empty() && found) campaign::write_reproducer(a.worst_out, r.worst, r.worst_result);
    const json j = {{"build", build::identity_json()},
                    {"evaluations", r.evaluations},
                    {"evaluations_requested", a.opts.evaluations},
                    {"partial", r.stopped},
                    {"interrupted_by", r.stopped ? json(StopOnSignal::name()) : json(nullptr)},
                    {"infeasible_evaluations", r.infeasible},
                    {"min_robustness_m", found ? json(r.min_robustness_m) : json(nullptr)},
                    {"worst_start_h_m", found ? json(r.worst_result.start_h) : json(nullptr)},
                    {"worst_case_file", (!a.worst_out.empty() && found) ? json(a.worst_out) : json(nullptr)},
                    {"plant", campaign::plant_name(a.opts.plant)},
                    {"population", a.opts.plant == campaign::Plant::Truth ? campaign::population_json(a.opts.population) : json(nullptr)},
                    {"seed", a.opts.seed},
                    {"segments", a.opts.segments},
                    {"corners", a.opts.corners},
                    {"duration_s", a.opts.duration_s},
                    {"algorithms", "GN_CRS2_LM then LN_BOBYQA"},
                    {"global_fraction", a.opts.global_fraction},
                    {"wall_time_s", wall},
                    {"evaluations_per_s", wall > 0 ? static_cast<double>(r.evaluations) / wall : 0.0}};
    if (r.stopped) {
        std::printf("falsify %s: interrupted by %s: partial result of the evaluations completed\n",
                    campaign::plant_name(a.opts.plant), StopOnSignal::name());
    }
    std::printf("falsify %s: %ld evaluations (%ld with h_I < 0, penalised), min robustness %.6f m, %.1f s\n",
                campaign::plant_name(a.opts.plant), r.evaluations, r.infeasible, found ? r.min_robustness_m : std::nan(""),
                wall);
    std::fflush(stdout);
    if (!a.json_out.empty()) write_text(a.json_out, j.dump(2) + "\n");
    if (r.stopped) return kExitInterrupted;
    if (found && r.min_robustness_m < 0.0) return kExitSafety;
    return found ? kExitOk : kExitTarget;  // no start in S_I: nothing was falsified, nothing shown
}

campaign::RunSpec read_reproducer(const std::string& path, json* file)
{
    std::ifstream in(path);
    if (!in) throw std::invalid_argument("replay: cannot open '" + path + "'");
    *file = parse_json_strict(in, "replay: " + path);
    return campaign::reproducer_from_json(*file);
}

int run_replay(const campaign::RunSpec& spec, const json& f, const std::string& path, const std::string& json_out)
{
    const campaign::RunResult r = campaign::run(spec);
    const std::vector<std::string> diff = campaign::reproducer_differences(f, r);
    const bool recorded = f.contains("min_robustness_m") && f.at("min_robustness_m").is_number();
    const bool same = diff.empty();
    for (const auto& d : diff) std::fprintf(stderr, "imcbf sim --replay: %s: NOT reproduced: %s\n", path.c_str(), d.c_str());
    const json j = {{"replay", path},
                    {"plant", campaign::plant_name(spec.plant)},
                    {"airframe", spec.plant == campaign::Plant::Truth},
                    {"seed", spec.seed},
                    {"index", spec.index},
                    {"min_robustness_m", r.min_h},
                    {"recorded_min_robustness_m", recorded ? f.at("min_robustness_m") : json(nullptr)},
                    {"reproduced", same},
                    {"differences", diff},
                    {"start_h_m", r.start_h},
                    {"first_period_min_h_m", r.first_period_min_h},
                    {"violations", r.violations},
                    {"step_errors", r.step_errors},
                    {"status_counts", status_counts_json(r.status)}};
    std::cout << j.dump(2) << "\n";
    if (!json_out.empty()) write_text(json_out, j.dump(2) + "\n");
    if (r.violations != 0U) return kExitSafety;
    return same ? kExitOk : kExitTarget;
}

}  // namespace imcbf::cli
