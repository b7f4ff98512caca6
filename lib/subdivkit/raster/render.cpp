// draw(): the rasterizer's stages in order (pipeline.h lists the file of each), with the
// per-draw choices and the vertex stage here; render(): clear, draw, resolve.

#include "subdivkit/raster/render.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/parallel.h"
#include "subdivkit/lighting/lighting.h"
#include "subdivkit/raster/pipeline.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>
#include <vector>

namespace subdivkit::raster {

namespace {

using namespace detail;
using lighting::LightingOptions;
using lighting::prepare_lighting;
using Clock = std::chrono::steady_clock;

/// Each thread's world points and normals of the vertices it lights (vertex_stage).
struct LightingScratch {
    std::vector<dvec3> p_world, n_world;
};
LightingScratch& lighting_scratch() {
    thread_local LightingScratch scratch;
    return scratch;
}

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Vertices (faces) per chunk of the vertex stage's parallel loops.
constexpr std::size_t vertex_grain = 4096;
constexpr std::size_t triangle_grain = 65536;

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

/// Object → world → clip for every vertex, normals by the normal matrix; under Gouraud the
/// vertices of the triangles that will be drawn are lit here (stats.lit_vertices).
Vertices vertex_stage(const core::MeshBuffers& mesh, const scene::Scene& scene,
                      const DrawContext& ctx, const LightingProgram& front,
                      const LightingProgram& back, std::span<const float> given,
                      const TileGrid& grid, int threads, RenderStats& stats) {
    const bool draw_front = scene.cull != scene::Cull::front;
    const bool draw_back = scene.cull != scene::Cull::back;
    const bool lit_back = scene.two_sided && draw_back;  // back faces use −N and the back material
    const bool has_normals = mesh.has_normals();
    const std::size_t nv = mesh.vertex_count();
    const glm::dmat4 view_projection = scene::projection_matrix(scene) *
                                       scene::view_matrix(scene.camera);
    const glm::dmat4 model = scene.model_matrix;
    const glm::dmat3 normal_matrix = scene::normal_matrix(scene);
    Vertices out;
    auto& p_world = out.p_world;
    auto& n_world = out.n_world;
    auto& p_clip = out.p_clip;
    const bool vertex_colors = ctx.mode == Mode::gouraud && has_normals;
    // Gouraud lit here: the world points and normals serve only the lighting of the vertices
    // that will be drawn, which computes them again (set-up reads the colours), so they are
    // not stored: 96 bytes a vertex not written and 2 of 3 normals not normalised.
    const bool keep_world = !(vertex_colors && given.empty());
    out.world_kept = keep_world;
    p_world.resize(keep_world ? nv : 0);
    n_world.resize(keep_world && has_normals ? nv : 0);
    p_clip.resize(nv);
    out.screen_xy.resize(nv);
    out.facing_by_area = !scene.wireframe;
    const double guard = grid.guard();
    const bool need_front_colors = vertex_colors && (draw_front || !scene.two_sided);
    out.color_front.resize(need_front_colors ? nv : 0);
    out.color_back.resize(vertex_colors && lit_back ? nv : 0);
    // Object to world of vertex i, and its normal: the same function wherever it is computed.
    const auto world_point = [&](std::size_t i) {
        const dvec4 p_object(mesh.positions[3 * i], mesh.positions[3 * i + 1],
                             mesh.positions[3 * i + 2], 1.0);
        const dvec4 pw = model * p_object;
        // w is exactly 1 for an affine model (and v / 1 is v for every double): three
        // divisions a vertex saved where the branch is always taken the same way.
        return pw.w == 1.0 ? dvec3(pw) : dvec3(pw) / pw.w;
    };
    const auto world_normal = [&](std::size_t i) {
        const dvec3 n_object(mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2]);
        return safe_normalize(normal_matrix * n_object);
    };
    core::parallel_for(nv, vertex_grain, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const dvec3 pw = world_point(i);
            if (keep_world) p_world[i] = pw;
            p_clip[i] = view_projection * dvec4(pw, 1.0);
            out.screen_xy[i].outcode_view = static_cast<std::uint8_t>(outcode(p_clip[i], 1.0));
            out.screen_xy[i].outcode_guard = static_cast<std::uint8_t>(outcode(p_clip[i], guard));
            if (keep_world && has_normals) n_world[i] = world_normal(i);
        }
        snap_positions(p_clip.data() + begin, end - begin, grid.width, grid.height,
                       out.screen_xy.data() + begin);
    });
    const std::size_t nt = mesh.triangle_count();
    if (!given.empty()) {  // baked colours: no light model
        out.colors_given = true;
        out.color_front.resize(nv);
        for (std::size_t i = 0; i < nv; ++i)
            out.color_front[i] = glm::clamp(dvec3(given[3 * i], given[3 * i + 1], given[3 * i + 2]),
                                            0.0, 1.0);
        out.color_back = out.color_front;
    } else if (vertex_colors) {
        // Gouraud: light only the vertices of triangles that will be drawn, on the side they
        // are drawn with (need[0]: front colour, need[1]: back colour); culled back faces and
        // triangles outside the view cost no lighting.
        // The faces across threads: each flag is only ever set to 1, by a relaxed atomic store
        // (a plain store, no locked read-modify-write: those cost ~10 ms on the 4M-triangle
        // sphere), so the result is the same. Each face's class is kept for set-up.
        std::vector<std::uint8_t> need_side[2] = {std::vector<std::uint8_t>(nv, 0),
                                                  std::vector<std::uint8_t>(nv, 0)};
        out.face_class.resize(nt);
        core::parallel_for(nt, triangle_grain, threads, [&](std::size_t begin, std::size_t end) {
            for (std::size_t f = begin; f < end; ++f) {
                const std::uint32_t* idx = &mesh.indices[3 * f];
                const FaceClass c = classify_face(out, idx, draw_front, draw_back);
                out.face_class[f] = c;
                if (c == face_rejected || c == face_culled) continue;
                auto& side = need_side[c == face_back && scene.two_sided ? 1 : 0];
                for (int k = 0; k < 3; ++k)
                    std::atomic_ref<std::uint8_t>(side[idx[k]]).store(1, std::memory_order_relaxed);
            }
        });
        std::atomic<std::size_t> lit{0};
        core::parallel_for(nv, vertex_grain, threads, [&](std::size_t begin, std::size_t end) {
            // The range's vertices to light (need: bit 0 front, bit 1 back), their world points
            // and normals computed again (world_point, world_normal: the same bits), indexed
            // from `begin`.
            std::uint8_t need_here[vertex_grain];
            const auto need = [&](std::size_t i) { return need_here[i - begin]; };
            std::size_t lit_here = 0;
            for (std::size_t i = begin; i < end; ++i) {
                need_here[i - begin] = static_cast<std::uint8_t>(need_side[0][i] |
                                                                 (need_side[1][i] << 1));
                lit_here += need_here[i - begin] != 0;
            }
            lit.fetch_add(lit_here, std::memory_order_relaxed);
            std::vector<dvec3>& pw = lighting_scratch().p_world;
            std::vector<dvec3>& nw = lighting_scratch().n_world;
            pw.resize(vertex_grain);
            nw.resize(vertex_grain);
            for (std::size_t i = begin; i < end; ++i)
                if (need(i)) {
                    pw[i - begin] = world_point(i);
                    nw[i - begin] = world_normal(i);
                }
            dvec3* front_out = out.color_front.empty() ? nullptr : out.color_front.data() + begin;
            dvec3* back_out = out.color_back.empty() ? nullptr : out.color_back.data() + begin;
            if (ctx.simd_vertex_lighting) {
                // Each side's vertices of the range listed, then lit a SIMD group at a time
                // (every lane's result independent of its group: the same for any chunking).
                std::uint32_t list[2][vertex_grain];
                std::size_t count[2] = {0, 0};
                for (std::size_t i = begin; i < end; ++i) {
                    list[0][count[0]] = static_cast<std::uint32_t>(i - begin);
                    count[0] += need(i) & 1;
                    list[1][count[1]] = static_cast<std::uint32_t>(i - begin);
                    count[1] += need(i) >> 1;
                }
                shade_vertices(front, ctx, count[0], list[0], pw.data(), nw.data(), false,
                               front_out);
                shade_vertices(back, ctx, count[1], list[1], pw.data(), nw.data(), true, back_out);
                return;
            }
            for (std::size_t i = begin; i < end; ++i) {
                if (!need(i)) continue;
                const std::size_t j = i - begin;
                const dvec3 v = viewer(ctx, pw[j]);
                if (need(i) & 1) front_out[j] = front.shade(pw[j], nw[j], v);
                if (need(i) & 2) back_out[j] = back.shade(pw[j], -nw[j], v);
            }
        });
        stats.lit_vertices += lit.load();
    }
    return out;
}

