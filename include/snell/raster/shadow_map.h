#pragma once
// Shadow maps: the lecture's point that shadows are hidden surfaces seen from the
// light (Williams 1978, "Casting curved shadows on curved surfaces"). Each spot and
// distant light gets one depth map, each point light a cube map of six 90-degree
// views (spots wider than 60 degrees too). A point is lit when it is no farther from
// the light than the nearest surface stored at its texel.
//
// Bias (no acne, no visible peter-panning): the lookup point is moved off its surface
// along the geometric normal by `normalOffset` texels (the texel's footprint at that
// depth, so it scales with distance), and the depth comparison allows `depthBias`
// texels more (after Holbert, "Normal Offset Shadows", 2011). Both in texels, so the
// same numbers hold for every map size and scene scale.
#include <tbb/cache_aligned_allocator.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "snell/raster/raster_mesh.h"

namespace snell {

struct ShadowMapOptions {
    int size = 2048;  // texels along each side of a spot/distant map; cube faces use size / 2
    double normalOffset = 1.5;  // lookup offset along the normal, texels
    double depthBias = 1.0;     // depth tolerance, texels
};

// One depth image seen from the light. Depth is the linear distance along the view
// axis (metres), +infinity where nothing was drawn. Texels are stored in blocks of 4 x 4 (one
// 64-byte cache line each, the blocks row by row): a row of camera pixels walks the map along
// a line in any direction, and blocks cut the cache lines such a walk touches about in half.
struct DepthView {
    Mat4 clipFromWorld{1.0};
    Vec3 eye{0.0};              // perspective: the light position; orthographic: unused
    Vec3 axis{0.0, 0.0, -1.0};  // unit viewing direction
    bool orthographic = false;
    double texelAtUnitDepth = 0.0;  // perspective: texel footprint per metre of depth
    double texel = 0.0;             // orthographic: texel footprint, metres
    int size = 0;
    int blocksPerRow = 0;  // (size + 3) / 4
    std::vector<float, tbb::cache_aligned_allocator<float>> depth;  // texelIndex(x, y)

    std::size_t texelIndex(int x, int y) const {
        const auto bx = static_cast<std::size_t>(x >> 2), by = static_cast<std::size_t>(y >> 2);
        return (by * static_cast<std::size_t>(blocksPerRow) + bx) * 16 +
               static_cast<std::size_t>(((y & 3) << 2) | (x & 3));
    }

    double depthOf(const Vec3& p) const;
    double texelFootprint(double atDepth) const {
        return orthographic ? texel : atDepth * texelAtUnitDepth;
    }
};

// The centre and radius of a sphere around every mesh vertex.
struct BoundingSphere {
    Vec3 center{0.0};
    double radius = 0.0;
};
BoundingSphere boundingSphere(const std::vector<RasterMesh>& meshes);

// How a mesh casts shadows: not at all, with every texel its triangles cover, or, for a
// surface with coverage (cut-outs, partly transparent materials), only with the texels where
// the ShadowCoverage test says the surface is there.
enum class Caster : std::uint8_t { None, Opaque, Coverage };
// Whether mesh `mesh`'s surface blocks light at the point p of its triangle `triangle`.
using ShadowCoverage = std::function<bool(std::size_t mesh, int triangle, const Vec3& p)>;

class ShadowMap {
  public:
    // Renders the views of `light` (not ambient) over every mesh that casts shadows (`casters`,
    // one per mesh; `coverage` is asked for Caster::Coverage meshes); `bounds` is
    // boundingSphere(meshes), computed once for all lights.
    ShadowMap(const Light& light, const std::vector<RasterMesh>& meshes,
              const std::vector<Caster>& casters, const BoundingSphere& bounds,
              const ShadowMapOptions& options, const ShadowCoverage& coverage = {});

    // 1 when p (on a surface with unit geometric normal ng facing the light) is lit, else 0.
    double visibility(const Vec3& p, const Vec3& ng) const;

    const std::vector<DepthView>& views() const { return views_; }

  private:
    const DepthView& viewFor(const Vec3& p) const;
    Vec3 position_{0.0};  // of a point or spot light
    ShadowMapOptions options_;
    bool cube_ = false;
    std::vector<DepthView> views_;
};

}  // namespace snell
