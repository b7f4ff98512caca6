#pragma once
// The view-dependent refinement criterion of a sphere: which faces a camera needs finer, and
// how far off, in pixels, each face looks. Feeds subdiv::adaptive_midpoint (see adaptive_sphere).

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/lighting/lighting.h"
#include "subdivkit/metrics/triangles.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/adaptive.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace subdivkit::view {

using metrics::Triangle;

/// The band along the outline where an adaptive mesh reproduces a uniform level's triangles
/// exactly (see AdaptiveSphereOptions::match_uniform).
struct GrazingBand {
    /// The uniform level the faces in the band are refined to (at least).
    int level = 0;
    /// The faces whose piece of sphere comes within this many pixels of the outline (or
    /// reaches it) are in the band (> 0).
    double band_px = 3.0;
};

/// What a refined face must achieve on screen.
struct ViewTarget {
    /// Largest screen-space displacement of the surface, pixels (> 0).
    double max_pixel_error = 0.5;
    /// Faces not on the silhouette (whose piece of sphere is wholly visible) may be off by
    /// this much instead (pixels, > 0): the silhouette stays within max_pixel_error, while
    /// inside it the image is the true sphere's shading displaced by up to this much. That is
    /// not within 2/255 of the uniform level (measured: up to 7/255 at 1.5 px under Phong,
    /// where the highlight is steep). Unset: max_pixel_error (the criterion as specified).
    std::optional<double> interior_pixel_error;
    /// Also judge the faces off the silhouette by what the image shows: such a face is done
    /// when its screen-space error is within the target, or when the shading it puts on
    /// screen may differ from the true sphere's by at most this many 8-bit levels (of 255,
    /// > 0; SphereView::shading_error). So it is never refined further than without this, and
    /// the silhouette stays within max_pixel_error. The shading bound is used where it holds
    /// (Phong or Blinn-Phong shading with perspective interpolation, no spot light, shininess
    /// ≥ 1 where there is a specular term, no specular gate across the face's terminator).
    std::optional<double> interior_shading_error;
    /// Also refine while the true normals over a face spread by more than this (degrees,
    /// > 0): what Gouraud shading interpolates across. Unset: no shading criterion.
    std::optional<double> max_normal_angle_deg;
};

/// A sphere seen by a scene's camera (Part 1 of SCENE_FORMAT.md: eye, target, up, fovy,
/// aspect, near, far, image size, model_matrix). Triangles are given in the mesh's own (object)
/// space, as the projector sees them; the model matrix takes them to the world.
///
/// A face is refined while
///   (a) it is at least partly inside the view frustum (the convex hull of the piece of sphere
///       it stands for is inside each of the six planes) and front-facing or adjacent to the
///       silhouette (that piece of sphere meets the cap the eye sees), and
///   (b) its screen-space error exceeds the target: the exact triangle-to-sphere deviation
///       (metrics::triangle_deviation) × the largest sine of the angle between the surface
///       normal and the view ray over the face (1 where the face turns away), × pixels per
///       world unit at the face's nearest depth (at least the near plane), or, with
///       max_normal_angle_deg, its normal spread exceeds that.
/// Faces outside the frustum or turned away keep the level they have.
/// Holds the camera's derived quantities, so that the criterion costs a few dot products.
class SphereView {
public:
    /// \throw core::InvalidInput for an invalid scene (scene::validate), a sphere radius that
    ///        is not a positive finite number, a target that is not a positive number, or a
    ///        model matrix that is not a similarity (rotation, uniform scale, translation: the
    ///        criterion needs the sphere to stay a sphere).
    /// With `grazing`, the faces in its band (in_grazing_band) that are visible are refined to
    /// at least its level, then by (b).
    /// \throw core::InvalidInput as well for a band that is not a positive number of pixels or
    ///        a negative level.
    SphereView(const scene::Scene& scene, const core::Sphere& sphere, const ViewTarget& target = {},
               std::optional<GrazingBand> grazing = {});

