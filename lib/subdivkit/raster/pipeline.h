#pragma once
// Private to the raster module: what the stages of draw() hand each other. One file a stage:
//   render.cpp     draw(): per-draw choices and the vertex stage, then the stages below; render()
//   clip.cpp       facing, outcodes, Sutherland–Hodgman against near/far and the guard band,
//                  and the near/far clip of a wireframe segment
//   setup.cpp      culling, clipping, perspective divide, viewport, snapping, binning
//   fill.cpp       the tiles across threads: edge functions, depth test, interpolation, shading
//                  (Phong: the tile's visible samples after its last triangle, shade.cpp)
//   shade.cpp      Phong and Blinn-Phong of a batch of samples in SSE2 or AVX2 (shade_lanes.inc)
//   wireframe.cpp  the depth-tested wireframe overlay
//   resolve.cpp    the SSAA box filter to 8 bits, of a framebuffer or of one tile
// Spaces are named in the variables: p_object, p_world, p_clip, p_ndc, p_screen (samples,
// y down, row 0 at the top) and the fixed-point screen position (1/256 sample).

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/cpu.h"
#include "subdivkit/lighting/lighting.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

// Everything between the two compiled for AVX2 (without FMA, so no contraction changes a bit),
// for functions called only where the CPU has it (simd_level()).
#if defined(__clang__)
#define SUBDIVKIT_TARGET_AVX2_BEGIN \
    _Pragma("clang attribute push(__attribute__((target(\"avx2\"))), apply_to = function)")
#define SUBDIVKIT_TARGET_AVX2_END _Pragma("clang attribute pop")
#else
#define SUBDIVKIT_TARGET_AVX2_BEGIN _Pragma("GCC push_options") _Pragma("GCC target(\"avx2\")")
#define SUBDIVKIT_TARGET_AVX2_END _Pragma("GCC pop_options")
#endif

namespace subdivkit::raster::detail {

using glm::dvec3;
using glm::dvec4;
using lighting::LightingProgram;  // the shared local light model (lib/subdivkit/lighting)

constexpr int subpixel_bits = 8;
constexpr std::int64_t subpixel = std::int64_t{1} << subpixel_bits;  // fixed-point units per sample
constexpr std::int64_t half_subpixel = subpixel / 2;                 // the sample centre

enum class Mode { flat, gouraud, phong };

/// The shading choices made once per draw.
struct DrawContext {
    Mode mode = Mode::phong;
    bool perspective = true;
    bool local_viewer = true;
    dvec3 eye{0.0};
    dvec3 v_infinite{0.0};
    /// Phong and Blinn-Phong: shade each tile's visible samples after its last triangle, in
    /// SIMD (shade.cpp), instead of every fragment as it passes the depth test. Needs the
    /// specialised lighting program (LightingOptions::skip_inactive_terms); the image is the same.
    bool deferred = false;
    /// Gouraud: light the vertices in SIMD (shade_vertices) rather than by
    /// LightingProgram::shade, the powers within a few ulp; with the specialised lighting
    /// program only (LightingOptions::skip_inactive_terms), like `deferred`.
    bool simd_vertex_lighting = false;
};

inline dvec3 safe_normalize(const dvec3& v) {
    const double len = glm::length(v);
    return len > 0.0 ? v / len : dvec3(0.0);
}

/// The unit vector towards the viewer from world point `p`.
inline dvec3 viewer(const DrawContext& ctx, const dvec3& p) {
    return ctx.local_viewer ? safe_normalize(ctx.eye - p) : ctx.v_infinite;
}

/// A vertex projected and snapped: fixed-point screen position (1/256 sample), window depth
/// and 1/w.
struct ScreenVertex {
    std::int64_t x = 0, y = 0;
    double z = 0, inv_w = 0;
};

/// std::llround(v) (half away from zero), inline where |v| < 2^52, without a branch on the
/// fraction: whether it is at least one half is a coin toss for screen coordinates, and as a
/// branch it was mispredicted about every other corner (the 4M-triangle sphere's set-up 36 %
/// slower than with the std::llround call it replaced, in fewer instructions).
inline std::int64_t round_to_integer(double v) {
    if (!(std::fabs(v) < 0x1p52)) return std::llround(v);
    const auto i = static_cast<std::int64_t>(v);     // towards zero
    const double rest = v - static_cast<double>(i);  // exact
    return i + static_cast<std::int64_t>(rest >= 0.5) - static_cast<std::int64_t>(rest <= -0.5);
}

/// The viewport transform: NDC to screen samples (y down) and window depth in [0, 1].
inline dvec3 ndc_to_screen(const dvec3& p_ndc, int width, int height) {
    return {(p_ndc.x * 0.5 + 0.5) * width, (0.5 - p_ndc.y * 0.5) * height, p_ndc.z * 0.5 + 0.5};
}

/// The perspective divide, the viewport and the snap of one corner inside the guard band.
inline ScreenVertex project(const dvec4& p_clip, int width, int height) {
    const double inv_w = 1.0 / p_clip.w;
    const dvec3 p_screen = ndc_to_screen(dvec3(p_clip) * inv_w, width, height);
    return {round_to_integer(p_screen.x * static_cast<double>(subpixel)),
            round_to_integer(p_screen.y * static_cast<double>(subpixel)), p_screen.z, inv_w};
}

/// An allocator whose resize() leaves new elements default-initialised (for the trivial types
/// here: not written), for the vertex stage's per-vertex arrays, which it writes in full (or,
/// colours, wherever set-up reads them) right after: zeroing 100–200 MB a frame first for the
/// 4M-triangle sphere was 2–3 % of its frame.
template <class T>
struct NoInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = NoInitAllocator<U>;
    };
    NoInitAllocator() = default;
    template <class U>
    NoInitAllocator(const NoInitAllocator<U>&) noexcept {}
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        if constexpr (sizeof...(Args) == 0) ::new (static_cast<void*>(p)) U;
        else ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};
