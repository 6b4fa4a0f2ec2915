#include "snell/accel/accel.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>

#include "snell/core/error.h"

namespace snell {

namespace {

void reportEmbreeError(void*, RTCError code, const char* message) {
    // Embree errors are bugs in how snell drives it, not user errors.
    checkFailed(
        "Embree call succeeded", __FILE__, __LINE__,
        "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : ""));
}

// An intersect context that records every candidate hit and rejects it, so the traversal
// goes on to the end of the ray (collectHits).
struct CollectContext {
    RTCIntersectContext base;
    std::span<RayHit> out;
    std::size_t found = 0;
};

void collectHitsFilter(const RTCFilterFunctionNArguments* args) {
    auto* context = reinterpret_cast<CollectContext*>(args->context);
    const auto* ray = reinterpret_cast<const RTCRayN*>(args->ray);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        args->valid[i] = 0;
        if (context->found >= context->out.size()) continue;
        context->out[context->found++] =
            RayHit{RTCRayN_tfar(const_cast<RTCRayN*>(ray), args->N, i),
                   static_cast<int>(RTCHitN_geomID(args->hit, args->N, i)),
                   static_cast<int>(RTCHitN_primID(args->hit, args->N, i)),
                   Vec2(RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i))};
    }
}

// An intersect context that carries the objects a query must look through; its filter
// runs for every candidate hit (RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION) and rejects them.
// The RTCIntersectContext must come first: Embree hands the filter a pointer to it.
struct IgnoreContext {
    RTCIntersectContext base;
    std::span<const int> ignore;
};

void ignoreObjectsFilter(const RTCFilterFunctionNArguments* args) {
    const auto* context = reinterpret_cast<const IgnoreContext*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const auto geomID = static_cast<int>(RTCHitN_geomID(args->hit, args->N, i));
        if (std::find(context->ignore.begin(), context->ignore.end(), geomID) !=
            context->ignore.end())
            args->valid[i] = 0;
    }
}

float floatTMax(double tMax) {
    return tMax < std::numeric_limits<float>::max() ? static_cast<float>(tMax)
                                                    : std::numeric_limits<float>::infinity();
}

// Lane i of a packet, exactly as makeRay would make the ray (o in the BVH frame).
void setLane(RTCRayHit8& rh, int i, const Vec3& o, const Vec3& d, double tMax) {
    rh.ray.org_x[i] = static_cast<float>(o.x);
    rh.ray.org_y[i] = static_cast<float>(o.y);
    rh.ray.org_z[i] = static_cast<float>(o.z);
    rh.ray.tnear[i] = 0.0f;
    rh.ray.dir_x[i] = static_cast<float>(d.x);
    rh.ray.dir_y[i] = static_cast<float>(d.y);
    rh.ray.dir_z[i] = static_cast<float>(d.z);
    rh.ray.time[i] = 0.0f;
    rh.ray.tfar[i] = floatTMax(tMax);
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = 0;
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

// The active lanes of `rays`, in the BVH frame whose origin is `frameOrigin`.
void setLanes(const RayPacket& rays, const Vec3& frameOrigin, RTCRayHit8& rh) {
    for (int i = 0; i < kPacketSize; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if ((rays.active >> i) & 1u)
            setLane(rh, i, rays.origin[k] - frameOrigin, rays.direction[k], rays.tMax[k]);
    }
}

}  // namespace

struct Accel::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }

    RTCRayHit makeRay(const Vec3& o, const Vec3& d, double tMax) const {
        RTCRayHit rh;
        rh.ray.org_x = static_cast<float>(o.x);
        rh.ray.org_y = static_cast<float>(o.y);
        rh.ray.org_z = static_cast<float>(o.z);
        rh.ray.tnear = 0.0f;
        rh.ray.dir_x = static_cast<float>(d.x);
        rh.ray.dir_y = static_cast<float>(d.y);
        rh.ray.dir_z = static_cast<float>(d.z);
        rh.ray.time = 0.0f;
        rh.ray.tfar = floatTMax(tMax);
        rh.ray.mask = 0xFFFFFFFFu;
        rh.ray.id = 0;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        return rh;
    }
};

