#pragma once
// The Whitted ray tracer: the reflection model summed over lights with one shadow
// ray each (an area light: `samples` stratified ones, shading/direct_light.h), ideal mirror
// reflection, and Snell refraction weighted by Fresnel, up to a depth limit and a throughput cutoff
// (Whitted 1980, "An Improved Illumination Model for Shaded Display").
//
// Conventions (docs/design.md): directions point away from the surface (wo toward the
// viewer); geometric normals point out of objects and alone decide which side a ray is
// on; shading normals only bend directions. At a dielectric interface eta = n_t / n_i
// and radiance scales by T / eta^2. Which medium a ray is in is tracked per path by a
// MediumStack (nested dielectrics, Schmidt and Budge 2002); docs/refraction.md
// describes the rules, shadow rays through glass and the stiff cases. Materials become
// BSDFs under BsdfScope::Specular (materials/bsdf.h) and direct light follows
// shading/direct_light.h, as in every renderer.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "snell/accel/accel.h"
#include "snell/accel/refine.h"
#include "snell/integrators/coincident_surfaces.h"
#include "snell/integrators/medium_stack.h"
#include "snell/integrators/ray_counts.h"
#include "snell/lights/area_light.h"
#include "snell/materials/bsdf.h"
#include "snell/scene/plan.h"
#include "snell/shading/pixel_footprint.h"

namespace snell {

struct BenchProbe;  // src/integrators/bench_probe.h: what `snell bench` measures
class ShadowOrigins;  // src/integrators/shadow_origin.h

// Per-thread state of one render: counters, and the bench's probe when it measures.
struct TraceContext {
    RayCounts counts;
    BenchProbe* bench = nullptr;  // non-null only in `snell bench`
    // Diagnostics for the stiff-case tests (docs/refraction.md).
    std::uint64_t selfHits = 0;         // secondary rays that found the surface they left
    std::uint64_t shadowsBlocked = 0;   // shadow rays that found something in the way
    std::uint64_t coincidentFaces = 0;  // dielectric faces merged into one interface
    std::uint64_t totalInternalReflections = 0;
    std::uint64_t mediaOverflows = 0;  // paths nested deeper than MediumStack::kCapacity
};

struct WhittedOptions {
    // Shadow rays from meshes with vertex normals start at Hanika's smooth-surface point
    // (SurfaceHit::pSmooth) instead of the flat triangle: no shadow-terminator steps.
    bool terminatorFix = true;
    // Dielectric faces closer than the ray offset (glass resting on water) are one
    // interface with the ratio of the two indices (Schmidt and Budge 2002).
    bool mergeCoincidentFaces = true;
};

class WhittedIntegrator {
  public:
    WhittedIntegrator(const Scene& scene, const Accel& accel, const Plan& plan,
                      const WhittedOptions& options = {});

    // Radiance arriving at `origin` from direction -dir (dir unit, pointing away). The
    // media around `origin` are found by mediaAt() (cached for the camera position).
    // `corners` are the pixel's corner rays, for textures filtered over the pixel footprint.
    Color radiance(const Vec3& origin, const Vec3& dir, TraceContext& context,
                   const PixelCorners& corners = {}) const;
    Color radiance(const Vec3& origin, const Vec3& dir, const MediumStack& media,
                   TraceContext& context, const PixelCorners& corners = {}) const;

    // Up to kPacketSize camera rays at once (active lanes of `rays`, tMax ignored), traced in
    // Embree packets: the rays, their hits' shadow rays toward each delta light, and the
    // reflections and refractions they spawn, level by level (tracePacket). out[i] is
    // radiance(rays.origin[i], rays.direction[i], context, corners[i]) to the last bit
    // (corners: null, or one per lane).
    void radiance(const RayPacket& rays, TraceContext& context, const PixelCorners* corners,
                  std::array<Color, kPacketSize>& out) const;

    // The dielectric objects containing p, outermost first: a probe ray from p counts the
    // faces it leaves without having entered them.
    MediumStack mediaAt(const Vec3& p) const;

    // What fraction of light gets from origin along dir over `distance` (0 blocked, 1
    // free); glass with shadow_transmission tints the ray by its transmittance at each
    // face and lets it through unrefracted.
    Color transmission(const Vec3& origin, const Vec3& dir, double distance,
                       TraceContext& context) const;

