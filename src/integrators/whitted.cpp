#include "snell/integrators/whitted.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <new>
#include <optional>

#include "bench_probe.h"
#include "shadow_origin.h"
#include "snell/shading/direct_light.h"
#include "snell/shading/environment.h"

namespace snell {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A hit on the surface a ray just left, closer than this many spawn offsets, is a self-hit.
constexpr double kSelfHitOffsets = 16.0;
// At most this many glass faces let one shadow ray through, and this many faces merge into
// one interface: beyond that the scene is degenerate and the ray is treated as blocked.
constexpr int kMaxShadowSurfaces = 64;
constexpr int kMaxCoincidentFaces = 4;
// The direction of the probe that finds the media around a point: not along any axis, so
// it does not run along the faces of axis-aligned boxes.
const Vec3 kMediaProbeDir =
    glm::normalize(Vec3(0.2672612, 0.5345225, 0.8017837) + Vec3(1e-3, -2e-3, 0.0));

// Up to kPacketSize objects made in place, for the lanes of a packet that need one: an array
// of std::optional is cleared whole when it is made (26 kB per packet, callgrind).
template <typename T>
class LaneSlots {
  public:
    LaneSlots() {}
    ~LaneSlots() {
        for (int i = 0; i < kPacketSize; ++i)
            if (T* t = get(i)) std::destroy_at(t);
    }
    LaneSlots(const LaneSlots&) = delete;
    LaneSlots& operator=(const LaneSlots&) = delete;

    template <typename... Args>
    T& emplace(int lane, Args&&... args) {
        made_ |= 1u << lane;
        return *std::construct_at(slot(lane), std::forward<Args>(args)...);
    }
    T* get(int lane) { return (made_ >> lane) & 1u ? std::launder(slot(lane)) : nullptr; }

  private:
    T* slot(int lane) {
        return reinterpret_cast<T*>(storage_[static_cast<std::size_t>(lane)].data());
    }
    struct alignas(T) Slot : std::array<std::byte, sizeof(T)> {};
    std::array<Slot, kPacketSize> storage_;
    std::uint32_t made_ = 0;
};

// How many lanes a mask holds (std::popcount is a library call without -mpopcnt).
int laneCount(std::uint32_t mask) {
    int n = 0;
    for (; mask != 0; mask &= mask - 1) ++n;
    return n;
}

// Glass or transmitting pbr bounding a medium (a thin-walled sheet has none inside).
bool isDielectric(const Material& m) {
    return m.boundsMedium();
}

// A pbr material with a glass lobe (PbrTransmissionBsdf): the packet path leaves it to shade().
bool transmitsAsPbr(const Material& m) {
    const auto* pbr = m.as<PbrMaterial>();
    return pbr && pbr->transmits();
}

// Beer-Lambert transmittance exp(-sigma_a t) of the innermost medium of `media` over a path
// of length t (KHR_materials_volume; GlassMaterial::absorption).
Color mediumTransmittance(const Scene& scene, const MediumStack& media, double t) {
    if (media.size == 0) return Color(1.0);
    const int object = media.entries[static_cast<std::size_t>(media.size - 1)].object;
    const Material& m = scene.materials[static_cast<std::size_t>(
        scene.objects[static_cast<std::size_t>(object)].material)];
    if (!m.boundsMedium()) return Color(1.0);
    const Color absorption = m.mediumAbsorption();
    if (!(maxComponent(absorption) > 0.0)) return Color(1.0);
    return glm::exp(-absorption * t);
}
}  // namespace

WhittedIntegrator::WhittedIntegrator(const Scene& scene, const Accel& accel, const Plan& plan,
                                     const WhittedOptions& options)
    : scene_(scene),
      accel_(accel),
      plan_(plan),
      options_(options),
      shading_{scene.model, scene.outsideIor, BsdfScope::Specular, &scene.textures},
      ambient_(ambientIntensity(scene.lights)),
      directLights_(directLights(scene.lights)),
      areaLights_(areaLightSamplers(scene, /*everyEmitter=*/false)),
      layers_(scene, accel, shading_, plan.surfaceFrames || plan.footprints) {
    for (const Object& o : scene.objects) {
        const Material& m = scene.materials[static_cast<std::size_t>(o.material)];
        if (const GlassMaterial* glass = m.glass())
            anyShadowTransmission_ |= glass->shadowTransmission;
        if (isDielectric(m)) ++dielectricObjects_;
    }
    // Coincident faces are within a few spawn offsets of each other; a margin of 1e-4 of
    // the pair's size plus its distance from the BVH frame is far more than that.
    touchesOtherDielectric_.assign(scene.objects.size(), false);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (!isDielectric(scene.materials[static_cast<std::size_t>(scene.objects[i].material)]))
            continue;
        const Bounds bi = objectBounds(scene.objects[i]);
        for (std::size_t j = 0; j < scene.objects.size(); ++j) {
            if (j == i ||
                !isDielectric(scene.materials[static_cast<std::size_t>(scene.objects[j].material)]))
                continue;
            if (mayCoincide(bi, objectBounds(scene.objects[j]), accel.frameOrigin()))
                touchesOtherDielectric_[i] = true;
        }
    }
    cameraMedia_ = mediaAt(scene.camera.position);
    deferShadows_ = !anyShadowTransmission_ && !layers_.anyTransparent() && !layers_.active() &&
                    directLights_.size() <= kPacketLights;
}

