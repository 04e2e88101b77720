#include "bench/embree_baseline.h"

#if defined(PIPS_HAVE_EMBREE)

#include <cstring>
#include <mutex>

#include "core/error.h"

namespace pips::bench {

namespace {

constexpr std::size_t kPacket = 16;

Error embree_error(const char* what, RTCError code) {
    return Error(std::string("Embree: ") + what + " failed, error " + std::to_string(int(code)));
}

RTCIntersectContext context(Coherence coherence) {
    RTCIntersectContext c;
    rtcInitIntersectContext(&c);
    c.flags = coherence == Coherence::coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                               : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return c;
}

RTCRay ray1(const RayStream& rays, std::size_t i) {
    RTCRay r;
    r.org_x = rays.ox[i], r.org_y = rays.oy[i], r.org_z = rays.oz[i], r.tnear = rays.tmin[i];
    r.dir_x = rays.dx[i], r.dir_y = rays.dy[i], r.dir_z = rays.dz[i], r.time = 0.0f;
    r.tfar = rays.tmax[i], r.mask = ~0u, r.id = 0, r.flags = 0;
    return r;
}

/// The 16 rays at first, copied field by field (both sides are SoA), with Embree's valid mask.
void ray16(const RayStream& rays, std::size_t first, RTCRay16& r, int valid[kPacket]) {
    const std::size_t bytes = kPacket * sizeof(float);
    std::memcpy(r.org_x, &rays.ox[first], bytes), std::memcpy(r.org_y, &rays.oy[first], bytes);
    std::memcpy(r.org_z, &rays.oz[first], bytes), std::memcpy(r.tnear, &rays.tmin[first], bytes);
    std::memcpy(r.dir_x, &rays.dx[first], bytes), std::memcpy(r.dir_y, &rays.dy[first], bytes);
    std::memcpy(r.dir_z, &rays.dz[first], bytes), std::memcpy(r.tfar, &rays.tmax[first], bytes);
    for (std::size_t l = 0; l < kPacket; ++l) {
        r.time[l] = 0.0f, r.mask[l] = ~0u, r.id[l] = 0, r.flags[l] = 0;
        valid[l] = first + l < rays.size() ? -1 : 0;
    }
}

std::int32_t prim_of(unsigned geom_id, unsigned prim_id) {
    return geom_id == RTC_INVALID_GEOMETRY_ID ? -1 : std::int32_t(prim_id);
}

} // namespace

RTCDevice embree_device() {
    static std::once_flag once;
    static RTCDevice device = nullptr;
    std::call_once(once, [] { device = rtcNewDevice(nullptr); });
    if (!device) throw embree_error("rtcNewDevice", rtcGetDeviceError(nullptr));
    return device;
}

std::string embree_summary() {
    return std::string("Embree ") + RTC_VERSION_STRING +
           ", build quality high, not robust, coherent flag on primary and shadow rays";
}

EmbreeScene::EmbreeScene(const std::vector<TriangleInput>& triangles) {
    const RTCDevice device = embree_device();
    scene_ = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_NONE);
    const RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    // New buffers rather than shared ones: Embree pads them for its 16-byte vertex loads, which
    // a shared std::vector would not be.
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), 3 * triangles.size()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), triangles.size()));
    if (!vertices || !indices) {
        const Error e = embree_error("rtcSetNewGeometryBuffer", rtcGetDeviceError(device));
        rtcReleaseGeometry(geometry);
        rtcReleaseScene(scene_);
        throw e;
    }
    for (std::size_t k = 0; k < triangles.size(); ++k) {
        const TriangleInput& t = triangles[k];
        const float xyz[9] = {t.v0.x, t.v0.y, t.v0.z, t.v1.x, t.v1.y,
                              t.v1.z, t.v2.x, t.v2.y, t.v2.z};
        std::memcpy(vertices + 9 * k, xyz, sizeof(xyz));
        for (unsigned i = 0; i < 3; ++i) indices[3 * k + i] = unsigned(3 * k + i);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
    // rtcGetDeviceError reads and clears the first error since the last call.
    if (const RTCError code = rtcGetDeviceError(device); code != RTC_ERROR_NONE) {
        const Error e = embree_error("building the scene", code);
        rtcReleaseScene(scene_);
        throw e;
    }
}

