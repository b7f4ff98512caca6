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
#include "subdivkit/sphere/error_table.h"
#include "subdivkit/subdiv/projectors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace subdivkit::view {

using core::Vec3;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Where the slope s·cos^(s−1)α·sin α of cos^s α peaks (s ≥ 1): α* = atan(1 / √(s − 1)), π/2
// for s = 1.
double lobe_peak(double s) {
    return s > 1.0 ? std::atan(1.0 / std::sqrt(s - 1.0)) : std::numbers::pi / 2;
}

double angle_between(const Vec3& a, const Vec3& b) {
    // atan2 of |a × b| and a · b: accurate for small angles too.
    return std::atan2(OpenMesh::cross(a, b).norm(), OpenMesh::dot(a, b));
}

// The largest u · n over the unit directions n of the spherical triangle with corners
// dir[0..2] (its sides great-circle arcs): 1·|u| when u points inside it, else the largest
// over its three arcs: on arc ab, u's projection onto the arc's plane when that falls between
// a and b, else the better end. Exact, and never larger for a part of the triangle.
// With v = u / |u|, the projection of v onto the plane of a and b is αa + βb with
// α = (v·a − (a·b) v·b) / (1 − (a·b)²), β likewise: it is on the short arc when α, β ≥ 0, and
// its length is √(α v·a + β v·b); dot products only (the selector calls this for every face).
// With `outside` (the caller knows u's direction is not in the triangle: its dot product
// with every corner is negative), the inside test's cross products are skipped.
double max_dot_over_patch(const Vec3 (&dir)[3], const Vec3& u, bool outside = false) {
    const double ul = u.norm();
    if (!(ul > 0.0)) return 0.0;
    const Vec3 v = u / ul;
    const double dv[3] = {OpenMesh::dot(dir[0], v), OpenMesh::dot(dir[1], v),
                          OpenMesh::dot(dir[2], v)};
    bool inside = !outside;
    if (inside) {
        const Vec3 arc[3] = {OpenMesh::cross(dir[0], dir[1]), OpenMesh::cross(dir[1], dir[2]),
                             OpenMesh::cross(dir[2], dir[0])};
        const double orientation = OpenMesh::dot(arc[0], dir[2]) >= 0.0 ? 1.0 : -1.0;
        for (int k = 0; k < 3; ++k)
            if (OpenMesh::dot(arc[k], v) * orientation < 0.0) inside = false;
    }
    double best = std::max({dv[0], dv[1], dv[2]});
    for (int k = 0; k < 3; ++k) {
        const int j = (k + 1) % 3;
        const double ab = OpenMesh::dot(dir[k], dir[j]);
        const double det = 1.0 - ab * ab;
        if (!(det > 0.0)) continue;
        const double alpha = dv[k] - ab * dv[j], beta = dv[j] - ab * dv[k];
        if (alpha >= 0.0 && beta >= 0.0)
            best = std::max(best, std::sqrt(std::max(0.0, (alpha * dv[k] + beta * dv[j]) / det)));
    }
    return (inside ? 1.0 : best) * ul;
}

}  // namespace