MediumStack WhittedIntegrator::mediaAt(const Vec3& p) const {
    MediumStack media;
    media.outsideIor = scene_.outsideIor;
    if (dielectricObjects_ == 0) return media;
    // Walk a ray from p to infinity: a face it leaves without having entered it bounds an
    // object around p. The innermost such object is left first.
    std::vector<int> enteredOnTheWay, containing;
    Vec3 o = p;
    for (int i = 0; i < 4 * kMaxShadowSurfaces; ++i) {
        const auto rayHit = accel_.intersect(o, kMediaProbeDir, kInfinity);
        if (!rayHit) break;
        const SurfaceHit hit = refineHit(scene_, o, kMediaProbeDir, *rayHit);
        if (isDielectric(scene_.materials[static_cast<std::size_t>(hit.material)])) {
            if (glm::dot(hit.ng, kMediaProbeDir) < 0.0) {
                enteredOnTheWay.push_back(hit.object);
            } else if (auto it =
                           std::find(enteredOnTheWay.begin(), enteredOnTheWay.end(), hit.object);
                       it != enteredOnTheWay.end()) {
                enteredOnTheWay.erase(it);
            } else if (std::find(containing.begin(), containing.end(), hit.object) ==
                       containing.end()) {
                containing.push_back(hit.object);
            }
        }
        o = accel_.spawnOrigin(hit.p, hit.ng, kMediaProbeDir, hit.featureSize);
    }
    for (auto it = containing.rbegin(); it != containing.rend(); ++it) {
        const Material& m = scene_.materials[static_cast<std::size_t>(
            scene_.objects[static_cast<std::size_t>(*it)].material)];
        media = media.entered(*it, m.mediumIor());
    }
    return media;
}

Color WhittedIntegrator::radiance(const Vec3& origin, const Vec3& dir, TraceContext& context,
                                  const PixelCorners& corners) const {
    // Bound by reference: a conditional of the cached stack and mediaAt()'s value would copy
    // the stack for every camera ray.
    if (origin == scene_.camera.position)
        return radiance(origin, dir, cameraMedia_, context, corners);
    return radiance(origin, dir, mediaAt(origin), context, corners);
}

Color WhittedIntegrator::radiance(const Vec3& origin, const Vec3& dir, const MediumStack& media,
                                  TraceContext& context, const PixelCorners& corners) const {
    Ray ray;
    ray.origin = origin;
    ray.dir = dir;
    if (plan_.footprints && corners.valid) ray.corners = &corners;
    if (context.bench)
        return trace(ray, RayKind::Primary, 0, Color(1.0), media, context, *context.bench);
    NoProbe probe;
    return trace(ray, RayKind::Primary, 0, Color(1.0), media, context, probe);
}

struct WhittedIntegrator::PendingLane {
    // Made in place by tracePacket (the shading point straight from makeShadingPoint); the
    // rest is set before it is read, so nothing is cleared for nothing.
    template <typename MakePoint>
    PendingLane(const Ray& r, const SurfaceHit& h, MakePoint&& makePoint)
        : ray(r), hit(h), point(makePoint()) {}
    const Ray& ray;  // the packet's, alive until the packet is done
    SurfaceHit hit;
    ShadingPoint point;
    Bsdf bsdf;
    std::optional<CornerHits> cornerHits;
    Color absorbed{1.0};  // on the way to the hit (trace())
    Color throughput{1.0};
    const MediumStack* media = nullptr;
    Color L{0.0};  // an opaque hit: emitted and direct light so far; glass: emitted
    bool glass = false;
    // Opaque: the shadow-ray origins, the deferred delta lights and the mirror ray.
    std::optional<ShadowOrigins> origins;  // refers to `point`: a lane is never moved
    bool deferred = false;
    DeferredDirectLight<kPacketLights> direct;
    bool mirrors = false;
    Spawned mirror;
    DielectricRays dielectric;  // glass: the reflected and refracted rays
};