  private:
    // A ray and the surface it was spawned from (for the self-hit diagnostic).
    struct Ray {
        Vec3 origin{0.0};
        Vec3 dir{0.0};
        int fromObject = -1;     // object the ray leaves, -1 for camera rays
        int fromPrimitive = -1;  // primitive it leaves
        Vec3 fromPoint{0.0};     // exact point it leaves
        double offset = 0.0;     // how far spawnOrigin moved it
        // The pixel's corner rays along this path, when a texture filter reads footprints
        // (null otherwise: nothing is copied or computed for them).
        const PixelCorners* corners = nullptr;
    };
    // One crossing of a dielectric interface: the indices on both sides and the media beyond.
    struct Interface {
        double etaI = 1.0;  // index on the incident side
        double etaT = 1.0;  // index on the transmitted side
        MediumStack beyond;
        Vec3 farPoint{0.0};  // the farthest of the coincident faces crossed
        double featureSize = 0.0;
        Color transmittance{1.0};  // product over the faces crossed
    };
    // The rays of a packet and the path state trace() takes with each, for the lanes of the
    // packet's `active` mask (nothing is made for the others: this is made for every packet).
    struct PacketRays {
        std::array<const Ray*, kPacketSize> ray;
        std::array<const Color*, kPacketSize> throughput;
        std::array<const MediumStack*, kPacketSize> media;
        void set(int lane, const Ray& r, const Color& t, const MediumStack& m) {
            const auto k = static_cast<std::size_t>(lane);
            ray[k] = &r;
            throughput[k] = &t;
            media[k] = &m;
        }
    };
    using PacketColors = std::array<Color, kPacketSize>;
    // A hit of a packet while its shadow rays and the rays it spawns are traced in packets.
    struct PendingLane;
    // trace() for the active lanes of `rays`, all of one kind at one depth, bit for bit: one
    // query for the rays, one per light for the shadow rays of their hits, one for the
    // mirror and Fresnel reflections they spawn and one for the refractions (each a
    // packet, or ray by ray when fewer than kMinPacketRays rays share it).
    template <typename Probe>
    void tracePacket(const PacketRays& rays, std::uint32_t active, RayKind kind, int depth,
                     TraceContext& context, Probe& probe, PacketColors& out) const;
    // Which of the active lanes of `shadow` are blocked (transmission()'s plain case).
    template <typename Probe>
    std::uint32_t occludedLanes(const RayPacket& shadow, TraceContext& context,
                                Probe& probe) const;
    // What trace() does after its query: absorption on the way and the hit's radiance.
    template <typename Probe>
    Color traceHit(const Ray& ray, RayKind kind, const SurfaceHit& hit, int depth,
                   const Color& throughput, const MediumStack& media, TraceContext& context,
                   Probe& probe) const;
    // A ray a hit spawns: its radiance is weighted by `weight`.
    struct Spawned {
        Ray ray;
        Color weight{0.0};
        Color throughput{0.0};
        const MediumStack* media = nullptr;
        std::optional<PixelCorners> corners;  // the ray's own corner rays (ray.corners)
        Spawned() {}
    };
    // The rays a dielectric hit spawns and how their radiance adds up (dielectric()).
    struct DielectricRays {
        std::optional<Interface> face;
        std::optional<Spawned> reflected, refracted;
        bool fromZero = true;  // 0 + R L_r + T L_t; else T L_t alone (an index-matched face)
        DielectricRays() {}
    };
    // Fills `out` (never moved afterwards: the rays point into it).
    void dielectricRays(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& point,
                        const SmoothGlassLobe& lobe, const Color& alsoReflected,
                        const CornerHits* cornerHits, int depth, const Color& throughput,
                        const MediumStack& media, TraceContext& context,
                        DielectricRays& out) const;
    static Color sumDielectric(const DielectricRays& rays, const Color& reflected,
                              const Color& refracted);
    // The ideal mirror ray of an opaque hit, if it spawns one (shadeAfterDirectLight).
    bool mirrorRay(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& point,
                   const Bsdf& bsdf, const CornerHits* cornerHits, int depth,
                   const Color& throughput, const MediumStack& media, Spawned& out) const;
    // The BSDF at a hit: the footprint and relief first (what shade does before the lights).
    Bsdf surfaceBsdf(const Ray& ray, const Material& material, ShadingPoint& point,
                     std::optional<CornerHits>& cornerHits) const;
    Ray spawn(const SurfaceHit& hit, const Vec3& point, const Vec3& sideNormal, const Vec3& dir,
              const PixelCorners* corners) const;
    template <typename Probe>
    Color trace(const Ray& ray, RayKind kind, int depth, const Color& throughput,
                const MediumStack& media, TraceContext& context, Probe& probe) const;
    // The radiance leaving the ray's first hit: one surface point, or the layers of
    // coincident surfaces when decals or opacity are in play.
    template <typename Probe>
    Color shadeHit(const Ray& ray, RayKind kind, const SurfaceHit& hit, int depth,
                   const Color& throughput, const MediumStack& media, TraceContext& context,
                   Probe& probe) const;
    // The surfaces at the ray's first hit when decals or opacity are in play.
    template <typename Probe>
    Color layered(const Ray& ray, RayKind kind, const SurfaceHit& nearest, int depth,
                  const Color& throughput, const MediumStack& media, TraceContext& context,
                  Probe& probe) const;
    // The radiance leaving one surface point toward the ray's origin.
    template <typename Probe>
    Color shade(const Ray& ray, const SurfaceHit& hit, ShadingPoint& point, int depth,
                const Color& throughput, const MediumStack& media, TraceContext& context,
                Probe& probe) const;
    // The area lights at an opaque hit, their shadow rays traced one by one.
    template <typename Probe>
    Color areaLight(const ShadingPoint& point, const Bsdf& bsdf, const Vec3& wo,
                    const ShadowOrigins& origins, TraceContext& context, Probe& probe) const;
    // What shade adds after the delta lights: the area lights and the mirror.
    template <typename Probe>
    Color shadeAfterDirectLight(const Ray& ray, const SurfaceHit& hit, ShadingPoint& point,
                                const Bsdf& bsdf, const CornerHits* cornerHits,
                                const ShadowOrigins& origins, Color L, int depth,
                                const Color& throughput, const MediumStack& media,
                                TraceContext& context, Probe& probe) const;
    Color escaped(const Ray& ray) const;
    // The rays of a smooth glass lobe (all of glass, w of transmitting pbr), times its weight;
    // `alsoReflected` (the pbr part's mirror) rides on its reflected ray: one ray, not two.
    template <typename Probe>
    Color dielectric(const Ray& ray, const SurfaceHit& hit, const ShadingPoint& point,
                     const SmoothGlassLobe& lobe, const Color& alsoReflected,
                     const CornerHits* cornerHits, int depth,
                     const Color& throughput, const MediumStack& media, TraceContext& context,
                     Probe& probe) const;
    template <typename Probe>
    Color transmission(const Vec3& origin, const Vec3& dir, double distance, TraceContext& context,
                       Probe& probe) const;
    // `tint`: the hit face's, at the point; merged coincident faces tint by their constant.
    Interface crossInterface(const Ray& ray, const SurfaceHit& hit, const Color& tint,
                             const MediumStack& media, TraceContext& context) const;
    bool isSelfHit(const Ray& ray, const SurfaceHit& hit) const;

    const Scene& scene_;
    const Accel& accel_;
    const Plan& plan_;
    WhittedOptions options_;
    ShadingContext shading_;
    Color ambient_;
    std::vector<const Light*> directLights_;
    std::vector<AreaLightSampler> areaLights_;  // the scene's area lights (lights/area_light.h)
    CoincidentSurfaces layers_;  // decal priorities and opacity
    int dielectricObjects_ = 0;
    // Per object: a dielectric whose bounds touch another dielectric's, so that a hit on it
    // may be a coincident face of two media (only those are probed for a second face).
    std::vector<bool> touchesOtherDielectric_;
    bool anyShadowTransmission_ = false;
    MediumStack cameraMedia_;
    // The lights a packet's shadow rays go to together, at most (more: ray by ray).
    static constexpr std::size_t kPacketLights = 8;
    // Fewer rays than this in a packet are queried one by one (a packet query costs more).
    static constexpr int kMinPacketRays = 2;
    // The hits of a packet defer their delta lights to shadow packets: every shadow ray is a
    // plain occlusion query (no shadow_transmission glass, nothing partly transparent, no
    // decals) and there are at most kPacketLights delta lights.
    bool deferShadows_ = false;
};

}  // namespace snell
