#pragma once
// The radiance of rays that leave the scene: the background colour, or the environment
// map (Scene::environment, an equirectangular lat-long image). In map space direction d has
// u = 0.5 + atan2(d.x, -d.z) / (2 pi) and v = 1 - acos(d.y) / pi: the image centre is the
// -z direction, the top row +y, u grows toward +x (docs/scene-format.md, "environment").
#include "snell/scene/scene.h"
#include "snell/shading/pixel_footprint.h"

namespace snell {

// uv of a world direction (unit) on the map.
Vec2 environmentUv(const EnvironmentMap& environment, const Vec3& direction);
// The world direction (unit) of a map uv.
Vec3 environmentDirection(const EnvironmentMap& environment, const Vec2& uv);

// Radiance arriving along -direction from outside the scene; `corners` (the pixel's
// corner rays, when the filter reads a footprint) give the map's footprint.
Color escapedRadiance(const Scene& scene, const Vec3& direction, const PixelCorners& corners = {});

}  // namespace snell
