// Whitted ray tracing. Based on: T. Whitted, "An Improved Illumination Model for Shaded
// Display" (CACM 23(6), 1980), as SCENE_FORMAT.md Part 2 restricts it: mirror reflection only
// (no refraction), hard shadows from point, spot and directional lights, the local model of
// Part 1 at every hit.
//
// At a hit P (barycentric, double precision, on the triangle's plane):
//   Ng = normalize((B − A) × (C − A))        geometric normal, counter-clockwise front
//   N  = interpolated NORMAL, renormalised   (Ng for flat shading or a mesh without NORMAL)
//   back face (Ng·D > 0) with two_sided: N = −N and the back material
//   V  = Part 1's V for primary rays; −D for reflected rays (their viewer is the ray origin)
//   c  = ke + global_ambient·ka + Σ_i [ambient_i + visibility_i · direct_i]
//      + kr · trace(P', R),  R = D − 2(D·N)N,  while depth < max_depth
// and the colour is clamped once, when the primary ray returns. Secondary rays start at
// P' = P ± ε·Ng on the side the ray leaves towards; ε = epsilon_scale · max(1, max |coord|).

#include "subdivkit/trace/whitted.h"

#include "subdivkit/core/parallel.h"

#include "subdivkit/core/error.h"
#include "subdivkit/lighting/lighting.h"
#include "subdivkit/rays/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

namespace subdivkit::trace {

namespace {

using glm::dvec3;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

dvec3 safe_normalize(const dvec3& v) {
    const double len = glm::length(v);
    return len > 0.0 ? v / len : dvec3(0.0);
}

/// An object ready for shading: double-precision corners and normals, both lighting programs.
struct Prepared {
    std::vector<dvec3> p, n;  // per vertex; n empty: face normals
    const std::vector<std::uint32_t>* indices = nullptr;
    lighting::LightingProgram front, back;
    dvec3 kr_front{0.0}, kr_back{0.0};
};

struct Counters {
    std::uint64_t primary = 0, shadow = 0, reflection = 0, hits = 0, skipped_zero = 0,
                  skipped_convex = 0;
    RayRecord* record = nullptr;  // this tile's rays, when recording
};

struct Tracer {
    const scene::Scene& scene;
    const rays::Engine& engine;
    const std::vector<Prepared>& objects;
    bool flat = false;
    bool shadows = true;
    bool skip_self_shadow = false;  // a lone convex object
    double epsilon = 1e-5;
    dvec3 v_infinite{0.0};