template <class T>
using VertexArray = std::vector<T, NoInitAllocator<T>>;

/// A vertex's snapped screen position (project()'s x and y), 32 bits inside the guard band,
/// and its outcodes, outcode(p_clip, 1) and outcode(p_clip, guard): what facing, culling and
/// rejection read of each corner of every face, one gather instead of three.
struct SnappedXY {
    std::int32_t x, y;
    std::uint8_t outcode_view, outcode_guard;
};

/// Twice the signed area of snapped corners (fixed point squared): in y-down screen space a
/// front face (counter-clockwise in NDC) has area < 0.
template <class C>
inline std::int64_t snapped_area(const std::array<C, 3>& x, const std::array<C, 3>& y) {
    return (std::int64_t{x[1]} - x[0]) * (std::int64_t{y[2]} - y[0]) -
           (std::int64_t{y[1]} - y[0]) * (std::int64_t{x[2]} - x[0]);
}

/// The vertex stage's output, one entry per mesh vertex (colours: Gouraud only), with each
/// vertex's outcodes and, inside the guard band, its snapped screen position, computed once
/// rather than once per triangle: a face whose corners all have one is classified by the sign
/// of its snapped area (classify_face), 36 bytes read instead of 96 (outcodes included). (Keeping the whole
/// ScreenVertex, depth and 1/w too, was measured slower: more memory written than arithmetic
/// saved; set-up projects the corners of the few faces that cover a sample again.)
struct Vertices {
    VertexArray<dvec3> p_world, n_world;
    VertexArray<dvec4> p_clip;
    VertexArray<SnappedXY> screen_xy;  // x, y where outcode_guard is 0
    /// classify_face may take the facing from the snapped area: not under the wireframe
    /// overlay, which draws the edges of every face that facing keeps, slivers included.
    bool facing_by_area = true;
    /// p_world and n_world hold every vertex's; false under Gouraud lit from the light model,
    /// where only the lighting needs them (it computes them again) and both are empty.
    bool world_kept = true;
    VertexArray<dvec3> color_front, color_back;  // lit: where a face set-up draws needs them
    bool colors_given = false;  // RenderOptions::vertex_colors: both arrays hold them
    /// Gouraud, lit from the light model: each face's facing and trivial rejection as the
    /// vertex stage found them when choosing the vertices to light (set-up reads them instead
    /// of testing again); empty otherwise.
    std::vector<std::uint8_t> face_class;
};

