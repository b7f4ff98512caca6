// Triangle setup: facing from the homogeneous determinant, culling, trivial rejection,
// clipping against the near and far planes and a guard band in x and y (clip.cpp), the
// perspective divide, the viewport, snapping to 1/256 sample and binning into tiles.
// Based on: Olano & Greer, "Triangle Scan Conversion using 2D Homogeneous Coordinates"
// (Graphics Hardware 1997) for facing before the divide; the OpenGL 4.6 specification §14.6.

#include "subdivkit/raster/pipeline.h"

#include "subdivkit/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <immintrin.h>

namespace subdivkit::raster::detail {

namespace {

std::atomic<int> point_box_samples{max_point_box};

/// project()'s depth and 1/w of a corner (x and y not computed: the vertex stage snapped them).
ScreenVertex depth_only(const dvec4& p_clip) {
    const double inv_w = 1.0 / p_clip.w;
    return {0, 0, p_clip.z * inv_w * 0.5 + 0.5, inv_w};
}

/// The depth and 1/w of projected corners `c` into `t`, in its corner order.
void set_depths(const std::array<ScreenVertex, 3>& c, Snapped& t) {
    for (int k = 0; k < 3; ++k) {
        const int from = t.swapped && k > 0 ? 3 - k : k;
        t.z[k] = c[from].z;
        t.inv_w[k] = c[from].inv_w;
    }
}

/// snap_corners and set_depths of projected corners `c`.
bool snap(const std::array<ScreenVertex, 3>& c, bool is_back, const TileGrid& grid, Snapped& t) {
    if (!snap_corners(std::array{c[0].x, c[1].x, c[2].x}, std::array{c[0].y, c[1].y, c[2].y},
                      is_back, grid, t))
        return false;
    set_depths(c, t);
    return true;
}

/// The samples a small triangle `t` covers, interpolated as the fill would (SampleWeights),
/// each binned to its tile as a sample point.
void emit_points(const ScreenTriangle& t, const DrawContext& ctx, const glm::vec3& flat_color,
                 const std::array<dvec3, 3>& color, const PhongCorners& phong, const TileGrid& grid,
                 SetupChunk& out) {
    const double inv_area = 1.0 / static_cast<double>(t.area);
    // The edge functions at the box's first sample, then stepped a sample at a time (exact
    // integers: the values EdgeFunction gives at each sample).
    const std::int64_t sx0 = std::int64_t{t.x0} * subpixel + half_subpixel;
    const std::int64_t sy0 = std::int64_t{t.y0} * subpixel + half_subpixel;
    const std::array<EdgeFunction, 3> f{EdgeFunction(t.x, t.y, 0, sx0, sy0),
                                        EdgeFunction(t.x, t.y, 1, sx0, sy0),
                                        EdgeFunction(t.x, t.y, 2, sx0, sy0)};
    std::array<std::int64_t, 3> row{f[0].value, f[1].value, f[2].value};
    for (int y = t.y0; y <= t.y1; ++y) {
        std::array<std::int64_t, 3> e = row;
        for (int x = t.x0; x <= t.x1; ++x) {
            const bool inside = (e[0] + f[0].bias >= 0) & (e[1] + f[1].bias >= 0) &
                                (e[2] + f[2].bias >= 0);
            if (inside) {
                const SampleWeights w(e, inv_area);
                SamplePoint point{.x = x, .y = y, .depth = w.depth(t), .color = flat_color};
                if (ctx.mode == Mode::gouraud)
                    point.color = gouraud_color(color, ctx.perspective ? w.attribute<true>(t)
                                                                       : w.attribute<false>(t));
                else if (ctx.mode == Mode::phong)
                    out.point_phong.push_back({phong.program,
                                               phong_inputs(phong, ctx.perspective
                                                                       ? w.attribute<true>(t)
                                                                       : w.attribute<false>(t))});
                const auto index = static_cast<std::uint32_t>(out.points.size());
                out.points.push_back(point);
                out.bins[static_cast<std::size_t>(y / grid.tile_size) * grid.tiles_x +
                         x / grid.tile_size]
                    .push_back(index | SetupChunk::point_bit);
            }
            for (int k = 0; k < 3; ++k) e[k] += f[k].step_x;
        }
        for (int k = 0; k < 3; ++k) row[k] += f[k].step_y;
    }
}

/// Where a triangle's corner attributes are, in the corner order before snapping: in the
/// vertex stage's arrays for an unclipped face (no copies), in the clipped pieces otherwise.
/// Only what the mode reads is set (Gouraud: colour; Phong: world point and normal).
struct CornerRefs {
    std::array<const dvec3*, 3> color{}, p_world{}, n_world{};
};

/// Bins one snapped triangle with its corners' attributes `c` (in the order before snapping):
/// as a screen triangle with its mode's attributes, or, when its box holds at most
/// max_point_box samples (and the fill would not shade at the sample: not immediate Phong),
/// as the sample points it covers.
void emit(const Snapped& s, const CornerRefs& c, bool is_back, bool two_sided,
          const LightingProgram* program, const dvec3& flat_color, const DrawContext& ctx,
          int point_box, const TileGrid& grid, SetupChunk& out, RenderStats& stats) {
    ScreenTriangle t;
    for (int k = 0; k < 3; ++k) {  // inside the guard band |x|, |y| < 2^28
        t.x[k] = static_cast<std::int32_t>(s.x[k]);
        t.y[k] = static_cast<std::int32_t>(s.y[k]);
    }
    t.z = s.z;
    t.inv_w = s.inv_w;
    t.area = s.area;
    t.x0 = s.x0, t.y0 = s.y0, t.x1 = s.x1, t.y1 = s.y1;
    std::array<dvec3, 3> color;
    PhongCorners phong;
    phong.program = program;
    for (int k = 0; k < 3; ++k) {
        const int from = s.swapped && k > 0 ? 3 - k : k;
        if (ctx.mode == Mode::gouraud) color[k] = *c.color[from];
        if (ctx.mode == Mode::phong) {
            phong.p_world[k] = *c.p_world[from];
            phong.n_world[k] = is_back && two_sided ? -*c.n_world[from] : *c.n_world[from];
        }
    }
    ++stats.rasterized;
    const glm::vec3 flat(flat_color);
    const int w = t.x1 - t.x0 + 1, h = t.y1 - t.y0 + 1;
    if (w <= point_box && h <= point_box && w * h <= point_box &&
        (ctx.mode != Mode::phong || ctx.deferred)) {
        const std::size_t before = out.points.size();
        emit_points(t, ctx, flat, color, phong, grid, out);
        stats.points += out.points.size() - before;
        return;
    }
    const auto index = static_cast<std::uint32_t>(out.screen.size());
    out.screen.push_back(t);
    if (ctx.mode == Mode::flat) out.flat_color.push_back(flat);
    if (ctx.mode == Mode::gouraud) out.color.push_back(color);
    if (ctx.mode == Mode::phong) out.phong.push_back(phong);
    for (int ty = t.y0 / grid.tile_size; ty <= t.y1 / grid.tile_size; ++ty)
        for (int tx = t.x0 / grid.tile_size; tx <= t.x1 / grid.tile_size; ++tx)
            out.bins[static_cast<std::size_t>(ty) * grid.tiles_x + tx].push_back(index);
}

/// Faces [begin, end) into `out`, counting into `stats`.
void setup_range(const core::MeshBuffers& mesh, const Vertices& vertices, const scene::Scene& scene,
                 const DrawContext& ctx, const LightingProgram& front, const LightingProgram& back,
                 const TileGrid& grid, std::size_t begin, std::size_t end, SetupChunk& out,
                 RenderStats& stats) {
    const bool draw_front = scene.cull != scene::Cull::front;
    const bool draw_back = scene.cull != scene::Cull::back;
    const bool has_normals = mesh.has_normals();
    const auto& p_clip = vertices.p_clip;
    const auto& p_world = vertices.p_world;
    const double guard = grid.guard();
    const int point_box = point_box_samples.load(std::memory_order_relaxed);
    out.bins.resize(static_cast<std::size_t>(grid.count()));

    const bool classified = !vertices.face_class.empty();
    for (std::size_t f = begin; f < end; ++f) {
        // Gouraud: the class as the vertex stage found it, before the face's indices are read.
        if (classified && vertices.face_class[f] < face_front) {
            ++(vertices.face_class[f] == face_culled ? stats.culled : stats.rejected);
            continue;
        }
        const std::uint32_t idx[3] = {mesh.indices[3 * f], mesh.indices[3 * f + 1],
                                      mesh.indices[3 * f + 2]};
        // Facing: the sign of det[x y w] equals the sign of the window-space area of the
        // (clipped) triangle, counter-clockwise positive, even for corners behind the eye; then
        // culling and trivial rejection.
        const FaceClass c = classified ? static_cast<FaceClass>(vertices.face_class[f])
                                       : classify_face(vertices, idx, draw_front, draw_back);
        if (c == face_culled) {
            ++stats.culled;
            continue;
        }
        if (c == face_rejected) {
            ++stats.rejected;
            continue;
        }
        const bool is_back = c == face_back;
        const dvec4& c0 = p_clip[idx[0]];
        const dvec4& c1 = p_clip[idx[1]];
        const dvec4& c2 = p_clip[idx[2]];
        if (scene.wireframe) out.drawn_faces.push_back(static_cast<std::uint32_t>(f));
        if (!scene.fill) continue;

        // Unclipped (nearly all): snapped first from the vertex stage's positions, so that a
        // triangle covering no sample (most of a dense mesh's) costs no projection, no
        // attributes and no flat or corner lighting. Its facing came from the snapped area;
        // it is drawn only where det[x y w] agrees (as before: snap rejects the faces whose
        // area disagrees with the det).
        const auto& xy = vertices.screen_xy;
        const SnappedXY &a = xy[idx[0]], &b = xy[idx[1]], &d = xy[idx[2]];
        const unsigned needs_clip = a.outcode_guard | b.outcode_guard | d.outcode_guard;
        Snapped snapped;
        const int w = grid.width, h = grid.height;
        if (!needs_clip) {
            bool drawn = snap_corners(std::array{a.x, b.x, d.x}, std::array{a.y, b.y, d.y}, is_back,
                                      grid, snapped);
            if (drawn) {
                const double det = facing_determinant(c0, c1, c2);
                drawn = det != 0.0 && (det < 0.0) == is_back;
            }
            if (!drawn) {
                ++stats.rejected;
                continue;
            }
            set_depths({depth_only(c0), depth_only(c1), depth_only(c2)}, snapped);
        }
        const bool use_back = is_back && scene.two_sided;
        const LightingProgram* program = use_back ? &back : &front;
        dvec3 face_normal(0.0);
        if (!has_normals || ctx.mode == Mode::flat)
            face_normal = safe_normalize(glm::cross(p_world[idx[1]] - p_world[idx[0]],
                                                    p_world[idx[2]] - p_world[idx[0]]));
        dvec3 flat_color(0.0);
        if (ctx.mode == Mode::flat) {
            const dvec3 centroid = (p_world[idx[0]] + p_world[idx[1]] + p_world[idx[2]]) / 3.0;
            flat_color = program->shade(centroid, use_back ? -face_normal : face_normal,
                                        viewer(ctx, centroid));
        }
        const bool gouraud_given = ctx.mode == Mode::gouraud &&
                                   (has_normals || vertices.colors_given);
        // Gouraud without NORMAL: the corners lit with the face normal.
        std::array<dvec3, 3> lit;
        if (ctx.mode == Mode::gouraud && !gouraud_given) {
            const dvec3 n = use_back ? -face_normal : face_normal;
            for (int k = 0; k < 3; ++k)
                lit[k] = program->shade(p_world[idx[k]], n, viewer(ctx, p_world[idx[k]]));
        }
        if (!needs_clip) {
            // An unclipped face reads only what its mode emits, where the vertex stage left it.
            CornerRefs refs;
            for (int k = 0; k < 3; ++k) {
                if (ctx.mode == Mode::gouraud)
                    refs.color[k] = !gouraud_given ? &lit[k]
                                    : use_back     ? &vertices.color_back[idx[k]]
                                                   : &vertices.color_front[idx[k]];
                if (ctx.mode == Mode::phong) {
                    refs.p_world[k] = &p_world[idx[k]];
                    refs.n_world[k] = has_normals ? &vertices.n_world[idx[k]] : &face_normal;
                }
            }
            emit(snapped, refs, is_back, scene.two_sided, program, flat_color, ctx, point_box, grid,
                 out, stats);
            continue;
        }
        // Clipping interpolates everything (without world points kept, Gouraud lit by the
        // vertex stage: a clipped face's world points and normals are never read, left zero).
        ++stats.clipped;
        Polygon poly;
        poly.n = 3;
        for (int k = 0; k < 3; ++k) {
            ClipVertex& v = poly.v[k];
            v.p_clip = p_clip[idx[k]];
            v.p_world = vertices.world_kept ? p_world[idx[k]] : dvec3(0.0);
            v.n_world = !vertices.world_kept ? dvec3(0.0)
                        : has_normals        ? vertices.n_world[idx[k]]
                                             : face_normal;
            v.color = ctx.mode != Mode::gouraud ? dvec3(0.0)
                      : !gouraud_given          ? lit[k]
                      : use_back                ? vertices.color_back[idx[k]]
                                                : vertices.color_front[idx[k]];
        }
        clip_polygon(poly, needs_clip, guard);
        for (int i = 1; i + 1 < poly.n; ++i) {
            const std::array<const ClipVertex*, 3> piece{&poly.v[0], &poly.v[i], &poly.v[i + 1]};
            if (!snap({project(piece[0]->p_clip, w, h), project(piece[1]->p_clip, w, h),
                       project(piece[2]->p_clip, w, h)},
                      is_back, grid, snapped)) {
                ++stats.rejected;
                continue;
            }
            CornerRefs refs;
            for (int k = 0; k < 3; ++k) {
                refs.color[k] = &piece[k]->color;
                refs.p_world[k] = &piece[k]->p_world;
                refs.n_world[k] = &piece[k]->n_world;
            }
            emit(snapped, refs, is_back, scene.two_sided, program, flat_color, ctx, point_box, grid,
                 out, stats);
        }
    }
}

}  // namespace

void snap_positions(const dvec4* p_clip, std::size_t count, int width, int height, SnappedXY* out) {
    const __m128d one = _mm_set1_pd(1.0), half = _mm_set1_pd(0.5);
    const __m128d w_scale = _mm_set1_pd(static_cast<double>(width));
    const __m128d h_scale = _mm_set1_pd(static_cast<double>(height));
    const __m128d fixed = _mm_set1_pd(static_cast<double>(subpixel));
    const __m128d minus_half = _mm_set1_pd(-0.5);
    // round_to_integer of v (|v| < 2^31): truncated, plus one where the rest is at least ½,
    // minus one where it is at most −½ (a true comparison is −1 in each 32-bit half).
    auto round = [&](__m128d v) {
        const __m128i i = _mm_cvttpd_epi32(v);
        const __m128d rest = _mm_sub_pd(v, _mm_cvtepi32_pd(i));
        const __m128i up = _mm_castpd_si128(_mm_cmpge_pd(rest, half));
        const __m128i down = _mm_castpd_si128(_mm_cmple_pd(rest, minus_half));
        const __m128i up32 = _mm_shuffle_epi32(up, _MM_SHUFFLE(3, 3, 2, 0));
        const __m128i down32 = _mm_shuffle_epi32(down, _MM_SHUFFLE(3, 3, 2, 0));
        return _mm_add_epi32(_mm_sub_epi32(i, up32), down32);  // lanes 0 and 1
    };
    for (std::size_t i = 0; i < count; i += 2) {
        const double* a = &p_clip[i].x;
        const double* b = i + 1 < count ? &p_clip[i + 1].x : a;  // an odd count: a twice
        const __m128d x = _mm_set_pd(b[0], a[0]), y = _mm_set_pd(b[1], a[1]);
        const __m128d inv_w = _mm_div_pd(one, _mm_set_pd(b[3], a[3]));
        const __m128d sx = _mm_mul_pd(_mm_add_pd(_mm_mul_pd(_mm_mul_pd(x, inv_w), half), half),
                                      w_scale);
        const __m128d sy = _mm_mul_pd(_mm_sub_pd(half, _mm_mul_pd(_mm_mul_pd(y, inv_w), half)),
                                      h_scale);
        alignas(16) std::int32_t ox[4], oy[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(ox), round(_mm_mul_pd(sx, fixed)));
        _mm_store_si128(reinterpret_cast<__m128i*>(oy), round(_mm_mul_pd(sy, fixed)));
        out[i].x = ox[0];
        out[i].y = oy[0];
        if (i + 1 < count) {
            out[i + 1].x = ox[1];
            out[i + 1].y = oy[1];
        }
    }
}

void force_point_box(std::optional<int> samples) {
    point_box_samples.store(samples.value_or(max_point_box), std::memory_order_relaxed);
}

bool SetupResult::empty() const {
    for (const auto& c : chunks)
        if (!c.screen.empty() || !c.points.empty()) return false;
    return true;
}

std::vector<std::uint32_t> SetupResult::drawn_faces() const {
    std::vector<std::uint32_t> out;
    for (const auto& c : chunks) out.insert(out.end(), c.drawn_faces.begin(), c.drawn_faces.end());
    return out;
}

SetupResult setup_triangles(const core::MeshBuffers& mesh, const Vertices& vertices,
                            const scene::Scene& scene, const DrawContext& ctx,
                            const LightingProgram& front, const LightingProgram& back,
                            const TileGrid& grid, int threads, RenderStats& stats) {
    const std::size_t nt = mesh.triangle_count();
    stats.triangles = nt;
    // One chunk a thread, none under a minimum size (a small mesh is not worth the threads).
    constexpr std::size_t min_chunk = 8192;
    const std::size_t chunks =
        std::clamp<std::size_t>(nt / min_chunk, 1, static_cast<std::size_t>(std::max(threads, 1)));
    SetupResult out;
    out.chunks.resize(chunks);
    std::vector<RenderStats> chunk_stats(chunks);
    core::parallel_for(chunks, 1, threads, [&](std::size_t first, std::size_t last) {
        for (std::size_t c = first; c < last; ++c)
            setup_range(mesh, vertices, scene, ctx, front, back, grid, nt * c / chunks,
                        nt * (c + 1) / chunks, out.chunks[c], chunk_stats[c]);
    });
    for (const auto& s : chunk_stats) {
        stats.culled += s.culled;
        stats.rejected += s.rejected;
        stats.clipped += s.clipped;
        stats.rasterized += s.rasterized;
        stats.points += s.points;
    }
    return out;
}

}  // namespace subdivkit::raster::detail
