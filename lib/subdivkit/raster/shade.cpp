// Phong and Blinn-Phong shading of a tile's visible samples, two at a time in SSE2 (the x86-64
// baseline, so no dispatch): the lighting program of lighting.h (specialised per light, the
// terms it kept) evaluated lane by lane with exactly the operations, in exactly the order, of
// its scalar functions and of glm (dot = (x·x + y·y) + z·z, length = sqrt(dot), normalize =
// v · (1 / length), safe_normalize = v / length, max(a, 0) = a < 0 ? 0 : a), so every lane is
// bit-identical to LightingProgram::shade. std::pow has no SIMD twin: it is called per lane.

#include "subdivkit/raster/pipeline.h"

#include <cmath>

#include <emmintrin.h>

namespace subdivkit::raster::detail {

namespace {

/// Two doubles, one a lane.
struct D2 {
    __m128d v;
};
inline D2 splat(double a) { return {_mm_set1_pd(a)}; }
inline D2 operator+(D2 a, D2 b) { return {_mm_add_pd(a.v, b.v)}; }
inline D2 operator-(D2 a, D2 b) { return {_mm_sub_pd(a.v, b.v)}; }
inline D2 operator*(D2 a, D2 b) { return {_mm_mul_pd(a.v, b.v)}; }
inline D2 operator/(D2 a, D2 b) { return {_mm_div_pd(a.v, b.v)}; }
inline D2 operator-(D2 a) { return {_mm_xor_pd(a.v, _mm_set1_pd(-0.0))}; }
inline D2 sqrt(D2 a) { return {_mm_sqrt_pd(a.v)}; }
/// std::max(a, 0.0): a < 0 ? 0 : a (NaN and −0 kept, as std::max keeps them).
inline D2 max0(D2 a) { return {_mm_max_pd(_mm_setzero_pd(), a.v)}; }
/// mask ? a : b, lane by lane (mask all ones or all zeros).
inline D2 select(__m128d mask, D2 a, D2 b) {
    return {_mm_or_pd(_mm_and_pd(mask, a.v), _mm_andnot_pd(mask, b.v))};
}

struct V3 {
    D2 x, y, z;
};
inline V3 splat(const dvec3& a) { return {splat(a.x), splat(a.y), splat(a.z)}; }
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(const V3& a, D2 s) { return {a.x * s, a.y * s, a.z * s}; }
inline V3 operator*(D2 s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 operator/(const V3& a, D2 s) { return {a.x / s, a.y / s, a.z / s}; }
inline V3 operator-(const V3& a) { return {-a.x, -a.y, -a.z}; }
inline D2 dot(const V3& a, const V3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
inline D2 length(const V3& a) { return sqrt(dot(a, a)); }

/// safe_normalize: v / |v|, or 0 where |v| = 0.
inline V3 safe_normalize(const V3& a) {
    const D2 len = length(a);
    const __m128d positive = _mm_cmpgt_pd(len.v, _mm_setzero_pd());
    const V3 q = a / len;
    const D2 zero = splat(0.0);
    return {select(positive, q.x, zero), select(positive, q.y, zero), select(positive, q.z, zero)};
}

/// cond ? std::pow(base, e) : 0, lane by lane.
inline D2 pow_where(__m128d cond, D2 base, double e) {
    alignas(16) double b[2], r[2];
    _mm_store_pd(b, base.v);
    const int m = _mm_movemask_pd(cond);
    r[0] = (m & 1) ? std::pow(b[0], e) : 0.0;
    r[1] = (m & 2) ? std::pow(b[1], e) : 0.0;
    return {_mm_load_pd(r)};
}

/// One light's ambient + direct, as lighting.cpp's special_light<…> for this light's flags.
V3 light_terms(const lighting::PreparedLight& l, const lighting::LightingConstants& k, const V3& p,
               const V3& n, const V3& v) {
    V3 to_light;
    D2 f = splat(1.0);
    if (l.positional) {
        const V3 delta = splat(l.position) - p;
        const D2 d = length(delta);
        to_light = delta / d;
        if (l.attenuated)
            f = splat(1.0) / ((splat(l.attenuation.x) + splat(l.attenuation.y) * d) +
                              splat(l.attenuation.z) * d * d);
        if (l.spot) {
            const D2 s = dot(-to_light, splat(l.spot_direction));
            // s < cos_cutoff ? 0 : (exponent 0 ? 1 : pow(s, exponent)); "not less" keeps NaN
            const __m128d inside = _mm_cmpnlt_pd(s.v, _mm_set1_pd(l.cos_cutoff));
            const D2 spot = l.spot_exponent == 0.0 ? select(inside, splat(1.0), splat(0.0))
                                                   : pow_where(inside, s, l.spot_exponent);
            f = f * spot;
        }
    } else {
        to_light = splat(l.direction);
    }
    const D2 n_dot_l = dot(n, to_light);
    const D2 zero = splat(0.0);
    V3 lit{zero, zero, zero};
    if (l.diffuse) lit = splat(l.kd_ld) * max0(n_dot_l);
    if (l.specular) {
        D2 base;
        if (k.halfway) {
            const V3 h = to_light + v;
            base = max0(dot(n, h * (splat(1.0) / sqrt(dot(h, h)))));
        } else {
            base = max0(dot((splat(2.0) * n_dot_l) * n - to_light, v));
        }
        D2 spec = pow_where(_mm_cmpgt_pd(base.v, _mm_setzero_pd()), base, k.shininess);
        if (k.specular_gate) spec = select(_mm_cmple_pd(n_dot_l.v, _mm_setzero_pd()), zero, spec);
        if (l.diffuse) lit = lit + splat(l.ks_ls) * spec;
        else lit = splat(l.ks_ls) * spec;
    }
    if (l.attenuated || l.spot) {
        const V3 ambient = k.attenuate_ambient ? splat(l.ka_la) * f : splat(l.ka_la) * splat(1.0);
        return ambient + f * lit;
    }
    return splat(l.ka_la) + lit;
}

}  // namespace

void shade_phong(const LightingProgram& program, const DrawContext& ctx, std::size_t count,
                 const DeferredSamples& in, glm::vec3* out) {
    const V3 eye = splat(ctx.eye);
    const V3 v_infinite = splat(ctx.v_infinite);
    const V3 base = splat(program.base);
    for (std::size_t i = 0; i < count; i += 2) {
        // The last odd sample is paired with itself.
        const std::size_t j = i + 1 < count ? i + 1 : i;
        auto lanes = [&](const std::vector<double>& a) { return D2{_mm_set_pd(a[j], a[i])}; };
        const V3 p{lanes(in.px), lanes(in.py), lanes(in.pz)};
        const V3 n = safe_normalize(V3{lanes(in.nx), lanes(in.ny), lanes(in.nz)});
        const V3 v = ctx.local_viewer ? safe_normalize(eye - p) : v_infinite;
        V3 c = base;
        for (const auto& light : program.lights) c = c + light_terms(light, program.constants, p, n, v);
        alignas(16) double r[3][2];
        _mm_store_pd(r[0], c.x.v);
        _mm_store_pd(r[1], c.y.v);
        _mm_store_pd(r[2], c.z.v);
        out[i] = glm::vec3(glm::clamp(dvec3(r[0][0], r[1][0], r[2][0]), 0.0, 1.0));
        if (j != i) out[j] = glm::vec3(glm::clamp(dvec3(r[0][1], r[1][1], r[2][1]), 0.0, 1.0));
    }
}

}  // namespace subdivkit::raster::detail
