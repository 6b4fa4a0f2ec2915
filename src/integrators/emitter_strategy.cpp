#include "snell/integrators/emitter_strategy.h"

#include <limits>

namespace snell {

double lobeSolidAngle(const Bsdf& bsdf) {
    if (const auto* rough = std::get_if<RoughDielectricBsdf>(&bsdf)) {
        const double spread = 2.0 * rough->interface.alpha;
        return kPi * spread * spread;
    }
    return std::numeric_limits<double>::infinity();
}

EmitterExtent::EmitterExtent(const AreaLightSampler& light)
    : boundsMin(light.boundsMin()),
      boundsMax(light.boundsMax()),
      centre(0.5 * (light.boundsMin() + light.boundsMax())),
      area(light.area()) {
    const Vec3 half = 0.5 * (boundsMax - boundsMin);
    radius2 = glm::dot(half, half);
}

double emitterSolidAngleBound(const EmitterExtent& emitter, const Vec3& p) {
    const Vec3 toCentre = emitter.centre - p;
    const double d2 = glm::dot(toCentre, toCentre);
    // The bounding sphere's cone: 2 pi (1 - cos theta_max), written sin^2 / (1 + cos).
    double cone = 2.0 * kPi;
    if (d2 > emitter.radius2) {
        const double sin2 = emitter.radius2 / d2;
        cone = 2.0 * kPi * sin2 / (1.0 + std::sqrt(1.0 - sin2));
    }
    // Every point of the emitter is at least as far as its box: Omega <= A / d_box^2.
    const Vec3 offBox = p - glm::clamp(p, emitter.boundsMin, emitter.boundsMax);
    const double box2 = glm::dot(offBox, offBox);
    if (!(box2 > 0.0)) return cone;
    return std::min(cone, emitter.area / box2);
}

}  // namespace snell