// ---- clip.cpp ---------------------------------------------------------------------------------

/// A vertex between the vertex stage and the screen: clipping interpolates all of it linearly.
struct ClipVertex {
    dvec4 p_clip;
    dvec3 p_world;
    dvec3 n_world;
    dvec3 color;  // Gouraud colour
};

/// Bit i set: outside plane i (near, far, then the guard band in x and y; guard = 1 gives the
/// view frustum itself), each plane's distance as clip.cpp's plane_distance computes it.
inline unsigned outcode(const dvec4& p, double guard) {
    const double gw = guard * p.w;
    return static_cast<unsigned>(p.w + p.z < 0.0) | (static_cast<unsigned>(p.w - p.z < 0.0) << 1) |
           (static_cast<unsigned>(gw + p.x < 0.0) << 2) |
           (static_cast<unsigned>(gw - p.x < 0.0) << 3) |
           (static_cast<unsigned>(gw + p.y < 0.0) << 4) |
           (static_cast<unsigned>(gw - p.y < 0.0) << 5);
}

/// det[x y w] of the three corners: its sign is the sign of the window-space area of the
/// (clipped) triangle, counter-clockwise positive, even for corners behind the eye.
inline double facing_determinant(const dvec4& c0, const dvec4& c1, const dvec4& c2) {
    return glm::dot(dvec3(c0.x, c0.y, c0.w),
                    glm::cross(dvec3(c1.x, c1.y, c1.w), dvec3(c2.x, c2.y, c2.w)));
}

/// What facing and the view volume decide for a face before it is projected.
enum FaceClass : std::uint8_t { face_rejected = 0, face_culled = 1, face_front = 2, face_back = 3 };

/// Facing, culling and trivial rejection against the view volume of the face with corners
/// `idx`. Facing: inside the guard band the sign of the snapped area, which set-up's snap
/// requires anyway (a face whose area and det[x y w] disagree is a sliver that covers no
/// sample: set-up rejects it, after testing the det of the few faces that cover one); else, and
/// under the wireframe overlay (Vertices::facing_by_area), the sign of det[x y w].
inline FaceClass classify_face(const Vertices& v, const std::uint32_t* idx, bool draw_front,
                               bool draw_back) {
    const SnappedXY &a = v.screen_xy[idx[0]], &b = v.screen_xy[idx[1]], &c = v.screen_xy[idx[2]];
    bool is_back;
    if (v.facing_by_area && (a.outcode_guard | b.outcode_guard | c.outcode_guard) == 0) {
        const std::int64_t area = snapped_area(std::array{a.x, b.x, c.x},
                                               std::array{a.y, b.y, c.y});
        if (area == 0) return face_rejected;
        is_back = area > 0;
    } else {
        const double det = facing_determinant(v.p_clip[idx[0]], v.p_clip[idx[1]], v.p_clip[idx[2]]);
        if (det == 0.0) return face_rejected;
        is_back = det < 0.0;
    }
    if (is_back ? !draw_back : !draw_front) return face_culled;
    if (a.outcode_view & b.outcode_view & c.outcode_view) return face_rejected;
    return is_back ? face_back : face_front;
}

/// A small polygon for Sutherland–Hodgman: a triangle clipped by six planes has at most nine
/// vertices.
struct Polygon {
    std::array<ClipVertex, 12> v;
    int n = 0;
};

/// Clips `poly` against the planes whose bits are set in `planes`.
void clip_polygon(Polygon& poly, unsigned planes, double guard);

/// Clips segment a–b against the near and far planes; false when nothing of it is left.
bool clip_segment_near_far(dvec4& a, dvec4& b);

// ---- setup.cpp --------------------------------------------------------------------------------

