/* SPDX-License-Identifier: Apache-2.0 */
#include "cli_io.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <set>
#include <stdlib.h>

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

namespace {

std::string folder_of(const std::filesystem::path& p)
{
    const std::filesystem::path parent = p.parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

void check_output_file(const std::string& option, const std::string& path)
{
    const std::string what = option + ": cannot write '" + path + "': ";
    if (path.empty()) throw OutputError(option + ": the file name is empty");
    const std::filesystem::path p(path);
    const std::string folder = folder_of(p);
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec)) throw OutputError(what + "the folder '" + folder + "' does not exist");
    if (::access(folder.c_str(), W_OK) != 0) throw OutputError(what + "the folder '" + folder + "' is not writable");
    if (std::filesystem::is_directory(p, ec)) throw OutputError(what + "it is a folder");
    if (std::filesystem::exists(p, ec) && ::access(path.c_str(), W_OK) != 0) throw OutputError(what + "the file is not writable");
}

void check_plot_file(const std::string& option, const std::string& path)
{
    const std::string ext = std::filesystem::path(path).extension().string();
    std::string lower;
    for (const char ch : ext) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
    if (lower != ".png") throw OutputError(option + ": '" + path + "' is not a .png file name (the plots are PNG images)");
    check_output_file(option, path);
}

void check_output_dir(const std::string& option, const std::string& dir)
{
    const std::string what = option + ": cannot create '" + dir + "': ";
    if (dir.empty()) throw OutputError(option + ": the folder name is empty");
    std::error_code ec;
    std::filesystem::path p = std::filesystem::absolute(dir, ec);
    if (ec) throw OutputError(what + ec.message());
    // the nearest existing ancestor must be a writable folder (bounded by the path's depth)
    while (!std::filesystem::exists(p, ec) && p.has_relative_path()) p = p.parent_path();
    if (!std::filesystem::is_directory(p, ec)) throw OutputError(what + "'" + p.string() + "' is not a folder");
    if (::access(p.c_str(), W_OK) != 0) throw OutputError(what + "'" + p.string() + "' is not writable");
}

TempFile::TempFile(const std::string& suffix)
{
    std::error_code ec;
    std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
    if (ec) dir = "/tmp";
    std::string pattern = (dir / "imcbf-XXXXXX").string() + suffix;
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    const int fd = ::mkstemps(buf.data(), static_cast<int>(suffix.size()));
    if (fd < 0) throw OutputError("cannot create a temporary file in '" + dir.string() + "': " + std::strerror(errno));
    (void)::close(fd);
    path_ = buf.data();
}

TempFile::~TempFile()
{
    std::error_code ec;
    std::filesystem::remove(path_, ec);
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
