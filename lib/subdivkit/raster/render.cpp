// The software rasterizer. Based on: Pineda, "A Parallel Algorithm for Polygon Rasterization"
// (SIGGRAPH 1988) for edge functions; Sutherland & Hodgman, "Reentrant Polygon Clipping"
// (CACM 1974) for clipping in homogeneous coordinates; the OpenGL 4.6 specification §14.6
// (polygon rasterization, perspective-correct interpolation) and Direct3D's top-left fill rule.
//
// Spaces are named in the variables: p_object, p_world, p_clip, p_ndc, p_screen (samples,
// y down, row 0 at the top) and the fixed-point screen position (1/256 sample).

#include "subdivkit/raster/render.h"

#include "subdivkit/core/error.h"
#include "subdivkit/raster/lighting.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

namespace subdivkit::raster {

namespace {

using glm::dvec3;
using glm::dvec4;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr int subpixel_bits = 8;
constexpr std::int64_t subpixel = std::int64_t{1} << subpixel_bits;  // fixed-point units per sample
constexpr std::int64_t half_subpixel = subpixel / 2;                 // the sample centre

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return -floor_div(-a, b); }

enum class Mode { flat, gouraud, phong };

/// A vertex between the vertex stage and the screen: clipping interpolates all of it linearly.
struct ClipVertex {
    dvec4 p_clip;
    dvec3 p_world;
    dvec3 n_world;
    dvec3 color;  // Gouraud colour
};

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, double t) {
    return {a.p_clip + t * (b.p_clip - a.p_clip), a.p_world + t * (b.p_world - a.p_world),
            a.n_world + t * (b.n_world - a.n_world), a.color + t * (b.color - a.color)};
}

bool lexicographically_less(const dvec4& a, const dvec4& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    if (a.z != b.z) return a.z < b.z;
    return a.w < b.w;
}

/// Clip planes, inside where distance ≥ 0: near, far, then the guard band in x and y.
constexpr int plane_count = 6;
double plane_distance(const dvec4& p, int plane, double guard) {
    switch (plane) {
        case 0: return p.w + p.z;
        case 1: return p.w - p.z;
        case 2: return guard * p.w + p.x;
        case 3: return guard * p.w - p.x;
        case 4: return guard * p.w + p.y;
        default: return guard * p.w - p.y;
    }
}

/// Bit i set: outside plane i (guard = 1 gives the view frustum itself).
unsigned outcode(const dvec4& p, double guard) {
    unsigned code = 0;
    for (int i = 0; i < plane_count; ++i)
        if (plane_distance(p, i, i < 2 ? 1.0 : guard) < 0.0) code |= 1u << i;
    return code;
}

/// det[x y w] of the three corners: its sign is the sign of the window-space area of the
/// (clipped) triangle, counter-clockwise positive, even for corners behind the eye.
double facing_determinant(const dvec4& c0, const dvec4& c1, const dvec4& c2) {
    return glm::dot(dvec3(c0.x, c0.y, c0.w), glm::cross(dvec3(c1.x, c1.y, c1.w), dvec3(c2.x, c2.y, c2.w)));
}

/// A small polygon for Sutherland–Hodgman: a triangle clipped by six planes has at most nine
/// vertices.
struct Polygon {
    std::array<ClipVertex, 12> v;
    int n = 0;
};

/// The point where edge a–b meets the plane, computed from the lexicographically smaller
/// endpoint, so the two triangles sharing the edge get the very same point.
ClipVertex intersect(const ClipVertex& a, const ClipVertex& b, double da, double db) {
    if (lexicographically_less(b.p_clip, a.p_clip)) return lerp(b, a, db / (db - da));
    return lerp(a, b, da / (da - db));
}