void WhittedIntegrator::radiance(const RayPacket& rays, TraceContext& context,
                                 const PixelCorners* corners,
                                 std::array<Color, kPacketSize>& out) const {
    // Camera rays from elsewhere than the camera position (an orthographic camera) need the
    // media at each origin: ray by ray.
    bool fromCamera = true;
    for (int i = 0; i < kPacketSize; ++i)
        fromCamera &= !((rays.active >> i) & 1u) ||
                      rays.origin[static_cast<std::size_t>(i)] == scene_.camera.position;
    if (!fromCamera) {
        for (int i = 0; i < kPacketSize; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if ((rays.active >> i) & 1u)
                out[k] = radiance(rays.origin[k], rays.direction[k], context,
                                  corners ? corners[k] : PixelCorners{});
        }
        return;
    }
    LaneSlots<Ray> cameraRays;
    const Color throughput(1.0);
    PacketRays lanes;
    for (int i = 0; i < kPacketSize; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (!((rays.active >> i) & 1u)) continue;
        Ray& ray = cameraRays.emplace(i);
        ray.origin = rays.origin[k];
        ray.dir = rays.direction[k];
        if (plan_.footprints && corners && corners[k].valid) ray.corners = &corners[k];
        lanes.set(i, ray, throughput, cameraMedia_);
    }
    if (context.bench)
        return tracePacket(lanes, rays.active, RayKind::Primary, 0, context, *context.bench, out);
    NoProbe probe;
    tracePacket(lanes, rays.active, RayKind::Primary, 0, context, probe, out);
}

template <typename Probe>
std::uint32_t WhittedIntegrator::occludedLanes(const RayPacket& shadow, TraceContext& context,
                                               Probe& probe) const {
    [[maybe_unused]] const auto timer = probe.time(RayKind::Shadow);
    const int n = laneCount(shadow.active);
    for (int i = 0; i < n; ++i) context.counts.add(RayKind::Shadow);
    std::uint32_t blocked = 0;
    if (n >= kMinPacketRays) {
        probe.record(shadow, true, RayKind::Shadow);
        blocked = accel_.occluded(shadow);
    } else {
        for (int i = 0; i < kPacketSize; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (!((shadow.active >> i) & 1u)) continue;
            probe.record(shadow.origin[k], shadow.direction[k], shadow.tMax[k], true,
                         RayKind::Shadow);
            if (accel_.occluded(shadow.origin[k], shadow.direction[k], shadow.tMax[k]))
                blocked |= 1u << i;
        }
    }
    context.shadowsBlocked += static_cast<std::uint64_t>(laneCount(blocked));
    return blocked;
}

