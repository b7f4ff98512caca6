#include "subdivkit/core/atomic_file.h"

#include "subdivkit/core/error.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <system_error>

namespace subdivkit::core {

namespace fs = std::filesystem;

fs::path temporary_sibling(const fs::path& target) {
    thread_local std::mt19937_64 rng{std::random_device{}()};
    std::ostringstream name;
    name << '.' << target.filename().string() << ".tmp" << std::hex << std::setw(16)
         << std::setfill('0') << rng();
    return target.parent_path() / name.str();
}

bool is_special_file(const fs::path& path) {
    std::error_code ec;
    const auto st = fs::status(path, ec);
    return !ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st);
}

namespace {

void write_all(const fs::path& file, std::string_view bytes, std::ios::openmode mode,
               const fs::path& target) {
    std::ofstream out(file, std::ios::binary | mode);
    if (!out) {
        const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
        fail<IOError>(target.string(), ": cannot create a file in ", dir.string(), ": ",
                      std::strerror(errno));
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) fail<IOError>(target.string(), ": writing failed: ", std::strerror(errno));
}

}  // namespace

namespace {
std::atomic<BeforeRenameHook> before_rename_hook{nullptr};
}  // namespace

void set_before_rename_hook(BeforeRenameHook hook) { before_rename_hook.store(hook); }

void before_rename(const fs::path& temporary, const fs::path& target) {
    if (const BeforeRenameHook hook = before_rename_hook.load()) hook(temporary, target);
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
    if (target.filename().empty()) fail<IOError>(target.string(), ": not a file name");
    if (fs::is_directory(target)) fail<IOError>(target.string(), ": is a folder");
    if (is_special_file(target)) {
        write_all(target, bytes, std::ios::out, target);
        return;
    }
    const fs::path tmp = temporary_sibling(target);
    try {
        write_all(tmp, bytes, std::ios::trunc, target);
        before_rename(tmp, target);
    } catch (...) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw;
    }
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        fail<IOError>(target.string(),
                      ": cannot move the temporary file into place: ", ec.message());
    }
}

}  // namespace subdivkit::core
