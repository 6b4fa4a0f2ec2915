#include "snell/lights/light.h"

#include <algorithm>
#include <limits>

namespace snell {

const char* toString(LightType t) {
    switch (t) {
        case LightType::Ambient:
            return "ambient";
        case LightType::Point:
            return "point";
        case LightType::Spot:
            return "spot";
        case LightType::Distant:
            return "distant";
    }
    return "?";
}

const char* toString(Attenuation a) {
    switch (a) {
        case Attenuation::InverseSquare:
            return "inverse_square";
        case Attenuation::Lecture:
            return "lecture";
        case Attenuation::None:
            return "none";
    }
    return "?";
}

double spotConeFactor(const SpotLight& light, double cosTheta) {
    const double cosOuter = std::cos(light.cutoff);
    if (cosTheta < cosOuter) return 0.0;
    if (light.falloff == SpotFalloff::Lecture) return powExponent(cosTheta, light.falloffExponent);
    // KHR_lights_punctual, "Inner and Outer Cone Angles": a squared linear ramp in cos.
    const double cosInner = std::cos(light.innerCone);
    const double scale = 1.0 / std::max(1e-3, cosInner - cosOuter);
    const double ramp = std::clamp((cosTheta - cosOuter) * scale, 0.0, 1.0);
    return ramp * ramp;
}

Color ambientIntensity(const std::vector<Light>& lights) {
    Color sum(0.0);
    for (const Light& l : lights)
        if (const auto* a = l.as<AmbientLight>()) sum += a->intensity;
    return sum;
}

std::vector<const Light*> directLights(const std::vector<Light>& lights) {
    std::vector<const Light*> out;
    for (const Light& l : lights)
        if (l.type() != LightType::Ambient) out.push_back(&l);
    return out;
}

}  // namespace snell
