#pragma once
// Monte Carlo radiance estimator for frosted and milk glass: one random path per call,
// through smooth, rough (GGX, materials/rough_dielectric.h) and diffusely transmitting
// (materials/diffuse_transmission.h) interfaces. Materials become BSDFs under
// BsdfScope::Full (materials/bsdf.h); direct light follows shading/direct_light.h, the
// rule every renderer uses.
//
// Conventions (docs/design.md): directions point away from the surface (wo toward where the
// path came from); geometric normals point out of objects and alone decide which side a
// path is on (inside or outside the glass); shading normals only orient the BSDF frame.
// At a crossing eta = n_transmitted / n_incident; radiance scales by 1 / eta^2.
//
// What a path does at each kind of surface:
//   opaque      emission + ambient Ka Ia + next-event estimation (one shadow ray per
//               point, spot and distant light) with the *physical* model (Lambert +
//               normalised Phong) whatever the scene's reflection_model; the path then
//               continues only along the ideal mirror (kr), else ends. Opaque surfaces
//               scatter no diffuse indirect light: as in the Whitted tracer, so that a
//               smooth-glass MC render converges to the Whitted image.
//   glass       smooth dielectric: reflect with probability F, else refract (weight
//               transmittance / eta^2), about the shading normal as in the Whitted
//               tracer (splitDielectric). Also used for rough glass with
//               effectivelySmooth(alpha) and for index-matched interfaces (eta = 1).
//   rough_glass NEE through the microfacet BSDF (reflection and transmission: a light
//               on the far side is seen through the frosted surface), then a
//               visible-normal sample (Heitz 2018) chooses reflection or refraction.
//   diffuse_transmission  NEE with f = reflectance/pi or transmittance/pi, then a
//               cosine sample on the reflected or transmitted side.
// The environment map (Scene::environment) is a light: next-event estimation samples it
// by its luminance (sampling/distribution2d.h) at every surface with a non-delta lobe, and
// a path that escapes after sampling such a lobe adds it too, each weighted by Veach's
// power heuristic against the other's pdf (MIS); after a delta lobe (or from the camera)
// the escaped path alone sees it. Every emissive object is an area light
// (lights/area_light.h) treated the same way: at every surface with a non-delta lobe one
// emitter is chosen in proportion to its power (luminance of the emission times area, as
// pbrt-v4's PowerLightSampler) and a point sampled on it, and a path that hits an emitter
// after such a lobe adds its emission weighted by the power heuristic against the density of
// that choice, so nothing is counted twice (Veach 1997, ch. 9); except that a vertex whose
// narrow lobe an emitter fills leaves that emitter to the BSDF sample alone, at weight 1
// (integrators/emitter_strategy.h). Point/spot/distant lights are delta
// lights: found only by NEE. Russian roulette by throughput (pbrt-v4 style, with the eta^2 factors
// taken out so that paths inside dense glass are not killed for their radiance scaling) starts
// after `rouletteDepth` bounces. The camera and lights are assumed to be in the outside medium
// (Scene::outsideIor); nested media are not tracked here.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "snell/accel/accel.h"
#include "snell/integrators/coincident_surfaces.h"
#include "snell/integrators/emitter_strategy.h"
#include "snell/integrators/ray_counts.h"
#include "snell/lights/area_light.h"
#include "snell/materials/bsdf.h"
#include "snell/sampling/distribution2d.h"
#include "snell/sampling/rng.h"
#include "snell/scene/scene.h"
#include "snell/shading/pixel_footprint.h"

namespace snell {

class ShadowOrigins;  // src/integrators/shadow_origin.h

// How emissive surfaces are estimated: both techniques combined (the renderer's), or one of
// them alone (for tests and measurements; each alone is unbiased too, only noisier).
enum class EmitterSampling {
    Mis,  // light samples and BSDF samples, power heuristic, except where a vertex leaves an
          // emitter to its BSDF sample (integrators/emitter_strategy.h)
    MisEveryVertex,  // light samples and BSDF samples at every vertex, power heuristic
    LightsOnly,  // light samples; a path that hits an emitter after a non-delta lobe adds nothing
    BsdfOnly,    // no light samples toward emitters: found only by the paths
};

struct PathOptions {
    int maxDepth = 64;      // interface events (reflection, refraction) per path
    int rouletteDepth = 3;  // bounces before Russian roulette may end a path
    EmitterSampling emitters = EmitterSampling::Mis;
};

// Per-thread counters of one render.
struct PathContext {
    RayCounts counts;
    std::uint64_t lostSamples = 0;  // BSDF samples lost (microfacet energy loss, side mismatch)
};

class PathTracer {
  public:
    PathTracer(const Scene& scene, const Accel& accel, const PathOptions& options = {});