int thread_count(const RenderOptions& opts) {
    return opts.threads > 0 ? opts.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// One draw up to its fill: the per-draw choices, the lighting programs (which the screen
/// triangles point to: a PreparedDraw is filled in place and never moved), the vertices and
/// the set-up.
struct PreparedDraw {
    DrawContext ctx;
    LightingProgram front, back;
    Vertices vertices;
    SetupResult setup;
};

/// The stages before the fill, for a sample grid `grid`.
void prepare_draw(PreparedDraw& d, const core::MeshBuffers& mesh, const scene::Scene& scene,
                  const TileGrid& grid, const RenderOptions& opts, RenderStats& stats) {
    const int threads = thread_count(opts);
    if (!opts.vertex_colors.empty() && opts.vertex_colors.size() != mesh.positions.size())
        core::fail<core::InvalidInput>("raster::draw: ", opts.vertex_colors.size(),
                                       " colour values for ", mesh.positions.size(),
                                       " position values");

    // ---- per-draw choices ------------------------------------------------------------------
    DrawContext& ctx = d.ctx;
    ctx.mode = scene.shading == scene::Shading::flat      ? Mode::flat
               : scene.shading == scene::Shading::gouraud ? Mode::gouraud
                                                          : Mode::phong;
    if (!opts.vertex_colors.empty()) ctx.mode = Mode::gouraud;
    ctx.perspective = scene.interpolation == scene::Interpolation::perspective;
    ctx.local_viewer = scene.local_viewer;
    ctx.eye = scene.camera.eye;
    ctx.v_infinite = -glm::normalize(scene.camera.target - scene.camera.eye);
    ctx.deferred = ctx.mode == Mode::phong && opts.skip_inactive_terms;
    ctx.simd_vertex_lighting = ctx.mode == Mode::gouraud && opts.skip_inactive_terms;
    const LightingOptions lighting_opts{.skip_inactive_terms = opts.skip_inactive_terms};
    d.front = prepare_lighting(scene, scene.material, lighting_opts);
    d.back = scene.two_sided ? prepare_lighting(scene, scene::back_material(scene), lighting_opts)
                             : LightingProgram{};

    // ---- vertex stage ------------------------------------------------------------------------
    core::ProgressStage progress(opts.progress, "triangles set up", mesh.triangle_count());
    auto t0 = Clock::now();
    d.vertices = vertex_stage(mesh, scene, ctx, d.front, d.back, opts.vertex_colors, grid, threads,
                              stats);
    stats.vertex_ms += ms_since(t0);

    // ---- setup: cull, clip, project, snap, bin -------------------------------------------
    t0 = Clock::now();
    d.setup = setup_triangles(mesh, d.vertices, scene, ctx, d.front, d.back, grid, threads, stats);
    stats.setup_ms += ms_since(t0);
    progress.advance(mesh.triangle_count());
}

/// Sums what the draws of one image saw (triangles and fragments; times are added where measured).
void add_counts(RenderStats& sum, const RenderStats& s) {
    sum.triangles += s.triangles;
    sum.culled += s.culled;
    sum.rejected += s.rejected;
    sum.clipped += s.clipped;
    sum.rasterized += s.rasterized;
    sum.points += s.points;
    sum.fragments += s.fragments;
    sum.lit_vertices += s.lit_vertices;
}

void check_tile_size(const RenderOptions& opts) {
    if (opts.tile_size < 8 || opts.tile_size > 4096)
        core::fail<core::InvalidInput>("raster::draw: tile size ", opts.tile_size,
                                       " is outside [8, 4096]");
}

}  // namespace