template <typename Probe>
void WhittedIntegrator::tracePacket(const PacketRays& rays, std::uint32_t active, RayKind kind,
                                    int depth, TraceContext& context, Probe& probe,
                                    PacketColors& out) const {
    const auto isActive = [](std::uint32_t mask, int lane) { return (mask >> lane) & 1u; };
    if (laneCount(active) < kMinPacketRays) {
        for (int i = 0; i < kPacketSize; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (isActive(active, i))
                out[k] = trace(*rays.ray[k], kind, depth, *rays.throughput[k], *rays.media[k],
                               context, probe);
        }
        return;
    }
    LaneSlots<PendingLane> pending;
    {
        // What trace() and shade() do for each ray up to its direct light.
        [[maybe_unused]] const auto timer = probe.time(kind);
        RayPacket query;
        for (int i = 0; i < kPacketSize; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (!isActive(active, i)) continue;
            context.counts.add(kind);
            query.set(i, rays.ray[k]->origin, rays.ray[k]->dir, kInfinity);
        }
        probe.record(query, false, kind);
        PacketHits hits;
        accel_.intersect(query, hits);
        for (int i = 0; i < kPacketSize; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (!isActive(active, i)) continue;
            const Ray& ray = *rays.ray[k];
            const Color& throughput = *rays.throughput[k];
            const MediumStack& media = *rays.media[k];
            if (!hits[k]) {
                out[k] = mediumTransmittance(scene_, media, kInfinity) * escaped(ray);
                continue;
            }
            const SurfaceHit hit = refineHit(scene_, ray.origin, ray.dir, *hits[k]);
            const Material& material = scene_.materials[static_cast<std::size_t>(hit.material)];
            // Decals and opacity: the layers ray by ray; transmitting pbr too (its glass lobe
            // and its direct light at one hit).
            if (layers_.active() || transmitsAsPbr(material)) {
                out[k] = traceHit(ray, kind, hit, depth, throughput, media, context, probe);
                continue;
            }
            // traceHit() and shadeHit() up to the lights.
            if (isSelfHit(ray, hit)) ++context.selfHits;
            PendingLane& lane = pending.emplace(i, ray, hit, [&] {
                return makeShadingPoint(scene_, hit, -ray.dir,
                                        plan_.surfaceFrames || plan_.footprints);
            });
            lane.media = &media;
            lane.absorbed = mediumTransmittance(scene_, media, hit.t);
            lane.throughput = lane.absorbed != Color(1.0) ? throughput * lane.absorbed : throughput;
            lane.bsdf = surfaceBsdf(lane.ray, material, lane.point, lane.cornerHits);
            lane.L = emittedRadiance(material, lane.point, shading_);
            const CornerHits* cornerHits = lane.cornerHits ? &*lane.cornerHits : nullptr;
            if (std::holds_alternative<SmoothDielectricBsdf>(lane.bsdf)) {
                lane.glass = true;
                dielectricRays(lane.ray, hit, lane.point, smoothGlassLobe(lane.bsdf), Color(0.0),
                               cornerHits, depth, lane.throughput, media, context,
                               lane.dielectric);
                continue;
            }
            const Vec3 wo = -lane.ray.dir;
            const ShadowOrigins& origins =
                lane.origins.emplace(accel_, lane.point, options_.terminatorFix);
            const Color ambient = ambientReflectance(lane.bsdf) * ambient_;
            lane.deferred = deferShadows_ && deferDirectLight(directLights_, lane.point, lane.bsdf,
                                                              wo, ambient, lane.direct);
            if (!lane.deferred)
                lane.L += directLight(
                    directLights_, lane.point, lane.bsdf, wo,
                    [&](std::size_t, const LightContribution& c) {
                        return transmission(origins(c), c.sample.wi, c.sample.distance, context,
                                            probe);
                    },
                    ambient);
        }
    }
    // The shadow rays toward each light together (transmission()'s plain case).
    std::array<std::uint32_t, kPacketLights> blocked{};
    for (std::size_t light = 0; deferShadows_ && light < directLights_.size(); ++light) {
        RayPacket shadow;
        for (int i = 0; i < kPacketSize; ++i) {
            const PendingLane* lane = pending.get(i);
            if (!lane || !lane->deferred ||
                !isActive(lane->direct.present, static_cast<int>(light)))
                continue;
            const LightContribution& c = lane->direct.contribution(light);
            shadow.set(i, (*lane->origins)(c), c.sample.wi, c.sample.distance);
        }
        if (shadow.active != 0) blocked[light] = occludedLanes(shadow, context, probe);
    }
    // The rest of shade() for opaque hits: the direct light summed as directLight() does, the
    // area lights, and the mirror ray.
    PacketRays reflected, refracted;
    std::uint32_t reflecting = 0, refracting = 0;
    {
        [[maybe_unused]] const auto timer = probe.time(kind);
        const auto spawned = [&](PacketRays& to, std::uint32_t& mask, int i, const Spawned& s) {
            to.set(i, s.ray, s.throughput, *s.media);
            mask |= 1u << i;
        };
        for (int i = 0; i < kPacketSize; ++i) {
            if (!pending.get(i)) continue;
            PendingLane& lane = *pending.get(i);
            if (lane.glass) {
                if (lane.dielectric.reflected)
                    spawned(reflected, reflecting, i, *lane.dielectric.reflected);
                if (lane.dielectric.refracted)
                    spawned(refracted, refracting, i, *lane.dielectric.refracted);
                continue;
            }
            if (lane.deferred)
                lane.L += sumDirectLight(lane.direct, [&](std::size_t light) {
                    return isActive(blocked[light], i) ? Color(0.0) : Color(1.0);
                });
            if (!areaLights_.empty())
                lane.L += areaLight(lane.point, lane.bsdf, -lane.ray.dir, *lane.origins, context,
                                    probe);
            lane.mirrors = mirrorRay(lane.ray, lane.hit, lane.point, lane.bsdf,
                                     lane.cornerHits ? &*lane.cornerHits : nullptr, depth,
                                     lane.throughput, *lane.media, lane.mirror);
            if (lane.mirrors) spawned(reflected, reflecting, i, lane.mirror);
        }
    }
    // The spawned rays, a packet of reflections and one of refractions.
    PacketColors fromReflected, fromRefracted;
    if (reflecting)
        tracePacket(reflected, reflecting, RayKind::Reflection, depth + 1, context, probe,
                    fromReflected);
    if (refracting)
        tracePacket(refracted, refracting, RayKind::Refraction, depth + 1, context, probe,
                    fromRefracted);
    [[maybe_unused]] const auto timer = probe.time(kind);
    for (int i = 0; i < kPacketSize; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (!pending.get(i)) continue;
        const PendingLane& lane = *pending.get(i);
        Color L = lane.L;
        if (lane.glass)
            L = L + sumDielectric(lane.dielectric, fromReflected[k], fromRefracted[k]);
        else if (lane.mirrors)
            L += lane.mirror.weight * fromReflected[k];
        out[k] = lane.absorbed != Color(1.0) ? lane.absorbed * L : L;
    }
}

Color WhittedIntegrator::transmission(const Vec3& origin, const Vec3& dir, double distance,
                                      TraceContext& context) const {
    NoProbe probe;
    return transmission(origin, dir, distance, context, probe);
}

