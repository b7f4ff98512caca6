#include "compare_support.h"

#include "data_dir.h"
#include "subdivkit/memory/budget.h"

#include "subdivkit/core/error.h"

#include <fmt/core.h>

#include <algorithm>
#include <cstdlib>
#include <unistd.h>

namespace subdivkit::cli {

namespace {

/// Single-quoted for /bin/sh.
std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

}  // namespace

void require_sweep_memory(const compare::SweepOptions& opts) {
    std::uint64_t worst = 0;
    for (const auto* s : opts.schemes)
        for (auto b : opts.bases)
            worst = std::max(worst,
                             compare::refined_faces(*s, shapes::solid_data(b).triangles.size(),
                                                    opts.max_level));
    if (worst > (1ull << 30))
        core::fail<core::InvalidInput>("level ", opts.max_level, " makes ", worst,
                                       " faces, too many to measure");
    // Mesh (~200 B/face with its connectivity), the metrics' triangle copies (72 B/face), the
    // normals and points (about 50 B/face), export and render buffers: about 400 B per face.
    memory::require_available(worst * 400,
                              fmt::format("level {} ({} faces)", opts.max_level, worst));
}

std::filesystem::path plot_script_path() {
    if (const char* env = std::getenv("SUBDIVKIT_PLOT_SCRIPT"); env && *env) return env;
    return data_dir() / "plot_compare.py";
}

std::filesystem::path temporary_path(const std::filesystem::path& near, const std::string& suffix) {
    auto p = near;
    p += fmt::format(".tmp{}{}", ::getpid(), suffix);
    return p;
}

void run_plot(const std::string& mode, const std::filesystem::path& csv,
              const std::filesystem::path& png) {
    const auto script = plot_script_path();
    if (!std::filesystem::exists(script))
        core::fail<core::IOError>("plot script '", script.string(),
                                  "' not found (set SUBDIVKIT_PLOT_SCRIPT)");
    const std::string cmd = fmt::format("/usr/bin/python3 {} {} {} {}",
                                        shell_quote(script.string()), shell_quote(mode),
                                        shell_quote(csv.string()), shell_quote(png.string()));
    const int status = std::system(cmd.c_str());
    if (status != 0)
        core::fail<core::IOError>("plotting '", png.string(), "' failed (", cmd, " exited with ",
                                  status, "; python3-matplotlib installed?)");
    if (!std::filesystem::exists(png))
        core::fail<core::IOError>("plotting '", png.string(), "': the script wrote nothing");
}

}  // namespace subdivkit::cli