void draw(const core::MeshBuffers& mesh, const scene::Scene& scene, Framebuffer& fb,
          const RenderOptions& opts) {
    scene::validate(scene);
    check_buffers(mesh);
    check_tile_size(opts);
    RenderStats stats;
    const TileGrid grid(fb.width(), fb.height(), opts.tile_size);
    PreparedDraw d;
    prepare_draw(d, mesh, scene, grid, opts, stats);

    // ---- raster: tiles across threads ------------------------------------------------------
    core::ProgressStage progress(opts.progress, "tiles filled",
                                 static_cast<std::uint64_t>(grid.count()));
    auto t0 = Clock::now();
    const FillPass pass{&d.setup, &d.ctx};
    stats.fragments += fill_tiles({&pass, 1}, grid, thread_count(opts), {.fb = &fb}, &progress);
    stats.raster_ms = ms_since(t0);

    // ---- overlay: the wireframe, depth-tested against the filled surface ------------------
    t0 = Clock::now();
    if (scene.wireframe) draw_wireframe(mesh, d.vertices.p_clip, d.setup.drawn_faces(), scene, fb);
    stats.overlay_ms = ms_since(t0);
    if (opts.stats) *opts.stats = stats;
}

Image render(const core::MeshBuffers& mesh, const scene::Scene& scene, const RenderOptions& opts) {
    return render(std::vector<DrawCall>{{&mesh, scene}}, opts);
}

