#include "subdivkit/normals/face_average.h"

#include "subdivkit/core/error.h"

namespace subdivkit::normals {

std::string_view to_string(Weighting w) {
    switch (w) {
        case Weighting::uniform: return "uniform";
        case Weighting::area: return "area";
        case Weighting::angle: return "angle";
        case Weighting::max: return "max";
    }
    return "?";
}

Weighting parse_weighting(std::string_view name) {
    for (Weighting w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max})
        if (name == to_string(w)) return w;
    core::fail<core::InvalidInput>("unknown normal weighting '", name,
                                   "' (expected uniform, area, angle or max)");
}

}  // namespace subdivkit::normals