WhittedIntegrator::Ray WhittedIntegrator::spawn(const SurfaceHit& hit, const Vec3& point,
                                                const Vec3& sideNormal, const Vec3& dir,
                                                const PixelCorners* corners) const {
    Ray ray;
    ray.corners = corners;
    // A ray leaving on the viewer's side starts in front of any coincident surface (a decal's
    // wall) too.
    const Vec3 from = glm::dot(dir, sideNormal) > 0.0 ? point + hit.clearance * sideNormal : point;
    ray.origin = accel_.spawnOrigin(from, sideNormal, dir, hit.featureSize);
    ray.dir = dir;
    ray.fromObject = hit.object;
    ray.fromPrimitive = hit.primitive;
    ray.fromPoint = point;
    ray.offset = accel_.spawnOffset(point, hit.featureSize);
    return ray;
}

bool WhittedIntegrator::isSelfHit(const Ray& ray, const SurfaceHit& hit) const {
    if (ray.fromObject != hit.object) return false;
    const Object& object = scene_.objects[static_cast<std::size_t>(hit.object)];
    // A straight ray that leaves a plane never meets that plane again.
    switch (object.shape) {
        case ShapeType::Quad:
            return true;
        case ShapeType::Box:
            // Only its own face: near an edge the ray may meet the next face within a few
            // offsets, and that hit is real (the faces are flat and meet at right angles).
            return ray.fromPrimitive / 2 == hit.primitive / 2;
        case ShapeType::Mesh:
            if (ray.fromPrimitive == hit.primitive) return true;
            break;
        case ShapeType::Sphere:
            break;
    }
    return glm::length(hit.p - ray.fromPoint) <= kSelfHitOffsets * ray.offset;
}

template <typename Probe>
Color WhittedIntegrator::trace(const Ray& ray, RayKind kind, int depth, const Color& throughput,
                               const MediumStack& media, TraceContext& context,
                               Probe& probe) const {
    [[maybe_unused]] const auto timer = probe.time(kind);
    context.counts.add(kind);
    probe.record(ray.origin, ray.dir, kInfinity, false, kind);
    const auto rayHit = accel_.intersect(ray.origin, ray.dir, kInfinity);
    if (!rayHit) return mediumTransmittance(scene_, media, kInfinity) * escaped(ray);
    return traceHit(ray, kind, refineHit(scene_, ray.origin, ray.dir, *rayHit), depth, throughput,
                    media, context, probe);
}

template <typename Probe>
Color WhittedIntegrator::traceHit(const Ray& ray, RayKind kind, const SurfaceHit& hit, int depth,
                                  const Color& throughput, const MediumStack& media,
                                  TraceContext& context, Probe& probe) const {
    // Absorption on the way to the hit, inside absorbing glass.
    const Color absorbed = mediumTransmittance(scene_, media, hit.t);
    if (absorbed != Color(1.0))
        return absorbed *
               shadeHit(ray, kind, hit, depth, throughput * absorbed, media, context, probe);
    return shadeHit(ray, kind, hit, depth, throughput, media, context, probe);
}

template <typename Probe>
Color WhittedIntegrator::shadeHit(const Ray& ray, RayKind kind, const SurfaceHit& hit, int depth,
                                  const Color& throughput, const MediumStack& media,
                                  TraceContext& context, Probe& probe) const {
    if (isSelfHit(ray, hit)) ++context.selfHits;
    if (!layers_.active()) {
        ShadingPoint point =
            makeShadingPoint(scene_, hit, -ray.dir, plan_.surfaceFrames || plan_.footprints);
        return shade(ray, hit, point, depth, throughput, media, context, probe);
    }
    return layered(ray, kind, hit, depth, throughput, media, context, probe);
}

Color WhittedIntegrator::escaped(const Ray& ray) const {
    return scene_.environment
               ? escapedRadiance(scene_, ray.dir, ray.corners ? *ray.corners : PixelCorners{})
               : scene_.background;
}

template <typename Probe>
Color WhittedIntegrator::layered(const Ray& ray, RayKind kind, const SurfaceHit& nearest, int depth,
                                 const Color& throughput, const MediumStack& media,
                                 TraceContext& context, Probe& probe) const {
    // Decals and opacity (integrators/coincident_surfaces.h): the surfaces at this place in
    // priority order, each weighted by its opacity times what the ones before let through;
    // the rest of the ray goes on past them all, exactly (not sampled).
    Color L(0.0);
    double passing = 1.0;  // fraction of the ray not yet stopped by a surface
    Ray current = ray;
    SurfaceHit hit = nearest;
    for (int place = 0; place < kMaxShadowSurfaces; ++place) {
        const SurfaceLayers layers = layers_.at(current.origin, current.dir, hit);
        for (int i = 0; i < layers.count && passing > 0.0; ++i) {
            const SurfaceHit& h = layers.hits[static_cast<std::size_t>(i)];
            ShadingPoint point = layers_.shadingPoint(h, -current.dir);
            const double alpha = layers_.opacity(h, point);
            if (alpha > 0.0)
                L += (passing * alpha) * shade(current, h, point, depth,
                                               throughput * (passing * alpha), media, context,
                                               probe);
            passing *= 1.0 - alpha;
        }
        if (!(passing > 0.0) || maxComponent(throughput * passing) <= scene_.limits.minContribution)
            return L;
        current.origin = layers_.beyond(layers, current.dir);
        current.fromObject = -1;
        context.counts.add(kind);
        probe.record(current.origin, current.dir, kInfinity, false, kind);
        const auto next = accel_.intersect(current.origin, current.dir, kInfinity);
        if (!next) return L + passing * escaped(current);
        hit = refineHit(scene_, current.origin, current.dir, *next);
    }
    return L;
}

