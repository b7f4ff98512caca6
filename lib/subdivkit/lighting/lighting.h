#pragma once
// The lecture's lighting model (docs/SCENE_FORMAT.md, "Lighting"), prepared once per draw: the
// one implementation of the local model, shared by the rasterizer and the ray tracer (which
// multiplies each light's direct term by its shadow visibility).
//
// prepare_lighting() looks at the scene and one material and keeps, for every light, only the
// terms that can contribute: a light whose ambient, diffuse and specular products are all zero
// is dropped, a zero specular product (ks·Ls = 0) removes the specular term, attenuation
// (1, 0, 0) removes the distance computation, cutoff 180 removes the spot test. Each kept light
// is evaluated by a function specialised at compile time for exactly its terms, so nothing is
// tested per fragment. The result is bit-identical to evaluating every term (the `generic`
// program), because every dropped term contributes an exact zero or an exact factor of one.

#include "subdivkit/scene/scene.h"

#include <vector>

#include <glm/glm.hpp>

namespace subdivkit::lighting {

/// One light with the material folded in (products ka·La, kd·Ld, ks·Ls), in world space.
struct PreparedLight {
    bool positional = true;     // w ≠ 0
    bool attenuated = false;    // attenuation ≠ (1, 0, 0)
    bool spot = false;          // positional and cutoff < 180
    bool diffuse = true;        // kd·Ld ≠ 0
    bool specular = true;       // ks·Ls ≠ 0
    glm::dvec3 position{0.0};   // xyz / w, for positional lights
    glm::dvec3 direction{0.0};  // normalize(xyz), towards the light, for directional lights
    glm::dvec3 attenuation{1.0, 0.0, 0.0};
    glm::dvec3 spot_direction{0.0, 0.0, -1.0};  // normalised
    double cos_cutoff = -1.0;
    double spot_exponent = 0.0;
    glm::dvec3 ka_la{0.0}, kd_ld{0.0}, ks_ls{0.0};
};

/// Per-draw constants of the lighting equation.
struct LightingConstants {
    double shininess = 32.0;
    bool halfway = false;           // specular base max(N·H, 0) instead of max(R·V, 0)
    bool specular_gate = false;     // spec = 0 where N·L ≤ 0
    bool attenuate_ambient = true;  // ambient scaled by att·spot
};

/// One light's share of c: `ambient` = ka·La·(att·spot or 1), never shadowed, and `direct` =
/// att·spot·(kd·Ld·diffuse + ks·Ls·spec), which a shadow removes.
struct LightTerms {
    glm::dvec3 ambient{0.0};
    glm::dvec3 direct{0.0};
};

using LightFunction = LightTerms (*)(const PreparedLight&, const LightingConstants&,
                                     const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& v);

/// The lighting equation for one material, ready to evaluate at many points.
struct LightingProgram {
    glm::dvec3 base{0.0};  // ke + global_ambient · ka
    LightingConstants constants;
    std::vector<PreparedLight> lights;     // the lights kept, in scene order
    std::vector<LightFunction> functions;  // one per kept light

    /// c at point `p` (world), unit normal `n`, unit vector towards the viewer `v`, clamped to
    /// [0, 1] componentwise.
    glm::dvec3 shade(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& v) const {
        glm::dvec3 c = base;
        for (std::size_t i = 0; i < lights.size(); ++i) {
            const LightTerms t = functions[i](lights[i], constants, p, n, v);
            c += t.ambient + t.direct;
        }
        return glm::clamp(c, 0.0, 1.0);
    }

    /// c with light i's direct term kept only where `visible(lights[i])` (a shadow test),
    /// not clamped. `visible` is not called for a light whose direct term is exactly zero
    /// here. With every light visible the sum is bit-identical to shade() before its clamp.
    template <class Visible>
    glm::dvec3 shade_unclamped(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& v,
                               Visible&& visible) const {
        glm::dvec3 c = base;
        for (std::size_t i = 0; i < lights.size(); ++i) {
            const LightTerms t = functions[i](lights[i], constants, p, n, v);
            const bool lit = t.direct != glm::dvec3(0.0) && visible(lights[i]);
            c += lit ? t.ambient + t.direct : t.ambient + glm::dvec3(0.0);
        }
        return c;
    }
};

struct LightingOptions {
    /// false: keep every light and term and evaluate them all with one generic function (the
    /// straightforward reading of the equation; for measuring what the skipping saves).
    bool skip_inactive_terms = true;
};

/// Prepares the lighting equation of `scene` for `material`.
LightingProgram prepare_lighting(const scene::Scene& scene, const scene::Material& material,
                                 const LightingOptions& opts = {});

}  // namespace subdivkit::lighting
