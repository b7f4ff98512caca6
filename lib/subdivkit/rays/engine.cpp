// The ray engine over Intel Embree 3 (https://www.embree.org, API 3.13): one RTCScene of
// triangle geometries, geometry ID = mesh index, built with RTC_SCENE_FLAG_ROBUST (watertight
// edges: a ray through a shared edge hits one of its triangles) on a device limited to one
// build thread. Queries are rtcIntersect1 (nearest) and rtcOccluded1 (any hit). Facing for
// culled primary rays is decided by a context filter from our own copy of the corners, so it
// does not depend on Embree's normal convention.

#include "subdivkit/rays/engine.h"

#include "subdivkit/core/error.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace subdivkit::rays {

namespace {

[[noreturn]] void embree_failed(RTCDevice device, const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    throw std::runtime_error(std::string("rays::Engine: Embree ") + what + " failed (RTCError " +
                             std::to_string(static_cast<int>(e)) + ")");
}

struct MeshData {
    const float* positions = nullptr;        // Embree's vertex buffer, 3 floats per vertex
    const std::uint32_t* indices = nullptr;  // Embree's index buffer
};

/// An intersection context that carries the facing to accept and the engine's meshes.
struct FacingContext {
    RTCIntersectContext context;  // first member: Embree passes a pointer to it back
    Facing accept = Facing::any;
    const std::vector<MeshData>* meshes = nullptr;
};

void facing_filter(const RTCFilterFunctionNArguments* args) {
    if (args->N != 1 || args->valid[0] == 0) return;
    const auto* ctx = reinterpret_cast<const FacingContext*>(args->context);
    const MeshData& m = (*ctx->meshes)[RTCHitN_geomID(args->hit, 1, 0)];
    const std::uint32_t* idx = m.indices +
                               3 * static_cast<std::size_t>(RTCHitN_primID(args->hit, 1, 0));
    auto corner = [&](int k) {
        const float* p = m.positions + 3 * static_cast<std::size_t>(idx[k]);
        return glm::dvec3(p[0], p[1], p[2]);
    };
    const glm::dvec3 a = corner(0);
    const glm::dvec3 n = glm::cross(corner(1) - a, corner(2) - a);
    const glm::dvec3 d(RTCRayN_dir_x(args->ray, 1, 0), RTCRayN_dir_y(args->ray, 1, 0),
                       RTCRayN_dir_z(args->ray, 1, 0));
    const bool front = glm::dot(n, d) < 0.0;
    if (front != (ctx->accept == Facing::front)) args->valid[0] = 0;
}

float to_float_t(double t) {
    if (std::isinf(t))
        return t > 0 ? std::numeric_limits<float>::infinity()
                     : -std::numeric_limits<float>::infinity();
    return static_cast<float>(t);
}

RTCRay to_embree(const Ray& r) {
    RTCRay out{};
    out.org_x = static_cast<float>(r.origin.x);
    out.org_y = static_cast<float>(r.origin.y);
    out.org_z = static_cast<float>(r.origin.z);
    out.dir_x = static_cast<float>(r.direction.x);
    out.dir_y = static_cast<float>(r.direction.y);
    out.dir_z = static_cast<float>(r.direction.z);
    out.tnear = to_float_t(r.t_min);
    out.tfar = to_float_t(r.t_max);
    out.mask = 0xFFFFFFFFu;
    out.time = 0.0f;
    out.flags = 0;
    return out;
}

}  // namespace

struct Engine::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<MeshData> meshes;
    std::size_t triangles = 0;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

Engine::Engine(std::span<const core::MeshBuffers> meshes) : impl_(std::make_unique<Impl>()) {
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        const auto& m = meshes[i];
        if (m.positions.size() % 3 != 0 || m.indices.size() % 3 != 0)
            core::fail<core::InvalidInput>("rays::Engine: mesh ", i,
                                           " has buffers that are not xyz triples");
        const std::size_t nv = m.vertex_count();
        for (std::size_t k = 0; k < m.indices.size(); ++k)
            if (m.indices[k] >= nv)
                core::fail<core::InvalidInput>("rays::Engine: mesh ", i, " triangle ", k / 3,
                                               " refers to vertex ", m.indices[k], " of ", nv);
    }
    Impl& e = *impl_;
    e.device = rtcNewDevice("threads=1");
    if (!e.device) throw std::runtime_error("rays::Engine: Embree rtcNewDevice failed");
    e.scene = rtcNewScene(e.device);
    if (!e.scene) embree_failed(e.device, "rtcNewScene");
    rtcSetSceneFlags(e.scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    rtcSetSceneBuildQuality(e.scene, RTC_BUILD_QUALITY_HIGH);
    e.meshes.resize(meshes.size());
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        const auto& m = meshes[i];
        if (m.triangle_count() == 0) continue;
        RTCGeometry g = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        if (!g) embree_failed(e.device, "rtcNewGeometry");
        // Embree's own buffers: padded as its SIMD loads require.
        auto* p = static_cast<float*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertex_count()));
        auto* idx = static_cast<std::uint32_t*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(std::uint32_t), m.triangle_count()));
        if (!p || !idx) {
            rtcReleaseGeometry(g);
            embree_failed(e.device, "rtcSetNewGeometryBuffer");
        }
        std::copy(m.positions.begin(), m.positions.end(), p);
        std::copy(m.indices.begin(), m.indices.end(), idx);
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(e.scene, g, static_cast<unsigned>(i));
        rtcReleaseGeometry(g);
        e.meshes[i] = {p, idx};
        e.triangles += m.triangle_count();
    }
    rtcCommitScene(e.scene);
    if (rtcGetDeviceError(e.device) != RTC_ERROR_NONE) embree_failed(e.device, "rtcCommitScene");
}

Engine::~Engine() = default;

std::size_t Engine::triangle_count() const { return impl_->triangles; }

Hit Engine::nearest(const Ray& ray, Facing accept) const {
    FacingContext ctx;
    rtcInitIntersectContext(&ctx.context);
    ctx.accept = accept;
    ctx.meshes = &impl_->meshes;
    if (accept != Facing::any) ctx.context.filter = &facing_filter;
    RTCRayHit rh{};
    rh.ray = to_embree(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &ctx.context, &rh);
    Hit h;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
    h.mesh = rh.hit.geomID;
    h.triangle = rh.hit.primID;
    h.t = rh.ray.tfar;
    h.u = rh.hit.u;
    h.v = rh.hit.v;
    return h;
}

bool Engine::occluded(const Ray& ray) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = to_embree(ray);
    rtcOccluded1(impl_->scene, &ctx, &r);
    return r.tfar == -std::numeric_limits<float>::infinity();
}

}  // namespace subdivkit::rays
