// snell bench [SCENE]: the same rays through the full pipeline and through raw Embree.
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "scene_input.h"
#include "snell/integrators/render.h"

namespace snell::cli {

namespace {

struct BenchArgs {
    SceneInput scene;
    int width = 1920, height = 1080, spp = 1, threads = 0, repeats = 3;
};

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Raw Embree over `rays`, parallel in chunks as the renderer is parallel in tiles.
double timeRaw(const Accel& accel, const std::vector<RecordedRay>& rays, tbb::task_arena& arena) {
    const auto start = std::chrono::steady_clock::now();
    constexpr std::size_t kChunk = 4096;
    arena.execute([&] {
        tbb::parallel_for(
            std::size_t{0}, (rays.size() + kChunk - 1) / kChunk, [&](std::size_t chunk) {
                const std::size_t first = chunk * kChunk;
                accel.traceRaw(
                    std::span(rays).subspan(first, std::min(kChunk, rays.size() - first)));
            });
    });
    return seconds(start);
}

int runBench(const BenchArgs& args) {
    Scene scene = loadSceneOrDefault(args.scene);
    scene.camera.width = args.width;
    scene.camera.height = args.height;
    scene.camera.samplesPerPixel = args.spp;
    const Plan plan = makePlan(scene);
    const Accel accel(scene);
    tbb::task_arena arena(args.threads > 0 ? args.threads : tbb::task_arena::automatic);
    std::printf(
        "scene %s at %dx%d, %d spp, %d threads; BVH build %.3f s over %zu triangles, %zu spheres\n",
        scene.source.c_str(), args.width, args.height, args.spp, arena.max_concurrency(),
        accel.stats().buildSeconds, accel.stats().triangles, accel.stats().spheres);

    RenderOptions options;
    options.threads = args.threads;
    // The full pipeline, best of `repeats` (the first run also warms the caches).
    double pipelineSeconds = 1e300;
    RenderResult pipeline;
    for (int i = 0; i < args.repeats; ++i) {
        pipeline = renderWhitted(scene, accel, plan, options);
        pipelineSeconds = std::min(pipelineSeconds, pipeline.seconds);
    }
    // Once timed by ray kind, and once recording the rays for the raw replay (apart,
    // so the recording's memory traffic does not count against the pipeline).
    options.timeRayKinds = true;
    const RenderResult timed = renderWhitted(scene, accel, plan, options);
    options.timeRayKinds = false;
    options.recordRays = true;
    const std::vector<RecordedRay> all = renderWhitted(scene, accel, plan, options).rays;
    std::vector<std::vector<RecordedRay>> byKind(kRayKinds);
    for (const RecordedRay& r : all) byKind[static_cast<std::size_t>(r.tag)].push_back(r);
    auto bestRaw = [&](const std::vector<RecordedRay>& rays) {
        double best = 1e300;
        for (int i = 0; i < args.repeats; ++i) best = std::min(best, timeRaw(accel, rays, arena));
        return best;
    };
    const double rawSeconds = bestRaw(all);

    std::uint64_t totalTicks = 0;
    for (auto t : timed.ticksByKind) totalTicks += t;
    const std::uint64_t total = pipeline.counts.total();
    // Per kind, the pipeline rate charges each kind its measured share of the best run
    // (query plus shading, nested rays excluded); raw replays that kind's rays alone.
    std::printf("%-12s %12s %16s %16s\n", "ray kind", "rays", "pipeline Mrays/s", "raw Mrays/s");
    for (int k = 0; k < kRayKinds; ++k) {
        const std::uint64_t n = timed.counts.byKind[static_cast<std::size_t>(k)];
        if (n == 0) continue;
        const double share =
            totalTicks
                ? static_cast<double>(timed.ticksByKind[static_cast<std::size_t>(k)]) / totalTicks
                : 0.0;
        const double pipelineRate = n / (pipelineSeconds * share) * 1e-6;
        const double rawRate = n / bestRaw(byKind[static_cast<std::size_t>(k)]) * 1e-6;
        std::printf("%-12s %12llu %16.2f %16.2f\n", kRayKindNames[k],
                    static_cast<unsigned long long>(n), pipelineRate, rawRate);
    }
    std::printf("%-12s %12llu %16.2f %16.2f\n", "all", static_cast<unsigned long long>(total),
                total / pipelineSeconds * 1e-6, all.size() / rawSeconds * 1e-6);
    std::printf("pipeline %.3f s, raw Embree %.3f s\n", pipelineSeconds, rawSeconds);
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double peakBytes = static_cast<double>(usage.ru_maxrss) * 1024.0;
    const std::size_t primitives = accel.stats().triangles + accel.stats().spheres;
    // The recorded rays (for the raw replay) dominate the peak here; `snell render` alone
    // measures what a scene costs. Per primitive only where geometry could dominate.
    std::printf("peak memory %.1f MB, recorded rays included", peakBytes * 1e-6);
    if (primitives >= 1000) std::printf(" (%.0f bytes per primitive)", peakBytes / primitives);
    std::printf("; Embree geometry buffers %.1f MB\n", accel.stats().geometryBytes * 1e-6);
    std::printf("pipeline/raw ratio: %.3f\n", rawSeconds / pipelineSeconds);
    return 0;
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* sub = app.add_subcommand("bench",
                                       "Trace the same rays through the full pipeline and through "
                                       "raw Embree; print Mrays/s by ray kind");
    addSceneArgument(sub, args->scene);
    addSizeOptions(sub, args->width, args->height, "Image", true);
    sub->add_option("--spp", args->spp, "Samples per pixel")
        ->capture_default_str()
        ->check(CLI::Range(1, 1 << 16));
    addThreadsOption(sub, args->threads);
    sub->add_option("--repeats", args->repeats, "Runs of each measurement; the best is reported")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    return [args] { return runBench(*args); };
}

}  // namespace snell::cli
