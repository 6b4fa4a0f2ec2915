#include "snell/shading/direct_light.h"

namespace snell {

std::optional<LightContribution> unshadowedLight(const Light& light, const ShadingPoint& point,
                                                 const Bsdf& bsdf, const Vec3& wo, const Vec2& u) {
    const auto sample = sampleLi(light, point.p, u);
    if (!sample) return std::nullopt;
    LightContribution c;
    c.sample = *sample;
    const Vec3& wi = sample->wi;
    if (transmitsDiffusely(bsdf)) {
        // evalBsdf checks the shading frame against the geometric side.
        c.side =
            (glm::dot(wi, point.ng) > 0.0) == point.front ? ShadowSide::Viewer : ShadowSide::Far;
    } else {
        if (glm::dot(wi, point.shadingNormal()) <= 0.0) return std::nullopt;
        if (!point.smooth && glm::dot(wi, point.sideNormal()) <= 0.0) return std::nullopt;
    }
    const Color f = evalBsdf(bsdf, point, wo, wi);
    if (!(maxComponent(f) > 0.0)) return std::nullopt;
    c.value = f * sample->incident;
    if (!sample->delta) c.value /= sample->pdf;
    return c;
}

}  // namespace snell
