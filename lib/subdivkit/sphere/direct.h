#pragma once

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/shapes/solids.h"

#include <cstdint>
#include <memory>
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
/// positions of level − 1 (¼ of the vertices) and its edges' endpoints (8 bytes an edge), and
/// the level-by-level face records live in the unused tail of the index array itself. With 2
/// threads, a copy of half the last level's face records is added (peak ≈ 1.25 × output with
/// normals on one thread, 1.375 on two). It is DirectLastLevel's producer, run with one range
/// of vertices (two on two threads) and the triangles in place over the records.
/// \throw core::InvalidInput for a negative level, a level over `max_direct_level`, or a sphere
///        that is not finite with a positive radius.
void direct_sphere(const DirectOptions& opts, core::MeshBuffers& out);

inline core::MeshBuffers direct_sphere(const DirectOptions& opts) {
    core::MeshBuffers out;
    direct_sphere(opts, out);
    return out;
}

/// The last level of a direct sphere as a producer of output ranges, for writers that do not
/// hold the whole output (io::write_gltf of an io::MeshSource streams the file chunk by
/// chunk). The constructor runs every level before the last; then `vertices` and `triangles`
/// fill any range of the output, in any order and from several threads at once, each value
/// bit for bit what direct_sphere(opts) puts there (direct_sphere itself is this producer with
/// one range each, filled in place).
///
/// Memory: the double points of level − 1, its face records (six uint32 a face) and its edges'
/// endpoints (two uint32 an edge): at level 10 from the tetrahedron 50 MB against the output's
/// 100.7 MB.
/// \throw core::InvalidInput as direct_sphere does.
class DirectLastLevel {
public:
    explicit DirectLastLevel(const DirectOptions& opts);
    ~DirectLastLevel();
    DirectLastLevel(const DirectLastLevel&) = delete;
    DirectLastLevel& operator=(const DirectLastLevel&) = delete;

    std::uint64_t vertex_count() const;
    std::uint64_t triangle_count() const;
    bool has_normals() const;
    /// Triangle ranges begin and end on multiples of this: the four children of one face of
    /// the level before (every base has a multiple of four faces).
    static constexpr std::uint64_t triangle_step = 4;

    /// Positions (and normals, when `normals` is not null and the options ask for them) of
    /// vertices [begin, end): 3·(end − begin) floats at each pointer.
    /// \throw core::InvalidInput for a vertex that is not finite (as direct_sphere).
    void vertices(std::uint64_t begin, std::uint64_t end, float* positions, float* normals) const;
    /// The index triples of triangles [begin, end), both multiples of triangle_step:
    /// 3·(end − begin) uint32 at `indices`. Reports them to the options' progress.
    void triangles(std::uint64_t begin, std::uint64_t end, std::uint32_t* indices) const;

    struct State;

private:
    std::unique_ptr<State> s_;
};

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
