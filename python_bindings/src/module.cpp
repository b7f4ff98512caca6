// subdivkit._core: the extension module behind the `subdivkit` Python package. Each library
// module is bound in its own bind_<module>.cpp; the ones whose library module is not built yet
// are left out by python_bindings/CMakeLists.txt.

#include "bindings.h"

#include "subdivkit/version.h"

#include <OpenMesh/Core/System/omstream.hh>

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
    // OpenMesh reports some problems (a face it cannot add) on its own error stream; the
    // toolkit reports them as exceptions instead, and library code never prints.
    omerr().disable();
    omlog().disable();

    m.doc() = "subdivkit's C++ core; use it through the `subdivkit` package.";
    m.attr("__version__") = SUBDIVKIT_VERSION;

    using namespace subdivkit::python;
    bind_core(m);
    bind_shapes(m);
    bind_subdiv(m);
    bind_normals(m);
    bind_sphere(m);
#ifdef SUBDIVKIT_PY_HAVE_IO
    bind_io(m);
#endif
#ifdef SUBDIVKIT_PY_HAVE_METRICS
    bind_metrics(m);
#endif
#ifdef SUBDIVKIT_PY_HAVE_RASTER
    bind_raster(m);
#endif
#ifdef SUBDIVKIT_PY_HAVE_SWEEP
    bind_sweep(m);
#endif
#ifdef SUBDIVKIT_PY_HAVE_COMPARE
    bind_compare(m);
#endif
#ifdef SUBDIVKIT_PY_HAVE_VIEW
    bind_view(m);
#endif
#ifdef SUBDIVKIT_PY_HAVE_STRESS
    bind_stress(m);
#endif
}
