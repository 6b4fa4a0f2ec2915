#pragma once
// The pinhole camera shared by the ray tracer and the rasterizer.
//
// Camera space is right-handed, +y up, looking along -z (as glTF). Pixel (0, 0) is
// the top-left pixel; pixel centres sit at half-integer film coordinates.
#include "snell/scene/scene.h"

namespace snell {

struct PinholeCamera {
    Vec3 position;         // eye, world space
    Vec3 forward;          // unit viewing direction (camera -z)
    Vec3 right;            // unit camera +x
    Vec3 up;               // unit camera +y
    double tanHalfFovY;    // tan(vertical fov / 2)
    double aspect;         // width / height
    int width, height;     // pixels
    double filmToCameraX;  // camera-plane units (at distance 1) per pixel, x
    double filmToCameraY;  // camera-plane units (at distance 1) per pixel, y (down)

    explicit PinholeCamera(const Camera& camera);

    // Unit direction through film point (x, y) in pixels, e.g. (i + 0.5, j + 0.5). Inline:
    // it runs once per camera ray, and the divisions are done once in the constructor.
    Vec3 rayDirection(double x, double y) const {
        const double cx = x * filmToCameraX - tanHalfFovY * aspect;
        const double cy = tanHalfFovY - y * filmToCameraY;
        return glm::normalize(forward + cx * right + cy * up);
    }

    // World -> camera (view) matrix and OpenGL-style camera -> clip projection.
    Mat4 viewFromWorld() const;
    Mat4 clipFromView(double zNear, double zFar) const;
};

}  // namespace snell
