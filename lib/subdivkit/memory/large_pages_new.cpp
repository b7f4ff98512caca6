// Replaces the global operator new of the executable that compiles this file, so that every
// large buffer (OpenMesh's, OpenSubdiv's, CGAL's and ours alike) is 2 MiB-aligned, backed by
// transparent huge pages before its first touch, and kept for reuse when freed. Small requests
// go straight to malloc. Compile it into an executable (the CLI, the benchmarks), never into a
// library: a program has one operator new.
//
// Why (README, Performance): first-touch page faults of fresh 4 KiB pages run at about
// 0.4 GB/s on these virtual machines and dominate the deep levels; glibc's own switch
// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) can only be set before the process starts, and it
// leaves the unaligned head and tail of each block on small pages.
//
// Large blocks are mmap'd at a 2 MiB boundary and listed in a small table (under a mutex; a
// program holds a few dozen at most). A pointer is looked up there only when it is 2 MiB-aligned,
// which malloc's small blocks practically never are. Freed blocks stay mapped, up to
// `kCacheBytes` in all, and are handed out again to a request of at most their size and at
// least half of it: repeated runs then work on memory that is already faulted in ("warm").

#include "subdivkit/memory/huge_pages.h"

#include <array>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>

#include <malloc.h>

#include <sys/mman.h>

namespace {

constexpr std::size_t kHuge = std::size_t{2} << 20;
constexpr std::size_t kCacheBytes = std::size_t{4} << 30;

struct Block {
    void* p = nullptr;
    std::size_t bytes = 0;  // mapped length, a multiple of kHuge
    bool in_use = false;
};

struct Table {
    std::mutex mutex;
    std::array<Block, 256> blocks{};
    std::size_t cached = 0;
};

Table& table() {
    static Table* t = [] {
        // Below our threshold malloc serves everything from its heap, and keeps up to 256 MiB
        // of freed heap instead of returning it (and faulting it in again) at every free.
        mallopt(M_MMAP_THRESHOLD, static_cast<int>(subdivkit::memory::kHugePageThreshold));
        mallopt(M_TRIM_THRESHOLD, 256 << 20);
        return new (std::malloc(sizeof(Table))) Table();  // never destroyed
    }();
    return *t;
}
// Set malloc's thresholds before main runs, not at the first large request.
[[maybe_unused]] const bool table_ready = (table(), true);

void* map_aligned(std::size_t bytes) {
    void* raw = mmap(nullptr, bytes + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                     -1, 0);
    if (raw == MAP_FAILED) return nullptr;
    const auto begin = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (begin + kHuge - 1) & ~(kHuge - 1);
    if (aligned > begin) munmap(raw, aligned - begin);
    const std::uintptr_t end = begin + bytes + kHuge, tail = aligned + bytes;
    if (end > tail) munmap(reinterpret_cast<void*>(tail), end - tail);
    void* p = reinterpret_cast<void*>(aligned);
    subdivkit::memory::advise_huge_pages(p, bytes);
    return p;
}

void* allocate_large(std::size_t request) {
    const std::size_t bytes = (request + kHuge - 1) / kHuge * kHuge;
    Table& t = table();
    std::lock_guard lock(t.mutex);
    Block* best = nullptr;
    for (auto& b : t.blocks)
        if (b.p && !b.in_use && b.bytes >= bytes && b.bytes / 2 <= bytes &&
            (!best || b.bytes < best->bytes))
            best = &b;
    if (best) {
        best->in_use = true;
        t.cached -= best->bytes;
        return best->p;
    }
    Block* slot = nullptr;
    for (auto& b : t.blocks)
        if (!b.p) {
            slot = &b;
            break;
        }
    if (!slot) {  // table full: drop the cache, else fall back to malloc
        for (auto& b : t.blocks)
            if (b.p && !b.in_use) {
                munmap(b.p, b.bytes);
                t.cached -= b.bytes;
                b = Block{};
                if (!slot) slot = &b;
            }
        if (!slot) {
            void* p = std::malloc(request);
            subdivkit::memory::advise_huge_pages(p, request);
            return p;
        }
    }
    void* p = map_aligned(bytes);
    if (!p) {  // out of address space: give the cache back and try once more
        for (auto& b : t.blocks)
            if (b.p && !b.in_use) {
                munmap(b.p, b.bytes);
                b = Block{};
            }
        t.cached = 0;
        p = map_aligned(bytes);
        if (!p) return nullptr;
    }
    *slot = Block{p, bytes, true};
    return p;
}

/// True when `p` was one of ours (and is now released).
bool release_large(void* p) {
    if ((reinterpret_cast<std::uintptr_t>(p) & (kHuge - 1)) != 0) return false;
    Table& t = table();
    std::lock_guard lock(t.mutex);
    for (auto& b : t.blocks)
        if (b.p == p && b.in_use) {
            b.in_use = false;
            t.cached += b.bytes;
            // Keep the cache bounded: unmap the largest idle blocks first.
            while (t.cached > kCacheBytes) {
                Block* largest = nullptr;
                for (auto& c : t.blocks)
                    if (c.p && !c.in_use && (!largest || c.bytes > largest->bytes)) largest = &c;
                munmap(largest->p, largest->bytes);
                t.cached -= largest->bytes;
                *largest = Block{};
            }
            return true;
        }
    return false;
}

void* allocate(std::size_t bytes) {
    void* p = bytes >= subdivkit::memory::kHugePageThreshold ? allocate_large(bytes)
                                                             : std::malloc(bytes == 0 ? 1 : bytes);
    if (p == nullptr) throw std::bad_alloc();
    return p;
}

void* allocate_aligned(std::size_t bytes, std::align_val_t align) {
    const std::size_t a = static_cast<std::size_t>(align);
    if (bytes >= subdivkit::memory::kHugePageThreshold && a <= kHuge) return allocate(bytes);
    void* p = std::aligned_alloc(a, (bytes + a - 1) / a * a);
    if (p == nullptr) throw std::bad_alloc();
    return p;
}

void release(void* p) noexcept {
    if (p != nullptr && !release_large(p)) std::free(p);
}

}  // namespace

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept {
    try {
        return allocate(bytes);
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept {
    try {
        return allocate(bytes);
    } catch (...) {
        return nullptr;
    }
}
void* operator new(std::size_t bytes, std::align_val_t align) {
    return allocate_aligned(bytes, align);
}
void* operator new[](std::size_t bytes, std::align_val_t align) {
    return allocate_aligned(bytes, align);
}
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }
