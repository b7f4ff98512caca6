// subdivkit._core: the base solids.

#include "bindings.h"

#include <string>

#include "subdivkit/shapes/solids.h"

namespace subdivkit::python {

void bind_shapes(py::module_& m) {
    m.def(
        "base_solid",
        [](const std::string& name) { return Mesh(shapes::make_solid(shapes::parse_base(name))); },
        py::arg("name"));
}

}  // namespace subdivkit::python