Bsdf WhittedIntegrator::surfaceBsdf(const Ray& ray, const Material& material, ShadingPoint& point,
                                    std::optional<CornerHits>& cornerHits) const {
    if (ray.corners) {
        cornerHits = hitTangentPlane(*ray.corners, point);
        point.footprint = uvFootprint(*cornerHits, point);
    }
    applyRelief(material.relief, scene_.textures, point);  // after the footprint: bump reads it
    return evalMaterial(material, point, shading_);
}

template <typename Probe>
Color WhittedIntegrator::shade(const Ray& ray, const SurfaceHit& hit, ShadingPoint& point,
                               int depth, const Color& throughput, const MediumStack& media,
                               TraceContext& context, Probe& probe) const {
    const Material& material = scene_.materials[static_cast<std::size_t>(hit.material)];
    const Vec3 wo = -ray.dir;
    std::optional<CornerHits> cornerHits;
    const Bsdf bsdf = surfaceBsdf(ray, material, point, cornerHits);
    Color L = emittedRadiance(material, point, shading_);
    if (std::holds_alternative<SmoothDielectricBsdf>(bsdf))
        return L + dielectric(ray, hit, point, smoothGlassLobe(bsdf), Color(0.0),
                              cornerHits ? &*cornerHits : nullptr, depth, throughput, media,
                              context, probe);

    // Ambient and every light that is not shadowed (shading/direct_light.h).
    const ShadowOrigins origins(accel_, point, options_.terminatorFix);
    L += directLight(
        directLights_, point, bsdf, wo,
        [&](std::size_t, const LightContribution& c) {
            // The distance from the surface point, not the offset origin: they differ by the
            // spawn offset, far below anything that could stand between them and the light.
            return transmission(origins(c), c.sample.wi, c.sample.distance, context, probe);
        },
        ambientReflectance(bsdf) * ambient_);
    return shadeAfterDirectLight(ray, hit, point, bsdf, cornerHits ? &*cornerHits : nullptr,
                                 origins, L, depth, throughput, media, context, probe);
}

template <typename Probe>
Color WhittedIntegrator::areaLight(const ShadingPoint& point, const Bsdf& bsdf, const Vec3& wo,
                                   const ShadowOrigins& origins, TraceContext& context,
                                   Probe& probe) const {
    // AreaLight::samples stratified shadow rays each (soft shadows).
    return stratifiedAreaLight(
        areaLights_, scene_, shading_, point, bsdf, wo, [&](const LightContribution& c) {
            const Vec3 origin = origins(c);
            return transmission(origin, c.sample.wi, origins.reach(c, origin), context, probe);
        });
}

bool WhittedIntegrator::mirrorRay(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& point,
                                  const Bsdf& bsdf, const CornerHits* cornerHits, int depth,
                                  const Color& throughput, const MediumStack& media,
                                  Spawned& out) const {
    // The ideal mirror: the local model's kr, or the Fresnel weight of a smooth pbr surface
    // (a rough one reflects only the direct light above: its lobe needs --mode mc).
    const Vec3 wo = -ray.dir;
    const Color kr = mirrorReflectance(bsdf, point, wo);
    if (!(maxComponent(kr) > 0.0)) return false;
    const Color mirrorThroughput = throughput * kr;
    if (!plan_.mirrorReflection || depth >= scene_.limits.maxDepth ||
        !(maxComponent(mirrorThroughput) > scene_.limits.minContribution))
        return false;
    if (cornerHits) out.corners = reflectCorners(*ray.corners, *cornerHits, point);
    out.ray = spawn(hit, hit.p, point.sideNormal(), mirrorDirection(point, wo),
                    out.corners ? &*out.corners : nullptr);
    out.weight = kr;
    out.throughput = mirrorThroughput;
    out.media = &media;
    return true;
}

template <typename Probe>
Color WhittedIntegrator::shadeAfterDirectLight(const Ray& ray, const SurfaceHit& hit,
                                               ShadingPoint& point, const Bsdf& bsdf,
                                               const CornerHits* cornerHits,
                                               const ShadowOrigins& origins, Color L, int depth,
                                               const Color& throughput, const MediumStack& media,
                                               TraceContext& context, Probe& probe) const {
    if (!areaLights_.empty()) L += areaLight(point, bsdf, -ray.dir, origins, context, probe);
    // Transmitting pbr: w of what glass would refract and reflect, the pbr part's mirror
    // on the same reflected ray.
    if (const SmoothGlassLobe glass = smoothGlassLobe(bsdf); glass.glass)
        return L + dielectric(ray, hit, point, glass, mirrorReflectance(bsdf, point, -ray.dir),
                              cornerHits, depth, throughput, media, context, probe);
    Spawned mirror;
    if (mirrorRay(ray, hit, point, bsdf, cornerHits, depth, throughput, media, mirror))
        L += mirror.weight * trace(mirror.ray, RayKind::Reflection, depth + 1, mirror.throughput,
                                   media, context, probe);
    return L;
}

