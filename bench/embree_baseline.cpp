#include "bench/embree_baseline.h"

#if defined(PIPS_HAVE_EMBREE)

#include <bit>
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
void ray16(const RayStream& rays, std::size_t first, RTCRay16& r, int valid[kPacket],
           const std::uint8_t* live) {
    const std::size_t bytes = kPacket * sizeof(float);
    std::memcpy(r.org_x, &rays.ox[first], bytes), std::memcpy(r.org_y, &rays.oy[first], bytes);
    std::memcpy(r.org_z, &rays.oz[first], bytes), std::memcpy(r.tnear, &rays.tmin[first], bytes);
    std::memcpy(r.dir_x, &rays.dx[first], bytes), std::memcpy(r.dir_y, &rays.dy[first], bytes);
    std::memcpy(r.dir_z, &rays.dz[first], bytes), std::memcpy(r.tfar, &rays.tmax[first], bytes);
    for (std::size_t l = 0; l < kPacket; ++l) {
        r.time[l] = 0.0f, r.mask[l] = ~0u, r.id[l] = 0, r.flags[l] = 0;
        valid[l] = first + l < rays.size() && (!live || live[first + l]) ? -1 : 0;
    }
}

constexpr unsigned kTriangleGeometry = 0, kShapeGeometry = 1;

void shape_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* shapes = static_cast<const Geometry*>(args->geometryUserPtr);
    const AABB b = shapes[args->primID].bounds();
    RTCBounds* o = args->bounds_o;
    o->lower_x = b.lo.x, o->lower_y = b.lo.y, o->lower_z = b.lo.z;
    o->upper_x = b.hi.x, o->upper_y = b.hi.y, o->upper_z = b.hi.z;
}

Ray lane_ray(RTCRayN* r, unsigned n, unsigned i) {
    return {{RTCRayN_org_x(r, n, i), RTCRayN_org_y(r, n, i), RTCRayN_org_z(r, n, i)},
            {RTCRayN_dir_x(r, n, i), RTCRayN_dir_y(r, n, i), RTCRayN_dir_z(r, n, i)},
            RTCRayN_tnear(r, n, i),
            RTCRayN_tfar(r, n, i)};
}

/// Lanes [first, first + W) of Embree's N rays (SoA with stride N, N a multiple of W) as one pips
/// packet: rtcIntersect16 hands an 8-wide build's callbacks two pips packets per call.
RayK<W> packet_ray(RTCRayN* r, unsigned n, unsigned first) {
    const float* f = reinterpret_cast<const float*>(r) + first;
    return {
        {load_unaligned<W>(f), load_unaligned<W>(f + n), load_unaligned<W>(f + 2 * n)},
        {load_unaligned<W>(f + 4 * n), load_unaligned<W>(f + 5 * n), load_unaligned<W>(f + 6 * n)},
        load_unaligned<W>(f + 3 * n),
        load_unaligned<W>(f + 8 * n)};
}

vbool<W> valid_lanes(const int* valid) {
    std::uint32_t bits = 0;
    for (int l = 0; l < W; ++l) bits |= std::uint32_t(valid[l] == -1) << l;
    return lane_mask<W>(bits);
}

/// Whether Embree's N rays go to pips' packet kernels W at a time (else one by one).
bool in_packets(unsigned n) {
    return n >= unsigned(W) && n % unsigned(W) == 0;
}

void store_hit(RTCRayHitN* rh, unsigned n, unsigned i, const Hit& h, unsigned prim,
               const RTCIntersectContext* context) {
    RTCRayN* r = RTCRayHitN_RayN(rh, n);
    RTCHitN* hit = RTCRayHitN_HitN(rh, n);
    RTCRayN_tfar(r, n, i) = h.t;
    RTCHitN_Ng_x(hit, n, i) = h.ng.x, RTCHitN_Ng_y(hit, n, i) = h.ng.y;
    RTCHitN_Ng_z(hit, n, i) = h.ng.z;
    // u and v carry pips' ids of the hit (for a CSG tree, its leaf's source), which Embree
    // passes through untouched for user geometry: store_ids reads them back.
    RTCHitN_u(hit, n, i) = int_as_float(h.kind), RTCHitN_v(hit, n, i) = int_as_float(h.prim);
    RTCHitN_primID(hit, n, i) = prim, RTCHitN_geomID(hit, n, i) = kShapeGeometry;
    RTCHitN_instID(hit, n, i, 0) = context->instID[0];
}

