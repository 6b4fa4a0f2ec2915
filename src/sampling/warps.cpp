#include "snell/sampling/warps.h"

#include <algorithm>

namespace snell {

Vec2 sampleConcentricDisk(const Vec2& u) {
    const Vec2 offset = 2.0 * u - 1.0;
    if (offset.x == 0.0 && offset.y == 0.0) return {0.0, 0.0};
    double r, theta;
    if (std::abs(offset.x) > std::abs(offset.y)) {
        r = offset.x;
        theta = (kPi / 4.0) * (offset.y / offset.x);
    } else {
        r = offset.y;
        theta = kPi / 2.0 - (kPi / 4.0) * (offset.x / offset.y);
    }
    return r * Vec2(std::cos(theta), std::sin(theta));
}

Vec3 sampleCosineHemisphere(const Vec2& u) {
    const Vec2 d = sampleConcentricDisk(u);
    const double z = std::sqrt(std::max(0.0, 1.0 - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}

Vec3 sampleUniformSphere(const Vec2& u) {
    const double z = 1.0 - 2.0 * u.x;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = 2.0 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace snell
