// Loop subdivision by OpenSubdiv's Far API (TopologyRefiner + PrimvarRefiner): osd_refine, and
// the compare scheme osd-loop (one uniform level per step, followed by projecting every vertex
// onto the sphere).
//
// Based on: OpenSubdiv 3 "far_tutorial_0" (uniform refinement with a PrimvarRefiner).

#include "subdivkit/compare/references.h"

#include "subdivkit/compare/schemes.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/subdiv/projectors.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <memory>
#include <vector>

namespace subdivkit::compare {

struct OsdTopology {
    std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> refiner;
};

OsdRefinement::OsdRefinement() = default;
OsdRefinement::OsdRefinement(OsdRefinement&&) noexcept = default;
OsdRefinement& OsdRefinement::operator=(OsdRefinement&&) noexcept = default;
OsdRefinement::~OsdRefinement() = default;

std::span<const OsdPoint> OsdRefinement::finest() const {
    if (!topology) return {};
    const auto n = static_cast<std::size_t>(topology->refiner->GetLevel(levels).GetNumVertices());
    return std::span<const OsdPoint>(points).last(n);
}

std::vector<std::uint32_t> OsdRefinement::finest_triangles() const {
    std::vector<std::uint32_t> tris;
    if (!topology) return tris;
    const auto& last = topology->refiner->GetLevel(levels);
    tris.reserve(3 * static_cast<std::size_t>(last.GetNumFaces()));
    for (int f = 0; f < last.GetNumFaces(); ++f) {
        const OpenSubdiv::Far::ConstIndexArray fv = last.GetFaceVertices(f);
        if (fv.size() != 3)
            core::fail<core::TopologyError>("osd_refine: refined face ", f, " is not a triangle");
        for (int v : fv) tris.push_back(static_cast<std::uint32_t>(v));
    }
    return tris;
}

OsdRefinement osd_refine(std::span<const std::array<double, 3>> vertices,
                         std::span<const std::array<int, 3>> triangles, int levels,
                         OsdWeights weights,
                         const std::function<void(std::span<OsdPoint>)>& after_level) {
    using namespace OpenSubdiv;
    std::vector<int> per_face(triangles.size(), 3), indices;
    indices.reserve(3 * triangles.size());
    for (const auto& t : triangles) indices.insert(indices.end(), t.begin(), t.end());
    Far::TopologyDescriptor desc;
    desc.numVertices = static_cast<int>(vertices.size());
    desc.numFaces = static_cast<int>(triangles.size());
    desc.numVertsPerFace = per_face.data();
    desc.vertIndicesPerFace = indices.data();
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;

    OsdRefinement out;
    out.topology = std::make_unique<OsdTopology>();
    auto& refiner = out.topology->refiner;
    refiner.reset(Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, sdc)));
    if (!refiner)
        core::fail<core::TopologyError>("osd-loop: OpenSubdiv rejected the mesh topology");
    refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
    out.levels = levels;
    out.points.resize(static_cast<std::size_t>(refiner->GetNumVerticesTotal()));
    for (std::size_t i = 0; i < vertices.size(); ++i)
        out.points[i] = {vertices[i][0], vertices[i][1], vertices[i][2]};
    const Far::PrimvarRefiner primvar(*refiner);
    OsdPoint* src = out.points.data();
    for (int l = 1; l <= levels; ++l) {
        OsdPoint* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
        if (weights == OsdWeights::linear) primvar.InterpolateVarying(l, src, dst);
        else primvar.Interpolate(l, src, dst);
        if (after_level)
            after_level({dst, static_cast<std::size_t>(refiner->GetLevel(l).GetNumVertices())});
        src = dst;
    }
    return out;
}

namespace detail {

void osd_loop_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    const auto corners = core::corner_indices_of(mesh, "osd-loop");
    if (corners.empty()) return;
    std::vector<std::array<double, 3>> points(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        points[static_cast<std::size_t>(v.idx())] = {p[0], p[1], p[2]};
    }
    const OsdRefinement refined = osd_refine(points, corners, 1, OsdWeights::loop);
    const auto fine = refined.finest();
    const auto tris = refined.finest_triangles();

    core::TriMesh out;
    out.reserve(fine.size(), fine.size() + tris.size() / 3, tris.size() / 3);
    const subdiv::SphereProjection project(sphere);
    for (const OsdPoint& p : fine) out.add_vertex(project(OpenMesh::Vec3d(p.x, p.y, p.z)));
    for (std::size_t f = 0; f < tris.size() / 3; ++f)
        if (!out.add_face(core::TriMesh::VertexHandle(static_cast<int>(tris[3 * f])),
                          core::TriMesh::VertexHandle(static_cast<int>(tris[3 * f + 1])),
                          core::TriMesh::VertexHandle(static_cast<int>(tris[3 * f + 2])))
                 .is_valid())
            core::fail<core::TopologyError>("osd-loop: refined face ", f, " could not be added");
    mesh = std::move(out);
}

}  // namespace detail

}  // namespace subdivkit::compare