Image render(const std::vector<DrawCall>& draws, const RenderOptions& opts) {
    if (draws.empty()) core::fail<core::InvalidInput>("raster::render: no draws");
    for (const auto& d : draws) {
        scene::validate(d.scene);
        if (!d.mesh) core::fail<core::InvalidInput>("raster::render: a draw without a mesh");
    }
    const scene::Scene& first = draws.front().scene;
    const int s = first.ssaa;
    RenderStats stats;
    bool wireframe = false;
    for (const auto& d : draws) wireframe = wireframe || d.scene.wireframe;
    if (!wireframe) {
        // Each tile cleared, filled by every draw in turn and resolved by the thread that fills
        // it: no framebuffer, no pass over the whole image (raster_ms includes the clear and the
        // resolve).
        for (const auto& d : draws) check_buffers(*d.mesh);
        check_tile_size(opts);
        Image out;
        out.width = first.image.width;
        out.height = first.image.height;
        out.rgb.resize(3 * static_cast<std::size_t>(out.width) *
                       static_cast<std::size_t>(out.height));
        const int tile_size = std::max(s, opts.tile_size / s * s);  // whole pixels in every tile
        const TileGrid grid(out.width * s, out.height * s, tile_size);
        std::vector<PreparedDraw> prepared(draws.size());  // filled in place, never moved
        std::vector<FillPass> passes;
        for (std::size_t i = 0; i < draws.size(); ++i) {
            RenderStats one;
            prepare_draw(prepared[i], *draws[i].mesh, draws[i].scene, grid, opts, one);
            add_counts(stats, one);
            stats.vertex_ms += one.vertex_ms;
            stats.setup_ms += one.setup_ms;
            passes.push_back({&prepared[i].setup, &prepared[i].ctx});
        }
        core::ProgressStage progress(opts.progress, "tiles filled",
                                     static_cast<std::uint64_t>(grid.count()));
        const auto t0 = Clock::now();
        stats.fragments += fill_tiles(
            passes, grid, thread_count(opts),
            {.image = &out, .factor = s, .background = glm::vec3(first.image.background)},
            &progress);
        stats.raster_ms = ms_since(t0);
        if (opts.stats) *opts.stats = stats;
        return out;
    }
    Framebuffer fb(first.image.width * s, first.image.height * s);
    fb.clear(first.image.background);
    for (const auto& d : draws) {
        RenderStats one;
        RenderOptions inner = opts;
        inner.stats = &one;
        draw(*d.mesh, d.scene, fb, inner);
        add_counts(stats, one);
        stats.vertex_ms += one.vertex_ms;
        stats.setup_ms += one.setup_ms;
        stats.raster_ms += one.raster_ms;
        stats.overlay_ms += one.overlay_ms;
    }
    const auto t0 = Clock::now();
    Image out = resolve(fb, s);
    stats.resolve_ms = ms_since(t0);
    if (opts.stats) *opts.stats = stats;
    return out;
}

}  // namespace subdivkit::raster
