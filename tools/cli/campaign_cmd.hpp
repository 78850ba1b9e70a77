/* SPDX-License-Identifier: Apache-2.0 */
// imcbf campaign, imcbf falsify and imcbf sim --replay (tools/campaign is the engine).
#pragma once

#include <string>

#include "campaign.hpp"

namespace imcbf::cli {

// The JSON key of a filter status, a stable identifier: passive, blended, backup, rejected_backup,
// rejected_hold ("unknown" outside the enumeration).
const char* status_key(imcbf_status_t s);

// {"passive": n, "blended": n, ...} from counts indexed by imcbf_status_t.
template <typename Counts>
nlohmann::json status_counts_json(const Counts& counts)
{
    nlohmann::json j = nlohmann::json::object();
    for (size_t k = 0; k < static_cast<size_t>(IMCBF_STATUS_COUNT); ++k) j[status_key(static_cast<imcbf_status_t>(k))] = counts[k];
    return j;
}

// Exit code of a campaign or falsification stopped by SIGINT or SIGTERM (after its partial summary).
constexpr int kExitInterrupted = 130;

struct CampaignArgs {
    campaign::Options opts;
    std::string json_out;         // --json
    std::string reproducer_dir;   // --reproducers: one file per violating run
    std::string worst_out;        // --worst: reproducer of the run with the smallest min h
    long max_reproducers = 1000;  // per rank
    bool progress = false;        // progress bar on stderr (rank 0)
};
// Exit code kExitOk when no run violated, kExitSafety otherwise, kExitInterrupted when a signal stopped it (the
// summary and JSON then cover the runs completed and say "partial": true).
int run_campaign(const CampaignArgs& a);

struct FalsifyArgs {
    campaign::FalsifyOptions opts;
    std::string json_out;
    std::string worst_out;        // worst_case_file
    bool progress = false;
};
// Exit code kExitOk when a start in S_I was found and min robustness >= 0, kExitSafety when min
// robustness < 0, kExitTarget when no start in S_I was found, kExitInterrupted when a signal stopped it.
int run_falsify(FalsifyArgs a);

// Read a reproducer file (strict JSON: duplicate keys rejected); throws std::invalid_argument.
campaign::RunSpec read_reproducer(const std::string& path, nlohmann::json* file);

// Rerun a reproducer read by read_reproducer from path; exit kExitOk when it reproduces the
// recorded min h exactly and stays inside the fence, kExitSafety when it crosses the fence,
// kExitTarget when it stays inside but does not reproduce the recorded min h (the JSON says which).
int run_replay(const campaign::RunSpec& spec, const nlohmann::json& file, const std::string& path, const std::string& json_out);

}  // namespace imcbf::cli
