// Loop, √3 and modified butterfly subdivision by OpenMesh's uniform subdividers
// (OpenMesh/Tools/Subdivider/Uniform) on our double-precision mesh: om_loop, and the compare
// schemes (one step each, followed by projecting every vertex onto the sphere).

#include "subdivkit/compare/references.h"

#include "subdivkit/compare/schemes.h"

#include "subdivkit/core/error.h"

#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/ModifiedButterFlyT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/Sqrt3T.hh>

namespace subdivkit::compare {

namespace {

template <class Subdivider>
void subdivide(core::TriMesh& mesh, int steps, const char* who) {
    Subdivider subdivider;
    if (!subdivider(mesh, static_cast<std::size_t>(steps)))
        core::fail<core::InvalidInput>(who, ": OpenMesh's subdivider refused the mesh");
    if (mesh.has_vertex_status() || mesh.has_edge_status() || mesh.has_face_status())
        mesh.garbage_collection();
}

template <class Subdivider>
void run(core::TriMesh& mesh, const core::Sphere& sphere, const char* who) {
    subdivide<Subdivider>(mesh, 1, who);
    project_all(mesh, sphere);
}

using Loop = OpenMesh::Subdivider::Uniform::LoopT<core::TriMesh, double>;

}  // namespace

void om_loop(core::TriMesh& mesh, int steps) { subdivide<Loop>(mesh, steps, "om-loop"); }

namespace detail {

void om_loop_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    run<Loop>(mesh, sphere, "om-loop");
}

void om_sqrt3_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    run<OpenMesh::Subdivider::Uniform::Sqrt3T<core::TriMesh, double>>(mesh, sphere, "om-sqrt3");
}

void om_butterfly_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    run<OpenMesh::Subdivider::Uniform::ModifiedButterflyT<core::TriMesh, double>>(mesh, sphere,
                                                                                  "om-butterfly");
}

}  // namespace detail

}  // namespace subdivkit::compare
