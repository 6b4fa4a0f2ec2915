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
#include <cstdint>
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
};

}  // namespace snell
