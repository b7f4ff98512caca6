#pragma once
// The true outline of a sphere in a scene's image, computed from the camera alone (no mesh,
// no rasterizer), and what a rendered mask gets wrong against it.

#include "subdivkit/core/mesh.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/scene/scene.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace subdivkit::test {

/// Signed distance, in pixels, from every pixel centre to the outline of the sphere (world
/// space: the scene's model matrix is not applied), negative inside. The ray through pixel
/// centre (x + ½, y + ½) (row 0 at the top) passes at distance d from the centre; g = d − r is
/// zero on the outline, and g / |∇g| (the gradient by central differences over ±½ pixel) is the
/// distance in pixels to first order.
class SphereOutline {
public:
    SphereOutline(const scene::Scene& s, const core::Sphere& sphere)
        : width_(s.image.width), height_(s.image.height), sphere_(sphere), eye_(s.camera.eye),
          unproject_(glm::inverse(scene::projection_matrix(s) * scene::view_matrix(s.camera))) {
        dist_.resize(std::size_t(width_) * height_);
        for (int y = 0; y < height_; ++y)
            for (int x = 0; x < width_; ++x) {
                const double px = x + 0.5, py = y + 0.5;
                const double g = gap(px, py);
                const double gx = (gap(px + 0.5, py) - gap(px - 0.5, py));
                const double gy = (gap(px, py + 0.5) - gap(px, py - 0.5));
                const double grad = std::sqrt(gx * gx + gy * gy);
                dist_[std::size_t(y) * width_ + x] = grad > 0.0 ? g / grad : g;
            }
    }

    double at(int x, int y) const { return dist_[std::size_t(y) * width_ + x]; }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    // d − r for the ray through window point (px, py).
    double gap(double px, double py) const {
        const glm::dvec4 far = unproject_ * glm::dvec4(2.0 * px / width_ - 1.0,
                                                       1.0 - 2.0 * py / height_, 1.0, 1.0);
        const glm::dvec3 dir = glm::normalize(glm::dvec3(far) / far.w - eye_);
        const glm::dvec3 c(sphere_.center[0], sphere_.center[1], sphere_.center[2]);
        const glm::dvec3 to_c = c - eye_;
        const double along = glm::dot(to_c, dir);
        const double d = along > 0.0 ? glm::length(to_c - along * dir) : glm::length(to_c);
        return d - sphere_.radius;
    }

    int width_, height_;
    core::Sphere sphere_;
    glm::dvec3 eye_;
    glm::dmat4 unproject_;
    std::vector<double> dist_;
};

/// How a render's coverage (pixels not of the background colour) compares with the outline.
struct MaskError {
    double worst_px = 0.0;         ///< largest |distance| of a pixel covered on one side only
    std::uint64_t mismatched = 0;  ///< pixels covered by the mesh or the sphere, not both
    std::uint64_t holes = 0;       ///< background pixels deeper inside than `inside_px`
    std::uint64_t covered = 0;     ///< pixels the mesh covers
};

inline MaskError mask_error(const raster::Image& image, const SphereOutline& outline,
                            glm::u8vec3 background, double inside_px) {
    MaskError e;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const auto* p = image.at(x, y);
            const bool mesh = !(p[0] == background.r && p[1] == background.g &&
                                p[2] == background.b);
            const double d = outline.at(x, y);
            const bool sphere = d < 0.0;
            if (mesh) ++e.covered;
            if (mesh != sphere) {
                ++e.mismatched;
                e.worst_px = std::max(e.worst_px, std::abs(d));
            }
            if (!mesh && d < -inside_px) ++e.holes;
        }
    return e;
}

/// The largest difference of two renders over the channels, in 8-bit levels, at the pixels
/// farther than `band_px` from the outline (on either side).
inline int max_difference_off_outline(const raster::Image& a, const raster::Image& b,
                                      const SphereOutline& outline, double band_px) {
    int worst = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            if (std::abs(outline.at(x, y)) <= band_px) continue;
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])));
        }
    return worst;
}

}  // namespace subdivkit::test
