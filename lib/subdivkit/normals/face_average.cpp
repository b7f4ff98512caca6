#include "subdivkit/normals/face_average.h"

#include "subdivkit/core/error.h"

#include <cmath>
#include <limits>
#include <ranges>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace subdivkit::normals {

std::string_view to_string(Weighting w) {
    switch (w) {
        case Weighting::uniform: return "uniform";
        case Weighting::area: return "area";
        case Weighting::angle: return "angle";
        case Weighting::max: return "max";
    }
    return "?";
}

Weighting parse_weighting(std::string_view name) {
    for (Weighting w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max})
        if (name == to_string(w)) return w;
    core::fail<core::InvalidInput>("unknown normal weighting '", name,
                                   "' (expected uniform, area, angle or max)");
}

namespace detail {

// Two lanes do what the scalar loops do, operation for operation: OpenMesh's norm() is
// sqrt((x² + y²) + z²) and a vector times a scalar multiplies each component, so each lane's
// bits are the scalar result's. The square roots and divisions are most of the time here.

void add_unit_normals(std::span<const FaceCross> faces, std::vector<core::Vec3>& sum) {
    std::size_t i = 0;
#if defined(__SSE2__)
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
    for (; i + 2 <= faces.size(); i += 2) {
        const FaceCross &f0 = faces[i], &f1 = faces[i + 1];
        __m128d c[3];
        for (int k = 0; k < 3; ++k) c[k] = _mm_set_pd(f1.cross[k], f0.cross[k]);
        __m128d sq = _mm_mul_pd(c[0], c[0]);
        sq = _mm_add_pd(sq, _mm_mul_pd(c[1], c[1]));
        sq = _mm_add_pd(sq, _mm_mul_pd(c[2], c[2]));
        const __m128d len = _mm_sqrt_pd(sq);
        const int nonzero = _mm_movemask_pd(_mm_cmpgt_pd(len, zero));
        const __m128d inv = _mm_div_pd(one, len);
        alignas(16) double u[3][2];
        for (int k = 0; k < 3; ++k) _mm_store_pd(u[k], _mm_mul_pd(c[k], inv));
        for (int lane = 0; lane < 2; ++lane) {
            if (!(nonzero & (1 << lane))) continue;
            const core::Vec3 unit(u[0][lane], u[1][lane], u[2][lane]);
            for (const int v : faces[i + lane].idx) sum[v] += unit;
        }
    }
#endif
    for (; i < faces.size(); ++i) {
        const double twice_area = faces[i].cross.norm();
        if (!(twice_area > 0.0)) continue;
        const core::Vec3 unit = faces[i].cross * (1.0 / twice_area);
        for (const int v : faces[i].idx) sum[v] += unit;
    }
}

void normalize_or_zero(std::vector<core::Vec3>& normals) {
    std::size_t i = 0;
#if defined(__SSE2__)
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0),
                  inf = _mm_set1_pd(std::numeric_limits<double>::infinity());
    for (; i + 2 <= normals.size(); i += 2) {
        core::Vec3 &n0 = normals[i], &n1 = normals[i + 1];
        __m128d c[3];
        for (int k = 0; k < 3; ++k) c[k] = _mm_set_pd(n1[k], n0[k]);
        __m128d sq = _mm_mul_pd(c[0], c[0]);
        sq = _mm_add_pd(sq, _mm_mul_pd(c[1], c[1]));
        sq = _mm_add_pd(sq, _mm_mul_pd(c[2], c[2]));
        const __m128d len = _mm_sqrt_pd(sq);
        // len > 0 and finite (a NaN fails both): else the lane is (0, 0, 0).
        const __m128d keep = _mm_and_pd(_mm_cmpgt_pd(len, zero), _mm_cmplt_pd(len, inf));
        const __m128d inv = _mm_div_pd(one, len);
        alignas(16) double u[3][2];
        for (int k = 0; k < 3; ++k) _mm_store_pd(u[k], _mm_and_pd(keep, _mm_mul_pd(c[k], inv)));
        n0 = core::Vec3(u[0][0], u[1][0], u[2][0]);
        n1 = core::Vec3(u[0][1], u[1][1], u[2][1]);
    }
#endif
    for (; i < normals.size(); ++i) {
        core::Vec3& n = normals[i];
        const double len = n.norm();
        n = len > 0.0 && std::isfinite(len) ? n * (1.0 / len) : core::Vec3(0.0);
    }
}

}  // namespace detail

std::vector<core::Vec3> vertex_normals_uniform(std::span<const core::Vec3> points,
                                               std::span<const std::uint32_t> triangles) {
    if (triangles.size() % 3 != 0)
        core::fail<core::InvalidInput>("vertex_normals_uniform: ", triangles.size(),
                                       " indices is not a multiple of 3");
    if (points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        core::fail<core::InvalidInput>("vertex_normals_uniform: ", points.size(),
                                       " vertices are more than int indexes");
    std::vector<core::Vec3> sum(points.size(), core::Vec3(0.0));
    const auto corners = [&](std::size_t f, int(&idx)[3], core::Vec3(&p)[3]) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = triangles[3 * f + static_cast<std::size_t>(k)];
            if (v >= points.size())
                core::fail<core::InvalidInput>("vertex_normals_uniform: triangle ", f,
                                               " refers to vertex ", v, " of ", points.size());
            idx[k] = static_cast<int>(v);
            p[k] = points[v];
        }
    };
    detail::sum_unit_normals(std::views::iota(std::size_t{0}, triangles.size() / 3), corners, sum);
    detail::normalize_or_zero(sum);
    return sum;
}

}  // namespace subdivkit::normals
