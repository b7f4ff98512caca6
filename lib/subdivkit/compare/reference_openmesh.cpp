// Loop, √3 and modified butterfly subdivision by OpenMesh's uniform subdividers
// (OpenMesh/Tools/Subdivider/Uniform), one step each, on our double-precision mesh, followed
// by projecting every vertex onto the sphere.

#include "subdivkit/compare/schemes.h"

#include "subdivkit/core/error.h"

#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/ModifiedButterFlyT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/Sqrt3T.hh>

namespace subdivkit::compare::detail {

namespace {

template <class Subdivider>
void run(core::TriMesh& mesh, const core::Sphere& sphere, const char* who) {
    Subdivider subdivider;
    if (!subdivider(mesh, 1))
        core::fail<core::InvalidInput>(who, ": OpenMesh's subdivider refused the mesh");
    if (mesh.has_vertex_status() || mesh.has_edge_status() || mesh.has_face_status())
        mesh.garbage_collection();
    project_all(mesh, sphere);
}

}  // namespace

void om_loop_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    run<OpenMesh::Subdivider::Uniform::LoopT<core::TriMesh, double>>(mesh, sphere, "om-loop");
}

void om_sqrt3_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    run<OpenMesh::Subdivider::Uniform::Sqrt3T<core::TriMesh, double>>(mesh, sphere, "om-sqrt3");
}

void om_butterfly_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    run<OpenMesh::Subdivider::Uniform::ModifiedButterflyT<core::TriMesh, double>>(mesh, sphere,
                                                                                "om-butterfly");
}

}  // namespace subdivkit::compare::detail