SphereView::SphereView(const scene::Scene& scene, const core::Sphere& sphere,
                       const ViewTarget& target, std::optional<GrazingBand> grazing)
    : target_(target), grazing_(grazing), sphere_(sphere), model_(scene.model_matrix) {
    scene::validate(scene);
    subdiv::SphereProjection check(sphere);  // throws for a bad radius or centre
    if (grazing && (!(grazing->band_px > 0.0) || !std::isfinite(grazing->band_px)))
        core::fail<core::InvalidInput>("grazing band ", grazing->band_px,
                                       " is not a positive number of pixels");
    if (grazing && grazing->level < 0)
        core::fail<core::InvalidInput>("grazing band level ", grazing->level, " is negative");
    if (!(target.max_pixel_error > 0.0) || !std::isfinite(target.max_pixel_error))
        core::fail<core::InvalidInput>("max pixel error ", target.max_pixel_error,
                                       " is not a positive number");
    if (target.interior_pixel_error &&
        (!(*target.interior_pixel_error > 0.0) || !std::isfinite(*target.interior_pixel_error)))
        core::fail<core::InvalidInput>("interior pixel error ", *target.interior_pixel_error,
                                       " is not a positive number");
    if (target.interior_shading_error &&
        (!(*target.interior_shading_error > 0.0) || !std::isfinite(*target.interior_shading_error)))
        core::fail<core::InvalidInput>("interior shading error ", *target.interior_shading_error,
                                       " is not a positive number of 8-bit levels");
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
        core::fail<core::InvalidInput>(
            "view criterion: model_matrix is not a similarity "
            "(rotation, uniform scale, translation), so the sphere "
            "would not stay a sphere");
    scale_ = std::sqrt(s2);
    identity_ = m == glm::dmat4(1.0);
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

    // The shading bound: per-fragment lighting of the perspective-correct interpolated normal,
    // smooth in the normal and the light direction (no spot cone edge, no step of a zero
    // shininess).
    lighting_ = lighting::prepare_lighting(scene, scene.material);
    local_viewer_ = scene.local_viewer;
    lobe_peak_ = lobe_peak(lighting_.constants.shininess);
    view_dir_ = -forward_;
    shading_applies_ = (scene.shading == scene::Shading::phong ||
                        scene.shading == scene::Shading::blinn_phong) &&
                       scene.interpolation == scene::Interpolation::perspective;
    for (const auto& l : lighting_.lights) {
        if (l.spot) shading_applies_ = false;
        if (l.specular && lighting_.constants.shininess < 1.0) shading_applies_ = false;
    }
}

Vec3 SphereView::to_world(const Vec3& p) const {
    if (identity_) return p;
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
    Vec3 dir[3];
    patch_directions(t, dir);
    return in_frustum(dir);
}

bool SphereView::in_frustum(const Vec3 (&dir)[3], bool* wholly_inside) const {
    // The face and the sphere it stands for lie in the convex hull of that piece of sphere (for
    // corners on the sphere); it is outside a plane when its farthest point is: the centre's
    // distance plus r times the largest n·dir over the patch. Monotone: a part of a face is
    // never inside where the face is not. A ball around the patch settles most planes first
    // (same answer): the patch is within r·ρ of its centre point, ρ its corners' largest chord
    // from the centre direction.
    Vec3 nc = dir[0] + dir[1] + dir[2];
    const double len = nc.norm();
    double ball = 2.0 * radius_w_;
    if (len > 0.0) {
        nc /= len;
        ball = 0.0;
        for (const Vec3& k : dir) ball = std::max(ball, (k - nc).norm());
        ball *= radius_w_;
    }
    const Vec3 xc = center_w_ + radius_w_ * nc;
    // For the children's hint, the ball inside every plane by more than rounding can move it.
    const double margin = 1e-9 * radius_w_;
    bool wholly = true;
    for (const auto& p : planes_) {
        const Vec3 n(p[0], p[1], p[2]);
        const double at_centre = OpenMesh::dot(n, xc) + p[3];
        if (at_centre - ball >= 0.0) {
            if (at_centre - ball < margin) wholly = false;
            continue;
        }
        wholly = false;
        if (at_centre + ball < 0.0) return false;
        if (OpenMesh::dot(n, center_w_) + p[3] + radius_w_ * max_dot_over_patch(dir, n) < 0.0)
            return false;
    }
    if (wholly_inside) *wholly_inside = wholly;
    return true;
}

SphereView::Sides SphereView::sides(const Vec3 (&dir)[3], bool facing_known) const {
    const Vec3 w = eye_ - center_w_;
    const double d = w.norm();
    // The eye inside the sphere sees every side, and no silhouette.
    if (!(d > radius_w_)) return {true, false, -1.0};
    // The eye sees the sphere's normals n with n·ŵ > r / d; the face stands for the spherical
    // triangle of its corners' directions.
    const double c = radius_w_ / d;
    // The corners settle most faces: one facing the eye makes the patch facing (`most` is
    // then a lower bound, over c − 1e-12 as the exact one), and one at or past the outline
    // puts the patch on the silhouette (`least` an upper bound, at most c: every use of a
    // silhouette face's least only asks whether it is at most c).
    const Vec3 u = w / d;
    double lo = OpenMesh::dot(dir[0], u), hi = lo;
    for (int k = 1; k < 3; ++k) {
        const double x = OpenMesh::dot(dir[k], u);
        lo = std::min(lo, x), hi = std::max(hi, x);
    }
    double most = hi;
    if (!facing_known && !(hi >= c - 1e-12)) {
        most = max_dot_over_patch(dir, u);
        if (!(most >= c - 1e-12)) return {false, false, 0.0, most};
    }
    if (lo <= c) return {true, true, lo, most};
    // Every corner is on u's side (lo > c > 0), so −u is not in the patch.
    const double least = -max_dot_over_patch(dir, -u, true);
    return {true, least <= c + 1e-12, least, most};
}

