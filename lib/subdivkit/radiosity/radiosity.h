#pragma once
// Radiosity over the subdivided patches (docs/SCENE_FORMAT.md Part 2, `method: radiosity`):
// every triangle of every assembled object is one patch, lit on its front side only, and
//     B_i = e_i + ρ_i (D_i + Σ_j F_ij B_j)          per channel, ρ = kd, e = ke,
// with D_i the direct light of the scene's point, spot and directional lights at the centroid
// (lighting::LightingProgram with shadow rays, as the ray tracer shades) and F_ij the form
// factor with visibility.
//
// Form factors are ray cast on rays::Engine: K rays from each patch (quasi-random points on it,
// cosine-weighted directions) estimate row i, F̂_ij = (rays of i whose nearest hit is the front
// of j) / K, an unbiased estimate of (1/A_i) ∫∫ cos θ_i cos θ_j V / (π r²). The estimate is then
// made reciprocal, G_ij = (A_i F̂_ij + A_j F̂_ji) / 2, and balanced (symmetric Sinkhorn scaling,
// G_ij s_i s_j) so that each row sums to the closure its own rays measured; F_ij = G_ij / A_i.
// So A_i F_ij = A_j F_ji holds exactly, Σ_j F_ij = 1 in a closed room (every ray hits a front
// face), and the energy balance holds to the solver's tolerance. The rows are sparse (at most
// 2K entries each), never the dense N × N matrix: memory grows as N · K.
//
// The system is solved by Jacobi iteration on those rows (a gathering pass per iteration,
// deterministic for any thread count), stopping when the residual
// max_i,c |B_i − e_i − ρ_i(D_i + Σ_j F_ij B_j)| / max_i,c B_i is at most radiosity.tolerance.

#include "subdivkit/assembly/assembly.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/rays/engine.h"
#include "subdivkit/scene/scene.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace subdivkit::radiosity {

/// One patch: a triangle of an assembled object, in world space, front side only.
struct Patch {
    glm::dvec3 p0{0.0}, p1{0.0}, p2{0.0};  // counter-clockwise seen from the front
    glm::dvec3 normal{0.0};                // unit geometric normal (zero for a degenerate one)
    double area = 0.0;
    std::uint32_t object = 0;  // index into the objects
    glm::dvec3 centroid() const { return (p0 + p1 + p2) / 3.0; }
};

/// The patches of `objects`, object after object, each object's triangles in index order.
std::vector<Patch> make_patches(std::span<const assembly::Object> objects);

/// Form factors in compressed rows: F_ij = values[k] for j = columns[k], k in
/// [rows[i], rows[i + 1]), columns ascending within a row.
struct FormFactors {
    std::vector<std::uint64_t> rows{0};
    std::vector<std::uint32_t> columns;
    std::vector<double> values;
    std::size_t patches() const { return rows.size() - 1; }
    std::size_t nonzeros() const { return columns.size(); }
    /// Σ_j F_ij.
    double row_sum(std::size_t i) const;
    /// F_ij (0 when not stored).
    double at(std::size_t i, std::size_t j) const;
};

/// What casting and balancing the form factors did.
struct FormFactorStats {
    std::uint64_t rays = 0;        // cast
    std::uint64_t front_hits = 0;  // rays whose nearest hit is a patch's front
    std::uint64_t back_hits = 0;   // ... a patch's back (absorbed: no light leaves a back)
    std::uint64_t misses = 0;      // ... nothing (escaped)
    double trace_ms = 0, balance_ms = 0;
    /// Of the raw ray estimate F̂: Σ_ij |A_i F̂_ij − A_j F̂_ji| / Σ_ij A_i F̂_ij (0 for exact form
    /// factors; the Monte Carlo error that making them reciprocal removes).
    double raw_reciprocity_error = 0;
    /// After balancing: max_i |Σ_j F_ij − ĉ_i|, ĉ_i the closure patch i's own rays measured,
    /// and the balancing iterations it took.
    double closure_error = 0;
    int balance_iterations = 0;
};

struct FormFactorOptions {
    int rays = 256;   // per patch, ≥ 1
    int threads = 0;  // 0: one per core
    /// Ray origins leave the patch by this much along its normal (world units).
    double epsilon = 1e-5;
    FormFactorStats* stats = nullptr;
    /// Filled with every ray cast (patch i's rays at [i·rays, (i + 1)·rays); zero-area patches
    /// get empty rays): for measuring the engine alone on exactly these rays (the benchmark's
    /// bound). Costs 56 bytes a ray.
    std::vector<rays::Ray>* record = nullptr;
};

/// The raw ray estimate F̂ (rows: patch i's rays), nothing else.
/// \throw core::InvalidInput for rays < 1.
FormFactors cast_form_factors(const rays::Engine& engine, std::span<const Patch> patches,
                              const FormFactorOptions& opts = {});

/// F̂ made reciprocal and balanced to its own row sums (see the file comment).
FormFactors reciprocal_form_factors(const FormFactors& raw, std::span<const Patch> patches,
                                    FormFactorStats* stats = nullptr);

/// cast_form_factors then reciprocal_form_factors.
FormFactors form_factors(const rays::Engine& engine, std::span<const Patch> patches,
                         const FormFactorOptions& opts = {});

/// Bytes the solve needs per patch at `rays` rays a patch (form factors, ray hits, patch
/// data), the figure the memory budget is checked against.
std::uint64_t bytes_per_patch(int rays);

