#include "snell/camera/camera.h"

namespace snell {

PinholeCamera::PinholeCamera(const Camera& camera)
    : position(camera.position),
      forward(glm::normalize(camera.target - camera.position)),
      right(glm::normalize(glm::cross(forward, camera.up))),
      up(glm::cross(right, forward)),
      tanHalfFovY(std::tan(0.5 * camera.verticalFov)),
      aspect(static_cast<double>(camera.width) / camera.height),
      width(camera.width),
      height(camera.height),
      filmToCameraX(2.0 * tanHalfFovY * aspect / camera.width),
      filmToCameraY(2.0 * tanHalfFovY / camera.height) {}

Mat4 PinholeCamera::viewFromWorld() const {
    Mat4 m(1.0);
    for (int i = 0; i < 3; ++i) {
        m[i][0] = right[i];
        m[i][1] = up[i];
        m[i][2] = -forward[i];
    }
    m[3] =
        Vec4(-glm::dot(right, position), -glm::dot(up, position), glm::dot(forward, position), 1.0);
    return m;
}

Mat4 PinholeCamera::clipFromView(double zNear, double zFar) const {
    Mat4 m(0.0);
    m[0][0] = 1.0 / (tanHalfFovY * aspect);
    m[1][1] = 1.0 / tanHalfFovY;
    m[2][2] = -(zFar + zNear) / (zFar - zNear);
    m[2][3] = -1.0;
    m[3][2] = -2.0 * zFar * zNear / (zFar - zNear);
    return m;
}

}  // namespace snell
