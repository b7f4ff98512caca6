// A solution out: vertex radiosity (area-weighted mean of the patches around each vertex), the
// image through the rasterizer with those colours and no light model, and a glTF with them
// as COLOR_0 under KHR_materials_unlit.

#include "subdivkit/radiosity/radiosity.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/raster/render.h"

#include <algorithm>

namespace subdivkit::radiosity {

namespace {

/// The first patch of every object (and one past the last).
std::vector<std::size_t> first_patches(const Solution& s) {
    std::vector<std::size_t> first(s.objects.size() + 1, 0);
    for (std::size_t k = 0; k < s.objects.size(); ++k)
        first[k + 1] = first[k] + s.objects[k].mesh.triangle_count();
    if (first.back() != s.radiosity.size())
        core::fail<core::InvalidInput>("radiosity: ", s.radiosity.size(), " radiosities for ",
                                       first.back(), " patches");
    return first;
}

float clamp01(double x) { return static_cast<float>(std::clamp(x, 0.0, 1.0)); }

}  // namespace

std::vector<float> vertex_colors(const Solution& s, std::size_t k) {
    const auto first = first_patches(s);
    if (k >= s.objects.size())
        core::fail<core::InvalidInput>("radiosity::vertex_colors: object ", k, " of ",
                                       s.objects.size());
    const auto& m = s.objects[k].mesh;
    std::vector<glm::dvec3> sum(m.vertex_count(), glm::dvec3(0.0));
    std::vector<double> weight(m.vertex_count(), 0.0);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const std::size_t i = first[k] + t;
        const double a = s.patches[i].area;
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = m.indices[3 * t + static_cast<std::size_t>(c)];
            sum[v] += a * s.radiosity[i];
            weight[v] += a;
        }
    }
    std::vector<float> out(3 * m.vertex_count(), 0.0f);
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
        if (weight[v] > 0.0)
            for (int c = 0; c < 3; ++c)
                out[3 * v + static_cast<std::size_t>(c)] = clamp01(sum[v][c] / weight[v]);
    return out;
}

raster::Image render(const Solution& s, const scene::Scene& scene, int threads) {
    scene::validate(scene);
    const auto first = first_patches(s);
    const int ss = scene.ssaa;
    raster::Framebuffer fb(scene.image.width * ss, scene.image.height * ss);
    fb.clear(scene.image.background);
    scene::Scene view = scene;
    view.objects.clear();
    view.model_matrix = glm::dmat4(1.0);  // the objects are in world space already
    const bool flat = scene.shading == scene::Shading::flat;
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
        const auto& m = s.objects[k].mesh;
        if (!flat) {
            const auto colors = vertex_colors(s, k);
            raster::draw(m, view, fb, {.threads = threads, .vertex_colors = colors});
            continue;
        }
        // Flat: every patch its own three corners, all of its own B.
        core::MeshBuffers unwelded;
        std::vector<float> colors;
        unwelded.positions.reserve(9 * m.triangle_count());
        colors.reserve(9 * m.triangle_count());
        unwelded.indices.reserve(3 * m.triangle_count());
        for (std::size_t t = 0; t < m.triangle_count(); ++t) {
            const glm::dvec3& b = s.radiosity[first[k] + t];
            for (int c = 0; c < 3; ++c) {
                const std::uint32_t v = m.indices[3 * t + static_cast<std::size_t>(c)];
                for (int x = 0; x < 3; ++x) {
                    unwelded.positions.push_back(m.positions[3 * v + static_cast<std::size_t>(x)]);
                    colors.push_back(clamp01(b[x]));
                }
                unwelded.indices.push_back(static_cast<std::uint32_t>(unwelded.indices.size()));
            }
        }
        raster::draw(unwelded, view, fb, {.threads = threads, .vertex_colors = colors});
    }
    return raster::resolve(fb, ss);
}

void write_gltf(const Solution& s, const std::filesystem::path& path) {
    core::MeshBuffers merged;
    merged.attributes.push_back({"COLOR_0", 3, {}});
    auto& colors = merged.attributes.back().values;
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
        const auto& m = s.objects[k].mesh;
        const auto base = static_cast<std::uint32_t>(merged.vertex_count());
        merged.positions.insert(merged.positions.end(), m.positions.begin(), m.positions.end());
        for (const auto i : m.indices) merged.indices.push_back(base + i);
        const auto c = vertex_colors(s, k);
        colors.insert(colors.end(), c.begin(), c.end());
    }
    // No NORMAL: an unlit material needs none, and objects may or may not carry them.
    io::write_gltf(path, merged, {.material = std::nullopt, .unlit = true});
}

}  // namespace subdivkit::radiosity