/// One iteration of the solve: the residual of the current B (before this iteration's update)
/// and the power it would still add, Σ_i A_i · mean_c |r_i,c| ("energy still unshot").
struct Iteration {
    int iteration = 0;
    double residual = 0;
    double unshot = 0;
};

/// Power (Σ area · value, per channel) by where it goes; at the solution
/// emitted + direct = absorbed + escaped, to the tolerance.
struct EnergyBalance {
    glm::dvec3 emitted{0.0};   // Σ A_i e_i
    glm::dvec3 direct{0.0};    // Σ A_i D_i: reaching the patches from the lights
    glm::dvec3 absorbed{0.0};  // Σ A_i (1 − ρ_i)(D_i + H_i), H_i = Σ_j F_ij B_j
    glm::dvec3 escaped{0.0};   // Σ A_i B_i (1 − Σ_j F_ij): leaving through misses and backs
    /// max_c |emitted + direct − absorbed − escaped| / (emitted + direct) (0 when dark).
    double relative_error() const;
};

struct SolveStats {
    std::size_t objects = 0, patches = 0;
    std::uint64_t nonzeros = 0;      // stored form factors
    std::uint64_t memory_bytes = 0;  // the estimate checked against the budget
    std::uint64_t shadow_rays = 0;   // direct light
    double assembly_ms = 0, build_ms = 0, direct_ms = 0, solve_ms = 0;
    FormFactorStats form_factors;
    int iterations = 0;
    double residual = 0;
    std::vector<Iteration> history;  // one entry per residual computed
    EnergyBalance energy;
    double total_ms() const {
        return assembly_ms + build_ms + direct_ms + form_factors.trace_ms +
               form_factors.balance_ms + solve_ms;
    }
};

struct SolveOptions {
    int threads = 0;                           // 0: one per core
    std::vector<rays::Ray>* record = nullptr;  // the form-factor rays (FormFactorOptions::record)
    /// Memory the solve may use; a scene with more patches than fit is refused before its
    /// form factors (or its meshes, when the assembly can tell) are allocated.
    std::uint64_t memory_budget = std::uint64_t{1} << 30;
    /// The solve's progress (see solve_system); empty: none.
    core::ProgressFn progress = {};
};

/// A solved scene: its objects, patches and the radiosity of each patch.
struct Solution {
    std::vector<assembly::Object> objects;
    std::vector<Patch> patches;
    std::vector<glm::dvec3> radiosity;  // B per patch, unclamped
    std::vector<glm::dvec3> direct;     // D per patch
    SolveStats stats;
};

/// Solves `objects` under `scene` (lights, radiosity options; objects carry their materials).
/// \throw core::InvalidInput for an invalid scene, a reflectance kd outside [0, 1] (its
///        object's key path named), more patches than the memory budget allows (count and
///        budget in the message, nothing allocated), or a residual still above the tolerance
///        after radiosity.max_iterations.
Solution solve(std::vector<assembly::Object> objects, const scene::Scene& scene,
               const SolveOptions& opts = {});

/// Assembles `scene` (with `model`, the command-line mesh, as one more object) and solves it.
/// The assembly's own triangle budget is lowered to what the memory budget allows, so an
/// oversized sphere is refused before it is generated.
Solution solve_scene(const scene::Scene& scene, const core::MeshBuffers* model = nullptr,
                     const SolveOptions& opts = {});

/// The Jacobi iteration alone on given form factors: B for patch areas `area` (for the unshot
/// energy), emission `e`, reflectance `rho`, direct light `d` (per patch). Fills stats.iterations, residual, history.
/// Reports to `progress` after each residual, as stage "solve" counting tenths of a decade of
/// residual gained from the first residual towards `tolerance` (Jacobi converges
/// geometrically, so the count grows about linearly in time), with the iteration, residual
/// and unshot energy as the stage's detail (core::progress_detail_separator).
/// \throw core::InvalidInput for arrays of different lengths or a residual above `tolerance`
///        after `max_iterations`.
std::vector<glm::dvec3> solve_system(const FormFactors& f, std::span<const double> area,
                                     std::span<const glm::dvec3> e, std::span<const glm::dvec3> rho,
                                     std::span<const glm::dvec3> d, double tolerance,
                                     int max_iterations, int threads, SolveStats& stats,
                                     const core::ProgressFn& progress = {});

/// Where the power of solution `b` goes under form factors `f` (arrays as solve_system's).
EnergyBalance energy_balance(const FormFactors& f, std::span<const double> area,
                             std::span<const glm::dvec3> e, std::span<const glm::dvec3> rho,
                             std::span<const glm::dvec3> d, std::span<const glm::dvec3> b);

/// Object `k`'s vertex colours (rgb triples): each vertex the area-weighted mean B of the
/// patches around it, clamped to [0, 1].
std::vector<float> vertex_colors(const Solution& solution, std::size_t k);

/// The image of the solution through the rasterizer (scene's camera, image, cull, ssaa):
/// Gouraud-interpolated vertex radiosity, or each patch's own B with `flat` shading.
raster::Image render(const Solution& solution, const scene::Scene& scene, int threads = 0);

/// Every object merged into one glTF mesh with the vertex colours as COLOR_0 and a
/// KHR_materials_unlit material (io::write_gltf: .glb or .gltf, atomic).
void write_gltf(const Solution& solution, const std::filesystem::path& path);

}  // namespace subdivkit::radiosity