template <typename Probe>
Color WhittedIntegrator::transmission(const Vec3& origin, const Vec3& dir, double distance,
                                      TraceContext& context, Probe& probe) const {
    [[maybe_unused]] const auto timer = probe.time(RayKind::Shadow);
    context.counts.add(RayKind::Shadow);
    probe.record(origin, dir, distance, true, RayKind::Shadow);
    if (!anyShadowTransmission_ && !layers_.anyTransparent()) {
        if (!accel_.occluded(origin, dir, distance)) return Color(1.0);
        ++context.shadowsBlocked;
        return Color(0.0);
    }
    // Through glass that lets shadows through (hit by hit, tinting at every face, the ray
    // going on unrefracted: the lecture's look; no caustics, no Fresnel loss) and partly
    // transparent surfaces (times 1 - opacity).
    int rays = 0;
    const Color T = layers_.shadowTransmittance(origin, dir, distance, true, rays);
    for (int i = 1; i < rays; ++i) context.counts.add(RayKind::Shadow);
    if (!(maxComponent(T) > 0.0)) ++context.shadowsBlocked;
    return T;
}

WhittedIntegrator::Interface WhittedIntegrator::crossInterface(const Ray& ray,
                                                               const SurfaceHit& hit,
                                                               const Color& tint,
                                                               const MediumStack& media,
                                                               TraceContext& context) const {
    Interface out;
    out.etaI = media.ior();
    out.beyond = media;
    out.farPoint = hit.p;
    out.featureSize = hit.featureSize;
    // Crossing one face: into its object when the ray arrives against the outward normal.
    auto cross = [&](const SurfaceHit& face, bool first) {
        const Material& m = scene_.materials[static_cast<std::size_t>(face.material)];
        out.transmittance *= first ? tint : m.mediumTint();
        if (glm::dot(face.ng, ray.dir) < 0.0) {
            out.beyond = out.beyond.entered(face.object, m.mediumIor());
            if (out.beyond.size == MediumStack::kCapacity && media.size == MediumStack::kCapacity)
                ++context.mediaOverflows;
        } else if (out.beyond.contains(face.object)) {
            out.beyond = out.beyond.left(face.object);
        } else if (first) {
            // Leaving an object the path was not known to be in (its start was inside glass
            // that mediaAt could not see): the ray is in that glass now.
            out.etaI = m.mediumIor();
        }
    };
    cross(hit, true);
    if (options_.mergeCoincidentFaces &&
        touchesOtherDielectric_[static_cast<std::size_t>(hit.object)]) {
        // Another dielectric face within the ray offset of this one is the same interface:
        // glass resting on water is one glass-water face, not glass-air then air-water.
        std::array<int, kMaxCoincidentFaces + 1> ignore{hit.object};
        int ignored = 1;
        const double tolerance = 2.0 * accel_.spawnOffset(hit.p, hit.featureSize);
        for (; ignored <= kMaxCoincidentFaces; ++ignored) {
            const auto probe = accel_.intersect(
                ray.origin, ray.dir, hit.t + 2.0 * tolerance,
                std::span<const int>(ignore.data(), static_cast<std::size_t>(ignored)));
            if (!probe) break;
            const SurfaceHit other = refineHit(scene_, ray.origin, ray.dir, *probe);
            if (std::abs(other.t - hit.t) > tolerance ||
                !isDielectric(scene_.materials[static_cast<std::size_t>(other.material)]))
                break;
            cross(other, false);
            ++context.coincidentFaces;
            if (other.t > glm::dot(out.farPoint - ray.origin, ray.dir)) out.farPoint = other.p;
            out.featureSize = std::max(out.featureSize, other.featureSize);
            ignore[static_cast<std::size_t>(ignored)] = other.object;
        }
    }
    out.etaT = out.beyond.ior();
    return out;
}

template <typename Probe>
Color WhittedIntegrator::dielectric(const Ray& ray, const SurfaceHit& hit,
                                    const ShadingPoint& point, const SmoothGlassLobe& lobe,
                                    const Color& alsoReflected, const CornerHits* cornerHits,
                                    int depth, const Color& throughput, const MediumStack& media,
                                    TraceContext& context, Probe& probe) const {
    DielectricRays rays;
    dielectricRays(ray, hit, point, lobe, alsoReflected, cornerHits, depth, throughput, media,
                   context, rays);
    Color reflected(0.0), refracted(0.0);
    if (const auto& r = rays.reflected)
        reflected = trace(r->ray, RayKind::Reflection, depth + 1, r->throughput, *r->media,
                          context, probe);
    if (const auto& r = rays.refracted)
        refracted = trace(r->ray, RayKind::Refraction, depth + 1, r->throughput, *r->media,
                          context, probe);
    return sumDielectric(rays, reflected, refracted);
}

