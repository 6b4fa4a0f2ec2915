#include "snell/shading/environment.h"

namespace snell {

Vec2 environmentUv(const EnvironmentMap& environment, const Vec3& direction) {
    const Vec3 d = glm::transpose(environment.worldFromMap) * direction;
    return {0.5 + std::atan2(d.x, -d.z) / (2.0 * kPi),
            1.0 - std::acos(std::clamp(d.y, -1.0, 1.0)) / kPi};
}

Vec3 environmentDirection(const EnvironmentMap& environment, const Vec2& uv) {
    const double phi = 2.0 * kPi * (uv.x - 0.5), theta = kPi * (1.0 - uv.y);
    const Vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta),
                 -std::sin(theta) * std::cos(phi));
    return environment.worldFromMap * d;
}

Color escapedRadiance(const Scene& scene, const Vec3& direction, const PixelCorners& corners) {
    if (!scene.environment) return scene.background;
    const EnvironmentMap& environment = *scene.environment;
    const TextureSpec& texture = scene.textures[static_cast<std::size_t>(environment.texture)];
    const Vec2 uv = environmentUv(environment, glm::normalize(direction));
    UvFootprint footprint;
    if (corners.valid && texture.needsFootprint()) {
        for (std::size_t k = 0; k < 4; ++k) {
            Vec2 c = environmentUv(environment, glm::normalize(corners.directions[k]));
            if (c.x - uv.x > 0.5) c.x -= 1.0;  // the same side of the seam as the centre
            if (uv.x - c.x > 0.5) c.x += 1.0;
            footprint.corners[k] = c;
        }
        footprint.valid = true;
    }
    return environment.intensity * lookupTexture(texture, uv, footprint);
}

}  // namespace snell
