#include "snell/integrators/render.h"

#include <atomic>
#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>

#include "bench_probe.h"
#include "snell/camera/camera.h"
#include "snell/core/error.h"
#include "snell/integrators/tiles.h"
#include "snell/sampling/rng.h"

namespace snell {

Vec2 pixelSamplePosition(int x, int y, int index, int count, std::uint64_t seed, int width) {
    if (count == 1) return {x + 0.5, y + 0.5};
    const std::uint64_t pixel = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(width) +
                                static_cast<std::uint64_t>(x);
    SampleStream stream(seed, pixel, static_cast<std::uint64_t>(index));
    const double jx = stream.next(), jy = stream.next();
    const int k = static_cast<int>(std::lround(std::sqrt(count)));
    if (k * k == count) return {x + (index % k + jx) / k, y + (index / k + jy) / k};
    // N-rooks: sample i in column i, row permuted per pixel (Shirley 1991).
    std::vector<int> rows(static_cast<std::size_t>(count));
    std::iota(rows.begin(), rows.end(), 0);
    SampleStream shuffle(seed ^ 0x5bd1e995ULL, pixel, 0xFFFFFFFFULL);
    for (int i = count - 1; i > 0; --i)
        std::swap(
            rows[static_cast<std::size_t>(i)],
            rows[static_cast<std::size_t>(shuffle.nextBits() % static_cast<std::uint64_t>(i + 1))]);
    return {x + (index + jx) / count, y + (rows[static_cast<std::size_t>(index)] + jy) / count};
}

RenderResult renderWhitted(const Scene& scene, const Accel& accel, const Plan& plan,
                           const RenderOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const ProjectiveCamera camera(scene.camera);
    const WhittedIntegrator integrator(scene, accel, plan);
    const int width = scene.camera.width, height = scene.camera.height;
    const int spp = scene.camera.samplesPerPixel;
    const PixelRect window = options.crop.value_or(PixelRect::whole(width, height));
    SNELL_CHECK(!window.empty() && PixelRect::whole(width, height).contains(window));
    const TileGrid tiles(window);
    const int tileCount = tiles.count();
    const bool measured = options.recordRays || options.timeRayKinds;

    RenderResult result;
    result.image = Image(window.width(), window.height());
    // One context per tile, summed in tile order afterwards: the totals do not depend on
    // which thread ran which tile.
    std::vector<TraceContext> tileContexts(static_cast<std::size_t>(tileCount));
    std::vector<std::uint64_t> tileNonFinite(static_cast<std::size_t>(tileCount), 0);
    std::vector<BenchProbe> tileProbes(measured ? static_cast<std::size_t>(tileCount) : 0);
    std::vector<std::vector<RecordedRay>> tileRays(
        options.recordRays ? static_cast<std::size_t>(tileCount) : 0);
    std::atomic<int> tilesDone{0};

    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    tiles.forEach(arena, [&](const Tile& tile) {
        if (options.cancel && options.cancel->load()) return;  // left black, counted below
        const std::size_t t = static_cast<std::size_t>(tile.index);
        TraceContext context;  // local while the tile runs: no false sharing between threads
        if (measured) {
            tileProbes[t].timed = options.timeRayKinds;
            if (options.recordRays) tileProbes[t].recorded = &tileRays[t];
            context.bench = &tileProbes[t];
        }
        // Runs of up to kPacketSize pixels of a row, one sample index at a time, are one ray
        // packet (WhittedIntegrator::radiance of a RayPacket: each pixel's value is the one
        // ray by ray would give); each pixel sums its samples in sample order.
        // The pixel's corner rays, when a texture filter reads the footprint (they are not
        // made otherwise: clearing them for every pixel showed in the profile).
        std::array<PixelCorners, kPacketSize> corners;
        std::array<Color, kPacketSize> sum, L;
        std::array<int, kPacketSize> kept;
        for (int y = tile.y0; y < tile.y1; ++y) {
            for (int x0 = tile.x0; x0 < tile.x1; x0 += kPacketSize) {
                const int n = std::min(kPacketSize, tile.x1 - x0);
                for (int i = 0; i < n; ++i) {
                    const auto k = static_cast<std::size_t>(i);
                    sum[k] = Color(0.0);
                    kept[k] = 0;
                    if (plan.footprints) corners[k] = pixelCorners(camera, x0 + i, y);
                }
                for (int s = 0; s < spp; ++s) {
                    RayPacket packet;
                    for (int i = 0; i < n; ++i) {
                        const Vec2 film =
                            pixelSamplePosition(x0 + i, y, s, spp, options.seed, width);
                        const CameraRay ray = camera.ray(film.x, film.y);
                        packet.set(i, ray.origin, ray.direction,
                                   std::numeric_limits<double>::infinity());
                    }
                    integrator.radiance(packet, context,
                                        plan.footprints ? corners.data() : nullptr, L);
                    for (int i = 0; i < n; ++i) {
                        const auto k = static_cast<std::size_t>(i);
                        // guard: NaN/Inf never reaches the film (docs/design.md)
                        if (!isFinite(L[k])) {
                            ++tileNonFinite[t];
                            continue;
                        }
                        sum[k] += L[k];
                        ++kept[k];
                    }
                }
                for (int i = 0; i < n; ++i) {
                    const auto k = static_cast<std::size_t>(i);
                    result.image.set(
                        x0 + i - window.x0, y - window.y0,
                        kept[k] > 0 ? sum[k] / static_cast<double>(kept[k]) : Color(0.0));
                }
            }
        }
        context.bench = nullptr;
        tileContexts[t] = context;
        const int done = ++tilesDone;
        if (options.progress) options.progress(static_cast<double>(done) / tileCount);
    });

    for (std::size_t t = 0; t < static_cast<std::size_t>(tileCount); ++t) {
        const TraceContext& context = tileContexts[t];
        result.counts += context.counts;
        result.nonFiniteSamples += tileNonFinite[t];
        result.selfHits += context.selfHits;
        result.totalInternalReflections += context.totalInternalReflections;
        if (!measured) continue;
        for (int k = 0; k < kRayKinds; ++k)
            result.ticksByKind[static_cast<std::size_t>(k)] +=
                tileProbes[t].ticksByKind[static_cast<std::size_t>(k)];
        if (options.recordRays)
            result.rays.insert(result.rays.end(), tileRays[t].begin(), tileRays[t].end());
    }
    result.tileCount = tileCount;
    result.tilesRendered = tilesDone.load();
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace snell
