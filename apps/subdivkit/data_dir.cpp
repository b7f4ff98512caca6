#include "data_dir.h"

#include "subdivkit/core/error.h"

#include <cstdlib>
#include <system_error>

namespace subdivkit::cli {

std::filesystem::path data_dir() {
    if (const char* env = std::getenv("SUBDIVKIT_DATA_DIR"); env && *env) return env;
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) core::fail<core::IOError>("data_dir: cannot read /proc/self/exe: ", ec.message());
    return exe.parent_path().parent_path() / "share" / "subdivkit";
}

}  // namespace subdivkit::cli