bool SphereView::facing(const Triangle& t) const {
    Vec3 dir[3];
    patch_directions(t, dir);
    return sides(dir).facing;
}

bool SphereView::on_silhouette(const Triangle& t) const {
    Vec3 dir[3];
    patch_directions(t, dir);
    return sides(dir).silhouette;
}

SphereView::CornerTerms SphereView::corner_terms(const Vec3& p) const {
    // As patch_directions (dir), pixel_error (sine, depth) and deviation (dist) do it.
    CornerTerms c;
    const Vec3 x = view_terms(p, c.sine, c.depth);
    const Vec3 n = x - center_w_;
    const double nl = n.norm();
    c.dir = nl > 0.0 ? n / nl : Vec3(1, 0, 0);
    c.dist = (p - sphere_.center).norm();
    return c;
}

Vec3 SphereView::view_terms(const Vec3& p, double& sine, double& depth) const {
    const Vec3 x = to_world(p);
    const Vec3 n = x - center_w_, to_eye = eye_ - x;
    const double nl = n.norm(), el = to_eye.norm();
    const double cosine = nl > 0.0 && el > 0.0 ? OpenMesh::dot(n, to_eye) / (nl * el) : 0.0;
    sine = cosine > 0.0 ? std::sqrt(std::max(0.0, 1.0 - cosine * cosine)) : 1.0;
    depth = OpenMesh::dot(x - eye_, forward_);
    return x;
}

SphereView::Deviation SphereView::deviation(const Triangle& t) const {
    const CornerTerms c[3] = {corner_terms(t[0]), corner_terms(t[1]), corner_terms(t[2])};
    const CornerTerms* const corners[3] = {&c[0], &c[1], &c[2]};
    return deviation(t, corners);
}

SphereView::Deviation SphereView::deviation(const Triangle& t,
                                            const CornerTerms* const (&corners)[3]) const {
    // As metrics::triangle_deviation, keeping the deepest point for pixel_error.
    Deviation dev;
    dev.deepest = metrics::closest_point_on_triangle(sphere_.center, t);
    const Vec3& c = sphere_.center;
    const double r = sphere_.radius;
    const double far = std::max({corners[0]->dist, corners[1]->dist, corners[2]->dist});
    dev.h = std::max(std::abs((dev.deepest - c).norm() - r), std::abs(far - r)) * scale_;
    return dev;
}

double SphereView::pixel_error(const Triangle& t) const { return pixel_error(t, deviation(t)); }

double SphereView::pixel_error(const Triangle& t, const Deviation& dev) const {
    const CornerTerms c[3] = {corner_terms(t[0]), corner_terms(t[1]), corner_terms(t[2])};
    const CornerTerms* const corners[3] = {&c[0], &c[1], &c[2]};
    return pixel_error(dev, corners);
}

double SphereView::pixel_error(const Deviation& dev, const CornerTerms* const (&corners)[3]) const {
    const double deviation = dev.h;
    if (!(deviation > 0.0)) return 0.0;
    // The largest sine and the nearest depth over the deepest point and the corners.
    double sine, depth;
    view_terms(dev.deepest, sine, depth);
    for (const CornerTerms* c : corners) {
        sine = std::max(sine, c->sine);
        depth = std::min(depth, c->depth);
    }
    return deviation * sine * focal_ / std::max(depth, near_);
}

double SphereView::normal_spread_deg(const Triangle& t) const {
    const Vec3 deepest = metrics::closest_point_on_triangle(sphere_.center, t) - sphere_.center;
    double spread = 0.0;
    for (const Vec3& p : t) spread = std::max(spread, angle_between(deepest, p - sphere_.center));
    return spread * kDeg;
}

