#pragma once
// Private to the io module: the writer's passes over whole arrays (bounds, largest index, unit
// normals), each one branch-free pass that SSE2 (x86-64's baseline) does four lanes at a time.
// At level 10 of the direct sphere they read 100 MB, as much as the file the writer then
// writes, so they are kept as cheap as the reads themselves.

#include <array>
#include <cstdint>
#include <span>

namespace subdivkit::io::detail {

/// The largest value; 0 for none.
std::uint32_t largest(std::span<const std::uint32_t> values);

/// Component-wise minimum and maximum of xyz triples (`xyz` holds at least one), bit for bit
/// what std::min / std::max folded over the triples in order give (a NaN in the first triple
/// stays, later ones are passed over; of 0 and −0, the first seen).
void vec3_bounds(std::span<const float> xyz, std::array<float, 3>& lo, std::array<float, 3>& hi);

/// True when every triple of `xyz` has a squared length within [lo, hi] in float arithmetic,
/// (x² + y²) + z²; NaN fails. The caller widens or narrows the interval by float rounding.
bool all_squared_lengths_within(std::span<const float> xyz, float lo, float hi);

}  // namespace subdivkit::io::detail
