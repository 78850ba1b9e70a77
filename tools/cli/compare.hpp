/* SPDX-License-Identifier: Apache-2.0 */
// imcbf compare pendulum|quadrotor: the paper's Fig. 4 experiment (regulation filter vs backup-set
// CBF QP), and the same measures on the quadrotor.
#pragma once
#include <string>

namespace imcbf::cli {
// Prints the table; writes JSON and a PNG when the paths are not empty. Returns the exit code.
int compare_pendulum(const std::string& json_path, const std::string& plot_path, const std::string& plot_script);
// The same measures on the approach of paper-horizontal (truth plant, 400 Hz): the library's
// regulation filter against the backup-set CBF QP on the quadrotor.
int compare_quadrotor(const std::string& json_path);
}  // namespace imcbf::cli