Accel::Accel(const Scene& scene) : impl_(std::make_unique<Impl>()) {
    const auto start = std::chrono::steady_clock::now();
    // The float frame is centred on everything in the scene.
    const Bounds all = sceneBounds(scene);
    frameOrigin_ = all.empty() ? Vec3(0.0) : 0.5 * (all.lo + all.hi);
    impl_->device = rtcNewDevice(nullptr);
    SNELL_CHECK_MSG(impl_->device, "rtcNewDevice failed");
    rtcSetDeviceErrorFunction(impl_->device, reportEmbreeError, nullptr);
    impl_->scene = rtcNewScene(impl_->device);
    // Robust traversal: rays through shared edges and vertices never slip between triangles.
    // The context filter is only called for queries that set one (intersect with ignoreObjects).
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

    auto addTriangles = [&](const Mesh& mesh, unsigned id) {
        RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    3 * sizeof(float), mesh.positions.size()));
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const Vec3 p = mesh.positions[i] - frameOrigin_;
            vertices[3 * i + 0] = static_cast<float>(p.x);
            vertices[3 * i + 1] = static_cast<float>(p.y);
            vertices[3 * i + 2] = static_cast<float>(p.z);
        }
        auto* indices = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), mesh.triangles.size()));
        std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * 3 * sizeof(unsigned));
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(impl_->scene, geom, id);
        rtcReleaseGeometry(geom);  // the scene holds its own reference
        stats_.triangles += mesh.triangles.size();
        stats_.geometryBytes += mesh.positions.size() * 3 * sizeof(float) +
                                mesh.triangles.size() * 3 * sizeof(unsigned);
    };

    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        const auto id = static_cast<unsigned>(i);
        switch (o.shape) {
            case ShapeType::Sphere: {
                RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
                auto* point = static_cast<float*>(rtcSetNewGeometryBuffer(
                    geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
                const Vec3 c = o.sphere.center - frameOrigin_;
                point[0] = static_cast<float>(c.x);
                point[1] = static_cast<float>(c.y);
                point[2] = static_cast<float>(c.z);
                point[3] = static_cast<float>(o.sphere.radius);
                rtcCommitGeometry(geom);
                rtcAttachGeometryByID(impl_->scene, geom, id);
                rtcReleaseGeometry(geom);
                ++stats_.spheres;
                stats_.geometryBytes += 4 * sizeof(float);
                break;
            }
            case ShapeType::Box:
                addTriangles(tessellateBox(o.box), id);
                break;
            case ShapeType::Quad:
                addTriangles(tessellateQuad(o.quad), id);
                break;
            case ShapeType::Mesh:
                addTriangles(o.mesh, id);
                break;
        }
    }
    rtcCommitScene(impl_->scene);
    stats_.buildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Accel::~Accel() = default;

std::optional<RayHit> Accel::intersect(const Vec3& origin, const Vec3& direction,
                                       double tMax) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = impl_->makeRay(origin - frameOrigin_, direction, tMax);
    rtcIntersect1(impl_->scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return RayHit{rh.ray.tfar, static_cast<int>(rh.hit.geomID), static_cast<int>(rh.hit.primID),
                  Vec2(rh.hit.u, rh.hit.v)};
}

std::optional<RayHit> Accel::intersect(const Vec3& origin, const Vec3& direction, double tMax,
                                       std::span<const int> ignoreObjects) const {
    if (ignoreObjects.empty()) return intersect(origin, direction, tMax);
    IgnoreContext context;
    rtcInitIntersectContext(&context.base);
    context.base.filter = ignoreObjectsFilter;
    context.ignore = ignoreObjects;
    RTCRayHit rh = impl_->makeRay(origin - frameOrigin_, direction, tMax);
    rtcIntersect1(impl_->scene, &context.base, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return RayHit{rh.ray.tfar, static_cast<int>(rh.hit.geomID), static_cast<int>(rh.hit.primID),
                  Vec2(rh.hit.u, rh.hit.v)};
}

std::size_t Accel::collectHits(const Vec3& origin, const Vec3& direction, double tMax,
                               std::span<RayHit> out) const {
    CollectContext context;
    rtcInitIntersectContext(&context.base);
    context.base.filter = collectHitsFilter;
    context.out = out;
    RTCRayHit rh = impl_->makeRay(origin - frameOrigin_, direction, tMax);
    rtcIntersect1(impl_->scene, &context.base, &rh);
    return context.found;
}

bool Accel::occluded(const Vec3& origin, const Vec3& direction, double tMax) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = impl_->makeRay(origin - frameOrigin_, direction, tMax);
    rtcOccluded1(impl_->scene, &context, &rh.ray);
    return rh.ray.tfar < 0.0f;  // Embree marks an occluded ray by setting tfar to -inf
}

namespace {
// Embree's packet validity mask: -1 for an active lane, 0 for an inactive one.
std::array<int, kPacketSize> validLanes(std::uint32_t active) {
    std::array<int, kPacketSize> valid{};
    for (int i = 0; i < kPacketSize; ++i)
        valid[static_cast<std::size_t>(i)] = (active >> i) & 1u ? -1 : 0;
    return valid;
}
}  // namespace

void Accel::intersect(const RayPacket& rays, PacketHits& hits) const {
    alignas(32) RTCRayHit8 rh;
    setLanes(rays, frameOrigin_, rh);
    alignas(32) const std::array<int, kPacketSize> valid = validLanes(rays.active);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect8(valid.data(), impl_->scene, &context, &rh);
    for (int i = 0; i < kPacketSize; ++i) {
        auto& hit = hits[static_cast<std::size_t>(i)];
        if (!((rays.active >> i) & 1u) || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
            hit.reset();
            continue;
        }
        hit = RayHit{rh.ray.tfar[i], static_cast<int>(rh.hit.geomID[i]),
                     static_cast<int>(rh.hit.primID[i]), Vec2(rh.hit.u[i], rh.hit.v[i])};
    }
}

std::uint32_t Accel::occluded(const RayPacket& rays) const {
    alignas(32) RTCRayHit8 rh;
    setLanes(rays, frameOrigin_, rh);
    alignas(32) const std::array<int, kPacketSize> valid = validLanes(rays.active);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcOccluded8(valid.data(), impl_->scene, &context, &rh.ray);
    std::uint32_t blocked = 0;
    for (int i = 0; i < kPacketSize; ++i)
        if ((rays.active >> i) & 1u && rh.ray.tfar[i] < 0.0f) blocked |= 1u << i;
    return blocked;
}

double Accel::spawnOffset(const Vec3& p, double featureSize) const {
    // The hit point is exact in double. What remains is its rounding to float in the
    // BVH frame (half an ulp of its largest coordinate), the rounding of the surface's
    // own vertices, and Embree's float error in the next hit test, which grows with
    // the size of the primitive. kUlps float epsilons of (|p| + feature size) cover
    // all three with a margin; it shrinks with the geometry, so tiny objects keep it.
    return floatSpawnOffset(frameMagnitude(p), featureSize);
}

double Accel::frameMagnitude(const Vec3& p) const {
    const Vec3 local = p - frameOrigin_;
    return std::max({std::abs(local.x), std::abs(local.y), std::abs(local.z)});
}

Vec3 Accel::spawnOrigin(const Vec3& p, const Vec3& geometricNormal, const Vec3& direction,
                        double featureSize) const {
    const Vec3 local = p - frameOrigin_;
    const double offset = spawnOffset(p, featureSize);
    const Vec3 side =
        glm::dot(geometricNormal, direction) >= 0.0 ? geometricNormal : -geometricNormal;
    const Vec3 moved = local + offset * side;
    // Round to float here, so the double origin and the float origin Embree sees agree.
    const Vec3 asFloat(static_cast<float>(moved.x), static_cast<float>(moved.y),
                       static_cast<float>(moved.z));
    return asFloat + frameOrigin_;
}

std::size_t Accel::traceRaw(std::span<const RecordedRay> rays, RawQueries queries) const {
    std::size_t hits = 0;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t i = 0; i < rays.size();) {
        const RecordedRay& first = rays[i];
        if (queries == RawQueries::AsRecorded && first.packetRays > 0) {
            // The packet's rays from here on, as the renderer queried them together.
            const std::size_t n = std::min<std::size_t>(
                static_cast<std::size_t>(first.packetRays - first.packetIndex), rays.size() - i);
            alignas(32) RTCRayHit8 rh;
            alignas(32) std::array<int, kPacketSize> valid{};
            for (std::size_t k = 0; k < n; ++k) {
                const RecordedRay& r = rays[i + k];
                setLane(rh, static_cast<int>(k), r.origin - frameOrigin_, r.direction, r.tMax);
                valid[k] = -1;
            }
            if (first.shadow) {
                rtcOccluded8(valid.data(), impl_->scene, &context, &rh.ray);
                for (std::size_t k = 0; k < n; ++k) hits += rh.ray.tfar[k] < 0.0f;
            } else {
                rtcIntersect8(valid.data(), impl_->scene, &context, &rh);
                for (std::size_t k = 0; k < n; ++k)
                    hits += rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
            }
            i += n;
            continue;
        }
        RTCRayHit rh = impl_->makeRay(first.origin - frameOrigin_, first.direction, first.tMax);
        if (first.shadow) {
            rtcOccluded1(impl_->scene, &context, &rh.ray);
            hits += rh.ray.tfar < 0.0f;
        } else {
            rtcIntersect1(impl_->scene, &context, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
        ++i;
    }
    return hits;
}

}  // namespace snell
