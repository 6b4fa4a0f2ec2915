#pragma once
// The one direct-lighting rule of every renderer (docs/design.md, "The shading layer"):
// for each light, sampleLi() says where light comes from and how much; the side rule
// says whether it can reach the viewer through this BSDF; evalBsdf() weighs it; the
// renderer's visibility (a shadow ray, a shadow map) says how much of it is unblocked.
//
// The side rule. A reflecting surface is lit only from the viewer's side: wi must be
// above the shading normal, and on a flat face (no vertex normals) above the face too. On
// a smooth mesh the shading normal alone decides, so a light just below a triangle's plane
// but above the smooth surface still lights it; its shadow ray then starts at Hanika's
// smooth-surface point (ShadingPoint::pSmooth) so the triangle itself does not shadow it:
// no shadow-terminator steps. A surface that transmits diffusely (rough and milk glass)
// is lit from both sides, wherever the shading frame agrees with the geometric side.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <vector>

#include "snell/lights/area_light.h"
#include "snell/lights/light.h"
#include "snell/materials/bsdf.h"
#include "snell/sampling/rng.h"

namespace snell {

// Which side of the surface a shadow ray toward the light leaves from.
enum class ShadowSide {
    Viewer,  // the side wo is on: one origin serves every such light (lifted by the terminator
             // rule)
    Far,     // through a transmitting surface
};

struct LightContribution {
    LightSample sample;
    ShadowSide side = ShadowSide::Viewer;
    Color value{0.0};  // f cos incident / pdf, before visibility
};

// One light's contribution at `point` toward wo before visibility, or nullopt when the light
// does not reach the point, the side rule excludes it or the BSDF gives it no weight.
// The side rule (above) for light arriving from wi: the side its shadow ray leaves from,
// or nullopt when it cannot reach the viewer through this BSDF. For the transmitting
// lobes evalBsdf also checks the shading frame against the geometric side.
inline std::optional<ShadowSide> shadowSide(const ShadingPoint& point, const Bsdf& bsdf,
                                            const Vec3& wi) {
    if (transmitsDiffusely(bsdf))
        return (glm::dot(wi, point.ng) > 0.0) == point.front ? ShadowSide::Viewer : ShadowSide::Far;
    if (glm::dot(wi, point.shadingNormal()) <= 0.0) return std::nullopt;
    if (!point.smooth && glm::dot(wi, point.sideNormal()) <= 0.0) return std::nullopt;
    return ShadowSide::Viewer;
}

// The contribution of one light sample (any light: delta, area, environment) before
// visibility. Always inline: it runs for every light at every shaded point, and as a call
// its optional result and the sample travel through memory (callgrind, docs/performance.md).
[[gnu::always_inline]] inline std::optional<LightContribution> lightContribution(
    const LightSample& sample, const ShadingPoint& point, const Bsdf& bsdf, const Vec3& wo) {
    const Vec3& wi = sample.wi;
    const auto side = shadowSide(point, bsdf, wi);
    if (!side) return std::nullopt;
    LightContribution c;
    c.sample = sample;
    c.side = *side;
    const Color f = evalBsdf(bsdf, point, wo, wi);
    if (!(maxComponent(f) > 0.0)) return std::nullopt;
    c.value = f * sample.incident;
    if (!sample.delta) c.value /= sample.pdf;
    return c;
}

[[gnu::always_inline]] inline std::optional<LightContribution> unshadowedLight(
    const Light& light, const ShadingPoint& point, const Bsdf& bsdf, const Vec3& wo,
    const Vec2& u = Vec2(0.5)) {
    const auto sample = sampleLi(light, point.p, u);
    if (!sample) return std::nullopt;
    return lightContribution(*sample, point, bsdf, wo);
}

// `base` plus, light by light in scene order, visibility(index, contribution) *
// contribution.value, where visibility returns the unblocked fraction (0 blocked, 1 free;
// glass may tint it) and is asked only about non-zero contributions. One order of
// summation for every renderer, so their images agree to the last bit.
template <typename Visibility>
Color directLight(const std::vector<const Light*>& lights, const ShadingPoint& point,
                  const Bsdf& bsdf, const Vec3& wo, Visibility&& visibility,
                  const Color& base = Color(0.0)) {
    Color L = base;
    if (!hasNonDeltaLobes(bsdf)) return L;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const auto c = unshadowedLight(*lights[i], point, bsdf, wo);
        if (!c) continue;
        const Color T = visibility(i, *c);
        if (maxComponent(T) <= 0.0) continue;
        L += T * c->value;
    }
    return L;
}