void shape_intersect(const RTCIntersectFunctionNArguments* args) {
    const Geometry& s = static_cast<const Geometry*>(args->geometryUserPtr)[args->primID];
    const unsigned n = args->N;
    RTCRayN* r = RTCRayHitN_RayN(args->rayhit, n);
    if (in_packets(n)) {
        for (unsigned first = 0; first < n; first += unsigned(W)) {
            const vbool<W> valid = valid_lanes(args->valid + first);
            if (none(valid)) continue;
            const HitK<W> h = s.intersect<W>(packet_ray(r, n, first), valid);
            const std::uint32_t bits = movemask(valid & float_mask(h.prim >= vint<W>(0)));
            for (std::uint32_t b = bits; b; b &= b - 1) {
                const int l = std::countr_zero(b);
                Hit one;
                one.t = lane(h.t, l), one.ng = lane(h.ng, l);
                one.kind = lane(h.kind, l), one.prim = lane(h.prim, l);
                store_hit(args->rayhit, n, first + unsigned(l), one, args->primID, args->context);
            }
        }
        return;
    }
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        const Hit h = s.intersect1(lane_ray(r, n, i));
        if (h.prim >= 0) store_hit(args->rayhit, n, i, h, args->primID, args->context);
    }
}

void shape_occluded(const RTCOccludedFunctionNArguments* args) {
    const Geometry& s = static_cast<const Geometry*>(args->geometryUserPtr)[args->primID];
    const unsigned n = args->N;
    if (in_packets(n)) {
        for (unsigned first = 0; first < n; first += unsigned(W)) {
            const vbool<W> valid = valid_lanes(args->valid + first);
            if (none(valid)) continue;
            const std::uint32_t bits =
                movemask(s.occluded<W>(packet_ray(args->ray, n, first), valid));
            for (std::uint32_t b = bits; b; b &= b - 1)
                RTCRayN_tfar(args->ray, n, first + unsigned(std::countr_zero(b))) = -kInf;
        }
        return;
    }
    for (unsigned i = 0; i < n; ++i)
        if (args->valid[i] == -1 && s.occluded1(lane_ray(args->ray, n, i)))
            RTCRayN_tfar(args->ray, n, i) = -kInf;
}

} // namespace

/// Embree picks its kernels from what the CPU can do; here they are held to what this pips build
/// was compiled for, so that the 8-wide build on an AVX-512 machine is compared as on an AVX2
/// machine (Embree's 8-wide AVX2 kernels), not against Embree's 16-wide ones.
#if defined(__AVX512F__)
constexpr const char* kEmbreeConfig = nullptr;
constexpr const char* kEmbreeIsa = "";
#elif defined(__AVX2__)
constexpr const char* kEmbreeConfig = "max_isa=avx2";
constexpr const char* kEmbreeIsa = ", kernels held to AVX2 (this build's ISA)";
#else
constexpr const char* kEmbreeConfig = "max_isa=sse4.2";
constexpr const char* kEmbreeIsa = ", kernels held to SSE4.2 (this build's ISA)";
#endif

RTCDevice embree_device() {
    static std::once_flag once;
    static RTCDevice device = nullptr;
    std::call_once(once, [] { device = rtcNewDevice(kEmbreeConfig); });
    if (!device) throw embree_error("rtcNewDevice", rtcGetDeviceError(nullptr));
    return device;
}

std::string embree_summary() {
    return std::string("Embree ") + RTC_VERSION_STRING +
           ", build quality high, not robust, coherent flag on primary and shadow rays" +
           kEmbreeIsa;
}

EmbreeScene::EmbreeScene(const std::vector<TriangleInput>& triangles) {
    scene_ = rtcNewScene(embree_device());
    try {
        add_triangles(triangles);
        commit();
    } catch (...) {
        rtcReleaseScene(scene_);
        throw;
    }
}

EmbreeScene::EmbreeScene(const GeometryInput& input) {
    scene_ = rtcNewScene(embree_device());
    try {
        add_triangles(input.triangles);
        add_shapes(input);
        commit();
    } catch (...) {
        rtcReleaseScene(scene_);
        throw;
    }
}

void EmbreeScene::add_triangles(const std::vector<TriangleInput>& triangles) {
    const RTCDevice device = embree_device();
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_NONE);
    if (triangles.empty()) return;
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
    rtcAttachGeometryByID(scene_, geometry, kTriangleGeometry);
    rtcReleaseGeometry(geometry);
}