namespace {

// The steepest slope of cos^s α over α ≥ alpha_lo (s ≥ 1): the slope peaks at `peak`
// (lobe_peak(s)) and falls after it; 0 past π/2 (the lobe is 0 there).
double lobe_slope(double alpha_lo, double s, double peak) {
    constexpr double half_pi = std::numbers::pi / 2;
    if (alpha_lo >= half_pi) return 0.0;
    const double a = std::max(alpha_lo, peak);
    return s * std::pow(std::cos(a), s - 1.0) * std::sin(a);
}

// The largest slope sin γ of max(cos γ, 0) over γ in [lo, hi].
double diffuse_slope(double lo, double hi) {
    constexpr double half_pi = std::numbers::pi / 2;
    if (lo >= half_pi) return 0.0;
    return std::sin(std::clamp(hi, 0.0, half_pi));
}

}  // namespace

std::optional<double> SphereView::shading_error(const Triangle& t) const {
    if (!shading_applies_) return std::nullopt;
    Vec3 dir[3];
    patch_directions(t, dir);
    const Sides side = sides(dir);
    if (!side.facing) return std::nullopt;  // (the bound below does not hold there either)
    return shading_error(dir, side, deviation(t).h);
}

std::optional<double> SphereView::shading_error(const Vec3 (&dir)[3], const Sides& side,
                                                double h) const {
    if (!shading_applies_) return std::nullopt;
    const Vec3 w = eye_ - center_w_;
    const double d = w.norm(), r = radius_w_;
    if (!(d > r)) return std::nullopt;
    // The smallest cos θ over the patch: cos θ grows with n·ŵ (for d > r), so it is least
    // where n·ŵ is.
    const double m = side.least;
    // The ray from P leaves towards the eye, not from P's radial projection R: the angle
    // between the two directions is at most h / |E − R| ≤ h / (d − r).
    const double cos_min = (d * m - r) / std::sqrt(d * d - 2.0 * r * d * m + r * r) - h / (d - r);
    if (!(cos_min > 0.0)) return std::nullopt;  // on (or too near) the silhouette
    if (!(h > 0.0)) return 0.0;
    if (!(h < r)) return std::nullopt;
    // In the frame of R, P's radial projection: the ray from P starts at most h below R's
    // tangent plane and climbs cot θ per unit of tangential travel, and the sphere falls below
    // that plane by at least s² / 2r at tangential distance s, so the ray leaves the sphere
    // before s* (the root of s² / 2r + s cot θ − h = 0: h tan θ to first order, √(2rh) at
    // grazing). S is then within s* of R's radial line, and within √(h² + s*²) of P.
    const double sin_max = std::sqrt(std::max(0.0, 1.0 - cos_min * cos_min));
    const double cot = cos_min / sin_max;
    const double s_star = r * (std::sqrt(cot * cot + 2.0 * h / r) - cot);
    const double dx = std::hypot(h, s_star);                   // |P − S|
    const double dphi = std::asin(std::min(1.0, s_star / r));  // shown normal vs true normal

    // The patch: centre direction, angular radius, and the radius of the ball around its
    // centre point that holds it and the face.
    Vec3 nc = dir[0] + dir[1] + dir[2];
    nc.normalize();
    // The corner farthest from nc (the least dot product of unit vectors) gives the largest
    // angle: one atan2 for it.
    int far_corner = 0;
    for (int k = 1; k < 3; ++k)
        if (OpenMesh::dot(nc, dir[k]) < OpenMesh::dot(nc, dir[far_corner])) far_corner = k;
    const double rho = angle_between(nc, dir[far_corner]);
    const Vec3 xc = center_w_ + r * nc;
    const double rho_x = r * rho + h;
    const Vec3 vc = local_viewer_ ? (eye_ - xc).normalized() : view_dir_;
    const double dv_patch = local_viewer_ ? rho_x / (d - r) : 0.0;

    const auto& k = lighting_.constants;
    const double peak = lobe_peak_;
    glm::dvec3 err(0.0);
    for (const auto& l : lighting_.lights) {
        Vec3 lc;
        double dl_patch = 0.0, dpsi = 0.0, att = 1.0, datt = 0.0;
        if (l.positional) {
            const Vec3 lp(l.position.x, l.position.y, l.position.z);
            const double dist = (lp - xc).norm();
            const double near_l = dist - rho_x - dx;
            if (!(near_l > 0.0)) return std::nullopt;  // the light is at the face
            lc = (lp - xc) / dist;
            dl_patch = std::min(std::numbers::pi, rho_x / near_l);
            dpsi = dx / near_l;
            if (l.attenuated) {
                const auto& a = l.attenuation;
                const double q = a.x + a.y * near_l + a.z * near_l * near_l;
                att = 1.0 / q;
                datt = att * att * (a.y + 2.0 * a.z * (dist + rho_x + dx)) * dx;
            }
        } else {
            lc = Vec3(l.direction.x, l.direction.y, l.direction.z);
        }
        // Diffuse: n·l over normals within rho + dphi of nc and lights within dl_patch + dpsi.
        const double gamma = angle_between(nc, lc);
        const double spread = rho + dphi + dl_patch + dpsi;
        const double diffuse = l.diffuse
                                   ? diffuse_slope(gamma - spread, gamma + spread) * (dphi + dpsi)
                                   : 0.0;
        double specular = 0.0;
        if (l.specular) {
            // A specular gate is a step where N·L = 0: no bound across it.
            if (k.specular_gate && gamma - spread < std::numbers::pi / 2 &&
                gamma + spread >= std::numbers::pi / 2)
                return std::nullopt;
            if (k.halfway) {
                const Vec3 hs = lc + vc;
                const double hmin = hs.norm() - (dl_patch + dpsi + dv_patch);
                if (!(hmin > 0.0)) return std::nullopt;  // light straight behind the sphere
                const double dh_patch = (dl_patch + dv_patch) / hmin, dh = dpsi / hmin;
                const double alpha = angle_between(nc, hs);
                specular = lobe_slope(alpha - rho - dphi - dh_patch - dh, k.shininess, peak) *
                           (dphi + dh);
            } else {
                const Vec3 rc = 2.0 * OpenMesh::dot(nc, lc) * nc - lc;
                const double alpha = angle_between(rc, vc);
                specular = lobe_slope(alpha - 2.0 * (rho + dphi) - dl_patch - dpsi - dv_patch,
                                      k.shininess, peak) *
                           (2.0 * dphi + dpsi);
            }
        }
        err += att * (l.kd_ld * diffuse + l.ks_ls * specular) +
               datt * (l.kd_ld + l.ks_ls + (k.attenuate_ambient ? l.ka_la : glm::dvec3(0.0)));
    }
    return 255.0 * std::max({err.x, err.y, err.z});
}