/// A triangle ready for the tiles: snapped corners ordered so that `area` > 0, depth and 1/w;
/// the attributes its shading mode reads are in the chunk's array of that mode, at the same
/// index (SetupChunk). 96 bytes: the fixed-point corners fit 32 bits inside the guard band.
struct ScreenTriangle {
    std::array<std::int32_t, 3> x, y;    // fixed point, 1/256 sample
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // samples covered by the bounding box, inclusive
    std::int64_t area = 0;               // twice the signed area, fixed point squared, > 0
    std::array<double, 3> z;             // window depth in [0, 1]
    std::array<double, 3> inv_w;
};

/// Phong's attributes of a screen triangle: its lighting program, world points and normals.
struct PhongCorners {
    const LightingProgram* program = nullptr;
    std::array<dvec3, 3> p_world, n_world;
};

/// A sample of a small triangle, interpolated in set-up (the fill only tests its depth): a
/// triangle whose box holds at most `max_point_box` samples is handed to the tiles as the
/// samples it covers instead (most of a dense mesh's), with the very arithmetic of the fill.
/// `color`: flat and Gouraud; deferred Phong's inputs in the chunk's `point_phong`.
struct SamplePoint {
    std::int32_t x = 0, y = 0;
    float depth = 0;
    glm::vec3 color{0.0f};
};
constexpr int max_point_box = 9;
/// For tests and measurements: set up boxes of at most `samples` samples as sample points from
/// now on (0: none, every triangle a screen triangle; nullopt: max_point_box), in every thread.
void force_point_box(std::optional<int> samples);

/// Deferred Phong's inputs at one sample point: the program, the world point and the
/// interpolated (not normalised) normal, as the fill leaves them in its pending samples.
struct PhongSample {
    const LightingProgram* program = nullptr;
    std::array<double, 6> pn{};  // px, py, pz, nx, ny, nz
};

/// The weights of corner k at a sample, l_k = e_k / area (e_k: edge k's function there), and
/// what the fill interpolates with them; shared by the fill and the small-triangle path, so
/// both give the same bits.
struct SampleWeights {
    double l0, l1, l2;
    SampleWeights(const std::array<std::int64_t, 3>& e, double inv_area)
        : l0(static_cast<double>(e[0]) * inv_area), l1(static_cast<double>(e[1]) * inv_area),
          l2(static_cast<double>(e[2]) * inv_area) {}
    float depth(const ScreenTriangle& t) const {
        return static_cast<float>(l0 * t.z[0] + l1 * t.z[1] + l2 * t.z[2]);
    }
    /// The attribute weights: perspective-correct (by 1/w, renormalised) or the screen ones.
    template <bool Perspective>
    std::array<double, 3> attribute(const ScreenTriangle& t) const {
        double b0 = l0, b1 = l1, b2 = l2;
        if constexpr (Perspective) {
            b0 *= t.inv_w[0];
            b1 *= t.inv_w[1];
            b2 *= t.inv_w[2];
            const double s = 1.0 / (b0 + b1 + b2);
            b0 *= s;
            b1 *= s;
            b2 *= s;
        }
        return {b0, b1, b2};
    }
};

/// The Gouraud colour at attribute weights `b`.
inline glm::vec3 gouraud_color(const std::array<dvec3, 3>& c, const std::array<double, 3>& b) {
    return glm::vec3(b[0] * c[0] + b[1] * c[1] + b[2] * c[2]);
}

/// Deferred Phong's world point and normal at attribute weights `b` (px, py, pz, nx, ny, nz).
inline std::array<double, 6> phong_inputs(const PhongCorners& a, const std::array<double, 3>& b) {
    std::array<double, 6> out;
    for (int k = 0; k < 3; ++k) {
        out[k] = (b[0] * a.p_world[0][k] + b[1] * a.p_world[1][k]) + b[2] * a.p_world[2][k];
        out[3 + k] = (b[0] * a.n_world[0][k] + b[1] * a.n_world[1][k]) + b[2] * a.n_world[2][k];
    }
    return out;
}