void clip_polygon(Polygon& poly, unsigned planes, double guard) {
    Polygon out;
    for (int plane = 0; plane < plane_count; ++plane) {
        if (!(planes & (1u << plane))) continue;
        const double g = plane < 2 ? 1.0 : guard;
        out.n = 0;
        for (int i = 0; i < poly.n; ++i) {
            const ClipVertex& a = poly.v[i];
            const ClipVertex& b = poly.v[(i + 1) % poly.n];
            const double da = plane_distance(a.p_clip, plane, g), db = plane_distance(b.p_clip, plane, g);
            if (da >= 0.0) out.v[out.n++] = a;
            if ((da >= 0.0) != (db >= 0.0)) out.v[out.n++] = intersect(a, b, da, db);
        }
        poly = out;
        if (poly.n < 3) return;
    }
}

/// A triangle ready for the tiles: snapped corners ordered so that `area` > 0, depth, 1/w and
/// the attributes the shading mode reads.
struct ScreenTriangle {
    std::array<std::int64_t, 3> x, y;  // fixed point, 1/256 sample
    std::array<double, 3> z;           // window depth in [0, 1]
    std::array<double, 3> inv_w;
    std::array<dvec3, 3> p_world, n_world, color;
    std::int64_t area = 0;              // twice the signed area, fixed point squared, > 0
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // samples covered by the bounding box, inclusive
    const LightingProgram* program = nullptr;
    dvec3 flat_color{0.0};
};

struct Tile {
    int x0, y0, x1, y1;  // samples [x0, x1) × [y0, y1)
};

struct DrawContext {
    Mode mode = Mode::phong;
    bool perspective = true;
    bool local_viewer = true;
    dvec3 eye{0.0};
    dvec3 v_infinite{0.0};
};

dvec3 safe_normalize(const dvec3& v) {
    const double len = glm::length(v);
    return len > 0.0 ? v / len : dvec3(0.0);
}

/// Fills one triangle's samples inside one tile. The three edge functions are exact integers;
/// a sample on an edge belongs to the triangle only when that edge is a top or a left edge.
template <Mode M, bool Perspective, bool LocalViewer>
std::uint64_t fill_triangle(const ScreenTriangle& t, const Tile& tile, const DrawContext& ctx,
                            Framebuffer& fb) {
    const int x0 = std::max(t.x0, tile.x0), x1 = std::min(t.x1, tile.x1 - 1);
    const int y0 = std::max(t.y0, tile.y0), y1 = std::min(t.y1, tile.y1 - 1);
    if (x0 > x1 || y0 > y1) return 0;

    // Edge k runs from corner k+1 to corner k+2; its function is the weight of corner k.
    std::array<std::int64_t, 3> step_x, step_y, row, bias;
    const std::int64_t sx = std::int64_t{x0} * subpixel + half_subpixel;
    const std::int64_t sy = std::int64_t{y0} * subpixel + half_subpixel;
    for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        const std::int64_t dx = t.x[b] - t.x[a], dy = t.y[b] - t.y[a];
        // E(p) = dx·(p.y − a.y) − dy·(p.x − a.x), positive inside (area > 0).
        step_x[k] = -dy * subpixel;
        step_y[k] = dx * subpixel;
        row[k] = dx * (sy - t.y[a]) - dy * (sx - t.x[a]);
        // With area > 0 in y-down screen space the corners run clockwise on screen: a top
        // edge runs left to right (dy = 0, dx > 0), a left edge runs upwards (dy < 0).
        const bool top_left = dy < 0 || (dy == 0 && dx > 0);
        bias[k] = top_left ? 0 : -1;
    }
    const double inv_area = 1.0 / static_cast<double>(t.area);
    std::uint64_t fragments = 0;
    for (int y = y0; y <= y1; ++y) {
        std::array<std::int64_t, 3> e = row;
        for (int x = x0; x <= x1; ++x) {
            if (((e[0] + bias[0]) | (e[1] + bias[1]) | (e[2] + bias[2])) >= 0) {
                const double l0 = static_cast<double>(e[0]) * inv_area;
                const double l1 = static_cast<double>(e[1]) * inv_area;
                const double l2 = static_cast<double>(e[2]) * inv_area;
                const float depth = static_cast<float>(l0 * t.z[0] + l1 * t.z[1] + l2 * t.z[2]);
                float& stored = fb.depth(x, y);
                if (depth < stored) {
                    stored = depth;
                    ++fragments;
                    if constexpr (M == Mode::flat) {
                        fb.color(x, y) = glm::vec3(t.flat_color);
                    } else {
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
                        if constexpr (M == Mode::gouraud) {
                            fb.color(x, y) = glm::vec3(b0 * t.color[0] + b1 * t.color[1] + b2 * t.color[2]);
                        } else {
                            const dvec3 p = b0 * t.p_world[0] + b1 * t.p_world[1] + b2 * t.p_world[2];
                            const dvec3 n =
                                safe_normalize(b0 * t.n_world[0] + b1 * t.n_world[1] + b2 * t.n_world[2]);
                            dvec3 v;
                            if constexpr (LocalViewer) v = safe_normalize(ctx.eye - p);
                            else v = ctx.v_infinite;
                            fb.color(x, y) = glm::vec3(t.program->shade(p, n, v));
                        }
                    }
                }
            }
            for (int k = 0; k < 3; ++k) e[k] += step_x[k];
        }
        for (int k = 0; k < 3; ++k) row[k] += step_y[k];
    }
    return fragments;
}