    /// (a), first half: the face (with its bulge onto the sphere) meets the view frustum.
    bool in_frustum(const Triangle& t) const;
    /// (a), second half: some of the sphere the face stands for faces the eye.
    bool facing(const Triangle& t) const;
    bool visible(const Triangle& t) const { return in_frustum(t) && facing(t); }
    /// The piece of sphere the face stands for holds both visible and hidden points.
    bool on_silhouette(const Triangle& t) const;
    /// (b): the screen-space error, pixels (≥ 0).
    double pixel_error(const Triangle& t) const;
    /// Largest angle between the sphere's normals at the corners and at the face's deepest
    /// point, degrees.
    double normal_spread_deg(const Triangle& t) const;
    /// How far, in 8-bit levels (of 255, largest over the channels), the shading this face puts
    /// on screen may be from the true sphere's at the same pixels, to first order; empty where
    /// the bound does not hold (see ViewTarget::interior_shading_error), the face is on the
    /// silhouette, or the scene's shading is not Phong / Blinn-Phong.
    /// With analytic normals and perspective-correct interpolation, the pixel showing point P
    /// of the face is lit with the sphere's normal at P's radial projection R, at position P,
    /// where the true sphere shows the point S the same ray meets. With h the face's deviation
    /// and θ the largest angle between normal and view ray over its piece of sphere, S is
    /// within s* of R's radial line, s* the root of s² / 2r + s·cot θ − h = 0 (the ray climbs
    /// out of R's tangent plane, the sphere falls below it by at least s² / 2r; s* ≈ h·tan θ,
    /// and √(2rh) at grazing), so the normals differ by Δφ ≤ asin(s* / r), the positions by
    /// |P − S| ≤ √(h² + s*²), the light directions by Δψ ≤ |P − S| / (distance to the light),
    /// the view directions not at all (one ray). The
    /// shading differs by at most Σ over lights of att·(kd·Ld·sin γ·(Δφ + Δψ) + ks·Ls·g'(α)·
    /// (2Δφ + Δψ)) + Δatt·(kd·Ld + ks·Ls + ka·La), with sin γ the largest over the patch of the
    /// diffuse term's slope, g'(α) = s·cos^(s−1)α·sin α the steepest slope of the specular lobe
    /// over the angles α the patch's reflections make with the view (halfway: Δφ + Δh
    /// instead), and Δatt the attenuation's change over |P − S|.
    std::optional<double> shading_error(const Triangle& t) const;
    /// Whether the scene's shading lets the interior be judged by shading_error at all.
    bool shading_bound_applies() const { return shading_applies_; }
    /// The piece of sphere the face stands for reaches the outline, or comes within the
    /// grazing band's width of it on screen: some of its points have r·(1 − sin θ) (the gap
    /// between the view ray through them and the tangent ray, θ the angle between the normal
    /// and the ray) under band_px pixels at the outline's distance from the eye, stretched as
    /// the image stretches angles at the patch's angle α off the view axis (1 / cos²α; first
    /// order). False without a band, or with the eye inside the sphere.
    bool in_grazing_band(const Triangle& t) const;
    /// (a) and (b); for a face of `level` splits in the grazing band, (a) and (level < the
    /// band's level or (b)) (a level < 0: the band is not applied).
    bool needs_refinement(const Triangle& t, int level = -1) const;
    /// The selector for subdiv::adaptive_1to4.
    bool operator()(const subdiv::CandidateFace& f) const {
        return needs_refinement(f.corners, f.level);
    }

    /// What needs_refinement computes for one corner of a face, alone: its direction from
    /// the centre (world space, unit), the sine of the angle between the normal and the view
    /// ray there, its depth along the view axis, and its distance from the centre (object
    /// space). The same for every face the corner belongs to, so a selector may keep it per
    /// vertex (ViewSelector).
    struct CornerTerms {
        core::Vec3 dir;
        double sine, depth, dist;
    };
    CornerTerms corner_terms(const core::Vec3& p) const;
    /// Facts a face's piece of sphere hands down to its children (each child's piece is part
    /// of it): needs_refinement_hinted sets them, with margins far above rounding, and skips
    /// the tests they settle.
    enum Hint : std::uint8_t {
        kWhollyInsideFrustum = 1,  ///< the ball around the patch is inside all six planes
        kWhollyFacing = 2,         ///< every point faces the eye (off the silhouette)
        kWhollyHidden = 4,         ///< no point faces the eye
    };
    /// needs_refinement(t, level), from the corners' terms (corner_terms of t's corners) and
    /// the hint the face's parent left (updated for its children): the same answer.
    bool needs_refinement_hinted(const Triangle& t, int level,
                                 const CornerTerms* const (&corners)[3], std::uint8_t& hint) const;