/// Edge k of a triangle with corners (x, y) ordered so that its area is positive (fixed point):
/// from corner k+1 to corner k+2, its function the weight of corner k,
/// E(p) = dx·(p.y − a.y) − dy·(p.x − a.x), positive inside, here at sample position (sx, sy),
/// with its steps per sample and the top-left rule's bias: a sample on the edge belongs to the
/// triangle only when the edge is a top or a left edge (E + bias ≥ 0 inside).
struct EdgeFunction {
    std::int64_t value, step_x, step_y, bias;
    template <class C>
    EdgeFunction(const std::array<C, 3>& x, const std::array<C, 3>& y, int k, std::int64_t sx,
                 std::int64_t sy) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        const std::int64_t dx = std::int64_t{x[b]} - x[a], dy = std::int64_t{y[b]} - y[a];
        step_x = -dy * subpixel;
        step_y = dx * subpixel;
        value = dx * (sy - y[a]) - dy * (sx - x[a]);
        // With area > 0 in y-down screen space the corners run clockwise on screen: a top
        // edge runs left to right (dy = 0, dx > 0), a left edge runs upwards (dy < 0).
        const bool top_left = dy < 0 || (dy == 0 && dx > 0);
        bias = top_left ? 0 : -1;
    }
};

/// The sample grid cut into tiles of `tile_size` samples, row-major.
struct TileGrid {
    int width = 0, height = 0, tile_size = 64;
    int tiles_x = 0, tiles_y = 0;
    TileGrid(int w, int h, int size)
        : width(w), height(h), tile_size(size), tiles_x((w + size - 1) / size),
          tiles_y((h + size - 1) / size) {}
    int count() const { return tiles_x * tiles_y; }
    /// The guard band (in units of w): keeps fixed-point coordinates below 2^28, so edge
    /// products fit in 63 bits.
    double guard() const {
        return std::clamp(std::ldexp(1.0, 21) / std::max(width, height) - 1.0, 1.0, 16.0);
    }
};

/// A triangle's corners projected and snapped, ordered so that `area` > 0, and the samples
/// of its bounding box: all that decides whether it is drawn at all.
struct Snapped {
    std::array<std::int64_t, 3> x, y;
    std::array<double, 3> z, inv_w;
    std::int64_t area = 0;
    bool swapped = false;  // corners 1 and 2 exchanged
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// Orders snapped corners (x, y) so that the area is positive and finds the samples of their
/// box (depth and 1/w: set_depths); false for slivers and triangles that cover no sample.
/// Without a branch on the outcome, which for a dense mesh is a coin toss (the vertex stage's
/// marking pass and set-up both ask it of every front face): floor and ceiling division by
/// `subpixel` as arithmetic shifts (exact), the one-sample test always evaluated.
template <class C>
inline bool snap_corners(const std::array<C, 3>& x, const std::array<C, 3>& y, bool is_back,
                         const TileGrid& grid, Snapped& t) {
    static_assert(subpixel == std::int64_t{1} << subpixel_bits);
    const std::int64_t area = snapped_area(x, y);
    // In y-down screen space a front face (counter-clockwise in NDC) has area < 0. A sliver
    // whose snapped corners flipped its orientation covers no sample its neighbours do not.
    const bool facing = (area != 0) & ((area < 0) != is_back);
    t.swapped = area < 0;  // corners 1 and 2 exchanged, so that the edge functions are positive
    t.area = t.swapped ? -area : area;
    t.x = {x[0], t.swapped ? x[2] : x[1], t.swapped ? x[1] : x[2]};
    t.y = {y[0], t.swapped ? y[2] : y[1], t.swapped ? y[1] : y[2]};
    const std::int64_t min_x = std::min({t.x[0], t.x[1], t.x[2]}),
                       max_x = std::max({t.x[0], t.x[1], t.x[2]});
    const std::int64_t min_y = std::min({t.y[0], t.y[1], t.y[2]}),
                       max_y = std::max({t.y[0], t.y[1], t.y[2]});
    // ceil((v − ½ sample) / subpixel) and floor(…): −((½ − v) >> bits) and (v − ½) >> bits.
    t.x0 = static_cast<int>(std::max<std::int64_t>(-((half_subpixel - min_x) >> subpixel_bits), 0));
    t.x1 = static_cast<int>(std::min<std::int64_t>((max_x - half_subpixel) >> subpixel_bits,
                                                   grid.width - 1));
    t.y0 = static_cast<int>(std::max<std::int64_t>(-((half_subpixel - min_y) >> subpixel_bits), 0));
    t.y1 = static_cast<int>(std::min<std::int64_t>((max_y - half_subpixel) >> subpixel_bits,
                                                   grid.height - 1));
    const bool box = (t.x0 <= t.x1) & (t.y0 <= t.y1);
    // A box of one sample (most triangles of a dense mesh): the fill's own test of that sample.
    const bool one_sample = (t.x0 == t.x1) & (t.y0 == t.y1);
    const std::int64_t sx = std::int64_t{t.x0} * subpixel + half_subpixel;
    const std::int64_t sy = std::int64_t{t.y0} * subpixel + half_subpixel;
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
        const EdgeFunction e(t.x, t.y, k, sx, sy);
        inside &= e.value + e.bias >= 0;
    }
    return facing & box & (!one_sample | inside);
}

