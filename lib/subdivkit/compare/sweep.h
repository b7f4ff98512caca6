#pragma once

#include "subdivkit/compare/schemes.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/metrics/normal_error.h"
#include "subdivkit/metrics/quality.h"
#include "subdivkit/metrics/sphere_error.h"
#include "subdivkit/shapes/solids.h"

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace subdivkit::compare {

/// Vertex-normal methods compared: the four face-average weightings and the analytic normal.
enum class NormalMethod { uniform, area, angle, max, analytic };

std::string_view to_string(NormalMethod m);
/// Comma-separated list, "all" for the five, "none" for none.
/// \throw core::InvalidInput for an unknown or repeated name.
std::vector<NormalMethod> parse_normal_list(std::string_view list);

/// The normals of `method` on `mesh` (analytic: the sphere's normal at each vertex direction).
std::vector<OpenMesh::Vec3d> compute_normals(const core::TriMesh& mesh, NormalMethod method,
                                             const core::Sphere& sphere);

struct NormalResult {
    NormalMethod method;
    metrics::AngleStats vertex;    ///< at the vertices
    metrics::AngleStats interior;  ///< interpolated inside the triangles (Phong)
    double ms = 0;                 ///< time to compute the normals (median over repeats)
};

/// One scheme × base × level.
struct Row {
    std::string scheme, family, base;
    int level = 0;
    std::size_t vertices = 0, faces = 0;
    metrics::SphereError error;
    metrics::Quality quality;
    std::vector<NormalResult> normals;
    double subdivide_ms = 0;  ///< from the base solid to this level, median over repeats
    double metrics_ms = 0;    ///< all metrics of this row
};

struct SweepOptions {
    std::vector<const SchemeInfo*> schemes;
    std::vector<shapes::Base> bases{shapes::Base::tetrahedron};
    int min_level = 0, max_level = 4;
    std::vector<NormalMethod> normals{NormalMethod::uniform, NormalMethod::area,
                                      NormalMethod::angle, NormalMethod::max,
                                      NormalMethod::analytic};
    int repeats = 1;                    ///< timed runs of each stage; the median is reported
    metrics::SphereErrorOptions error;  ///< quadrature and Hausdorff sampling
    int normal_density = 4;             ///< interpolated-normal samples: density² per triangle
    core::Sphere sphere = core::unit_sphere();
    /// Called with each row as soon as it is measured, and with the refined mesh; optional.
    std::function<void(const Row&, const core::TriMesh&)> on_row;
    /// "meshes" done of schemes × bases × levels, each reported after its on_row; optional.
    core::ProgressFn progress;
};

/// Runs every scheme on every base from level 0 up to max_level, one step at a time, and
/// measures the levels from min_level on. Timing: each level's subdivide time is the
/// cumulative time from the base solid (median of `repeats` runs of the whole chain); the
/// reference schemes' times include converting to and from their own mesh structure.
/// \throw core::InvalidInput for an empty scheme or base list, levels outside 0 ≤ min ≤ max,
///        repeats < 1, and the schemes' and metrics' errors.
std::vector<Row> run_sweep(const SweepOptions& opts);

/// Median of the values (the mean of the middle two for an even count); 0 for none.
double median(std::vector<double> values);

}  // namespace subdivkit::compare
