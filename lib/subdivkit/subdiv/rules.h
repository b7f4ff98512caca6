#pragma once

#include "subdivkit/core/error.h"
#include "subdivkit/core/vec3.h"

#include <array>
#include <concepts>

namespace subdivkit::subdiv {

/// Places the new vertex of an edge from its two end points (double precision).
template <class R>
concept EdgeRule = requires(const R& rule, const core::Vec3& a) {
    { rule(a, a) } -> std::convertible_to<core::Vec3>;
};

/// Places the new vertex of a triangle from its three corners (double precision).
template <class R>
concept FaceRule = requires(const R& rule, const core::Vec3& a) {
    { rule(a, a, a) } -> std::convertible_to<core::Vec3>;
};

/// A face rule that also says its point's barycentric weights, so that the kernels can give
/// the new vertex's corner attributes (UVs, colours: core/corners.h) by the same rule.
template <class R>
concept WeightedFaceRule = FaceRule<R> && requires(const R& rule, const core::Vec3& a) {
    { rule.weights(a, a, a) } -> std::convertible_to<std::array<double, 3>>;
};

/// The midpoint (a + b) / 2: one rounding per component, symmetric in a and b.
/// Corner attributes: the mean of the edge's two ends, on each side of the edge.
struct EdgeMidpoint {
    core::Vec3 operator()(const core::Vec3& a, const core::Vec3& b) const { return 0.5 * (a + b); }
};

/// The centroid (a + b + c) / 3, formed relative to `a` so that a triangle far from the
/// origin loses no more digits than its own size demands.
struct Centroid {
    core::Vec3 operator()(const core::Vec3& a, const core::Vec3& b, const core::Vec3& c) const {
        return a + ((b - a) + (c - a)) / 3.0;
    }
    std::array<double, 3> weights(const core::Vec3&, const core::Vec3&, const core::Vec3&) const {
        return {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
    }
};

/// The incenter, where the three angle bisectors meet: the corners weighted by the lengths of
/// the opposite sides, I = (|BC|·A + |CA|·B + |AB|·C) / perimeter, formed relative to `a`
/// (I = A + (|CA|·(B − A) + |AB|·(C − A)) / perimeter). The weights are lengths, all ≥ 0, so
/// the sum has no cancellation. A degenerate (collinear) triangle of non-zero perimeter has
/// a well-defined point on its longest side.
/// \throw core::InvalidInput for a zero-perimeter triangle (all three corners equal).
struct Incenter {
    core::Vec3 operator()(const core::Vec3& a, const core::Vec3& b, const core::Vec3& c) const {
        const core::Vec3 ab = b - a, ac = c - a;
        const double la = (c - b).norm(), lb = ac.norm(), lc = ab.norm();
        const double perimeter = la + lb + lc;
        if (!(perimeter > 0.0))
            core::fail<core::InvalidInput>("incenter_1to3: triangle (", a, ") (", b, ") (", c,
                                           ") has zero perimeter; its incenter is undefined");
        return a + (lb * ab + lc * ac) / perimeter;
    }
    /// (|BC|, |CA|, |AB|) / perimeter; same error as operator().
    std::array<double, 3> weights(const core::Vec3& a, const core::Vec3& b,
                                  const core::Vec3& c) const {
        const double la = (c - b).norm(), lb = (c - a).norm(), lc = (b - a).norm();
        const double perimeter = la + lb + lc;
        if (!(perimeter > 0.0))
            core::fail<core::InvalidInput>("incenter_1to3: triangle (", a, ") (", b, ") (", c,
                                           ") has zero perimeter; its incenter is undefined");
        return {la / perimeter, lb / perimeter, lc / perimeter};
    }
};

}  // namespace subdivkit::subdiv
