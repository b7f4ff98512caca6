// The view criterion for adaptive sphere refinement.
//
// Based on: the screen-space error bounds of view-dependent refinement (Hoppe, "View-dependent
// refinement of progressive meshes", SIGGRAPH 1997, §4: a deviation δ seen at angle θ to the
// view ray moves the image by δ·sin θ, scaled by the projection at its depth; Duchaineau et al.,
// "ROAMing terrain", 1997, §5); frustum planes from the projection matrix (Gribb & Hartmann,
// "Fast extraction of viewing frustum planes from the world-view-projection matrix", 2001).

#include "subdivkit/view/sphere_view.h"

#include "subdivkit/core/error.h"
#include "subdivkit/metrics/sphere_error.h"
#include "subdivkit/subdiv/projectors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace subdivkit::view {

using core::Vec3;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double angle_between(const Vec3& a, const Vec3& b) {
    // atan2 of |a × b| and a · b: accurate for small angles too.
    return std::atan2(OpenMesh::cross(a, b).norm(), OpenMesh::dot(a, b));
}

// The largest u · n over the unit directions n of the spherical triangle with corners
// dir[0..2] (its sides great-circle arcs): 1·|u| when u points inside it, else the largest
// over its three arcs: on arc ab, u's projection onto the arc's plane when that falls between
// a and b, else the better end. Exact, and never larger for a part of the triangle.
double max_dot_over_patch(const Vec3 (&dir)[3], const Vec3& u) {
    const double ul = u.norm();
    if (!(ul > 0.0)) return 0.0;
    const Vec3 v = u / ul;
    const Vec3 normal = OpenMesh::cross(dir[1] - dir[0], dir[2] - dir[0]);
    const double orientation = OpenMesh::dot(normal, dir[0]) >= 0.0 ? 1.0 : -1.0;
    bool inside = true;
    double best = -1.0;
    for (int k = 0; k < 3; ++k) {
        const Vec3 &a = dir[k], &b = dir[(k + 1) % 3];
        best = std::max(best, OpenMesh::dot(a, v));
        const Vec3 ab = OpenMesh::cross(a, b);
        if (OpenMesh::dot(ab, v) * orientation < 0.0) inside = false;
        const double len = ab.norm();
        if (!(len > 0.0)) continue;
        const Vec3 k_hat = ab / len;
        const Vec3 p = v - OpenMesh::dot(v, k_hat) * k_hat;
        // p is on the short arc from a to b when a × p and p × b both point like a × b.
        if (OpenMesh::dot(OpenMesh::cross(a, p), ab) >= 0.0 &&
            OpenMesh::dot(OpenMesh::cross(p, b), ab) >= 0.0)
            best = std::max(best, p.norm());
    }
    return (inside ? 1.0 : best) * ul;
}

}  // namespace