    const ViewTarget& target() const { return target_; }
    const core::Sphere& sphere() const { return sphere_; }
    /// Pixels per world unit at unit depth (the larger of the two axes).
    double focal_pixels() const { return focal_; }
    /// The sphere's diameter on screen, pixels, as `--pixels` takes it: 2·f·tan(asin(r/d)) for
    /// a sphere at distance d from the eye (its silhouette's size when it is on the axis).
    /// \throw core::InvalidInput when the eye is inside the sphere.
    double screen_diameter() const;

private:
    core::Vec3 to_world(const core::Vec3& p) const;
    // The sine and depth of corner_terms, for a point; returns the point in world space.
    core::Vec3 view_terms(const core::Vec3& p, double& sine, double& depth) const;
    void patch_directions(const Triangle& t, core::Vec3 (&dir)[3]) const;
    struct Sides {
        bool facing, silhouette;
        double least;  // the least n·ŵ over the patch (when facing; −1 with the eye inside)
        double most = 1.0;  // the largest n·ŵ over the patch (1 with the eye inside)
    };
    // With facing_known, the patch is known to face the eye (a wholly facing parent's).
    Sides sides(const core::Vec3 (&dir)[3], bool facing_known = false) const;
    // `wholly_inside`, when given, is set to whether the ball around the patch is inside every
    // plane with a margin (so every part of the face is in the frustum too).
    bool in_frustum(const core::Vec3 (&dir)[3], bool* wholly_inside = nullptr) const;
    bool in_grazing_band(const core::Vec3 (&dir)[3], const Sides& side) const;
    struct Deviation {
        core::Vec3 deepest;  // the face's point nearest the centre (object space)
        double h;            // metrics::triangle_deviation, world units
    };
    Deviation deviation(const Triangle& t) const;
    Deviation deviation(const Triangle& t, const CornerTerms* const (&corners)[3]) const;
    double pixel_error(const Triangle& t, const Deviation& dev) const;
    double pixel_error(const Deviation& dev, const CornerTerms* const (&corners)[3]) const;
    std::optional<double> shading_error(const core::Vec3 (&dir)[3], const Sides& side,
                                        double h) const;

    ViewTarget target_;
    std::optional<GrazingBand> grazing_;
    core::Sphere sphere_;  // object space
    glm::dmat4 model_{1.0};
    double scale_ = 1.0;    // world length / object length
    bool identity_ = true;  // the model matrix is the identity
    core::Vec3 center_w_, eye_, forward_;
    double radius_w_ = 1.0, near_ = 0.1, focal_ = 1.0;
    double planes_[6][4] = {};            // world space, unit normals, inside where n·p + d ≥ 0
    lighting::LightingProgram lighting_;  // the scene's lights and front material
    bool shading_applies_ = false;
    bool local_viewer_ = true;
    double lobe_peak_ = 0.0;  // where the specular lobe's slope peaks (shininess ≥ 1)
    core::Vec3 view_dir_;     // towards the viewer, when not local_viewer
};

/// SphereView's selector for one refinement at a time: the same decisions as the view's own
/// operator(), with the corner terms kept per vertex (SphereView::corner_terms: a vertex is a
/// corner of about six faces) and the facts a face hands to its children
/// (SphereView::needs_refinement_hinted). A cached vertex is recomputed when its point is not
/// the one cached (another refinement); being a cache, it is for one thread at a time.
class ViewSelector {
public:
    explicit ViewSelector(const SphereView& view, std::size_t expected_vertices = 0) : view_(view) {
        cache_.reserve(expected_vertices);
    }
    bool operator()(const subdiv::CandidateFace& f) const {
        std::uint8_t hint = f.hint;
        return (*this)(f, hint);
    }
    bool operator()(const subdiv::CandidateFace& f, std::uint8_t& hint) const;

private:
    const SphereView& view_;
    struct Cached {
        core::Vec3 point;  // NaN until computed
        SphereView::CornerTerms terms;
    };
    mutable std::vector<Cached> cache_;  // per vertex index
};

