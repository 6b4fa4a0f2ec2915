#pragma once
// The Whitted ray tracer: the reflection model summed over lights with one shadow
// ray each, ideal mirror reflection, and Snell refraction weighted by Fresnel, up to
// a depth limit and a throughput cutoff (Whitted 1980, "An Improved Illumination
// Model for Shaded Display").
#include <array>
#include <cstdint>
#include <vector>

#include "snell/accel/accel.h"
#include "snell/accel/refine.h"
#include "snell/integrators/ray_counts.h"
#include "snell/scene/plan.h"

namespace snell {

// Per-thread state of one render: counters and, for `snell bench`, the rays traced
// and the time spent on each ray kind.
struct TraceContext {
    RayCounts counts;
    std::vector<RecordedRay>* recorded = nullptr;  // when non-null, every ray is appended
    bool timed = false;  // measure each ray kind's own time (its query and its shading)
    std::array<std::uint64_t, kRayKinds> ticksByKind{};
    std::uint64_t childTicks = 0;  // bookkeeping of the timer: ticks of nested rays
};

// A cheap monotonic tick counter for the timed bench run (TSC on x86-64).
std::uint64_t readTicks();

class WhittedIntegrator {
public:
    WhittedIntegrator(const Scene& scene, const Accel& accel, const Plan& plan);

    // Radiance arriving at `origin` from direction -dir (dir unit, pointing away).
    Color radiance(const Vec3& origin, const Vec3& dir, TraceContext& context) const;

private:
    // Starts and stops timing one ray of `kind`; its nested rays' time is excluded.
    struct KindTimer {
        TraceContext& context;
        RayKind kind;
        std::uint64_t start = 0, savedChildTicks = 0;
        KindTimer(TraceContext& c, RayKind k);
        ~KindTimer();
    };
    Color trace(const Vec3& origin, const Vec3& dir, RayKind kind, int depth, const Color& throughput,
                TraceContext& context) const;
    // Ambient plus every direct light that is not shadowed, by the scene's model.
    Color directLight(const SurfaceHit& hit, const Material& material, const Vec3& wo, const Vec3& n,
                      const Vec3& sideNormal, TraceContext& context) const;
    Color dielectric(const SurfaceHit& hit, const Material& material, const Vec3& wo, int depth,
                     const Color& throughput, TraceContext& context) const;
    bool visible(const Vec3& origin, const Vec3& dir, double distance, TraceContext& context) const;

    const Scene& scene_;
    const Accel& accel_;
    const Plan& plan_;
    Color ambient_;
    std::vector<const Light*> directLights_;
};

}  // namespace snell
