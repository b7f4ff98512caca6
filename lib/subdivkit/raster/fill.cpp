// The fill stage: each tile's triangles in mesh order, tiles across threads. Based on: Pineda,
// "A Parallel Algorithm for Polygon Rasterization" (SIGGRAPH 1988) for edge functions; the
// OpenGL 4.6 specification §14.6 (polygon rasterization, perspective-correct interpolation)
// and Direct3D's top-left fill rule. A tile is written by one thread only (core::parallel_for,
// one tile a chunk) and sees its triangles in mesh order, so the image does not depend on the
// thread count.

#include "subdivkit/raster/pipeline.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>

#include <immintrin.h>

#include "subdivkit/core/parallel.h"

namespace subdivkit::raster::detail {

namespace {

struct Tile {
    int x0, y0, x1, y1;  // samples [x0, x1) × [y0, y1)
};

/// Deferred Phong: what the fragment that last passed the depth test left at each sample of
/// the tile being filled (program null: none), shaded after the tile's last triangle; the
/// world point and normal a plane a coordinate, as shade_phong reads them.
struct Pending {
    std::vector<const LightingProgram*> program;
    std::vector<double> px, py, pz, nx, ny,
        nz;                  // world point, interpolated normal (not normalised)
    std::size_t stride = 0;  // samples per row of the tile
    int x0 = 0, y0 = 0;      // the tile's first sample
    std::size_t at(int x, int y) const {
        return static_cast<std::size_t>(y - y0) * stride + static_cast<std::size_t>(x - x0);
    }
    void resize(std::size_t n) {
        if (program.size() >= n) return;
        program.assign(n, nullptr);
        for (auto* a : {&px, &py, &pz, &nx, &ny, &nz}) a->resize(n);
    }
    void set(std::size_t j, const LightingProgram* p, const std::array<double, 6>& pn) {
        program[j] = p;
        px[j] = pn[0], py[j] = pn[1], pz[j] = pn[2];
        nx[j] = pn[3], ny[j] = pn[4], nz[j] = pn[5];
    }
    PhongInputs inputs() const {
        return {px.data(), py.data(), pz.data(), nx.data(), ny.data(), nz.data()};
    }
};

/// Colour and depth of the samples of one tile, wherever they live: the framebuffer (draw())
/// or a thread's scratch tile (render()); `pending` for deferred Phong.
struct Target {
    glm::vec3* color;
    float* depth;
    std::size_t stride;  // samples per row
    int x0, y0;          // the sample at color[0]
    Pending* pending = nullptr;
    std::size_t at(int x, int y) const {
        return static_cast<std::size_t>(y - y0) * stride + static_cast<std::size_t>(x - x0);
    }
};

/// A triangle's box clipped to a tile, [x0, x1] × [y0, y1] (empty: x0 > x1 or y0 > y1), and its
/// three edge functions at the box's first sample with their steps per sample and top-left
/// biases. Edge k runs from corner k+1 to corner k+2; its function is the weight of corner k.
struct EdgeWalk {
    int x0, x1, y0, y1;
    std::array<std::int64_t, 3> step_x{}, step_y{}, row{}, bias{};
    EdgeWalk(const ScreenTriangle& t, const Tile& tile)
        : x0(std::max(t.x0, tile.x0)), x1(std::min(t.x1, tile.x1 - 1)), y0(std::max(t.y0, tile.y0)),
          y1(std::min(t.y1, tile.y1 - 1)) {
        if (empty()) return;
        const std::int64_t sx = std::int64_t{x0} * subpixel + half_subpixel;
        const std::int64_t sy = std::int64_t{y0} * subpixel + half_subpixel;
        for (int k = 0; k < 3; ++k) {
            const EdgeFunction e(t.x, t.y, k, sx, sy);
            step_x[k] = e.step_x;
            step_y[k] = e.step_y;
            row[k] = e.value;
            bias[k] = e.bias;
        }
    }
    bool empty() const { return x0 > x1 || y0 > y1; }
    /// Whether every edge value over the box widened by `pad` samples to the right is below
    /// 2^52 in magnitude, so that doubles hold it exactly and add its steps exactly (a
    /// function linear in x and y is largest at a corner of the box).
    bool exact_in_doubles(int pad) const {
        const std::int64_t w = x1 + pad - x0, h = y1 - y0;
        for (int k = 0; k < 3; ++k)
            for (const std::int64_t i : {std::int64_t{0}, w})
                for (const std::int64_t j : {std::int64_t{0}, h}) {
                    const std::int64_t v = row[k] + i * step_x[k] + j * step_y[k];
                    if (v >= (std::int64_t{1} << 52) || v <= -(std::int64_t{1} << 52)) return false;
                }
        return true;
    }
};

/// Fills one triangle's samples inside one tile. The three edge functions are exact integers;
/// a sample on an edge belongs to the triangle only when that edge is a top or a left edge.
template <Mode M, bool Perspective, bool LocalViewer, bool Deferred = false>
std::uint64_t fill_triangle(const SetupChunk& chunk, std::uint32_t index, const Tile& tile,
                            const DrawContext& ctx, const Target& fb) {
    const ScreenTriangle& t = chunk.screen[index];
    EdgeWalk walk(t, tile);
    if (walk.empty()) return 0;
    const auto& [x0, x1, y0, y1, step_x, step_y, row_start, bias] = walk;
    std::array<std::int64_t, 3> row = row_start;
    const double inv_area = 1.0 / static_cast<double>(t.area);
    std::uint64_t fragments = 0;
    for (int y = y0; y <= y1; ++y) {
        std::array<std::int64_t, 3> e = row;
        for (int x = x0; x <= x1; ++x) {
            if (((e[0] + bias[0]) | (e[1] + bias[1]) | (e[2] + bias[2])) >= 0) {
                const SampleWeights w(e, inv_area);
                const float depth = w.depth(t);
                const std::size_t i = fb.at(x, y);
                float& stored = fb.depth[i];
                if (depth < stored) {
                    stored = depth;
                    ++fragments;
                    if constexpr (M == Mode::flat) {
                        fb.color[i] = chunk.flat_color[index];
                    } else {
                        const std::array<double, 3> b = w.attribute<Perspective>(t);
                        if constexpr (M == Mode::gouraud) {
                            fb.color[i] = gouraud_color(chunk.color[index], b);
                        } else if constexpr (Deferred) {
                            Pending& pending = *fb.pending;
                            const std::size_t j = pending.at(x, y);
                            const PhongCorners& a = chunk.phong[index];
                            pending.set(j, a.program, phong_inputs(a, b));
                        } else {
                            const PhongCorners& a = chunk.phong[index];
                            const dvec3 p = b[0] * a.p_world[0] + b[1] * a.p_world[1] +
                                            b[2] * a.p_world[2];
                            const dvec3 n = safe_normalize(
                                b[0] * a.n_world[0] + b[1] * a.n_world[1] + b[2] * a.n_world[2]);
                            dvec3 v;
                            if constexpr (LocalViewer) v = safe_normalize(ctx.eye - p);
                            else v = ctx.v_infinite;
                            fb.color[i] = glm::vec3(a.program->shade(p, n, v));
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

/// A small triangle's sample, interpolated in set-up: the depth test and the write of
/// fill_triangle at that sample.
template <bool Deferred>
std::uint64_t put_point(const SetupChunk& chunk, std::uint32_t index, const Target& fb) {
    const SamplePoint& p = chunk.points[index];
    const std::size_t i = fb.at(p.x, p.y);
    float& stored = fb.depth[i];
    if (!(p.depth < stored)) return 0;
    stored = p.depth;
    if constexpr (Deferred) {
        const PhongSample& s = chunk.point_phong[index];
        fb.pending->set(fb.pending->at(p.x, p.y), s.program, s.pn);
    } else {
        fb.color[i] = p.color;
    }
    return 1;
}

using FillFunction = std::uint64_t (*)(const SetupChunk&, std::uint32_t, const Tile&,
                                       const DrawContext&, const Target&);

// ---- the lane walk: four samples of a row a step, in AVX2 --------------------------------------
// Each lane runs the scalar fill_triangle's IEEE operations in its order (no FMA) on the same
// values: the edge functions are exact integers held in doubles (EdgeWalk::exact_in_doubles,
// else the scalar walk), so coverage, depth and the interpolated attributes are the scalar
// walk's bits. Compiled for AVX2 and chosen only where the CPU has it (simd_level); without
// AVX2 the fill is the scalar walk.

SUBDIVKIT_TARGET_AVX2_BEGIN

namespace fill_avx2 {

/// Four doubles, one a lane, with the compiler's + · / of vector types (one IEEE operation a
/// lane, as _mm256_add_pd and the others).
using D = __m256d;
constexpr int lanes = 4;
inline D splat(double a) { return _mm256_set1_pd(a); }
/// Lane l: l · step (exact for the integer steps of an edge function).
inline D ramp(double step) { return _mm256_set_pd(3.0 * step, 2.0 * step, step, 0.0); }
/// Bit l: lane l of a ≥ lane l of b.
inline int ge_mask(D a, D b) { return _mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_GE_OQ)); }
/// The lanes rounded to float, into out[0..lanes).
inline void to_floats(D a, float* out) { _mm_storeu_ps(out, _mm256_cvtpd_ps(a)); }
/// Bit l: a[l] < b[l].
inline int less(const float* a, const float* b) {
    return _mm_movemask_ps(_mm_cmplt_ps(_mm_loadu_ps(a), _mm_loadu_ps(b)));
}

/// fill_triangle<M, Perspective, false, Deferred>, `lanes` samples a step.
template <Mode M, bool Perspective, bool Deferred>
std::uint64_t fill(const SetupChunk& chunk, std::uint32_t index, const Tile& tile,
                   const DrawContext& ctx, const Target& fb) {
    const ScreenTriangle& t = chunk.screen[index];
    const EdgeWalk walk(t, tile);
    if (walk.empty()) return 0;
    if (!walk.exact_in_doubles(lanes))
        return fill_triangle<M, Perspective, false, Deferred>(chunk, index, tile, ctx, fb);
    const D inv_area = splat(1.0 / static_cast<double>(t.area));
    D ramp_x[3], step[3], need[3], z[3], inv_w[3];
    for (int k = 0; k < 3; ++k) {
        ramp_x[k] = ramp(static_cast<double>(walk.step_x[k]));  // lane l: l · step, exact
        step[k] = splat(static_cast<double>(walk.step_x[k] * lanes));
        need[k] = splat(static_cast<double>(-walk.bias[k]));  // e + bias ≥ 0 ⟺ e ≥ −bias
        z[k] = splat(t.z[k]);
        inv_w[k] = splat(t.inv_w[k]);
    }
    constexpr int full = (1 << lanes) - 1;
    std::uint64_t fragments = 0;
    std::array<std::int64_t, 3> row = walk.row;
    for (int y = walk.y0; y <= walk.y1; ++y) {
        D e[3];
        for (int k = 0; k < 3; ++k) {
            e[k] = splat(static_cast<double>(row[k])) + ramp_x[k];
            row[k] += walk.step_y[k];
        }
        for (int x = walk.x0; x <= walk.x1;
             x += lanes, e[0] = e[0] + step[0], e[1] = e[1] + step[1], e[2] = e[2] + step[2]) {
            const int left = walk.x1 - x + 1;
            const int valid = left >= lanes ? full : (1 << left) - 1;
            int mask = ge_mask(e[0], need[0]) & ge_mask(e[1], need[1]) & ge_mask(e[2], need[2]) &
                       valid;
            if (!mask) continue;
            const D l0 = e[0] * inv_area, l1 = e[1] * inv_area, l2 = e[2] * inv_area;
            alignas(32) float depth[lanes];
            to_floats((l0 * z[0] + l1 * z[1]) + l2 * z[2], depth);
            const std::size_t i = fb.at(x, y);
            float* stored = fb.depth + i;
            if (valid == full) {
                mask &= less(depth, stored);
            } else {
                for (int l = 0; l < lanes; ++l)  // only the row's own samples: past x1 is
                    if ((mask >> l & 1) && !(depth[l] < stored[l])) mask &= ~(1 << l);  // not ours
            }
            if (!mask) continue;
            fragments += static_cast<std::uint64_t>(std::popcount(static_cast<unsigned>(mask)));
            if (mask == full) {
                std::memcpy(stored, depth, sizeof depth);
            } else {
                for (int l = 0; l < lanes; ++l)
                    if (mask >> l & 1) stored[l] = depth[l];
            }
            if constexpr (M == Mode::flat) {
                for (int l = 0; l < lanes; ++l)
                    if (mask >> l & 1) fb.color[i + l] = chunk.flat_color[index];
            } else {
                D b0 = l0, b1 = l1, b2 = l2;
                if constexpr (Perspective) {
                    b0 = b0 * inv_w[0];
                    b1 = b1 * inv_w[1];
                    b2 = b2 * inv_w[2];
                    const D s = splat(1.0) / ((b0 + b1) + b2);
                    b0 = b0 * s;
                    b1 = b1 * s;
                    b2 = b2 * s;
                }
                // (b0 · a0 + b1 · a1) + b2 · a2 of one coordinate of the corner attributes
                auto blend = [&](double a0, double a1, double a2) {
                    return (b0 * splat(a0) + b1 * splat(a1)) + b2 * splat(a2);
                };
                if constexpr (M == Mode::gouraud) {
                    const std::array<dvec3, 3>& c = chunk.color[index];
                    alignas(32) float r[3][lanes];  // glm::vec3(dvec3): each rounded to float
                    for (int k = 0; k < 3; ++k) to_floats(blend(c[0][k], c[1][k], c[2][k]), r[k]);
                    for (int l = 0; l < lanes; ++l)
                        if (mask >> l & 1) fb.color[i + l] = glm::vec3(r[0][l], r[1][l], r[2][l]);
                } else {
                    static_assert(Deferred, "immediate Phong shades in the scalar walk");
                    const PhongCorners& a = chunk.phong[index];
                    Pending& pending = *fb.pending;
                    const std::size_t j = pending.at(x, y);
                    double* const plane[6] = {&pending.px[j], &pending.py[j], &pending.pz[j],
                                              &pending.nx[j], &pending.ny[j], &pending.nz[j]};
                    alignas(32) double r[6][lanes];
                    for (int k = 0; k < 3; ++k) {
                        const D p = blend(a.p_world[0][k], a.p_world[1][k], a.p_world[2][k]);
                        const D n = blend(a.n_world[0][k], a.n_world[1][k], a.n_world[2][k]);
                        if (mask == full) {
                            _mm256_storeu_pd(plane[k], p);
                            _mm256_storeu_pd(plane[3 + k], n);
                        } else {
                            _mm256_store_pd(r[k], p);
                            _mm256_store_pd(r[3 + k], n);
                        }
                    }
                    for (int l = 0; l < lanes; ++l) {
                        if (!(mask >> l & 1)) continue;
                        pending.program[j + l] = a.program;
                        if (mask != full)
                            for (int k = 0; k < 6; ++k) plane[k][l] = r[k][l];
                    }
                }
            }
        }
    }
    _mm256_zeroupper();  // for the SSE code after it, whatever paths the compiler's own took
    return fragments;
}

/// The lane walk for `c` (null: immediate Phong, which shades in the scalar walk).
FillFunction choose(const DrawContext& c) {
    if (c.mode == Mode::phong && !c.deferred) return nullptr;
    // [mode][perspective]; flat interpolates nothing
    static constexpr FillFunction by_mode[3][2] = {
        {&fill<Mode::flat, false, false>, &fill<Mode::flat, false, false>},
        {&fill<Mode::gouraud, false, false>, &fill<Mode::gouraud, true, false>},
        {&fill<Mode::phong, false, true>, &fill<Mode::phong, true, true>}};
    return by_mode[static_cast<int>(c.mode)][c.perspective ? 1 : 0];
}

}  // namespace fill_avx2

SUBDIVKIT_TARGET_AVX2_END

std::atomic<bool> scalar_fill{false};  // force_scalar_fill

FillFunction choose_fill(const DrawContext& c) {
    if (!scalar_fill.load(std::memory_order_relaxed) && simd_level() == Simd::avx2)
        if (const FillFunction f = fill_avx2::choose(c)) return f;
    switch (c.mode) {
        case Mode::flat: return &fill_triangle<Mode::flat, false, false>;
        case Mode::gouraud:
            return c.perspective ? &fill_triangle<Mode::gouraud, true, false>
                                 : &fill_triangle<Mode::gouraud, false, false>;
        case Mode::phong:
            if (c.deferred)
                return c.perspective ? &fill_triangle<Mode::phong, true, false, true>
                                     : &fill_triangle<Mode::phong, false, false, true>;
            if (c.perspective)
                return c.local_viewer ? &fill_triangle<Mode::phong, true, true>
                                      : &fill_triangle<Mode::phong, true, false>;
            return c.local_viewer ? &fill_triangle<Mode::phong, false, true>
                                  : &fill_triangle<Mode::phong, false, false>;
    }
    return nullptr;
}

/// Deferred Phong: shades the samples `pending` holds for `tile` into `target`, one batch per
/// lighting program (front, back), and leaves `pending` empty. The batches' arrays keep their
/// size between tiles and are written by index (no push_back in the scan of every sample).
void shade_pending(Pending& pending, const Tile& tile, const Target& target,
                   const DrawContext& ctx) {
    struct Batch {
        const LightingProgram* program = nullptr;
        std::size_t count = 0;
        std::vector<std::uint32_t> sample;  // indices into pending
        std::vector<std::size_t> where;     // indices into target.color
        std::vector<glm::vec3> color;
    };
    thread_local std::vector<Batch> batches(2);
    const std::size_t width = static_cast<std::size_t>(tile.x1 - tile.x0);
    const std::size_t samples = width * static_cast<std::size_t>(tile.y1 - tile.y0);
    for (auto& b : batches) {
        b.program = nullptr;
        b.count = 0;
    }
    const LightingProgram* last = nullptr;  // the program of the batch `current`
    Batch* current = nullptr;
    for (int y = tile.y0; y < tile.y1; ++y) {
        const std::size_t j0 = pending.at(tile.x0, y);
        const std::size_t where0 = target.at(tile.x0, y);
        const LightingProgram** program = pending.program.data() + j0;
        for (std::size_t x = 0; x < width; ++x) {
            const LightingProgram* p = program[x];
            if (!p) continue;
            if (p != last) {
                std::size_t k = 0;
                while (k < batches.size() && batches[k].program && batches[k].program != p) ++k;
                if (k == batches.size()) batches.emplace_back();
                current = &batches[k];
                if (!current->program) {
                    current->program = p;
                    if (current->sample.size() < samples) {
                        current->sample.resize(samples);
                        current->where.resize(samples);
                    }
                }
                last = p;
            }
            current->sample[current->count] = static_cast<std::uint32_t>(j0 + x);
            current->where[current->count++] = where0 + x;
        }
        std::fill_n(program, width, nullptr);
    }
    const PhongInputs in = pending.inputs();
    for (auto& b : batches) {
        if (!b.program) continue;
        if (b.color.size() < b.count) b.color.resize(b.count);
        shade_phong(*b.program, ctx, b.count, b.sample.data(), in, b.color.data());
        for (std::size_t i = 0; i < b.count; ++i) target.color[b.where[i]] = b.color[i];
    }
}

}  // namespace

void force_scalar_fill(bool scalar) { scalar_fill.store(scalar, std::memory_order_relaxed); }

std::uint64_t fill_tiles(std::span<const FillPass> passes, const TileGrid& grid, int threads,
                         const FillOutput& out, core::ProgressStage* progress) {
    std::vector<FillFunction> fills;
    bool nothing = true;
    for (const FillPass& pass : passes) {
        fills.push_back(choose_fill(*pass.ctx));
        nothing = nothing && pass.setup->empty();
    }
    const int tile_count = grid.count();
    const int factor = out.factor;
    std::vector<std::uint64_t> tile_fragments(static_cast<std::size_t>(tile_count), 0);
    // render(): what a pixel of background only resolves to (the same arithmetic as any other
    // pixel, so an empty tile is written without being filled).
    std::array<std::uint8_t, 3> background_rgb{};
    if (out.image) {
        const std::vector<glm::vec3> block(static_cast<std::size_t>(factor) * factor,
                                           out.background);
        resolve_block(block.data(), static_cast<std::size_t>(factor), factor, 1, 1,
                      background_rgb.data(), 3);
    }
    auto fill_tile = [&](int i) {
        const int tx = i % grid.tiles_x, ty = i / grid.tiles_x;
        const Tile tile{tx * grid.tile_size, ty * grid.tile_size,
                        std::min(grid.width, (tx + 1) * grid.tile_size),
                        std::min(grid.height, (ty + 1) * grid.tile_size)};
        const auto bin_index = static_cast<std::size_t>(i);
        // One pass: its triangles in mesh order, chunk by chunk, each chunk's bin in order.
        auto fill_pass = [&](const SetupResult& setup, const DrawContext& ctx, FillFunction fill,
                             Target target) {
            thread_local Pending pending;
            if (ctx.deferred) {
                pending.resize(static_cast<std::size_t>(grid.tile_size) * grid.tile_size);
                pending.stride = static_cast<std::size_t>(tile.x1 - tile.x0);
                pending.x0 = tile.x0;
                pending.y0 = tile.y0;
                target.pending = &pending;
            }
            std::uint64_t count = 0;
            const auto point = ctx.deferred ? &put_point<true> : &put_point<false>;
            for (const SetupChunk& chunk : setup.chunks)
                for (const std::uint32_t t : chunk.bins[bin_index])
                    count += (t & SetupChunk::point_bit)
                                 ? point(chunk, t & ~SetupChunk::point_bit, target)
                                 : fill(chunk, t, tile, ctx, target);
            if (ctx.deferred) shade_pending(pending, tile, target, ctx);
            return count;
        };
        // The passes (draws) in order.
        auto fill_bins = [&](const Target& target) {
            std::uint64_t count = 0;
            for (std::size_t p = 0; p < passes.size(); ++p) {
                const DrawContext& ctx = *passes[p].ctx;
                count += fill_pass(*passes[p].setup, ctx, fills[p], target);
            }
            tile_fragments[bin_index] = count;
        };
        if (out.fb) {
            fill_bins({&out.fb->color(0, 0), &out.fb->depth(0, 0),
                       static_cast<std::size_t>(out.fb->width()), 0, 0});
            return;
        }
        // render(): the tile's samples live in this thread's scratch tile from clear to resolve.
        Image& image = *out.image;
        const int px0 = tile.x0 / factor, py0 = tile.y0 / factor;
        const int pw = (tile.x1 - tile.x0) / factor, ph = (tile.y1 - tile.y0) / factor;
        const std::size_t row_bytes = 3 * static_cast<std::size_t>(image.width);
        bool empty = true;
        for (const FillPass& pass : passes)
            for (const SetupChunk& chunk : pass.setup->chunks)
                empty = empty && chunk.bins[bin_index].empty();
        if (empty) {  // one row of background pixels, copied row by row
            thread_local std::vector<std::uint8_t> row;
            row.resize(3 * static_cast<std::size_t>(pw));
            for (int x = 0; x < pw; ++x)
                std::copy(background_rgb.begin(), background_rgb.end(), &row[3 * x]);
            for (int y = py0; y < py0 + ph; ++y)
                std::memcpy(image.at(px0, y), row.data(), row.size());
            return;
        }
        const std::size_t stride = static_cast<std::size_t>(tile.x1 - tile.x0);
        const std::size_t samples = stride * static_cast<std::size_t>(tile.y1 - tile.y0);
        thread_local std::vector<glm::vec3> color;
        thread_local std::vector<float> depth;
        if (color.size() < samples) {
            color.resize(samples);
            depth.resize(samples);
        }
        std::fill_n(color.begin(), samples, out.background);
        std::fill_n(depth.begin(), samples, 1.0f);
        fill_bins({color.data(), depth.data(), stride, tile.x0, tile.y0});
        resolve_block(color.data(), stride, factor, pw, ph, image.at(px0, py0), row_bytes);
    };
    // One tile a chunk: a tile is written by one thread only.
    core::parallel_for(static_cast<std::size_t>(tile_count), 1, nothing ? 1 : threads,
                       [&](std::size_t begin, std::size_t end) {
                           for (std::size_t i = begin; i < end; ++i) {
                               fill_tile(static_cast<int>(i));
                               if (progress) progress->advance();
                           }
                       });
    std::uint64_t fragments = 0;
    for (const auto c : tile_fragments) fragments += c;
    return fragments;
}

}  // namespace subdivkit::raster::detail
