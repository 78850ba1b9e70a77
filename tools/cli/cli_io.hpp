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