/// The set-up of one consecutive run of the mesh's faces: screen triangles with their mode's
/// attributes at the same index (flat: `flat_color`, Gouraud: `color`, Phong: `phong`), and
/// the sample points of the small ones (deferred Phong: `point_phong` at the same index).
struct SetupChunk {
    std::vector<ScreenTriangle> screen;
    std::vector<glm::vec3> flat_color;
    std::vector<std::array<dvec3, 3>> color;
    std::vector<PhongCorners> phong;
    std::vector<SamplePoint> points;
    std::vector<PhongSample> point_phong;
    /// Per tile, in mesh order: an index into `screen`, or with `point_bit` set into `points`.
    std::vector<std::vector<std::uint32_t>> bins;
    std::vector<std::uint32_t> drawn_faces;  // wireframe: faces that survived culling
    static constexpr std::uint32_t point_bit = 0x80000000u;
};

/// What setup hands the fill stage (and the wireframe): the faces cut into consecutive chunks,
/// one a thread, so a tile's triangles in mesh order are its bins of chunk 0, 1, … in turn.
/// Every triangle's set-up is the same whatever chunk it falls in: the image does not depend on
/// the number of chunks.
struct SetupResult {
    std::vector<SetupChunk> chunks;
    bool empty() const;                              // no screen triangle at all
    std::vector<std::uint32_t> drawn_faces() const;  // all chunks', in mesh order
};

/// project()'s x and y of `count` clip-space points into `out` (x and y only), two at a time in SSE2 with
/// project()'s operations in its order (the same bits), for the points inside the guard band
/// (elsewhere anything: |x| or |y| of 2^31 and more, a w of 0, do not trap and are not read).
void snap_positions(const dvec4* p_clip, std::size_t count, int width, int height, SnappedXY* out);

/// Culls, clips and projects every face, snaps the corners and bins the screen triangles, the
/// faces in chunks across `threads` (stats: triangles, culled, rejected, clipped, rasterized).
SetupResult setup_triangles(const core::MeshBuffers& mesh, const Vertices& vertices,
                            const scene::Scene& scene, const DrawContext& ctx,
                            const LightingProgram& front, const LightingProgram& back,
                            const TileGrid& grid, int threads, RenderStats& stats);

// ---- fill.cpp ---------------------------------------------------------------------------------

/// Where the fill stage writes. draw(): into `fb`, which keeps the samples. render() without
/// the wireframe overlay (`fb` null): tile by tile, each tile's samples cleared to `background`
/// in a scratch tile of the filling thread, filled, then resolved by `factor` straight into
/// `image` (the grid's tile size a multiple of `factor`), so the image needs no framebuffer
/// and no full-image pass.
struct FillOutput {
    Framebuffer* fb = nullptr;
    Image* image = nullptr;
    int factor = 1;
    glm::vec3 background{0.0f};
};

