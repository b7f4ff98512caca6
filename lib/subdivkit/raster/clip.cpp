// Clipping in homogeneous coordinates. Based on: Sutherland & Hodgman, "Reentrant Polygon
// Clipping" (CACM 1974); the OpenGL 4.6 specification §13.7 (primitive clipping).

#include "subdivkit/raster/pipeline.h"

namespace subdivkit::raster::detail {

namespace {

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

/// The point where edge a–b meets the plane, computed from the lexicographically smaller
/// endpoint, so the two triangles sharing the edge get the very same point.
ClipVertex intersect(const ClipVertex& a, const ClipVertex& b, double da, double db) {
    if (lexicographically_less(b.p_clip, a.p_clip)) return lerp(b, a, db / (db - da));
    return lerp(a, b, da / (da - db));
}

}  // namespace

void clip_polygon(Polygon& poly, unsigned planes, double guard) {
    Polygon out;
    for (int plane = 0; plane < plane_count; ++plane) {
        if (!(planes & (1u << plane))) continue;
        const double g = plane < 2 ? 1.0 : guard;
        out.n = 0;
        for (int i = 0; i < poly.n; ++i) {
            const ClipVertex& a = poly.v[i];
            const ClipVertex& b = poly.v[(i + 1) % poly.n];
            const double da = plane_distance(a.p_clip, plane, g),
                         db = plane_distance(b.p_clip, plane, g);
            if (da >= 0.0) out.v[out.n++] = a;
            if ((da >= 0.0) != (db >= 0.0)) out.v[out.n++] = intersect(a, b, da, db);
        }
        poly = out;
        if (poly.n < 3) return;
    }
}

bool clip_segment_near_far(dvec4& a, dvec4& b) {
    for (int plane = 0; plane < 2; ++plane) {
        const double da = plane_distance(a, plane, 1.0), db = plane_distance(b, plane, 1.0);
        if (da < 0.0 && db < 0.0) return false;
        if (da < 0.0) a = a + (da / (da - db)) * (b - a);
        else if (db < 0.0) b = b + (db / (db - da)) * (a - b);
    }
    return true;
}

}  // namespace subdivkit::raster::detail