SphereView::SphereView(const scene::Scene& scene, const core::Sphere& sphere, const ViewTarget& target)
    : target_(target), sphere_(sphere), model_(scene.model_matrix) {
    scene::validate(scene);
    subdiv::SphereProjection check(sphere);  // throws for a bad radius or centre
    if (!(target.max_pixel_error > 0.0) || !std::isfinite(target.max_pixel_error))
        core::fail<core::InvalidInput>("max pixel error ", target.max_pixel_error,
                                       " is not a positive number");
    if (target.interior_pixel_error &&
        (!(*target.interior_pixel_error > 0.0) || !std::isfinite(*target.interior_pixel_error)))
        core::fail<core::InvalidInput>("interior pixel error ", *target.interior_pixel_error,
                                       " is not a positive number");
    if (target.max_normal_angle_deg &&
        (!(*target.max_normal_angle_deg > 0.0) || !std::isfinite(*target.max_normal_angle_deg)))
        core::fail<core::InvalidInput>("max normal angle ", *target.max_normal_angle_deg,
                                       " is not a positive number of degrees");
    // A similarity: no projective row, and columns of the 3×3 part orthogonal and of one length.
    const glm::dmat4& m = model_;
    const glm::dvec3 c0(m[0]), c1(m[1]), c2(m[2]);
    const double s2 = glm::dot(c0, c0);
    const double tol = 1e-9 * s2;
    if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0 ||
        std::abs(glm::dot(c1, c1) - s2) > tol || std::abs(glm::dot(c2, c2) - s2) > tol ||
        std::abs(glm::dot(c0, c1)) > tol || std::abs(glm::dot(c1, c2)) > tol ||
        std::abs(glm::dot(c0, c2)) > tol || !(s2 > 0.0))
        core::fail<core::InvalidInput>("view criterion: model_matrix is not a similarity "
                                       "(rotation, uniform scale, translation), so the sphere "
                                       "would not stay a sphere");
    scale_ = std::sqrt(s2);
    center_w_ = to_world(sphere.center);
    radius_w_ = sphere.radius * scale_;

    const auto& cam = scene.camera;
    eye_ = Vec3(cam.eye.x, cam.eye.y, cam.eye.z);
    const glm::dvec3 f = glm::normalize(cam.target - cam.eye);
    forward_ = Vec3(f.x, f.y, f.z);
    near_ = cam.near;
    const double aspect = scene::aspect_ratio(scene);
    const double t = std::tan(0.5 * cam.fovy * std::numbers::pi / 180.0);
    focal_ = std::max(0.5 * scene.image.height / t, 0.5 * scene.image.width / (aspect * t));

    const glm::dmat4 pv = scene::projection_matrix(scene) * scene::view_matrix(cam);
    const auto row = [&](int i) { return glm::dvec4(pv[0][i], pv[1][i], pv[2][i], pv[3][i]); };
    const glm::dvec4 planes[6] = {row(3) + row(0), row(3) - row(0), row(3) + row(1),
                                  row(3) - row(1), row(3) + row(2), row(3) - row(2)};
    for (int i = 0; i < 6; ++i) {
        const double len = glm::length(glm::dvec3(planes[i]));
        for (int k = 0; k < 4; ++k) planes_[i][k] = planes[i][k] / len;
    }
}

Vec3 SphereView::to_world(const Vec3& p) const {
    const glm::dvec4 w = model_ * glm::dvec4(p[0], p[1], p[2], 1.0);
    return {w.x, w.y, w.z};
}

void SphereView::patch_directions(const Triangle& t, Vec3 (&dir)[3]) const {
    for (int k = 0; k < 3; ++k) {
        dir[k] = to_world(t[k]) - center_w_;
        const double len = dir[k].norm();
        dir[k] = len > 0.0 ? dir[k] / len : Vec3(1, 0, 0);
    }
}

bool SphereView::in_frustum(const Triangle& t) const {
    // The face and the sphere it stands for lie in the convex hull of that piece of sphere (for
    // corners on the sphere); it is outside a plane when its farthest point is: the centre's
    // distance plus r times the largest n·dir over the patch. Monotone: a part of a face is
    // never inside where the face is not.
    Vec3 dir[3];
    patch_directions(t, dir);
    for (const auto& p : planes_) {
        const Vec3 n(p[0], p[1], p[2]);
        if (OpenMesh::dot(n, center_w_) + p[3] + radius_w_ * max_dot_over_patch(dir, n) < 0.0)
            return false;
    }
    return true;
}

bool SphereView::facing(const Triangle& t) const {
    const Vec3 w = eye_ - center_w_;
    const double d = w.norm();
    if (!(d > radius_w_)) return true;  // the eye inside the sphere sees every side
    // The eye sees the sphere's normals n with n·ŵ > r / d; the face stands for the spherical
    // triangle of its corners' directions.
    Vec3 dir[3];
    patch_directions(t, dir);
    return max_dot_over_patch(dir, w / d) >= radius_w_ / d - 1e-12;
}