/// One draw's share of a fill: its set-up triangles and its shading choices.
struct FillPass {
    const SetupResult* setup;
    const DrawContext* ctx;
};

/// For tests and measurements: fill every triangle with the scalar walk (true) or, where the
/// CPU has AVX2 (simd_level()) and the mode has one, the lane walk (false, the default), in
/// every thread; the image is the same.
void force_scalar_fill(bool scalar);

/// Fills every tile with the passes in order (each pass's triangles in mesh order; deferred
/// Phong shaded at the end of each pass), tiles across `threads`; returns the fragments.
/// Advances `progress` (when set) by one per tile filled.
std::uint64_t fill_tiles(std::span<const FillPass> passes, const TileGrid& grid, int threads,
                         const FillOutput& out, core::ProgressStage* progress = nullptr);

// ---- resolve.cpp ------------------------------------------------------------------------------

/// Box-filters `factor` × `factor` blocks of samples (from `color`, `stride` samples a row) into
/// `width` × `height` 8-bit RGB pixels (from `rgb`, `rgb_stride` bytes a row): the average of the
/// clamped colours, converted by to_8bit. resolve() is this over the whole framebuffer.
void resolve_block(const glm::vec3* color, std::size_t stride, int factor, int width, int height,
                   std::uint8_t* rgb, std::size_t rgb_stride);

// ---- shade.cpp --------------------------------------------------------------------------------

/// Deferred Phong's inputs, one entry a sample of a tile: the interpolated world point and the
/// interpolated (not yet normalised) normal, a plane a coordinate.
struct PhongInputs {
    const double *px, *py, *pz, *nx, *ny, *nz;
};

/// The instruction set of the SIMD kernels: SSE2 (2 lanes of double) or AVX2 (4 lanes), the
/// same bits either way.
enum class Simd { sse2 = 0, avx2 = 1 };
using core::cpu_has_avx2;
/// AVX2 when the CPU has it, unless force_simd() chose.
Simd simd_level();
/// For tests and measurements: use `level` (nullopt: the CPU's best) from now on, in every
/// thread. \throw core::InvalidInput for AVX2 on a CPU without it.
void force_simd(std::optional<Simd> level);

/// out[i] = program.shade(p, safe_normalize(n), viewer(ctx, p)) at the samples sample[0..count)
/// of `in`, in SIMD (simd_level()); bit for bit the scalar evaluation except the powers, which
/// are whole_pow's or vector_pow's (shade_lanes.inc) instead of std::pow's.
void shade_phong(const LightingProgram& program, const DrawContext& ctx, std::size_t count,
                 const std::uint32_t* sample, const PhongInputs& in, glm::vec3* out);

/// Gouraud's vertex lighting in SIMD (simd_level()): out[j] = program.shade(p_world[j], ±n_world[j]
/// (− where `negate`: the back side), viewer(ctx, p_world[j])) for j = vertex[0..count), the
/// normals taken as given (unit); bit for bit the scalar evaluation except the powers, as
/// shade_phong.
void shade_vertices(const LightingProgram& program, const DrawContext& ctx, std::size_t count,
                    const std::uint32_t* vertex, const dvec3* p_world, const dvec3* n_world,
                    bool negate, dvec3* out);

/// out[i] = x[i]^y for x[i] > 0 by the kernels' vector_pow (for tests).
void simd_pow(const double* x, double y, std::size_t count, double* out);
/// out[i] = x[i]^y for x[i] > 0 by the kernels' power: whole exponents in [1, 64] by binary
/// powering (whole_pow), others by vector_pow (for tests).
void simd_power(const double* x, double y, std::size_t count, double* out);

// ---- wireframe.cpp ----------------------------------------------------------------------------

/// The edges of `faces`, depth-tested against what `fb` holds.
void draw_wireframe(const core::MeshBuffers& mesh, std::span<const dvec4> p_clip,
                    const std::vector<std::uint32_t>& faces, const scene::Scene& scene,
                    Framebuffer& fb);

}  // namespace subdivkit::raster::detail