using FillFunction = std::uint64_t (*)(const ScreenTriangle&, const Tile&, const DrawContext&, Framebuffer&);

FillFunction choose_fill(const DrawContext& c) {
    switch (c.mode) {
        case Mode::flat: return &fill_triangle<Mode::flat, false, false>;
        case Mode::gouraud:
            return c.perspective ? &fill_triangle<Mode::gouraud, true, false>
                                 : &fill_triangle<Mode::gouraud, false, false>;
        case Mode::phong:
            if (c.perspective)
                return c.local_viewer ? &fill_triangle<Mode::phong, true, true>
                                      : &fill_triangle<Mode::phong, true, false>;
            return c.local_viewer ? &fill_triangle<Mode::phong, false, true>
                                  : &fill_triangle<Mode::phong, false, false>;
    }
    return nullptr;
}

/// Runs fn(begin, end) over [0, n) in `threads` contiguous chunks.
template <class F>
void parallel_chunks(std::size_t n, int threads, F&& fn) {
    const std::size_t chunks = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)),
                                                     std::max<std::size_t>(n / 4096, 1));
    if (chunks <= 1) {
        fn(std::size_t{0}, n);
        return;
    }
    std::vector<std::thread> pool;
    for (std::size_t c = 1; c < chunks; ++c)
        pool.emplace_back([&, c] { fn(n * c / chunks, n * (c + 1) / chunks); });
    fn(std::size_t{0}, n / chunks);
    for (auto& t : pool) t.join();
}

void check_buffers(const core::MeshBuffers& mesh) {
    if (mesh.positions.size() % 3 != 0)
        core::fail<core::InvalidInput>("raster::draw: ", mesh.positions.size(),
                                       " position values is not a multiple of 3");
    if (mesh.has_normals() && mesh.normals.size() != mesh.positions.size())
        core::fail<core::InvalidInput>("raster::draw: ", mesh.normals.size(), " normal values for ",
                                       mesh.positions.size(), " position values");
    if (mesh.indices.size() % 3 != 0)
        core::fail<core::InvalidInput>("raster::draw: ", mesh.indices.size(),
                                       " indices is not a multiple of 3");
    const std::size_t nv = mesh.vertex_count();
    for (std::size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= nv)
            core::fail<core::InvalidInput>("raster::draw: triangle ", i / 3, " refers to vertex ",
                                           mesh.indices[i], " of ", nv);
}

/// Eye-space distance along the view axis of a window depth, for the wireframe's depth test.
double eye_depth(double z_window, double near, double far) {
    const double z_ndc = 2.0 * z_window - 1.0;
    return 2.0 * far * near / ((far + near) - z_ndc * (far - near));
}

}  // namespace

