#pragma once
// Rendering an image with the Whitted tracer: parallel over 16x16-pixel tiles with
// TBB. Every pixel is a pure function of the scene, its coordinates and the seed, so
// the image does not depend on the thread count or on the order tiles finish.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "snell/image/image.h"
#include "snell/integrators/whitted.h"

namespace snell {

struct RenderOptions {
    int threads = 0;            // 0: all hardware threads
    std::uint64_t seed = 0;     // keys the pixel jitter
    bool recordRays = false;    // keep every ray for `snell bench`
    bool timeRayKinds = false;  // measure time by ray kind (`snell bench`)
    // Called from worker threads as tiles finish, with the fraction done in [0, 1].
    std::function<void(double)> progress;
    // Checked before each tile: once set, tiles not yet started are skipped and stay black
    // (RenderResult::tilesRendered says how many were drawn). The tiles in flight finish.
    const std::atomic<bool>* cancel = nullptr;
    // Only these pixels of the full image (image/crop.h; inside it, checked); none: all.
    // RenderResult::image is then the crop's size, its pixels bitwise those of the full render.
    std::optional<PixelRect> crop;
};

struct RenderResult {
    Image image;  // the full image, or the crop
    RayCounts counts;
    double seconds = 0.0;
    std::uint64_t nonFiniteSamples = 0;  // NaN/Inf samples dropped before the film
    std::uint64_t selfHits = 0;  // secondary rays that found the surface they left (speckles)
    std::uint64_t totalInternalReflections = 0;
    std::vector<RecordedRay> rays;  // when RenderOptions::recordRays, in tile order
    std::array<std::uint64_t, kRayKinds> ticksByKind{};  // when RenderOptions::timeRayKinds
    int tilesRendered = 0;  // of tileCount; fewer when RenderOptions::cancel stopped the render
    int tileCount = 0;      // 16x16-pixel tiles (integrators/tiles.h), cut to the crop
    bool complete() const { return tilesRendered == tileCount; }
};

RenderResult renderWhitted(const Scene& scene, const Accel& accel, const Plan& plan,
                           const RenderOptions& options);

// Film position of sample `index` of `count` inside pixel (x, y): the pixel centre for
// one sample, jittered strata otherwise (a k x k grid when count = k^2, else N-rooks).
Vec2 pixelSamplePosition(int x, int y, int index, int count, std::uint64_t seed, int width);

}  // namespace snell