bool SphereView::in_grazing_band(const Triangle& t) const {
    Vec3 dir[3];
    patch_directions(t, dir);
    const Sides side = sides(dir);
    return side.facing && in_grazing_band(dir, side);
}

bool SphereView::in_grazing_band(const Vec3 (&dir)[3], const Sides& side) const {
    if (!grazing_) return false;
    const Vec3 w = eye_ - center_w_;
    const double d = w.norm(), r = radius_w_;
    if (!(d > r)) return false;
    // θ grows as n·ŵ falls (for d > r), so the patch's largest θ is where n·ŵ is least; at or
    // past the silhouette (n·ŵ ≤ r / d) the patch reaches the outline.
    const double m = side.least;
    if (m <= r / d) return true;
    const double cos_t = (d * m - r) / std::sqrt(d * d - 2.0 * r * d * m + r * r);
    const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
    // The ray passes r·sin θ from the centre, the tangent ray r: the gap is an angle of
    // r·(1 − sin θ) over the outline's distance from the eye √(d² − r²), which the image
    // stretches by focal / cos²α at an angle α off the view axis (α of the patch's centre).
    Vec3 nc = dir[0] + dir[1] + dir[2];
    const double len = nc.norm();
    nc = len > 0.0 ? nc / len : dir[0];
    const Vec3 to_patch = center_w_ + r * nc - eye_;
    const double cos_a = OpenMesh::dot(to_patch, forward_) / to_patch.norm();
    if (!(cos_a > 0.0)) return false;  // behind the eye: not on screen
    const double px = r * (1.0 - sin_t) / std::sqrt(d * d - r * r) * focal_ / (cos_a * cos_a);
    return px <= grazing_->band_px;
}

bool SphereView::needs_refinement(const Triangle& t, int level) const {
    const CornerTerms c[3] = {corner_terms(t[0]), corner_terms(t[1]), corner_terms(t[2])};
    const CornerTerms* const corners[3] = {&c[0], &c[1], &c[2]};
    std::uint8_t hint = 0;
    return needs_refinement_hinted(t, level, corners, hint);
}

