#include "snell/core/math.h"

#include <ostream>

namespace snell {

Frame Frame::fromNormal(const Vec3& n) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z);
    const double b = n.x * n.y * a;
    return {Vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
            Vec3(b, sign + n.y * n.y * a, -n.y), n};
}

}  // namespace snell

namespace glm {
std::ostream& operator<<(std::ostream& os, const dvec3& v) {
    return os << '(' << v.x << ", " << v.y << ", " << v.z << ')';
}
std::ostream& operator<<(std::ostream& os, const dvec2& v) {
    return os << '(' << v.x << ", " << v.y << ')';
}
}  // namespace glm
