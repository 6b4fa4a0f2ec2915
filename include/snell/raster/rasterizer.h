#pragma once
// The rasterizer: the lecture's flat, Gouraud and Phong shading by scanline and
// z-buffer, on the same Scene, camera, lights and reflection model as the ray tracer,
// so the two images align pixel for pixel (pixel (i, j) samples film point
// (i + 0.5, j + 0.5), as ProjectiveCamera::ray).
//
// Stages (one per file): tessellation (raster_mesh.h) -> vertex stage (model-view-
// projection; Gouraud lights the vertices here) -> clipping in homogeneous coordinates
// (clip.h) -> perspective divide and viewport -> back-face culling of closed objects ->
// scanline fill with the top-left rule -> z-buffer -> fragment shading, with shadow
// maps (shadow_map.h) masking each light. Shading goes through the shading layer under
// BsdfScope::Local (materials/bsdf.h, shading/direct_light.h): the code the ray tracer
// calls. What it draws differently is rendererLimitations(scene, Renderer::Raster).
//
// Parallel over bands of rows with TBB; each band draws every triangle in scene order
// into its own rows, so the image does not depend on the thread count (nor on a crop).
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "snell/image/image.h"
#include "snell/raster/raster_mesh.h"
#include "snell/raster/shadow_map.h"

namespace snell {

enum class Shading {
    Flat,     // one intensity per face, from its face normal at the face centroid
    Gouraud,  // intensities at the vertices, interpolated along edges and scanlines
    Phong,    // normals interpolated the same way, the model evaluated at every pixel
};

enum class Interpolation {
    Screen,       // linear in screen space, the lecture's formulas as written
    Perspective,  // perspective-correct: attribute/w and 1/w interpolated, then divided
};

struct RasterOptions {
    Shading shading = Shading::Phong;
    Interpolation interpolation = Interpolation::Perspective;
    TessellationOptions tessellation;
    bool shadows = true;  // shadow maps for every point, spot and distant light
    ShadowMapOptions shadowMaps;
    bool backFaceCulling = true;  // of closed objects whose inside the camera is not in
    double zNear = 0.0;           // camera near plane, metres; 0: from the scene bounds
    double zFar = 0.0;            // camera far plane, metres; 0: from the scene bounds
    int threads = 0;              // 0: all hardware threads
    bool recordCoverage = false;  // fill RasterResult::fragmentCount, objectIds, triangleIds
    // Only these pixels of the full image (image/crop.h; inside it, checked); none: all. The
    // projection, shadow maps and fill rule stay the full image's and triangles reach each
    // pixel in the same order, so the crop's pixels are bitwise those of the full render.
    std::optional<PixelRect> crop;
};

struct RasterStats {
    long long triangles = 0;  // submitted to the camera view
    long long culled = 0;     // back faces removed
    long long outside = 0;    // rejected by the frustum test
    long long clipped = 0;    // crossed a frustum plane and were clipped
    long long fragments = 0;  // covered pixels generated, before the depth test
    long long inFront = 0;    // fragments nearer than what their pixel held when drawn
    long long shaded = 0;     // fragment shader runs: one per covered pixel with the plain
                              // z-buffer (its visibility buffer), one per passing fragment
                              // with decals
    int shadowViews = 0;      // depth images rendered from lights
    // Wall-clock seconds by stage (a frame is shadowSeconds + drawSeconds):
    double tessellateSeconds = 0;  // scene to triangles (renderRaster(scene, options) only)
    double shadowSeconds = 0;      // every shadow-map view, depth only
    double vertexSeconds = 0;      // camera transform, outcodes, per-vertex attributes
    double setupSeconds = 0;       // per-triangle culling and binning into bands of rows
    double fragmentSeconds = 0;    // background, scan conversion, depth test, shading
    double drawSeconds = 0;        // the camera image: vertex + setup + fragments
    double frameSeconds() const { return shadowSeconds + drawSeconds; }
    // The same stages in CPU seconds of the whole process (every thread's work): on a shared
    // machine these vary less than the wall clock.
    double shadowCpuSeconds = 0, vertexCpuSeconds = 0, setupCpuSeconds = 0, fragmentCpuSeconds = 0;
};

struct RasterResult {
    Image image;  // the full image, or the crop
    RasterStats stats;
    // With RasterOptions::recordCoverage, per pixel of the image (row-major): fragments generated
    // there, and the object and triangle that won the depth test (-1: background).
    std::vector<std::uint32_t> fragmentCount;
    std::vector<int> objectIds, triangleIds;
};

// Tessellates the scene and renders it.
RasterResult renderRaster(const Scene& scene, const RasterOptions& options);
// Renders already tessellated meshes (tessellateScene(scene, options.tessellation)).
RasterResult renderRaster(const Scene& scene, const std::vector<RasterMesh>& meshes,
                          const RasterOptions& options);

const char* toString(Shading);
const char* toString(Interpolation);

}  // namespace snell