EmbreeScene::~EmbreeScene() {
    if (scene_) rtcReleaseScene(scene_);
}

AABB EmbreeScene::bounds() const {
    RTCBounds b;
    rtcGetSceneBounds(scene_, &b);
    return {{b.lower_x, b.lower_y, b.lower_z}, {b.upper_x, b.upper_y, b.upper_z}};
}

void EmbreeScene::intersect1(const RayStream& rays, std::size_t first, std::size_t last,
                             HitStream& hits, Coherence coherence) const {
    RTCIntersectContext c = context(coherence);
    for (std::size_t i = first; i < last && i < rays.size(); ++i) {
        RTCRayHit rh;
        rh.ray = ray1(rays, i);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &c, &rh);
        hits.t[i] = rh.ray.tfar, hits.u[i] = rh.hit.u, hits.v[i] = rh.hit.v;
        hits.prim[i] = prim_of(rh.hit.geomID, rh.hit.primID), hits.kind[i] = 0;
        hits.ngx[i] = rh.hit.Ng_x, hits.ngy[i] = rh.hit.Ng_y, hits.ngz[i] = rh.hit.Ng_z;
    }
}

void EmbreeScene::intersect16(const RayStream& rays, std::size_t first, std::size_t last,
                              HitStream& hits, Coherence coherence) const {
    RTCIntersectContext c = context(coherence);
    for (std::size_t p = first; p < last; p += kPacket) {
        RTCRayHit16 rh;
        alignas(64) int valid[kPacket];
        ray16(rays, p, rh.ray, valid);
        for (std::size_t l = 0; l < kPacket; ++l)
            rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID,
            rh.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect16(valid, scene_, &c, &rh);
        const std::size_t bytes = kPacket * sizeof(float);
        std::memcpy(&hits.t[p], rh.ray.tfar, bytes), std::memcpy(&hits.u[p], rh.hit.u, bytes);
        std::memcpy(&hits.v[p], rh.hit.v, bytes), std::memcpy(&hits.ngx[p], rh.hit.Ng_x, bytes);
        std::memcpy(&hits.ngy[p], rh.hit.Ng_y, bytes),
            std::memcpy(&hits.ngz[p], rh.hit.Ng_z, bytes);
        for (std::size_t l = 0; l < kPacket; ++l) {
            hits.prim[p + l] = prim_of(rh.hit.geomID[l], rh.hit.primID[l]);
            hits.kind[p + l] = 0;
        }
    }
}

void EmbreeScene::occluded1(const RayStream& rays, std::size_t first, std::size_t last,
                            std::vector<std::uint8_t>& occluded, Coherence coherence) const {
    RTCIntersectContext c = context(coherence);
    for (std::size_t i = first; i < last && i < rays.size(); ++i) {
        RTCRay r = ray1(rays, i);
        rtcOccluded1(scene_, &c, &r);
        occluded[i] = r.tfar < 0.0f; // Embree sets tfar to -inf where something was hit
    }
}

void EmbreeScene::occluded16(const RayStream& rays, std::size_t first, std::size_t last,
                             std::vector<std::uint8_t>& occluded, Coherence coherence) const {
    RTCIntersectContext c = context(coherence);
    for (std::size_t p = first; p < last; p += kPacket) {
        RTCRay16 r;
        alignas(64) int valid[kPacket];
        ray16(rays, p, r, valid);
        rtcOccluded16(valid, scene_, &c, &r);
        for (std::size_t l = 0; l < kPacket; ++l) occluded[p + l] = valid[l] && r.tfar[l] < 0.0f;
    }
}

} // namespace pips::bench

#endif // PIPS_HAVE_EMBREE
