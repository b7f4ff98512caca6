#pragma once

#include <cstddef>

namespace subdivkit::memory {

/// Bytes from which a buffer is worth backing with transparent huge pages (two 2 MiB pages).
inline constexpr std::size_t kHugePageThreshold = std::size_t{4} << 20;

/// Asks the kernel to back the 2 MiB-aligned interior of [p, p + bytes) with transparent huge
/// pages (madvise MADV_HUGEPAGE) before the memory is first touched.
///
/// On these virtual machines a first touch of fresh 4 KiB pages runs at about 0.4 GB/s; a huge
/// page is faulted once per 2 MiB and makes fresh memory about ten times cheaper (measured in
/// the README's Performance section). Does nothing for buffers under `kHugePageThreshold`, on
/// kernels without THP, or where THP is disabled; never fails (it is only advice).
void advise_huge_pages(void* p, std::size_t bytes) noexcept;

/// True when the kernel honours MADV_HUGEPAGE (THP mode "always" or "madvise").
bool huge_pages_available() noexcept;

}  // namespace subdivkit::memory