void draw(const core::MeshBuffers& mesh, const scene::Scene& scene, Framebuffer& fb,
          const RenderOptions& opts) {
    scene::validate(scene);
    check_buffers(mesh);
    if (opts.tile_size < 8 || opts.tile_size > 4096)
        core::fail<core::InvalidInput>("raster::draw: tile size ", opts.tile_size, " is outside [8, 4096]");
    RenderStats stats;
    const int threads = opts.threads > 0 ? opts.threads
                                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int width = fb.width(), height = fb.height();

    // ---- per-draw choices ------------------------------------------------------------------
    DrawContext ctx;
    ctx.mode = scene.shading == scene::Shading::flat      ? Mode::flat
               : scene.shading == scene::Shading::gouraud ? Mode::gouraud
                                                          : Mode::phong;
    ctx.perspective = scene.interpolation == scene::Interpolation::perspective;
    ctx.local_viewer = scene.local_viewer;
    ctx.eye = scene.camera.eye;
    ctx.v_infinite = -glm::normalize(scene.camera.target - scene.camera.eye);
    const LightingOptions lighting_opts{.skip_inactive_terms = opts.skip_inactive_terms};
    const LightingProgram front = prepare_lighting(scene, scene.material, lighting_opts);
    const LightingProgram back = scene.two_sided
                                     ? prepare_lighting(scene, scene::back_material(scene), lighting_opts)
                                     : LightingProgram{};
    const bool draw_front = scene.cull != scene::Cull::front;
    const bool draw_back = scene.cull != scene::Cull::back;
    const bool lit_back = scene.two_sided && draw_back;  // back faces use −N and the back material
    const bool has_normals = mesh.has_normals();
    const FillFunction fill = choose_fill(ctx);
    auto viewer = [&](const dvec3& p) { return ctx.local_viewer ? safe_normalize(ctx.eye - p) : ctx.v_infinite; };

    // ---- vertex stage ------------------------------------------------------------------------
    auto t0 = Clock::now();
    const std::size_t nv = mesh.vertex_count();
    const glm::dmat4 view_projection = scene::projection_matrix(scene) * scene::view_matrix(scene.camera);
    const glm::dmat4 model = scene.model_matrix;
    const glm::dmat3 normal_matrix = scene::normal_matrix(scene);
    std::vector<dvec3> p_world(nv), n_world(has_normals ? nv : 0);
    std::vector<dvec4> p_clip(nv);
    const bool vertex_colors = ctx.mode == Mode::gouraud && has_normals;
    const bool need_front_colors = vertex_colors && (draw_front || !scene.two_sided);
    std::vector<dvec3> color_front(need_front_colors ? nv : 0);
    std::vector<dvec3> color_back(vertex_colors && lit_back ? nv : 0);
    parallel_chunks(nv, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const dvec4 p_object(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2], 1.0);
            const dvec4 pw = model * p_object;
            p_world[i] = dvec3(pw) / pw.w;
            p_clip[i] = view_projection * dvec4(p_world[i], 1.0);
            if (has_normals) {
                const dvec3 n_object(mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2]);
                n_world[i] = safe_normalize(normal_matrix * n_object);
            }
        }
    });
    const std::size_t nt = mesh.triangle_count();
    if (vertex_colors) {
        // Gouraud: light only the vertices of triangles that will be drawn, on the side they
        // are drawn with (bit 0: front colour, bit 1: back colour); culled back faces and
        // triangles outside the view cost no lighting.
        std::vector<std::uint8_t> need(nv, 0);
        for (std::size_t f = 0; f < nt; ++f) {
            const std::uint32_t* idx = &mesh.indices[3 * f];
            const double det = facing_determinant(p_clip[idx[0]], p_clip[idx[1]], p_clip[idx[2]]);
            if (det == 0.0) continue;
            const bool is_back = det < 0.0;
            if (is_back ? !draw_back : !draw_front) continue;
            if (outcode(p_clip[idx[0]], 1.0) & outcode(p_clip[idx[1]], 1.0) & outcode(p_clip[idx[2]], 1.0)) continue;
            const std::uint8_t side = is_back && scene.two_sided ? 2 : 1;
            need[idx[0]] |= side;
            need[idx[1]] |= side;
            need[idx[2]] |= side;
        }
        for (const auto n : need) stats.lit_vertices += n != 0;
        parallel_chunks(nv, threads, [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                if (!need[i]) continue;
                const dvec3 v = viewer(p_world[i]);
                if (need[i] & 1) color_front[i] = front.shade(p_world[i], n_world[i], v);
                if (need[i] & 2) color_back[i] = back.shade(p_world[i], -n_world[i], v);
            }
        });
    }
    stats.vertex_ms = ms_since(t0);

    // ---- setup: cull, clip, project, snap, bin -------------------------------------------
    t0 = Clock::now();
    stats.triangles = nt;
    // Guard band: keeps fixed-point coordinates below 2^28, so edge products fit in 63 bits.
    const double guard = std::clamp(std::ldexp(1.0, 21) / std::max(width, height) - 1.0, 1.0, 16.0);
    std::vector<ScreenTriangle> screen;
    screen.reserve(scene.fill ? nt : 0);
    std::vector<std::uint32_t> drawn_sources;  // for the wireframe: triangles that survived culling
    const int tiles_x = (width + opts.tile_size - 1) / opts.tile_size;
    const int tiles_y = (height + opts.tile_size - 1) / opts.tile_size;
    std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(tiles_x) * tiles_y);

    auto emit = [&](const std::array<ClipVertex, 3>& c, bool is_back, const LightingProgram* program,
                    const dvec3& flat_color) {
        ScreenTriangle t;
        for (int k = 0; k < 3; ++k) {
            const double inv_w = 1.0 / c[k].p_clip.w;
            const dvec3 p_ndc = dvec3(c[k].p_clip) * inv_w;
            const double x_screen = (p_ndc.x * 0.5 + 0.5) * width;
            const double y_screen = (0.5 - p_ndc.y * 0.5) * height;
            t.x[k] = std::llround(x_screen * static_cast<double>(subpixel));
            t.y[k] = std::llround(y_screen * static_cast<double>(subpixel));
            t.z[k] = p_ndc.z * 0.5 + 0.5;
            t.inv_w[k] = inv_w;
            t.p_world[k] = c[k].p_world;
            t.n_world[k] = is_back && scene.two_sided ? -c[k].n_world : c[k].n_world;
            t.color[k] = c[k].color;
        }
        t.area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.y[1] - t.y[0]) * (t.x[2] - t.x[0]);
        // In y-down screen space a front face (counter-clockwise in NDC) has area < 0. A sliver
        // whose snapped corners flipped its orientation covers no sample its neighbours do not.
        if (t.area == 0 || (t.area < 0) == is_back) {
            ++stats.rejected;
            return;
        }
        if (t.area < 0) {  // order the corners so that the edge functions are positive inside
            std::swap(t.x[1], t.x[2]);
            std::swap(t.y[1], t.y[2]);
            std::swap(t.z[1], t.z[2]);
            std::swap(t.inv_w[1], t.inv_w[2]);
            std::swap(t.p_world[1], t.p_world[2]);
            std::swap(t.n_world[1], t.n_world[2]);
            std::swap(t.color[1], t.color[2]);
            t.area = -t.area;
        }
        const std::int64_t min_x = std::min({t.x[0], t.x[1], t.x[2]}), max_x = std::max({t.x[0], t.x[1], t.x[2]});
        const std::int64_t min_y = std::min({t.y[0], t.y[1], t.y[2]}), max_y = std::max({t.y[0], t.y[1], t.y[2]});
        t.x0 = static_cast<int>(std::max<std::int64_t>(ceil_div(min_x - half_subpixel, subpixel), 0));
        t.x1 = static_cast<int>(std::min<std::int64_t>(floor_div(max_x - half_subpixel, subpixel), width - 1));
        t.y0 = static_cast<int>(std::max<std::int64_t>(ceil_div(min_y - half_subpixel, subpixel), 0));
        t.y1 = static_cast<int>(std::min<std::int64_t>(floor_div(max_y - half_subpixel, subpixel), height - 1));
        if (t.x0 > t.x1 || t.y0 > t.y1) {
            ++stats.rejected;
            return;
        }
        t.program = program;
        t.flat_color = flat_color;
        const auto index = static_cast<std::uint32_t>(screen.size());
        screen.push_back(t);
        ++stats.rasterized;
        for (int ty = t.y0 / opts.tile_size; ty <= t.y1 / opts.tile_size; ++ty)
            for (int tx = t.x0 / opts.tile_size; tx <= t.x1 / opts.tile_size; ++tx)
                bins[static_cast<std::size_t>(ty) * tiles_x + tx].push_back(index);
    };

    for (std::size_t f = 0; f < nt; ++f) {
        const std::uint32_t idx[3] = {mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]};
        const dvec4& c0 = p_clip[idx[0]];
        const dvec4& c1 = p_clip[idx[1]];
        const dvec4& c2 = p_clip[idx[2]];
        // Facing: the sign of det[x y w] equals the sign of the window-space area of the
        // (clipped) triangle, counter-clockwise positive, even for corners behind the eye.
        const double det = facing_determinant(c0, c1, c2);
        if (det == 0.0) {
            ++stats.rejected;
            continue;
        }
        const bool is_back = det < 0.0;
        if (is_back ? !draw_back : !draw_front) {
            ++stats.culled;
            continue;
        }
        const unsigned o0 = outcode(c0, 1.0), o1 = outcode(c1, 1.0), o2 = outcode(c2, 1.0);
        if (o0 & o1 & o2) {
            ++stats.rejected;
            continue;
        }
        if (scene.wireframe) drawn_sources.push_back(static_cast<std::uint32_t>(f));
        if (!scene.fill) continue;

        const bool use_back = is_back && scene.two_sided;
        const LightingProgram* program = use_back ? &back : &front;
        std::array<ClipVertex, 3> corner;
        dvec3 face_normal(0.0);
        if (!has_normals || ctx.mode == Mode::flat)
            face_normal = safe_normalize(glm::cross(p_world[idx[1]] - p_world[idx[0]], p_world[idx[2]] - p_world[idx[0]]));
        for (int k = 0; k < 3; ++k) {
            corner[k].p_clip = p_clip[idx[k]];
            corner[k].p_world = p_world[idx[k]];
            corner[k].n_world = has_normals ? n_world[idx[k]] : face_normal;
            if (ctx.mode == Mode::gouraud) {
                if (has_normals) {
                    corner[k].color = use_back ? color_back[idx[k]] : color_front[idx[k]];
                } else {  // no NORMAL: the corners are lit with the face normal
                    const dvec3 n = use_back ? -face_normal : face_normal;
                    corner[k].color = program->shade(corner[k].p_world, n, viewer(corner[k].p_world));
                }
            }
        }
        dvec3 flat_color(0.0);
        if (ctx.mode == Mode::flat) {
            const dvec3 centroid = (p_world[idx[0]] + p_world[idx[1]] + p_world[idx[2]]) / 3.0;
            flat_color = program->shade(centroid, use_back ? -face_normal : face_normal, viewer(centroid));
        }
        const unsigned needs_clip = outcode(c0, guard) | outcode(c1, guard) | outcode(c2, guard);
        if (!needs_clip) {
            emit(corner, is_back, program, flat_color);
            continue;
        }
        ++stats.clipped;
        Polygon poly;
        poly.n = 3;
        for (int k = 0; k < 3; ++k) poly.v[k] = corner[k];
        clip_polygon(poly, needs_clip, guard);
        for (int i = 1; i + 1 < poly.n; ++i) emit({poly.v[0], poly.v[i], poly.v[i + 1]}, is_back, program, flat_color);
    }
    stats.setup_ms = ms_since(t0);

    // ---- raster: tiles across threads ------------------------------------------------------
    t0 = Clock::now();
    const int tile_count = tiles_x * tiles_y;
    std::vector<std::uint64_t> tile_fragments(static_cast<std::size_t>(tile_count), 0);
    std::atomic<int> next_tile{0};
    auto worker = [&] {
        for (int i = next_tile.fetch_add(1); i < tile_count; i = next_tile.fetch_add(1)) {
            const int tx = i % tiles_x, ty = i / tiles_x;
            const Tile tile{tx * opts.tile_size, ty * opts.tile_size, std::min(width, (tx + 1) * opts.tile_size),
                            std::min(height, (ty + 1) * opts.tile_size)};
            std::uint64_t count = 0;
            for (const std::uint32_t t : bins[static_cast<std::size_t>(i)]) count += fill(screen[t], tile, ctx, fb);
            tile_fragments[static_cast<std::size_t>(i)] = count;
        }
    };
    const int workers = std::min(threads, tile_count);
    if (workers <= 1 || screen.empty()) {
        worker();
    } else {
        std::vector<std::thread> pool;
        for (int i = 1; i < workers; ++i) pool.emplace_back(worker);
        worker();
        for (auto& t : pool) t.join();
    }
    for (const auto c : tile_fragments) stats.fragments += c;
    stats.raster_ms = ms_since(t0);

    // ---- overlay: the wireframe, depth-tested against the filled surface ------------------
    t0 = Clock::now();
    if (scene.wireframe) {
        const glm::vec3 line_color(scene.wireframe_color);
        const int thickness = std::max(1, static_cast<int>(std::lround(static_cast<double>(width) / scene.image.width)));
        const double near = scene.camera.near, far = scene.camera.far;
        auto plot = [&](double xs, double ys, double z) {
            const int cx = static_cast<int>(std::floor(xs)) - (thickness - 1) / 2;
            const int cy = static_cast<int>(std::floor(ys)) - (thickness - 1) / 2;
            const double line_depth = eye_depth(z, near, far);
            for (int j = 0; j < thickness; ++j)
                for (int i = 0; i < thickness; ++i) {
                    const int x = cx + i, y = cy + j;
                    if (x < 0 || y < 0 || x >= width || y >= height) continue;
                    // 1% of the eye depth: edges on the visible surface pass, hidden ones do not.
                    if (line_depth <= eye_depth(fb.depth(x, y), near, far) * 1.01) fb.color(x, y) = line_color;
                }
        };
        for (const std::uint32_t f : drawn_sources)
            for (int k = 0; k < 3; ++k) {
                dvec4 a = p_clip[mesh.indices[3 * f + k]], b = p_clip[mesh.indices[3 * f + (k + 1) % 3]];
                bool visible = true;
                for (int plane = 0; plane < 2 && visible; ++plane) {
                    const double da = plane_distance(a, plane, 1.0), db = plane_distance(b, plane, 1.0);
                    if (da < 0.0 && db < 0.0) visible = false;
                    else if (da < 0.0) a = a + (da / (da - db)) * (b - a);
                    else if (db < 0.0) b = b + (db / (db - da)) * (a - b);
                }
                if (!visible) continue;
                auto to_screen = [&](const dvec4& p) {
                    const dvec3 p_ndc = dvec3(p) / p.w;
                    return dvec3((p_ndc.x * 0.5 + 0.5) * width, (0.5 - p_ndc.y * 0.5) * height, p_ndc.z * 0.5 + 0.5);
                };
                const dvec3 sa = to_screen(a), sb = to_screen(b);
                const double span = std::max(std::abs(sb.x - sa.x), std::abs(sb.y - sa.y));
                if (!(span < 1e7)) continue;  // off-screen far beyond any image
                const int steps = std::max(1, static_cast<int>(std::ceil(span)));
                for (int s = 0; s <= steps; ++s) {
                    const double u = static_cast<double>(s) / steps;
                    const dvec3 q = sa + u * (sb - sa);
                    plot(q.x, q.y, q.z);
                }
            }
    }
    stats.overlay_ms = ms_since(t0);
    if (opts.stats) *opts.stats = stats;
}

Image render(const core::MeshBuffers& mesh, const scene::Scene& scene, const RenderOptions& opts) {
    scene::validate(scene);
    const int s = scene.ssaa;
    Framebuffer fb(scene.image.width * s, scene.image.height * s);
    fb.clear(scene.image.background);
    RenderStats stats;
    RenderOptions inner = opts;
    inner.stats = &stats;
    draw(mesh, scene, fb, inner);
    const auto t0 = Clock::now();
    Image out = resolve(fb, s);
    stats.resolve_ms = ms_since(t0);
    if (opts.stats) *opts.stats = stats;
    return out;
}

}  // namespace subdivkit::raster