bool SphereView::on_silhouette(const Triangle& t) const {
    const Vec3 w = eye_ - center_w_;
    const double d = w.norm();
    if (!(d > radius_w_)) return false;
    Vec3 dir[3];
    patch_directions(t, dir);
    const double c = radius_w_ / d;
    return max_dot_over_patch(dir, w / d) >= c - 1e-12 && -max_dot_over_patch(dir, -w / d) <= c + 1e-12;
}

double SphereView::pixel_error(const Triangle& t) const {
    const double deviation = metrics::triangle_deviation(t, sphere_) * scale_;
    if (!(deviation > 0.0)) return 0.0;
    // The largest sine and the nearest depth over the deepest point and the corners.
    const Vec3 deepest = metrics::closest_point_on_triangle(sphere_.center, t);
    double sine = 0.0, depth = std::numeric_limits<double>::infinity();
    for (const Vec3& p : {deepest, t[0], t[1], t[2]}) {
        const Vec3 x = to_world(p);
        const Vec3 n = x - center_w_, to_eye = eye_ - x;
        const double nl = n.norm(), el = to_eye.norm();
        const double cosine = nl > 0.0 && el > 0.0 ? OpenMesh::dot(n, to_eye) / (nl * el) : 0.0;
        sine = std::max(sine, cosine > 0.0 ? std::sqrt(std::max(0.0, 1.0 - cosine * cosine)) : 1.0);
        depth = std::min(depth, OpenMesh::dot(x - eye_, forward_));
    }
    return deviation * sine * focal_ / std::max(depth, near_);
}

double SphereView::normal_spread_deg(const Triangle& t) const {
    const Vec3 deepest = metrics::closest_point_on_triangle(sphere_.center, t) - sphere_.center;
    double spread = 0.0;
    for (const Vec3& p : t) spread = std::max(spread, angle_between(deepest, p - sphere_.center));
    return spread * kDeg;
}

bool SphereView::needs_refinement(const Triangle& t) const {
    if (!visible(t)) return false;
    const double limit = target_.interior_pixel_error && !on_silhouette(t)
                             ? *target_.interior_pixel_error
                             : target_.max_pixel_error;
    if (pixel_error(t) > limit) return true;
    return target_.max_normal_angle_deg && normal_spread_deg(t) > *target_.max_normal_angle_deg;
}

double SphereView::screen_diameter() const {
    const double d = (eye_ - center_w_).norm();
    if (!(d > radius_w_))
        core::fail<core::InvalidInput>("screen_diameter: the eye is inside the sphere");
    const double s = radius_w_ / d;
    return 2.0 * focal_ * s / std::sqrt(1.0 - s * s);
}

ViewError view_error(std::span<const Triangle> triangles, const SphereView& view) {
    ViewError e;
    for (const Triangle& t : triangles) {
        if (!view.visible(t)) continue;
        ++e.visible_faces;
        const double px = view.pixel_error(t);
        if (view.on_silhouette(t))
            e.worst_silhouette_pixel_error = std::max(e.worst_silhouette_pixel_error, px);
        e.worst_pixel_error = std::max(e.worst_pixel_error, px);
        e.worst_normal_spread_deg = std::max(e.worst_normal_spread_deg, view.normal_spread_deg(t));
    }
    return e;
}

AdaptiveSphere adaptive_sphere(const scene::Scene& scene, const AdaptiveSphereOptions& opts) {
    const SphereView view(scene, opts.sphere, opts.target);
    const subdiv::SphereProjection project(opts.sphere);
    AdaptiveSphere out;
    out.mesh = shapes::make_solid(opts.base);
    for (auto v : out.mesh.vertices())
        out.mesh.set_point(v, opts.sphere.center + out.mesh.point(v) * opts.sphere.radius);
    out.stats = subdiv::adaptive_midpoint(
        out.mesh, view, project,
        {.max_level = opts.max_level, .max_faces = opts.max_faces, .name = "adaptive_sphere"});
    out.error = view_error(metrics::triangles_of(out.mesh), view);
    return out;
}

}  // namespace subdivkit::view
