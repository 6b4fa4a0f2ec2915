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

double attenuationFactor(const PointLight& light, double r) {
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

namespace {

// A point or spot light seen from p; `cone(wi)` is the spot factor (1 for a point light).
template <typename Cone>
std::optional<LightSample> fromPosition(const PointLight& light, const Vec3& p, Cone&& cone) {
    const Vec3 toLight = light.position - p;
    const double r = glm::length(toLight);
    if (!(r > 0.0)) return std::nullopt;
    LightSample s;
    s.wi = toLight * (1.0 / r);  // one division, not three
    s.distance = r;
    const double factor = attenuationFactor(light, r) * cone(s.wi);
    if (factor <= 0.0) return std::nullopt;
    s.incident = light.radiantIntensity * factor;
    return s;
}

}  // namespace

std::optional<LightSample> sampleLi(const Light& light, const Vec3& p, const Vec2& /*u*/) {
    switch (light.type()) {
        case LightType::Ambient:
            return std::nullopt;
        case LightType::Point:
            return fromPosition(*light.as<PointLight>(), p, [](const Vec3&) { return 1.0; });
        case LightType::Spot: {
            const SpotLight& spot = *light.as<SpotLight>();
            return fromPosition(spot, p, [&](const Vec3& wi) {
                return spotConeFactor(spot, glm::dot(-wi, spot.direction));
            });
        }
        case LightType::Distant: {
            const DistantLight& d = *light.as<DistantLight>();
            LightSample s;
            s.wi = -d.direction;
            s.distance = std::numeric_limits<double>::infinity();
            s.incident = d.irradiance;
            return s;
        }
    }
    return std::nullopt;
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
