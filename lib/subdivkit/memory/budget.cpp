#include "subdivkit/memory/budget.h"

#include "subdivkit/core/error.h"

#include <sys/resource.h>

#include <fstream>
#include <limits>
#include <string>

namespace subdivkit::memory {

std::uint64_t available_bytes() {
    std::uint64_t bytes = std::numeric_limits<std::uint64_t>::max();
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    std::uint64_t kib = 0;
    std::string unit;
    while (meminfo >> key >> kib >> unit)
        if (key == "MemAvailable:") {
            bytes = kib * 1024;
            break;
        }
    rlimit lim{};
    if (getrlimit(RLIMIT_AS, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY && lim.rlim_cur < bytes)
        bytes = lim.rlim_cur;
    return bytes;
}

void require_available(std::uint64_t bytes, std::string_view what) {
    const std::uint64_t have = available_bytes();
    if (bytes > have)
        core::fail<core::InvalidInput>(what, " needs about ", bytes / (1 << 20), " MiB, but only ",
                                       have / (1 << 20), " MiB are available");
}

}  // namespace subdivkit::memory