    // One sample of the radiance arriving at `origin` along -dir (dir unit). Each decision
    // draws its own dimension of `stream` (integrators/sample_dimensions.h), so a (pixel,
    // sample) key fixes the path.
    // `pixel`: the pixel's corner rays, for textures filtered over the pixel footprint.
    Color radiance(const Vec3& origin, const Vec3& dir, SampleStream& stream, PathContext& context,
                   const PixelCorners& pixel = {}) const;

    const PathOptions& options() const { return options_; }
    bool footprints() const { return footprints_; }

  private:
    // Next-event estimation toward the environment map and the area lights, each sample
    // MIS-weighted against the BSDF (misLight).
    Color environmentLight(const ShadingPoint& point, const Bsdf& bsdf, const Vec3& wo,
                           const ShadowOrigins& origins, SampleStream& stream,
                           PathContext& context) const;
    // `lobe`: lobeSolidAngle(bsdf), for the choice of emitter_strategy.h.
    Color areaLights(const ShadingPoint& point, const Bsdf& bsdf, double lobe, const Vec3& wo,
                     const ShadowOrigins& origins, SampleStream& stream,
                     PathContext& context) const;
    // One light sample of a non-delta light: its contribution if unshadowed, times the power
    // heuristic of its pdf against the BSDF's pdf of the same direction (`weighted` false:
    // weight 1, the light-only estimator).
    Color misLight(const LightSample& sample, const ShadingPoint& point, const Bsdf& bsdf,
                   const Vec3& wo, const ShadowOrigins& origins, PathContext& context,
                   bool weighted = true) const;
    // Whether a shadow ray from `point` toward a light `distance` away along wi is blocked by
    // the surface's own object without tracing it: a sphere or box (closed and convex) that
    // wi enters meets the ray again at its far side before any light outside it (every
    // surface blocks shadow rays here, glass included). At a glass ball's front face this
    // spares the shadow rays toward everything behind the ball.
    bool blockedByItself(const ShadingPoint& point, const Vec3& wi, double distance) const;
    // The same for every point of an emitter at once: the emitter's bounding box lies wholly
    // outside the sphere or box of `point` and behind its tangent plane, so each of its
    // points is reached only through the object. The light sample is then not drawn at all
    // (its contribution would be 0).
    bool emitterBehindItself(const ShadingPoint& point, const AreaLightSampler& light) const;
    // The MIS weight of emission found by a path whose last BSDF sample (density scatterPdf,
    // 0 after a delta lobe; from a lobe of `lobe` sr, lobeSolidAngle) left `from` and hit `hit`.
    double emitterHitWeight(const SurfaceHit& hit, const Vec3& from, double scatterPdf,
                            double lobe) const;
    // Whether the vertex at `from` with a lobe of `lobe` sr leaves emitter `light` (an index
    // of areaLights_) to its BSDF sample (integrators/emitter_strategy.h).
    bool leftToBsdfSample(int light, const Vec3& from, double lobe) const;
    // What fraction of light gets from origin along dir over `distance` (0 or 1, or between
    // where partly transparent surfaces lie in the way).
    Color shadowTransmittance(const Vec3& origin, const Vec3& dir, double distance,
                              PathContext& context) const;

    const Scene& scene_;
    const Accel& accel_;
    PathOptions options_;
    ShadingContext shading_;
    bool surfaceFrames_ = false;  // a material reads uv (materialsReadSurfaceFrames)
    bool footprints_ = false;     // a texture filter reads the footprint
    // The environment map as a light: importance sampling by its luminance (null without one).
    std::shared_ptr<const LatLongDistribution> environment_;
    Color ambient_;
    std::vector<const Light*> directLights_;
    std::vector<AreaLightSampler> areaLights_;       // every emitter (lights/area_light.h)
    std::vector<EmitterExtent> emitterExtents_;      // per emitter, for leftToBsdfSample
    std::optional<Distribution2D> areaLightChoice_;  // one row: an emitter by its power
    std::vector<int> areaLightOf_;                   // per object: its index in areaLights_, or -1
    CoincidentSurfaces layers_;                      // decal priorities and opacity
};

}  // namespace snell
