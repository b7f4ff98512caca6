// The fill's lane walk: `lanes` samples of a row a step (namespace fill_sse2: two doubles,
// fill_avx2: four), included once for each width in fill.cpp after the lane type D of that
// width and its operations (splat, + − · /, ramp, ge_mask, store, storeu, to_floats, less).
// Each lane runs the scalar fill_triangle's IEEE operations in its order (no FMA) on the same
// values: the edge functions are exact integers held in doubles (EdgeWalk::exact_in_doubles,
// else the scalar walk), so coverage, depth and the interpolated attributes are the scalar
// fill's bits whatever the width.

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
    std::array<D, 3> ramp_x, step, need, z, inv_w;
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
        std::array<D, 3> e;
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
                for (int l = 0; l < lanes; ++l)
                    if (!(depth[l] < stored[l])) mask &= ~(1 << l);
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
                            storeu(plane[k], p);
                            storeu(plane[3 + k], n);
                        } else {
                            store(r[k], p);
                            store(r[3 + k], n);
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
    return fragments;
}

/// The lane walk for `c` (null: immediate Phong, which shades in the scalar walk).
FillFunction choose(const DrawContext& c) {
    switch (c.mode) {
        case Mode::flat: return &fill<Mode::flat, false, false>;
        case Mode::gouraud:
            return c.perspective ? &fill<Mode::gouraud, true, false>
                                 : &fill<Mode::gouraud, false, false>;
        case Mode::phong:
            if (!c.deferred) return nullptr;
            return c.perspective ? &fill<Mode::phong, true, true> : &fill<Mode::phong, false, true>;
    }
    return nullptr;
}