bool SphereView::needs_refinement_hinted(const Triangle& t, int level,
                                         const CornerTerms* const (&corners)[3],
                                         std::uint8_t& hint) const {
    if (hint & kWhollyHidden) return false;
    // The patch once, the cheap side test before the frustum's six planes.
    const Vec3 dir[3] = {corners[0]->dir, corners[1]->dir, corners[2]->dir};
    // Every point of a wholly facing parent's patch faces the eye by a margin, so every point
    // of this one does.
    const Sides side = sides(dir, (hint & kWhollyFacing) != 0);
    if (!(hint & kWhollyFacing)) {
        // Margins of 1e-9 (against sides()' 1e-12) keep the children's answers those of their
        // own tests, whatever the rounding of their corners.
        const double d = (eye_ - center_w_).norm();
        if (d > radius_w_) {
            if (side.most < radius_w_ / d - 1e-9) hint |= kWhollyHidden;
            else if (side.facing && side.least > radius_w_ / d + 1e-9) hint |= kWhollyFacing;
        }
    }
    if (!side.facing) return false;
    if (!(hint & kWhollyInsideFrustum)) {
        bool wholly = false;
        if (!in_frustum(dir, &wholly)) return false;
        if (wholly) hint |= kWhollyInsideFrustum;
    }
    // In the grazing band, at least the uniform level (its triangles exactly, where that
    // level meets the target too).
    if (level >= 0 && grazing_ && level < grazing_->level && in_grazing_band(dir, side))
        return true;
    const double limit = target_.interior_pixel_error && !side.silhouette
                             ? *target_.interior_pixel_error
                             : target_.max_pixel_error;
    const Deviation dev = deviation(t, corners);
    if (pixel_error(dev, corners) > limit) {
        // Off the silhouette, a face the image shows within the shading target is done too.
        if (!target_.interior_shading_error || side.silhouette) return true;
        const auto e = shading_error(dir, side, dev.h);
        if (!e || *e > *target_.interior_shading_error) return true;
    }
    return target_.max_normal_angle_deg && normal_spread_deg(t) > *target_.max_normal_angle_deg;
}

bool ViewSelector::operator()(const subdiv::CandidateFace& f, std::uint8_t& hint) const {
    // Grow the cache once, before taking pointers into it: a resize between two corners
    // would leave the first corner's pointer dangling.
    const auto last =
        static_cast<std::size_t>(std::max({f.vertices[0], f.vertices[1], f.vertices[2]}));
    if (last >= cache_.size()) {
        constexpr double nan = std::numeric_limits<double>::quiet_NaN();
        cache_.resize(std::max(last + 1, 2 * cache_.size()), {Vec3(nan, nan, nan), {}});
    }
    const SphereView::CornerTerms* corners[3];
    for (int k = 0; k < 3; ++k) {
        Cached& c = cache_[static_cast<std::size_t>(f.vertices[k])];
        if (!(c.point == f.corners[k])) c = {f.corners[k], view_.corner_terms(f.corners[k])};
        corners[k] = &c.terms;
    }
    return view_.needs_refinement_hinted(f.corners, f.level, corners, hint);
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
        if (!view.on_silhouette(t) && px > view.target().max_pixel_error)
            if (const auto s = view.shading_error(t))
                e.worst_shading_error = std::max(e.worst_shading_error, *s);
    }
    return e;
}

std::optional<UniformReference> uniform_reference(const scene::Scene& scene,
                                                  const core::Sphere& sphere,
                                                  double max_pixel_error, int max_level) {
    ViewTarget vt;
    vt.max_pixel_error = max_pixel_error;
    const SphereView view(scene, sphere, vt);
    double pixels = 0.0;
    try {
        pixels = view.screen_diameter();
    } catch (const core::InvalidInput&) {
        return std::nullopt;  // the eye is inside the sphere
    }
    // `--pixels D` asks for half a pixel at diameter D: E pixels is half a pixel at D·0.5/E.
    sphere::ErrorTarget target;
    target.pixels = pixels * 0.5 / max_pixel_error;
    try {
        const auto c = sphere::choose_refinement(
            target,
            {shapes::Base::tetrahedron, shapes::Base::octahedron, shapes::Base::icosahedron},
            {subdiv::Scheme::midpoint}, max_level);
        return UniformReference{c.base, c.level};
    } catch (const core::InvalidInput&) {
        return std::nullopt;  // no level up to max_level is fine enough
    }
}

