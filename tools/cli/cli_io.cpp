#include "cli_io.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

extern char** environ;

namespace imcbf::cli {

void write_text(const std::string& path, const std::string& text)
{
    errno = 0;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (out) {
        out << text;
        out.close();
    }
    if (!out) {
        const int err = errno;
        throw OutputError("cannot write '" + path + "'" + (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
    }
}

void make_directories(const std::string& dir)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw OutputError("cannot create '" + dir + "': " + ec.message());
    if (!std::filesystem::is_directory(dir, ec)) throw OutputError("cannot create '" + dir + "': not a directory");
}

int run_program(const std::vector<std::string>& argv)
{
    if (argv.empty()) return 127;
    std::vector<char*> args;
    args.reserve(argv.size() + 1U);
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));  // posix_spawn does not write them
    args.push_back(nullptr);
    std::fflush(stdout);
    std::fflush(stderr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return 127;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) return 127;
    }
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return 127;
}

std::string plot_script(const std::string& name)
{
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path installed = exe.parent_path() / IMCBF_PLOT_DIR_INSTALLED / name;
        if (std::filesystem::is_regular_file(installed, ec)) return installed.lexically_normal().string();
    }
    return std::string(IMCBF_PLOT_DIR_SOURCE) + "/" + name;
}

nlohmann::json parse_json_strict(std::istream& in, const std::string& file)
{
    using nlohmann::json;
    std::vector<std::set<std::string>> keys;  // one set per open object
    std::string duplicate;
    const json::parser_callback_t check = [&](int, json::parse_event_t ev, json& parsed) {
        if (ev == json::parse_event_t::object_start) {
            keys.emplace_back();
        } else if (ev == json::parse_event_t::object_end) {
            keys.pop_back();
        } else if (ev == json::parse_event_t::key && !keys.empty() && duplicate.empty()) {
            const std::string k = parsed.get<std::string>();
            if (!keys.back().insert(k).second) duplicate = k;
        }
        return true;
    };
    json j;
    try {
        j = json::parse(in, check);
    } catch (const json::parse_error& e) {
        throw std::invalid_argument(file + ": not valid JSON: " + e.what());
    }
    if (!duplicate.empty()) throw std::invalid_argument(file + ": duplicate field '" + duplicate + "'");
    return j;
}

}  // namespace imcbf::cli
