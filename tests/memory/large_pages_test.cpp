// The huge-page operator new (lib/subdivkit/memory/large_pages_new.cpp), linked into this test
// binary as into the CLI.

#include "subdivkit/memory/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {

/// AnonHugePages (kB) of the mapping that holds `p`, from /proc/self/smaps.
long huge_kb_at(const void* p) {
    const auto at = reinterpret_cast<std::uintptr_t>(p);
    std::ifstream in("/proc/self/smaps");
    std::string line;
    bool inside = false;
    while (std::getline(in, line)) {
        unsigned long lo = 0, hi = 0;
        if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2 &&
            line.find(':') > line.find('-')) {
            inside = lo <= at && at < hi;
            continue;
        }
        if (inside && line.rfind("AnonHugePages:", 0) == 0) return std::stol(line.substr(14));
    }
    return -1;
}

}  // namespace

TEST(LargePagesNew, LargeBlocksAreHugePageAligned) {
    auto v = std::make_unique<char[]>(16 << 20);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.get()) % (2 << 20), 0u);
    std::vector<double> w(1 << 20);  // 8 MiB
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w.data()) % (2 << 20), 0u);
}

TEST(LargePagesNew, SmallBlocksComeFromMalloc) {
    std::vector<int> small(100);
    small[99] = 7;
    EXPECT_EQ(small[99], 7);
    EXPECT_NE(reinterpret_cast<std::uintptr_t>(small.data()) % (2 << 20), 0u);
}

TEST(LargePagesNew, FreedBlocksAreReused) {
    void* first = nullptr;
    {
        std::vector<char> a(24 << 20, 1);
        first = a.data();
    }
    std::vector<char> b(20 << 20);  // fits the freed block (at most its size, at least half)
    EXPECT_EQ(static_cast<void*>(b.data()), first);
}

TEST(LargePagesNew, TouchedBlocksAreBackedByHugePages) {
    if (!subdivkit::memory::huge_pages_available()) GTEST_SKIP() << "THP disabled on this kernel";
    auto v = std::make_unique<char[]>(32 << 20);
    std::memset(v.get(), 1, 32 << 20);
    EXPECT_GE(huge_kb_at(v.get()), 16 * 1024) << "at least half of the block on 2 MiB pages";
}