Color WhittedIntegrator::sumDielectric(const DielectricRays& rays, const Color& reflected,
                                       const Color& refracted) {
    if (!rays.fromZero) return rays.refracted ? rays.refracted->weight * refracted : Color(0.0);
    Color L(0.0);
    if (rays.reflected) L += rays.reflected->weight * reflected;
    if (rays.refracted) L += rays.refracted->weight * refracted;
    return L;
}

void WhittedIntegrator::dielectricRays(const Ray& ray, const SurfaceHit& hit,
                                       const ShadingPoint& point, const SmoothGlassLobe& lobe,
                                       const Color& alsoReflected, const CornerHits* cornerHits,
                                       int depth, const Color& throughput,
                                       const MediumStack& media, TraceContext& context,
                                       DielectricRays& out) const {
    if (!plan_.refraction || depth >= scene_.limits.maxDepth) return;
    const Vec3 wo = -ray.dir;
    const Vec3 sideNormal = point.sideNormal();
    // The reflected ray with reflectance R, on the viewer's side, in the same medium.
    auto reflect = [&](const Vec3& dir, const Color& R) {
        if (!(maxComponent(throughput * R) > scene_.limits.minContribution)) return;
        Spawned& r = out.reflected.emplace();
        if (cornerHits) r.corners = reflectCorners(*ray.corners, *cornerHits, point);
        r.ray = spawn(hit, hit.p, sideNormal, dir, r.corners ? &*r.corners : nullptr);
        r.weight = R;
        r.throughput = throughput * R;
        r.media = &media;
    };
    if (lobe.glass->thin) {
        // A thin sheet (GlassMaterial::thinWalled): its two faces reflect thinSlabReflectance,
        // the rest goes straight on, tinted, in the same medium.
        const DielectricSplit split = splitDielectric(point, wo, lobe.glass->ior / media.ior());
        const double R =
            lobe.weight * (split.transmitted ? thinSlabReflectance(split.reflectance) : 1.0);
        const Color weight = (lobe.weight - R) * lobe.glass->tint;
        reflect(split.reflected, R + alsoReflected);
        if (maxComponent(throughput * weight) > scene_.limits.minContribution) {
            Spawned& t = out.refracted.emplace();
            t.ray = spawn(hit, hit.p, sideNormal, ray.dir, ray.corners);
            t.weight = weight;
            t.throughput = throughput * weight;
            t.media = &media;
        }
        return;
    }
    const Interface& face =
        out.face.emplace(crossInterface(ray, hit, lobe.glass->tint, media, context));
    const double eta = face.etaT / face.etaI;
    if (eta == 1.0) {
        // Index-matched (an IOR-1 object, or a face inside a medium that outranks it): no
        // reflection, no bending, only the colour (and the pbr part's mirror, if any).
        if (maxComponent(alsoReflected) > 0.0)
            reflect(mirrorDirection(point, wo), alsoReflected);
        else
            out.fromZero = false;
        const Color weight = lobe.weight * face.transmittance;
        const Color passThroughput = throughput * weight;
        if (maxComponent(passThroughput) <= scene_.limits.minContribution) return;
        Spawned& t = out.refracted.emplace();
        t.ray = spawn(hit, face.farPoint, sideNormal, ray.dir, ray.corners);
        t.weight = weight;
        t.throughput = passThroughput;
        t.media = &face.beyond;
        return;
    }
    // The shading normal bends both rays (materials/bsdf.h, splitDielectric).
    const DielectricSplit split = splitDielectric(point, wo, eta);
    const double R = lobe.weight * split.reflectance;
    reflect(split.reflected, R + alsoReflected);
    if (!split.transmitted) {
        ++context.totalInternalReflections;
        return;
    }
    // Radiance crossing the interface scales by T / eta^2 (docs/numerics.md, "Radiance
    // across an interface").
    const Color weight = face.transmittance * ((lobe.weight - R) / (eta * eta));
    const Color refractedThroughput = throughput * weight;
    if (maxComponent(refractedThroughput) > scene_.limits.minContribution) {
        Spawned& t = out.refracted.emplace();
        if (cornerHits) t.corners = refractCorners(*ray.corners, *cornerHits, point, eta);
        t.ray = spawn(hit, face.farPoint, sideNormal, *split.transmitted,
                      t.corners ? &*t.corners : nullptr);
        t.weight = weight;
        t.throughput = refractedThroughput;
        t.media = &face.beyond;
    }
}

}  // namespace snell