void EmbreeScene::add_shapes(const GeometryInput& input) {
    // Each primitive alone in a Geometry of its own kind's list.
    auto each = [&](const auto& list, auto GeometryInput::*member) {
        for (const auto& prim : list) {
            GeometryInput g;
            (g.*member).push_back(prim);
            shapes_.push_back(Geometry::build(g));
        }
    };
    each(input.spheres, &GeometryInput::spheres);
    each(input.cylinders, &GeometryInput::cylinders);
    each(input.boxes, &GeometryInput::boxes);
    each(input.csg, &GeometryInput::csg);
    if (shapes_.empty()) return;
    const RTCGeometry geometry = rtcNewGeometry(embree_device(), RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geometry, unsigned(shapes_.size()));
    rtcSetGeometryUserData(geometry, shapes_.data());
    rtcSetGeometryBoundsFunction(geometry, shape_bounds, nullptr);
    rtcSetGeometryIntersectFunction(geometry, shape_intersect);
    rtcSetGeometryOccludedFunction(geometry, shape_occluded);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene_, geometry, kShapeGeometry);
    rtcReleaseGeometry(geometry);
}

void EmbreeScene::commit() {
    rtcCommitScene(scene_);
    // rtcGetDeviceError reads and clears the first error since the last call.
    if (const RTCError code = rtcGetDeviceError(embree_device()); code != RTC_ERROR_NONE)
        throw embree_error("building the scene", code);
}

void EmbreeScene::store_ids(HitStream& hits, std::size_t i, unsigned geom_id,
                            unsigned prim_id) const {
    if (geom_id == RTC_INVALID_GEOMETRY_ID) {
        hits.prim[i] = -1, hits.kind[i] = 0;
    } else if (geom_id == kShapeGeometry) {
        hits.kind[i] = float_as_int(hits.u[i]), hits.prim[i] = float_as_int(hits.v[i]);
        hits.u[i] = hits.v[i] = 0.0f;
    } else {
        hits.prim[i] = std::int32_t(prim_id), hits.kind[i] = std::int32_t(PrimKind::triangle);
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
                             HitStream& hits, Coherence coherence, const std::uint8_t* live) const {
    RTCIntersectContext c = context(coherence);
    for (std::size_t i = first; i < last && i < rays.size(); ++i) {
        if (live && !live[i]) continue;
        RTCRayHit rh;
        rh.ray = ray1(rays, i);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &c, &rh);
        hits.t[i] = rh.ray.tfar, hits.u[i] = rh.hit.u, hits.v[i] = rh.hit.v;
        store_ids(hits, i, rh.hit.geomID, rh.hit.primID);
        hits.ngx[i] = rh.hit.Ng_x, hits.ngy[i] = rh.hit.Ng_y, hits.ngz[i] = rh.hit.Ng_z;
    }
}

void EmbreeScene::intersect16(const RayStream& rays, std::size_t first, std::size_t last,
                              HitStream& hits, Coherence coherence,
                              const std::uint8_t* live) const {
    RTCIntersectContext c = context(coherence);
    for (std::size_t p = first; p < last; p += kPacket) {
        RTCRayHit16 rh;
        alignas(64) int valid[kPacket];
        ray16(rays, p, rh.ray, valid, live);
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
            store_ids(hits, p + l, rh.hit.geomID[l], rh.hit.primID[l]);
        }
    }
}

void EmbreeScene::occluded1(const RayStream& rays, std::size_t first, std::size_t last,
                            std::vector<std::uint8_t>& occluded, Coherence coherence,
                            const std::uint8_t* live) const {
    RTCIntersectContext c = context(coherence);
    for (std::size_t i = first; i < last && i < rays.size(); ++i) {
        if (live && !live[i]) continue;
        RTCRay r = ray1(rays, i);
        rtcOccluded1(scene_, &c, &r);
        occluded[i] = r.tfar < 0.0f; // Embree sets tfar to -inf where something was hit
    }
}

void EmbreeScene::occluded16(const RayStream& rays, std::size_t first, std::size_t last,
                             std::vector<std::uint8_t>& occluded, Coherence coherence,
                             const std::uint8_t* live) const {
    RTCIntersectContext c = context(coherence);
    for (std::size_t p = first; p < last; p += kPacket) {
        RTCRay16 r;
        alignas(64) int valid[kPacket];
        ray16(rays, p, r, valid, live);
        rtcOccluded16(valid, scene_, &c, &r);
        for (std::size_t l = 0; l < kPacket; ++l) occluded[p + l] = valid[l] && r.tfar[l] < 0.0f;
    }
}

} // namespace pips::bench

#endif // PIPS_HAVE_EMBREE
