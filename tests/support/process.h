#pragma once
// Running an executable as a child process (stdout and stderr captured): the one fork/exec
// helper of the test suites (tests/cli, tests/io bad-input corpus).

#include <gtest/gtest.h>

#include "support/test_dirs.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace subdivkit::test {

struct Run {
    int status = -1;  ///< exit code, or −1 when the child did not exit normally
    int signal = 0;   ///< the signal that ended it, if any
    std::string out, err;
};

inline std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A fresh folder for the current test under the build's tests/work.
inline std::filesystem::path test_dir(const std::string& area) {
    return fresh_test_dir(std::filesystem::current_path() / "work" / area);
}

/// Starts `exe args...` in `cwd` with stdout/stderr going to files in `io_dir`; returns the pid.
inline pid_t spawn(const std::string& exe, const std::vector<std::string>& args,
                   const std::filesystem::path& io_dir, const std::filesystem::path& cwd) {
    const auto out_path = io_dir / ".stdout", err_path = io_dir / ".stderr";
    const pid_t pid = fork();
    if (pid == 0) {
        const int o = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (o < 0 || e < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0 || chdir(cwd.c_str()) != 0)
            _exit(127);
        std::vector<std::string> copy = args;
        std::string exe_copy = exe;
        std::vector<char*> argv{exe_copy.data()};
        for (auto& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(exe_copy.c_str(), argv.data());  // no shell: arguments pass as they are
        _exit(127);
    }
    return pid;
}

inline Run wait_for(pid_t pid, const std::filesystem::path& io_dir) {
    Run r;
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFEXITED(status)) r.status = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = slurp(io_dir / ".stdout");
    r.err = slurp(io_dir / ".stderr");
    return r;
}

inline Run run(const std::string& exe, const std::vector<std::string>& args,
               const std::filesystem::path& io_dir, const std::filesystem::path& cwd) {
    return wait_for(spawn(exe, args, io_dir, cwd), io_dir);
}

/// The names in `dir` (files starting with '.' included), sorted, without the capture files.
inline std::vector<std::string> entries(const std::filesystem::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const auto name = e.path().filename().string();
        if (name != ".stdout" && name != ".stderr") out.push_back(name);
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace subdivkit::test
