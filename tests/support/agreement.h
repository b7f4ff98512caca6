#pragma once
// What the two sphere paths owe each other (sphere/direct.cpp against subdiv + analytic
// normals): the same index triples and positions bit for bit, and normals no more than
// 1 float ulp apart per component. Both paths project with the same arithmetic; the direct
// path writes the unit direction a new vertex was projected along as its normal, the generic
// path the normal of the projected point. Both round to float within ½ ulp + a few double ulps
// of the exact normal (tests/sphere/projection_accuracy_test), hence at most 1 ulp apart.

#include "subdivkit/core/buffers.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace subdivkit::test {

/// How many representable floats lie between a and b (0 for equal values, ±0 included).
inline std::uint32_t float_ulps(float a, float b) {
    const auto ordered = [](float f) {
        std::int32_t i;
        std::memcpy(&i, &f, sizeof i);
        return i < 0 ? std::int64_t(INT32_MIN) - i : std::int64_t(i);  // −0 and +0 both 0
    };
    const std::int64_t d = ordered(a) - ordered(b);
    return static_cast<std::uint32_t>(d < 0 ? -d : d);
}

struct Agreement {
    bool same_indices = false;
    bool same_positions = false;  // bit for bit
    bool same_normal_count = false;
    std::uint32_t max_normal_ulps = 0;
    std::size_t normals_differing = 0;  // components not bit-identical

    bool ok(std::uint32_t ulps = 1) const {
        return same_indices && same_positions && same_normal_count && max_normal_ulps <= ulps;
    }
};

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    // memcmp must not see the null data() of an empty vector (UBSan: nonnull argument).
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

inline Agreement agreement(const core::MeshBuffers& a, const core::MeshBuffers& b) {
    Agreement g;
    g.same_indices = same_bits(a.indices, b.indices);
    g.same_positions = same_bits(a.positions, b.positions);
    g.same_normal_count = a.normals.size() == b.normals.size();
    if (!g.same_normal_count) return g;
    for (std::size_t i = 0; i < a.normals.size(); ++i) {
        const std::uint32_t u = float_ulps(a.normals[i], b.normals[i]);
        g.max_normal_ulps = std::max(g.max_normal_ulps, u);
        g.normals_differing += std::memcmp(&a.normals[i], &b.normals[i], sizeof(float)) != 0;
    }
    return g;
}

}  // namespace subdivkit::test
