/* SPDX-License-Identifier: Apache-2.0 */
// What the imcbf program does outside its own memory: output files, folders, child processes and
// input JSON. No shell is ever involved: a child gets its argument vector as it is, so a name or
// path holding quotes, ';', '$()', spaces or newlines stays one argument.
#pragma once

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace imcbf::cli {

// A file or folder could not be written or created; what() names the path (exit code 2).
struct OutputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The exit codes of every imcbf subcommand (printed by --help, docs/user-guide.md section 13.1).
// A safety failure outranks a missed target: a run that both crossed the fence and missed a
// quality target exits kExitSafety.
constexpr int kExitOk = 0;
constexpr int kExitSafety = 1;   // the fence was crossed, an h_I overstated, min robustness < 0
constexpr int kExitUsage = 2;    // bad usage, bad input, an output that cannot be written
constexpr int kExitTarget = 3;   // a quality target missed with no safety failure

// Check, before any work starts, that path can be written as a file: its folder exists and is
// writable, and path is not a folder or a read-only file. Nothing is created. Throws OutputError
// "option: cannot write 'path': reason".
void check_output_file(const std::string& option, const std::string& path);

// check_output_file for a plot, which must also end in ".png" (the one format the plot scripts
// write): "option: 'path' is not a .png file name".
void check_plot_file(const std::string& option, const std::string& path);

// Check, before any work starts, that dir is a writable folder or can be created (its nearest
// existing ancestor is a writable folder). Nothing is created. Throws OutputError
// "option: cannot create 'dir': reason".
void check_output_dir(const std::string& option, const std::string& dir);

// A file name in the system's temporary folder, unique to this process, removed (if it was
// written) when the object goes out of scope: the CSV a plot is drawn from when no --csv is kept.
class TempFile {
public:
    explicit TempFile(const std::string& suffix);
    ~TempFile();
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// Write text to path (replacing it), checked through the close: throws OutputError
// "cannot write 'path': reason".
void write_text(const std::string& path, const std::string& text);

// std::filesystem::create_directories, throwing OutputError "cannot create 'dir': reason".
void make_directories(const std::string& dir);

// Run argv[0] (looked up in PATH unless it holds a '/') with argv, wait for it and return its
// exit status: 128 + N if signal N ended it, 127 if it could not be started. stdout is flushed
// first so that our output stays ahead of the child's.
int run_program(const std::vector<std::string>& argv);

// The path of a plot script (plot_sim.py, plot_compare.py): beside an installed program
// (<bindir>/IMCBF_PLOT_DIR_INSTALLED/name, found from /proc/self/exe) if it is there, else in the
// source tree the program was built from.
std::string plot_script(const std::string& name);

// Parse a JSON document; duplicate keys in an object are an error. Throws std::invalid_argument
// "file: not valid JSON: ..." or "file: duplicate field 'k'" (file is the name used in messages).
nlohmann::json parse_json_strict(std::istream& in, const std::string& file);

}  // namespace imcbf::cli
