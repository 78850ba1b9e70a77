// imcbf compare pendulum: the paper's Fig. 4 experiment (regulation filter vs backup-set CBF QP).
#pragma once
#include <string>

namespace imcbf::cli {
// Prints the table; writes JSON and a PNG when the paths are not empty. Returns the exit code.
int compare_pendulum(const std::string& json_path, const std::string& plot_path, const std::string& plot_script);
}  // namespace imcbf::cli
