#pragma once

#include <cstdint>
#include <string_view>

namespace subdivkit::memory {

/// Bytes of memory available to this process now (MemAvailable from /proc/meminfo, capped by
/// RLIMIT_AS); UINT64_MAX when neither says anything.
std::uint64_t available_bytes();

/// Checks a size estimated before allocating anything.
/// \throw core::InvalidInput "<what> needs about N MiB, but only M MiB are available" when
///        `bytes` exceeds `available_bytes()`.
void require_available(std::uint64_t bytes, std::string_view what);

}  // namespace subdivkit::memory