namespace {

// The base and the grazing band adaptive_sphere refines with.
struct Plan {
    shapes::Base base;
    std::optional<GrazingBand> grazing;
};

Plan plan_of(const scene::Scene& scene, const AdaptiveSphereOptions& opts) {
    Plan p{opts.base, std::nullopt};
    if (!opts.match_uniform) return p;
    if (!(opts.grazing_band_px > 0.0) || !std::isfinite(opts.grazing_band_px))
        core::fail<core::InvalidInput>("grazing band ", opts.grazing_band_px,
                                       " is not a positive number of pixels");
    if (const auto ref = uniform_reference(scene, opts.sphere, opts.target.max_pixel_error,
                                           opts.max_level)) {
        p.base = ref->base;
        p.grazing = GrazingBand{ref->level, opts.grazing_band_px};
    }
    return p;
}

}  // namespace

AdaptiveSphere adaptive_sphere(const scene::Scene& scene, const AdaptiveSphereOptions& opts) {
    const Plan plan = plan_of(scene, opts);
    const SphereView view(scene, opts.sphere, opts.target, plan.grazing);
    const subdiv::SphereProjection project(opts.sphere);
    AdaptiveSphere out;
    out.mesh = shapes::make_solid(plan.base);
    for (auto v : out.mesh.vertices())
        out.mesh.set_point(v, opts.sphere.center + out.mesh.point(v) * opts.sphere.radius);
    const ViewSelector select(view, out.mesh.n_vertices());
    out.stats = subdiv::adaptive_midpoint(
        out.mesh, select, project,
        {.max_level = opts.max_level, .max_faces = opts.max_faces, .name = "adaptive_sphere"});
    out.error = view_error(metrics::triangles_of(out.mesh), view);
    return out;
}

AdaptiveSphereBuffers adaptive_sphere_buffers(const scene::Scene& scene,
                                              const AdaptiveSphereOptions& opts) {
    const Plan plan = plan_of(scene, opts);
    const SphereView view(scene, opts.sphere, opts.target, plan.grazing);
    const subdiv::SphereProjection project(opts.sphere);
    const shapes::SolidData& base = shapes::solid_data(plan.base);
    subdiv::AdaptiveArrays arrays;
    arrays.points.reserve(base.vertices.size());
    // As make_solid then the scaling in adaptive_sphere: the points go through the mesh's
    // double precision unchanged.
    for (const auto& p : base.vertices)
        arrays.points.push_back(opts.sphere.center + p * opts.sphere.radius);
    arrays.triangles = base.triangles;
    AdaptiveSphereBuffers out;
    const ViewSelector select(view, arrays.points.size());
    out.stats = subdiv::adaptive_1to4<core::TriMesh>(
        arrays, subdiv::EdgeMidpoint{}, select, project,
        {.max_level = opts.max_level, .max_faces = opts.max_faces, .name = "adaptive_sphere"});
    auto& b = out.buffers;
    b.positions.resize(3 * arrays.points.size());
    b.normals.resize(3 * arrays.points.size());
    for (std::size_t v = 0; v < arrays.points.size(); ++v) {
        const Vec3& p = arrays.points[v];
        const Vec3 n = project.normal(p);
        for (int k = 0; k < 3; ++k) {
            b.positions[3 * v + k] = static_cast<float>(p[k]);
            b.normals[3 * v + k] = static_cast<float>(n[k]);
        }
    }
    b.indices.resize(3 * arrays.triangles.size());
    for (std::size_t t = 0; t < arrays.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k)
            b.indices[3 * t + k] = static_cast<std::uint32_t>(arrays.triangles[t][k]);
    return out;
}

std::vector<Triangle> triangles_of(const core::MeshBuffers& buffers) {
    std::vector<Triangle> out(buffers.triangle_count());
    for (std::size_t t = 0; t < out.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const std::size_t i = buffers.indices[3 * t + k];
            out[t][k] = Vec3(buffers.positions[3 * i], buffers.positions[3 * i + 1],
                             buffers.positions[3 * i + 2]);
        }
    return out;
}

}  // namespace subdivkit::view
