#pragma once
// For tests of kernels with an AVX2 twin of their SSE2 lanes: the choice forced for one
// scope, then back to the CPU's.

#include <optional>

namespace subdivkit::test {

/// `Force` is a module's force_avx2(std::optional<bool>) (nullopt: the CPU's choice).
template <void (*Force)(std::optional<bool>)>
struct ScopedAvx2 {
    explicit ScopedAvx2(bool on) { Force(on); }
    ~ScopedAvx2() { Force(std::nullopt); }
    ScopedAvx2(const ScopedAvx2&) = delete;
    ScopedAvx2& operator=(const ScopedAvx2&) = delete;
};

}  // namespace subdivkit::test
