// An icosahedron refined three times by the 1→4 midpoint split onto the unit sphere, with
// Max (1999) face-averaged vertex normals, written as a GLB: subdivkit used from outside.
//   icosphere out.glb

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "subdivkit/version.h"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: icosphere OUT.glb\n");
        return 2;
    }
    namespace sk = subdivkit;
    try {
        auto mesh = sk::shapes::icosahedron();
        sk::subdiv::subdivide(mesh, sk::subdiv::Scheme::midpoint, 3, sk::subdiv::SphereProjection());
        const auto normals = sk::normals::vertex_normals(mesh, sk::normals::Weighting::max);
        sk::io::write_gltf(argv[1], sk::core::to_indexed_buffers(mesh, normals));
        std::printf("subdivkit %s: wrote %s (%zu vertices, %zu faces)\n", SUBDIVKIT_VERSION,
                    argv[1], mesh.n_vertices(), mesh.n_faces());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "icosphere: %s\n", e.what());
        return 1;
    }
    return 0;
}
