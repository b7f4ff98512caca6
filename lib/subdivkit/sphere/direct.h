#pragma once

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/shapes/solids.h"

#include <cstdint>
#include <optional>

namespace subdivkit::sphere {

/// What `direct_sphere` builds. Only the midpoint 1→4 scheme has a direct path.
struct DirectOptions {
    shapes::Base base = shapes::Base::tetrahedron;
    int level = 5;                ///< times the 1→4 split is applied
    core::Sphere sphere{};        ///< base vertices are centre + radius·(unit vertex)
    bool normals = true;          ///< analytic (true sphere) normals; none when false
    int threads = 1;              ///< 1 or 2 (more are treated as 2; levels under 2¹⁹
                                  ///< output faces use 1); output is the same
    core::ProgressFn progress{};  ///< optional: "faces made", every level's output faces
};

/// Element counts and bytes of a direct sphere, from the closed-form counts.
struct DirectSize {
    std::uint64_t vertices = 0, faces = 0;
    std::uint64_t output_bytes = 0;  ///< float32 positions (+ normals) and uint32 indices
    std::uint64_t peak_bytes = 0;    ///< output plus working memory, for a budget check
};

/// \throw core::InvalidInput for a negative level.
DirectSize direct_size(const DirectOptions& opts);

/// Deepest level whose output uint32 indices can address (V ≤ 2³² − 1): 15 from the
/// tetrahedron, 14 from the octahedron and the icosahedron.
int max_direct_level(shapes::Base base);

/// The sphere of `subdiv::subdivide(base, Scheme::midpoint, level, SphereProjection(sphere))`
/// followed by `analytic_normals` and `core::to_indexed_buffers`, written straight into
/// glTF-ready float32/uint32 arrays, with no halfedge connectivity.
///
/// Bit-identical to that generic path on a double mesh after float rounding (same rule and
/// projector functions, same order of operations, same vertex and triangle order), and the
/// same for any thread count. New vertex ids come from OpenMesh's edge numbering by index
/// arithmetic (edge e of a level is vertex V + e of the next one), so nothing is hashed.
///
/// Memory: `out`'s vectors are resized to the exact sizes (kept when already that size, so a
/// buffer reused at the same level is not touched twice); besides them it holds the double
/// positions of level − 1 (¼ of the vertices), and the level-by-level face records live in the
/// unused tail of the index array itself. With 2 threads, a copy of half the last level's
/// face records is added (peak ≈ 1.25 × output with normals).
/// \throw core::InvalidInput for a negative level, a level over `max_direct_level`, or a sphere
///        that is not finite with a positive radius.
void direct_sphere(const DirectOptions& opts, core::MeshBuffers& out);

inline core::MeshBuffers direct_sphere(const DirectOptions& opts) {
    core::MeshBuffers out;
    direct_sphere(opts, out);
    return out;
}

namespace detail {

/// The last level's new vertices go four at a time with AVX2 where the CPU has it (chosen at
/// run time), else two at a time with SSE2 (the x86-64 baseline): the same bits either way.
bool cpu_has_avx2();
/// Whether direct_sphere uses AVX2: the CPU's answer unless force_avx2() chose.
bool uses_avx2();
/// For tests and measurements: AVX2 on or off (nullopt: the CPU's choice) from now on, in
/// every thread. \throw core::InvalidInput for AVX2 on a CPU without it.
void force_avx2(std::optional<bool> on);

}  // namespace detail

}  // namespace subdivkit::sphere
