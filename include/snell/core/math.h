#pragma once
// Core math types and constants.
//
// Conventions (DESIGN.md): right-handed, +y up, camera looks along -z in camera
// space. Units are metres; angles are degrees in scene files and radians in code.
// Colours are linear Rec.709 RGB. Shading math runs in double; Embree (float32)
// is confined to accel/.
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <iosfwd>
#include <numbers>

namespace snell {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;
using Vec4 = glm::dvec4;
using Mat3 = glm::dmat3;
using Mat4 = glm::dmat4;
using Color = glm::dvec3;  // linear Rec.709 RGB

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInvPi = std::numbers::inv_pi;

constexpr double radians(double degrees) {
    return degrees * (kPi / 180.0);
}
constexpr double degrees(double radians) {
    return radians * (180.0 / kPi);
}

inline double luminance(const Color& c) {
    return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}
inline double maxComponent(const Color& c) {
    return std::max(c.r, std::max(c.g, c.b));
}
inline bool isFinite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// x^n for x in [0, 1] (cosines). Phong and spot exponents are usually whole numbers;
// for those up to 1024 repeated squaring is several times faster than std::pow. Each
// squaring doubles the relative error of the power so far, so the result is within
// about (n + 2 log2 n) ulps: 4.5e-14 relative at n = 200, against std::pow's 1 ulp.
inline double powExponent(double x, double n) {
    if (n >= 0.0 && n <= 1024.0 && n == std::floor(n)) {
        auto k = static_cast<unsigned>(n);
        double result = 1.0, base = x;
        while (k) {
            if (k & 1u) result *= base;
            base *= base;
            k >>= 1u;
        }
        return result;
    }
    return std::pow(x, n);
}

// Reflect wo (pointing away from the surface) about n: the mirror direction, also away.
inline Vec3 reflect(const Vec3& wo, const Vec3& n) {
    return 2.0 * glm::dot(wo, n) * n - wo;
}

// An orthonormal basis around a unit normal (Duff et al. 2017, "Building an
// Orthonormal Basis, Revisited"): continuous except at n.z = -1 exactly.
struct Frame {
    Vec3 s, t, n;

    static Frame fromNormal(const Vec3& n);
    Vec3 toLocal(const Vec3& v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }
    Vec3 toWorld(const Vec3& v) const { return s * v.x + t * v.y + n * v.z; }
};

}  // namespace snell

// Printing for logs and failing tests; declared in glm's namespace so that
// argument-dependent lookup finds it from anywhere (gtest, std::format-free code).
namespace glm {
std::ostream& operator<<(std::ostream& os, const dvec3& v);
std::ostream& operator<<(std::ostream& os, const dvec2& v);
}  // namespace glm
