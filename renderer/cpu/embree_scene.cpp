// Embree 3 device and scene set-up, and single-ray queries.
#include "cpu/embree_scene.h"

#include "core/error.h"

#include <embree3/rtcore.h>
#include <limits>

namespace snell::cpu {

struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
};

EmbreeScene::EmbreeScene(const Scene& s) : m_impl(std::make_unique<Impl>()) {
    m_impl->device = rtcNewDevice("verbose=0");
    if (!m_impl->device)
        throw Error("Embree: cannot create a device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    m_impl->scene = rtcNewScene(m_impl->device);
    rtcSetSceneBuildQuality(m_impl->scene, RTC_BUILD_QUALITY_HIGH);
    if (!s.triangles.empty()) {
        RTCGeometry geom = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                     3 * sizeof(float), s.positions.size()));
        for (size_t i = 0; i < s.positions.size(); ++i)
            vertices[3 * i] = s.positions[i].x, vertices[3 * i + 1] = s.positions[i].y,
                         vertices[3 * i + 2] = s.positions[i].z;
        auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                       3 * sizeof(unsigned), s.triangles.size()));
        for (size_t i = 0; i < s.triangles.size(); ++i)
            indices[3 * i] = s.triangles[i].x, indices[3 * i + 1] = s.triangles[i].y,
                        indices[3 * i + 2] = s.triangles[i].z;
        rtcCommitGeometry(geom);
        rtcAttachGeometry(m_impl->scene, geom);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(m_impl->scene);
    if (rtcGetDeviceError(m_impl->device) != RTC_ERROR_NONE) throw Error("Embree: scene build failed");
}

EmbreeScene::~EmbreeScene() {
    if (m_impl->scene) rtcReleaseScene(m_impl->scene);
    if (m_impl->device) rtcReleaseDevice(m_impl->device);
}

Hit EmbreeScene::intersect(const glm::dvec3& o, const glm::dvec3& d, double tnear, double tfar) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray.org_x = float(o.x), rh.ray.org_y = float(o.y), rh.ray.org_z = float(o.z);
    rh.ray.dir_x = float(d.x), rh.ray.dir_y = float(d.y), rh.ray.dir_z = float(d.z);
    rh.ray.tnear = float(tnear);
    rh.ray.tfar =
        tfar >= double(std::numeric_limits<float>::max()) ? std::numeric_limits<float>::infinity() : float(tfar);
    rh.ray.mask = ~0u;
    rh.ray.flags = 0;
    rh.ray.time = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m_impl->scene, &ctx, &rh);
    Hit h;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
    h.hit = true;
    h.t = rh.ray.tfar;
    h.triangle = rh.hit.primID;
    h.u = rh.hit.u, h.v = rh.hit.v;
    return h;
}

bool EmbreeScene::occluded(const glm::dvec3& o, const glm::dvec3& d, double tnear, double tfar) const {
    if (!(tfar > tnear)) return false;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay ray;
    ray.org_x = float(o.x), ray.org_y = float(o.y), ray.org_z = float(o.z);
    ray.dir_x = float(d.x), ray.dir_y = float(d.y), ray.dir_z = float(d.z);
    ray.tnear = float(tnear);
    ray.tfar = float(tfar);
    ray.mask = ~0u;
    ray.flags = 0;
    ray.time = 0;
    rtcOccluded1(m_impl->scene, &ctx, &ray);
    return ray.tfar < 0;  // Embree sets tfar to −inf on a hit
}

}  // namespace snell::cpu
