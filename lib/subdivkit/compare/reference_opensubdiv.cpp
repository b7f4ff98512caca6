// Loop subdivision by OpenSubdiv's Far API (TopologyRefiner + PrimvarRefiner), one uniform
// level per step, followed by projecting every vertex onto the sphere.
//
// Based on: OpenSubdiv 3 "far_tutorial_0" (uniform refinement with a PrimvarRefiner).

#include "subdivkit/compare/schemes.h"

#include "subdivkit/core/error.h"
#include "subdivkit/metrics/triangles.h"
#include "subdivkit/subdiv/projectors.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <memory>
#include <vector>

namespace subdivkit::compare::detail {

namespace {

/// A position as PrimvarRefiner wants it: Clear() and AddWithWeight(). Double precision;
/// OpenSubdiv's stencil weights are float.
struct OsdPoint {
    double x = 0, y = 0, z = 0;
    void Clear() { x = y = z = 0; }
    void AddWithWeight(const OsdPoint& p, float w) {
        x += static_cast<double>(w) * p.x;
        y += static_cast<double>(w) * p.y;
        z += static_cast<double>(w) * p.z;
    }
};

}  // namespace

void osd_loop_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    using namespace OpenSubdiv;
    const auto corners = metrics::corner_indices_of(mesh);
    if (corners.empty()) return;
    std::vector<int> per_face(corners.size(), 3), indices;
    indices.reserve(3 * corners.size());
    for (const auto& c : corners) indices.insert(indices.end(), c.begin(), c.end());

    Far::TopologyDescriptor desc;
    desc.numVertices = static_cast<int>(mesh.n_vertices());
    desc.numFaces = static_cast<int>(corners.size());
    desc.numVertsPerFace = per_face.data();
    desc.vertIndicesPerFace = indices.data();
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> refiner(
        Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, sdc)));
    if (!refiner) core::fail<core::TopologyError>("osd-loop: OpenSubdiv rejected the mesh topology");
    refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));

    std::vector<OsdPoint> src(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        src[v.idx()] = {p[0], p[1], p[2]};
    }
    const Far::TopologyLevel& fine = refiner->GetLevel(1);
    std::vector<OsdPoint> dst(fine.GetNumVertices());
    OsdPoint* in = src.data();
    OsdPoint* out_points = dst.data();
    Far::PrimvarRefiner(*refiner).Interpolate(1, in, out_points);

    core::TriMesh out;
    out.reserve(dst.size(), dst.size() + fine.GetNumFaces(), fine.GetNumFaces());
    const subdiv::SphereProjection project(sphere);
    for (const OsdPoint& p : dst) out.add_vertex(project(OpenMesh::Vec3d(p.x, p.y, p.z)));
    for (int f = 0; f < fine.GetNumFaces(); ++f) {
        const Far::ConstIndexArray fv = fine.GetFaceVertices(f);
        if (fv.size() != 3) core::fail<core::TopologyError>("osd-loop: refined face ", f, " is not a triangle");
        if (!out.add_face(core::TriMesh::VertexHandle(fv[0]), core::TriMesh::VertexHandle(fv[1]),
                          core::TriMesh::VertexHandle(fv[2]))
                 .is_valid())
            core::fail<core::TopologyError>("osd-loop: refined face ", f, " could not be added");
    }
    mesh = std::move(out);
}

}  // namespace subdivkit::compare::detail
