#include "snell/materials/microfacet.h"

#include <algorithm>
#include <limits>

namespace snell {

namespace {
double clampAlpha(double alpha) {
    return std::max(alpha, kMinAlpha);
}
Vec3 upperSide(const Vec3& w) {
    return w.z < 0.0 ? Vec3(w.x, w.y, -w.z) : w;
}
}  // namespace

double roughnessToAlpha(double roughness) {
    const double r = std::clamp(roughness, 0.0, 1.0);
    return r * r;
}

double ggxD(const Vec3& m, double alpha) {
    if (!(m.z > 0.0)) return 0.0;
    const double a = clampAlpha(alpha);
    const double a2 = a * a;
    const double s = (m.x * m.x + m.y * m.y) / a2 + m.z * m.z;
    return 1.0 / (kPi * a2 * s * s);
}

double ggxLambda(const Vec3& w, double alpha) {
    const double z2 = w.z * w.z;
    if (z2 == 0.0) return std::numeric_limits<double>::infinity();
    const double a = clampAlpha(alpha);
    const double t = a * a * (w.x * w.x + w.y * w.y) / z2;  // alpha^2 tan^2(theta)
    if (!std::isfinite(t)) return std::numeric_limits<double>::infinity();
    // (sqrt(1 + t) - 1) / 2 without the cancellation at small t.
    return t / (2.0 * (std::sqrt(1.0 + t) + 1.0));
}

double ggxG1(const Vec3& w, double alpha) {
    if (w.z == 0.0) return 0.0;
    return 1.0 / (1.0 + ggxLambda(w, alpha));
}

double ggxG2(const Vec3& wo, const Vec3& wi, double alpha) {
    if (wo.z == 0.0 || wi.z == 0.0) return 0.0;
    return 1.0 / (1.0 + ggxLambda(wo, alpha) + ggxLambda(wi, alpha));
}

Vec3 sampleGgxVisibleNormal(const Vec3& w, double alpha, const Vec2& u) {
    const double a = clampAlpha(alpha);
    const Vec3 wUp = upperSide(w);
    // Stretch the view direction to the configuration where alpha = 1: there the
    // visible normals are the projected-area-weighted hemisphere (Heitz 2018, sec. 2).
    const Vec3 vh = glm::normalize(Vec3(a * wUp.x, a * wUp.y, wUp.z));
    // Orthonormal basis around vh (the listing's T1, T2); T1 = x when vh is the pole.
    const double lensq = vh.x * vh.x + vh.y * vh.y;
    const Vec3 t1 = lensq > 0.0 ? Vec3(-vh.y, vh.x, 0.0) / std::sqrt(lensq) : Vec3(1.0, 0.0, 0.0);
    const Vec3 t2 = glm::cross(vh, t1);
    // A uniform point on the disk, then squashed onto the visible half of it.
    const double r = std::sqrt(u.x);
    const double phi = 2.0 * kPi * u.y;
    const double p1 = r * std::cos(phi);
    double p2 = r * std::sin(phi);
    const double s = 0.5 * (1.0 + vh.z);
    p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * p2;
    // Reproject onto the hemisphere and unstretch.
    const Vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(Vec3(a * nh.x, a * nh.y, std::max(0.0, nh.z)));
}

double ggxVisibleNormalPdf(const Vec3& w, const Vec3& m, double alpha) {
    const Vec3 wUp = upperSide(w);
    if (wUp.z == 0.0) return 0.0;
    const double cosWM = glm::dot(wUp, m);
    if (!(cosWM > 0.0)) return 0.0;
    return ggxG1(wUp, alpha) * cosWM * ggxD(m, alpha) / wUp.z;
}

}  // namespace snell
