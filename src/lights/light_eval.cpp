#include "snell/lights/light_eval.h"

#include <algorithm>

namespace snell {

double attenuationFactor(const Light& light, double r) {
    switch (light.attenuation) {
        case Attenuation::InverseSquare:
            return 1.0 / (r * r);
        case Attenuation::Lecture:
            return 1.0 / (r + light.lectureK);
        case Attenuation::None:
            return 1.0;
    }
    return 1.0;
}

double spotConeFactor(const Light& light, double cosTheta) {
    const double cosOuter = std::cos(light.cutoff);
    if (cosTheta < cosOuter) return 0.0;
    if (light.falloff == SpotFalloff::Lecture) return powExponent(cosTheta, light.falloffExponent);
    // KHR_lights_punctual, "Inner and Outer Cone Angles": a squared linear ramp in cos.
    const double cosInner = std::cos(light.innerCone);
    const double scale = 1.0 / std::max(1e-3, cosInner - cosOuter);
    const double ramp = std::clamp((cosTheta - cosOuter) * scale, 0.0, 1.0);
    return ramp * ramp;
}

std::optional<LightSample> illuminate(const Light& light, const Vec3& p) {
    switch (light.type) {
        case LightType::Ambient:
            return std::nullopt;
        case LightType::Distant:
            return LightSample{-light.direction, std::numeric_limits<double>::infinity(),
                               light.intensity};
        case LightType::Point:
        case LightType::Spot: {
            const Vec3 toLight = light.position - p;
            const double r = glm::length(toLight);
            if (!(r > 0.0)) return std::nullopt;
            const Vec3 wi = toLight * (1.0 / r);  // one division, not three
            double factor = attenuationFactor(light, r);
            if (light.type == LightType::Spot)
                factor *= spotConeFactor(light, glm::dot(-wi, light.direction));
            if (factor <= 0.0) return std::nullopt;
            return LightSample{wi, r, light.intensity * factor};
        }
    }
    return std::nullopt;
}

Color ambientIntensity(const std::vector<Light>& lights) {
    Color sum(0.0);
    for (const Light& l : lights)
        if (l.type == LightType::Ambient) sum += l.intensity;
    return sum;
}

}  // namespace snell