/// The error a mesh achieves, over the faces the view sees (SphereView::visible).
struct ViewError {
    double worst_pixel_error = 0.0;             ///< over every visible face
    double worst_silhouette_pixel_error = 0.0;  ///< over the faces on the silhouette
    double worst_normal_spread_deg = 0.0;
    /// Over the visible faces off the silhouette over the pixel target whose shading bound
    /// holds (SphereView::shading_error): the faces the shading criterion let through, 8-bit
    /// levels; 0 when there are none. The green halves of accepted faces are never judged (the
    /// bound is not monotone in the patch), so this can be a little over the target.
    double worst_shading_error = 0.0;
    std::uint64_t visible_faces = 0;
};
ViewError view_error(std::span<const Triangle> triangles, const SphereView& view);

struct AdaptiveSphereOptions {
    shapes::Base base = shapes::Base::icosahedron;
    core::Sphere sphere = core::unit_sphere();
    ViewTarget target{};
    int max_level = 12;                                ///< see subdiv::AdaptiveOptions
    std::uint64_t max_faces = std::uint64_t{1} << 27;  ///< see subdiv::AdaptiveOptions
    /// Reproduce, where the image depends on its exact triangles, the uniform sphere that
    /// `subdivkit sphere --pixels` makes for this view (uniform_reference): its base replaces
    /// `base`, and the visible faces within `grazing_band_px` of the outline are refined to
    /// at least its level (GrazingBand), which is its triangles exactly wherever that level
    /// meets the criterion there too. Near the outline the shading of a mesh with analytic
    /// normals moves with the sag of its triangles (a chord δ pixels inside the outline shows
    /// the normal of a point √(2δ/R) from the silhouette, R the sphere's radius in pixels), so
    /// two meshes that both meet 0.5 px can show different colours a pixel or two inside it;
    /// the band keeps the adaptive image equal to the uniform one there. Off when the eye is
    /// inside the sphere or no uniform level up to max_level meets the target.
    bool match_uniform = true;
    double grazing_band_px = 3.0;  ///< see match_uniform (> 0)
};

/// The uniform midpoint sphere `subdivkit sphere --pixels` picks for this view: the fewest
/// faces among the tetrahedron, octahedron and icosahedron bases whose silhouette error is
/// under `max_pixel_error` pixels for the sphere's diameter on screen D
/// (SphereView::screen_diameter; sphere::choose_refinement with pixels = D·0.5 / E, which is
/// `--pixels D` for E = 0.5), up to `max_level`. Empty when the eye is inside the sphere or no
/// level up to max_level is fine enough.
/// \throw core::InvalidInput for SphereView's errors.
struct UniformReference {
    shapes::Base base;
    int level;
};
std::optional<UniformReference> uniform_reference(const scene::Scene& scene,
                                                  const core::Sphere& sphere,
                                                  double max_pixel_error = 0.5, int max_level = 12);

struct AdaptiveSphere {
    core::TriMesh mesh;
    subdiv::AdaptiveStats stats;
    ViewError error;  ///< what the mesh achieves (view_error)
};

/// The base solid scaled onto `opts.sphere`, refined by red–green midpoint subdivision (new
/// vertices projected onto the sphere) where `scene`'s camera needs it.
/// \throw core::InvalidInput for SphereView's errors and subdiv::adaptive_1to4's.
AdaptiveSphere adaptive_sphere(const scene::Scene& scene, const AdaptiveSphereOptions& opts = {});

/// The same refinement as flat buffers for the rasterizer, with no OpenMesh mesh in between:
/// positions, analytic normals (the sphere's, (p − c) / r) and indices, the same vertices in the
/// same order and the same triangles as core::to_indexed_buffers of adaptive_sphere's mesh
/// with normals::analytic_normals. The achieved error is not measured (view_error over
/// triangles_of(buffers) does that).
struct AdaptiveSphereBuffers {
    core::MeshBuffers buffers;
    subdiv::AdaptiveStats stats;
};
AdaptiveSphereBuffers adaptive_sphere_buffers(const scene::Scene& scene,
                                              const AdaptiveSphereOptions& opts = {});

/// The triangles of indexed buffers, in double precision.
std::vector<Triangle> triangles_of(const core::MeshBuffers& buffers);

}  // namespace subdivkit::view