    /// The colour seen along D from O (unclamped); `depth` 1 for primary rays.
    dvec3 trace(const rays::Ray& ray, int depth, rays::Facing accept, Counters& k) const {
        const rays::Hit hit = engine.nearest(ray, accept);
        if (!hit.found()) return scene.image.background;
        ++k.hits;
        const Prepared& o = objects[hit.mesh];
        const std::uint32_t* idx = o.indices->data() + 3 * static_cast<std::size_t>(hit.triangle);
        const dvec3 &a = o.p[idx[0]], &b = o.p[idx[1]], &c = o.p[idx[2]];
        const double w = 1.0 - hit.u - hit.v;
        const dvec3 p = w * a + hit.u * b + hit.v * c;
        const dvec3 ng = safe_normalize(glm::cross(b - a, c - a));
        const dvec3 d = glm::normalize(ray.direction);
        dvec3 n = (flat || o.n.empty())
                      ? ng
                      : safe_normalize(w * o.n[idx[0]] + hit.u * o.n[idx[1]] + hit.v * o.n[idx[2]]);
        const bool use_back = scene.two_sided && glm::dot(ng, d) > 0.0;
        if (use_back) n = -n;
        const lighting::LightingProgram& program = use_back ? o.back : o.front;
        dvec3 v;
        if (depth > 1) v = -d;
        else v = scene.local_viewer ? safe_normalize(scene.camera.eye - p) : v_infinite;

        // Leaves P on the side of the geometric plane that `towards` points to.
        auto departure = [&](const dvec3& towards) {
            return p + (glm::dot(ng, towards) >= 0.0 ? epsilon : -epsilon) * ng;
        };
        std::size_t asked = 0;
        auto visible = [&](const lighting::PreparedLight& l) {
            ++asked;
            if (skip_self_shadow) {
                ++k.skipped_convex;
                return true;
            }
            rays::Ray s;
            if (!shadow_ray(l, p, ng, epsilon, s)) return true;
            ++k.shadow;
            if (k.record) k.record->shadow.push_back(s);
            return !engine.occluded(s);
        };
        dvec3 color = shadows
                          ? program.shade_unclamped(p, n, v, visible)
                          : program.shade_unclamped(p, n, v, [](const lighting::PreparedLight&) {
                                return true;
                            });
        if (shadows) k.skipped_zero += program.lights.size() - asked;

        const dvec3& kr = use_back ? o.kr_back : o.kr_front;
        if (kr != dvec3(0.0) && depth < scene.raytrace.max_depth) {
            rays::Ray r;
            r.direction = d - 2.0 * glm::dot(d, n) * n;
            r.origin = departure(r.direction);
            ++k.reflection;
            if (k.record) k.record->reflection.push_back(r);
            color += kr * trace(r, depth + 1, rays::Facing::any, k);
        }
        return color;
    }
};

}  // namespace

bool shadow_ray(const lighting::PreparedLight& l, const dvec3& p, const dvec3& ng, double epsilon,
                rays::Ray& s) {
    // Leaves P on the side of the geometric plane that `towards` points to.
    auto departure = [&](const dvec3& towards) {
        return p + (glm::dot(ng, towards) >= 0.0 ? epsilon : -epsilon) * ng;
    };
    s = rays::Ray{};
    if (l.positional) {
        s.origin = departure(l.position - p);
        const dvec3 delta = l.position - s.origin;
        const double dist = glm::length(delta);
        s.direction = delta / dist;
        s.t_max = dist - epsilon;  // the open segment to the light
        return s.t_max > 0.0;
    }
    s.origin = departure(l.direction);
    s.direction = l.direction;
    return true;
}

raster::Image render(std::span<const assembly::Object> objects, const scene::Scene& scene,
                     const TraceOptions& opts) {
    scene::validate(scene);
    if (scene.shading == scene::Shading::gouraud)
        core::fail<core::InvalidInput>("shading: \"gouraud\" is not defined for ray tracing");
    if (opts.tile_size < 4 || opts.tile_size > 4096)
        core::fail<core::InvalidInput>("trace::render: tile size ", opts.tile_size,
                                       " is outside [4, 4096]");
    TraceStats stats;
    const int threads = opts.threads > 0
                            ? opts.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

    // ---- build: the engine and the shading data of every object -----------------------------
    auto t0 = Clock::now();
    std::vector<core::MeshBuffers> meshes;
    meshes.reserve(objects.size());
    for (const auto& o : objects) meshes.push_back(o.mesh);
    const rays::Engine engine(meshes);
    std::vector<Prepared> prepared(objects.size());
    double extent = 1.0;
    for (std::size_t i = 0; i < objects.size(); ++i) {
        const auto& m = objects[i].mesh;
        Prepared& p = prepared[i];
        p.p.resize(m.vertex_count());
        for (std::size_t v = 0; v < m.vertex_count(); ++v) {
            p.p[v] = dvec3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
            extent = std::max({extent, std::abs(p.p[v].x), std::abs(p.p[v].y), std::abs(p.p[v].z)});
        }
        if (m.has_normals()) {
            p.n.resize(m.vertex_count());
            for (std::size_t v = 0; v < m.vertex_count(); ++v)
                p.n[v] = safe_normalize(dvec3(m.normals[3 * v], m.normals[3 * v + 1],
                                              m.normals[3 * v + 2]));
        }
        p.indices = &m.indices;
        const scene::Material& back = objects[i].back_material ? *objects[i].back_material
                                                               : objects[i].material;
        p.front = lighting::prepare_lighting(scene, objects[i].material);
        p.back = lighting::prepare_lighting(scene, back);
        p.kr_front = objects[i].material.kr;
        p.kr_back = back.kr;
    }
    stats.triangles = engine.triangle_count();
    stats.build_ms = ms_since(t0);

    // ---- trace: tiles of the sample grid across threads -------------------------------------
    t0 = Clock::now();
    const int s = scene.ssaa;
    raster::Framebuffer fb(scene.image.width * s, scene.image.height * s);
    const Tracer tracer{.scene = scene,
                        .engine = engine,
                        .objects = prepared,
                        .flat = scene.shading == scene::Shading::flat,
                        .shadows = scene.raytrace.shadows,
                        .skip_self_shadow = objects.size() == 1 && objects[0].convex,
                        .epsilon = epsilon_scale * extent,
                        .v_infinite = -glm::normalize(scene.camera.target - scene.camera.eye)};
    const auto& cam = scene.camera;
    const glm::dmat3 eye_to_world = glm::inverse(glm::dmat3(scene::view_matrix(cam)));
    const dvec3 forward = glm::normalize(cam.target - cam.eye);
    const double tan_half = std::tan(glm::radians(cam.fovy) / 2.0);
    const double aspect = scene::aspect_ratio(scene);
    const rays::Facing accept = scene.cull == scene::Cull::back    ? rays::Facing::front
                                : scene.cull == scene::Cull::front ? rays::Facing::back
                                                                   : rays::Facing::any;
    const int width = fb.width(), height = fb.height(), tile = opts.tile_size;
    const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
    const int tile_count = tiles_x * tiles_y;
    std::vector<Counters> tile_counters(static_cast<std::size_t>(tile_count));
    std::vector<RayRecord> tile_records(opts.record ? static_cast<std::size_t>(tile_count) : 0);
    for (std::size_t i = 0; i < tile_records.size(); ++i)
        tile_counters[i].record = &tile_records[i];
    // One tile a chunk: each tile writes only its own pixels and counters, so the image and the
    // summed counts do not depend on the thread count.
    core::ProgressStage progress(opts.progress, "tiles traced",
                                 static_cast<std::uint64_t>(tile_count));
    core::parallel_for(
        static_cast<std::size_t>(tile_count), 1, threads, [&](std::size_t begin, std::size_t end) {
            for (int i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
                Counters& k = tile_counters[static_cast<std::size_t>(i)];
                const int x0 = (i % tiles_x) * tile, y0 = (i / tiles_x) * tile;
                for (int y = y0; y < std::min(height, y0 + tile); ++y)
                    for (int x = x0; x < std::min(width, x0 + tile); ++x) {
                        // The sample centre in NDC, as the rasterizer maps samples (row 0 at the top).
                        const double x_ndc = 2.0 * (x + 0.5) / width - 1.0;
                        const double y_ndc = 1.0 - 2.0 * (y + 0.5) / height;
                        const dvec3 d_eye(x_ndc * tan_half * aspect, y_ndc * tan_half, -1.0);
                        rays::Ray ray;
                        ray.origin = cam.eye;
                        ray.direction = glm::normalize(eye_to_world * d_eye);
                        const double along = glm::dot(ray.direction,
                                                      forward);  // > 0 inside the frustum
                        ray.t_min = cam.near / along;
                        ray.t_max = cam.far / along;
                        ++k.primary;
                        if (k.record) k.record->primary.push_back(ray);
                        fb.color(x, y) =
                            glm::vec3(glm::clamp(tracer.trace(ray, 1, accept, k), 0.0, 1.0));
                    }
                progress.advance();
            }
        });
    for (const auto& k : tile_counters) {
        stats.primary += k.primary;
        stats.shadow += k.shadow;
        stats.reflection += k.reflection;
        stats.hits += k.hits;
        stats.shadow_skipped_zero += k.skipped_zero;
        stats.shadow_skipped_convex += k.skipped_convex;
    }
    stats.trace_ms = ms_since(t0);
    if (opts.record) {
        *opts.record = {};
        for (auto& r : tile_records) {
            opts.record->primary.insert(opts.record->primary.end(), r.primary.begin(),
                                        r.primary.end());
            opts.record->shadow.insert(opts.record->shadow.end(), r.shadow.begin(), r.shadow.end());
            opts.record->reflection.insert(opts.record->reflection.end(), r.reflection.begin(),
                                           r.reflection.end());
        }
    }

    t0 = Clock::now();
    raster::Image out = raster::resolve(fb, s);
    stats.resolve_ms = ms_since(t0);
    if (opts.stats) *opts.stats = stats;
    return out;
}

}  // namespace subdivkit::trace