// directLight in two halves, for a renderer that traces the shadow rays of several points
// together (the Whitted tracer's ray packets): deferDirectLight stores each light's
// contribution, sumDirectLight adds them up with their visibilities in directLight's order, so
// the result is directLight's to the last bit. Up to N lights (deferDirectLight says false
// beyond, and the renderer calls directLight instead).
template <std::size_t N>
class DeferredDirectLight {
  public:
    static_assert(N <= 32);
    std::uint32_t present = 0;  // bit i: light i reaches the point before visibility
    std::size_t lights = 0;
    Color base{0.0};

    // Light i's contribution (present only): stored in place, never cleared beforehand.
    const LightContribution& contribution(std::size_t i) const {
        return *std::launder(reinterpret_cast<const LightContribution*>(storage_.data()) + i);
    }
    void setContribution(std::size_t i, const LightContribution& c) {
        std::construct_at(reinterpret_cast<LightContribution*>(storage_.data()) + i, c);
        present |= 1u << i;
    }

  private:
    alignas(LightContribution) std::array<std::byte, N * sizeof(LightContribution)> storage_;
};

template <std::size_t N>
bool deferDirectLight(const std::vector<const Light*>& lights, const ShadingPoint& point,
                      const Bsdf& bsdf, const Vec3& wo, const Color& base,
                      DeferredDirectLight<N>& out) {
    if (lights.size() > N) return false;
    out.present = 0;
    out.lights = lights.size();
    out.base = base;
    if (!hasNonDeltaLobes(bsdf)) return true;
    for (std::size_t i = 0; i < lights.size(); ++i)
        if (const auto c = unshadowedLight(*lights[i], point, bsdf, wo)) out.setContribution(i, *c);
    return true;
}

// The sum of directLight, asking visibility(index) about every light present.
template <std::size_t N, typename Visibility>
Color sumDirectLight(const DeferredDirectLight<N>& deferred, Visibility&& visibility) {
    Color L = deferred.base;
    for (std::size_t i = 0; i < deferred.lights; ++i) {
        if (!((deferred.present >> i) & 1u)) continue;
        const Color T = visibility(i);
        if (maxComponent(T) <= 0.0) continue;
        L += T * deferred.contribution(i).value;
    }
    return L;
}

// A rotation of the unit square that depends only on the shaded point's position (its bits),
// so that neighbouring points use decorrelated sample sets and an image does not depend on
// thread count or tile order.
inline Vec2 pointRotation(const Vec3& p, std::uint64_t salt) {
    std::uint64_t h = mix64(salt + 0x9e3779b97f4a7c15ULL);
    for (int i = 0; i < 3; ++i) h = mix64(h ^ std::bit_cast<std::uint64_t>(p[i]));
    return {static_cast<double>(h >> 11) * 0x1.0p-53,
            static_cast<double>(mix64(h) >> 11) * 0x1.0p-53};
}

// The direct light of the area lights at `point` by AreaLight::samples stratified samples
// each (rotatedHammersley, rotated by pointRotation): the mean over its samples of
// visibility(contribution) * contribution.value, light by light in order, added to `base`.
// The Whitted tracer's soft shadows: the estimate of the light's irradiance is unbiased and
// its penumbra is sampled by `samples` shadow rays.
template <typename Visibility>
Color stratifiedAreaLight(const std::vector<AreaLightSampler>& lights, const Scene& scene,
                          const ShadingContext& context, const ShadingPoint& point,
                          const Bsdf& bsdf, const Vec3& wo, Visibility&& visibility,
                          const Color& base = Color(0.0)) {
    Color L = base;
    if (!hasNonDeltaLobes(bsdf)) return L;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const int n = lights[i].light().samples;
        const Vec2 rotation = pointRotation(point.p, i);
        Color sum(0.0);
        for (int k = 0; k < n; ++k) {
            const auto sample =
                sampleLi(lights[i], scene, context, point.p, rotatedHammersley(k, n, rotation));
            if (!sample) continue;
            const auto c = lightContribution(*sample, point, bsdf, wo);
            if (!c) continue;
            const Color T = visibility(*c);
            if (maxComponent(T) <= 0.0) continue;
            sum += T * c->value;
        }
        L += sum / static_cast<double>(n);
    }
    return L;
}

}  // namespace snell
