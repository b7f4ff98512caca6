#pragma once

#include <cstdint>
#include <string>

namespace subdivkit::cli {

/// Bytes of memory available to this process now (MemAvailable, capped by RLIMIT_AS).
std::uint64_t available_memory_bytes();

/// Throws core::InvalidInput naming `what` when `bytes` exceeds the available memory.
void require_memory(std::uint64_t bytes, const std::string& what);

}  // namespace subdivkit::cli
