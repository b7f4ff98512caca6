// The writer's array passes (io/gltf_scan.h, private to io) against the scalar loops they
// replace, bit for bit: every length around the four-lane blocks, signed zeros and NaNs.

#include "subdivkit/io/gltf_scan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using namespace subdivkit;

namespace {

void scalar_bounds(const std::vector<float>& xyz, std::array<float, 3>& lo,
                   std::array<float, 3>& hi) {
    lo = {xyz[0], xyz[1], xyz[2]};
    hi = lo;
    for (std::size_t i = 0; i < xyz.size(); i += 3)
        for (std::size_t k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], xyz[i + k]);
            hi[k] = std::max(hi[k], xyz[i + k]);
        }
}

void expect_same_bounds(const std::vector<float>& xyz, const char* what) {
    std::array<float, 3> lo, hi, want_lo, want_hi;
    io::detail::vec3_bounds(xyz, lo, hi);
    scalar_bounds(xyz, want_lo, want_hi);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(std::bit_cast<std::uint32_t>(lo[k]), std::bit_cast<std::uint32_t>(want_lo[k]))
            << what << ", " << xyz.size() / 3 << " triples, min " << k;
        EXPECT_EQ(std::bit_cast<std::uint32_t>(hi[k]), std::bit_cast<std::uint32_t>(want_hi[k]))
            << what << ", " << xyz.size() / 3 << " triples, max " << k;
    }
}

}  // namespace

TEST(GltfScan, BoundsAreTheScalarFoldsBitForBit) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    for (std::size_t n = 1; n <= 40; ++n) {
        std::vector<float> xyz(3 * n);
        for (auto& x : xyz) x = u(rng);
        expect_same_bounds(xyz, "random");
        // Zeros of both signs, where the lanes' order matters: the first one seen wins.
        for (auto& x : xyz) x = std::abs(x) + 1.0f;
        for (std::size_t i = 0; i < xyz.size(); ++i)
            if (i % 5 == 2) xyz[i] = (i / 5) % 2 ? -0.0f : 0.0f;
        expect_same_bounds(xyz, "zeros");
        for (auto& x : xyz) x = -x;
        expect_same_bounds(xyz, "negated zeros");
        // A NaN first stays; a NaN later is passed over.
        xyz[1] = std::numeric_limits<float>::quiet_NaN();
        expect_same_bounds(xyz, "NaN first");
        xyz[1] = 1.0f;
        xyz.back() = std::numeric_limits<float>::quiet_NaN();
        expect_same_bounds(xyz, "NaN last");
    }
}

TEST(GltfScan, LargestIsTheMaximumOverTheWholeUnsignedRange) {
    EXPECT_EQ(io::detail::largest({}), 0u);
    std::mt19937 rng(3);
    for (std::size_t n = 1; n <= 40; ++n)
        for (const std::uint32_t top : {5u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu}) {
            std::vector<std::uint32_t> v(n);
            for (auto& x : v) x = static_cast<std::uint32_t>(rng()) % 1000;
            v[rng() % n] = top;
            EXPECT_EQ(io::detail::largest(v), *std::max_element(v.begin(), v.end()))
                << n << " values, top " << top;
        }
}

TEST(GltfScan, SquaredLengthsFailAnyTripleOutsideTheInterval) {
    for (std::size_t n = 1; n <= 20; ++n)
        for (std::size_t bad = 0; bad < n; ++bad)
            for (const float x : {1.01f, 0.99f, std::numeric_limits<float>::quiet_NaN(),
                                  std::numeric_limits<float>::infinity()}) {
                std::vector<float> xyz(3 * n, 0.0f);
                for (std::size_t v = 0; v < n; ++v) xyz[3 * v + v % 3] = v % 2 ? -1.0f : 1.0f;
                EXPECT_TRUE(io::detail::all_squared_lengths_within(xyz, 0.999f, 1.001f)) << n;
                xyz[3 * bad + bad % 3] = x;
                EXPECT_FALSE(io::detail::all_squared_lengths_within(xyz, 0.999f, 1.001f))
                    << n << " triples, triple " << bad << " = " << x;
            }
}
