// libFuzzer target: the scene reader (parse_scene) on arbitrary text. Expected rejections are
// core::InvalidInput; anything else is a finding. An accepted scene must pass validate().

#include "subdivkit/core/error.h"
#include "subdivkit/scene/scene.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const auto s = subdivkit::scene::parse_scene(
            std::string_view(reinterpret_cast<const char*>(data), size));
        subdivkit::scene::validate(s);
    } catch (const subdivkit::core::InvalidInput&) {
    }
    return 0;
}
