// snell bench [SCENE]: the same rays through the full pipeline and through raw Embree, timed
// alternately; the ratio is of CPU time (docs/performance.md, "Whitted against raw Embree").
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sys/resource.h>
#include <time.h>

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

// Elapsed time and the CPU time of the whole process (every thread, user and system) of
// one measured run. On a shared machine the elapsed time of a parallel run depends on what
// else runs; the CPU time of the work does much less, so the ratio is taken from it.
struct RunTime {
    double wall = 0.0, cpu = 0.0;
};

double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <typename Run>
RunTime measure(Run&& run) {
    const double cpuStart = processCpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    run();
    RunTime t;
    t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    t.cpu = processCpuSeconds() - cpuStart;
    return t;
}

RunTime best(const RunTime& a, const RunTime& b) {
    return {std::min(a.wall, b.wall), std::min(a.cpu, b.cpu)};
}

constexpr RunTime kNoRun{1e300, 1e300};

// Raw Embree over `rays`, parallel in chunks as the renderer is parallel in tiles: one query
// per ray, or the renderer's packets (a packet that straddles two chunks is cut in two).
RunTime timeRaw(const Accel& accel, const std::vector<RecordedRay>& rays, tbb::task_arena& arena,
                RawQueries queries = RawQueries::Single) {
    constexpr std::size_t kChunk = 4096;
    return measure([&] {
        arena.execute([&] {
            tbb::parallel_for(
                std::size_t{0}, (rays.size() + kChunk - 1) / kChunk, [&](std::size_t chunk) {
                    const std::size_t first = chunk * kChunk;
                    accel.traceRaw(
                        std::span(rays).subspan(first, std::min(kChunk, rays.size() - first)),
                        queries);
                });
        });
    });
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
    // Once timed by ray kind (this run also warms the caches), and once recording the rays
    // for the raw replay: apart from the measured runs, so neither the timers nor the
    // recording's memory traffic count against the pipeline.
    options.timeRayKinds = true;
    const RenderResult timed = renderWhitted(scene, accel, plan, options);
    options.timeRayKinds = false;
    options.recordRays = true;
    std::vector<RecordedRay> all = renderWhitted(scene, accel, plan, options).rays;
    options.recordRays = false;
    // The full pipeline and raw Embree over the same rays, alternately, best of `repeats`
    // each: a change in the machine's load between them falls on both. Raw twice: one
    // rtcIntersect1 / rtcOccluded1 per ray (the reference), and the very packets the pipeline
    // traced (rtcIntersect8 / rtcOccluded8 for camera rays and their shadow rays).
    RunTime pipelineTime = kNoRun, rawTime = kNoRun, rawPacketTime = kNoRun;
    RenderResult pipeline;
    for (int i = 0; i < args.repeats; ++i) {
        pipelineTime = best(
            pipelineTime, measure([&] { pipeline = renderWhitted(scene, accel, plan, options); }));
        rawTime = best(rawTime, timeRaw(accel, all, arena));
        rawPacketTime = best(rawPacketTime, timeRaw(accel, all, arena, RawQueries::AsRecorded));
    }
    std::size_t packetRays = 0;
    for (const RecordedRay& r : all) packetRays += r.packetRays > 0;
    // Each kind alone: copied out of the recording, which is freed then (the peak is two copies).
    std::vector<std::vector<RecordedRay>> byKind(kRayKinds);
    for (int k = 0; k < kRayKinds; ++k)
        byKind[static_cast<std::size_t>(k)].reserve(
            timed.counts.byKind[static_cast<std::size_t>(k)]);
    for (const RecordedRay& r : all) byKind[static_cast<std::size_t>(r.tag)].push_back(r);
    std::vector<RecordedRay>().swap(all);

    std::uint64_t totalTicks = 0;
    for (auto t : timed.ticksByKind) totalTicks += t;
    const std::uint64_t total = pipeline.counts.total();
    // Per kind, the pipeline rate charges each kind its measured share of the best run
    // (query plus shading, nested rays excluded); raw replays that kind's rays alone.
    // Mrays/s divides by elapsed time (all threads together), Mrays/cpu-s by CPU time.
    std::printf("%-12s %10s %12s %12s %12s %12s\n", "", "", "pipeline", "raw", "pipeline", "raw");
    std::printf("%-12s %10s %12s %12s %12s %12s\n", "ray kind", "rays", "Mrays/s", "Mrays/s",
                "Mrays/cpu-s", "Mrays/cpu-s");
    auto row = [](const char* name, double n, const RunTime& pipe, const RunTime& raw) {
        std::printf("%-12s %10.0f %12.2f %12.2f %12.2f %12.2f\n", name, n, n / pipe.wall * 1e-6,
                    n / raw.wall * 1e-6, n / pipe.cpu * 1e-6, n / raw.cpu * 1e-6);
    };
    for (int k = 0; k < kRayKinds; ++k) {
        const std::uint64_t n = timed.counts.byKind[static_cast<std::size_t>(k)];
        if (n == 0) continue;
        const double share =
            totalTicks
                ? static_cast<double>(timed.ticksByKind[static_cast<std::size_t>(k)]) / totalTicks
                : 0.0;
        RunTime rawKind = kNoRun;
        for (int i = 0; i < args.repeats; ++i)
            rawKind = best(rawKind, timeRaw(accel, byKind[static_cast<std::size_t>(k)], arena));
        row(kRayKindNames[k], static_cast<double>(n),
            {pipelineTime.wall * share, pipelineTime.cpu * share}, rawKind);
    }
    row("all", static_cast<double>(total), pipelineTime, rawTime);
    row("all, packets", static_cast<double>(total), pipelineTime, rawPacketTime);
    std::printf(
        "pipeline %.3f s (%.3f cpu-s), raw Embree %.3f s (%.3f cpu-s), raw Embree in the "
        "pipeline's packets %.3f s (%.3f cpu-s); %.1f%% of the rays were traced in packets\n",
        pipelineTime.wall, pipelineTime.cpu, rawTime.wall, rawTime.cpu, rawPacketTime.wall,
        rawPacketTime.cpu, 100.0 * static_cast<double>(packetRays) / std::max<double>(1.0, total));
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double peakBytes = static_cast<double>(usage.ru_maxrss) * 1024.0;
    const std::size_t primitives = accel.stats().triangles + accel.stats().spheres;
    // The recorded rays (for the raw replay) dominate the peak here; `snell render` alone
    // measures what a scene costs. Per primitive only where geometry could dominate.
    std::printf("peak memory %.1f MB, recorded rays included", peakBytes * 1e-6);
    if (primitives >= 1000) std::printf(" (%.0f bytes per primitive)", peakBytes / primitives);
    std::printf("; Embree geometry buffers %.1f MB\n", accel.stats().geometryBytes * 1e-6);
    std::printf("elapsed-time ratio: %.3f\n", rawTime.wall / pipelineTime.wall);
    // Against raw Embree issuing the same packets: what snell's own work costs beside them.
    std::printf("pipeline/raw-packets ratio: %.3f\n", rawPacketTime.cpu / pipelineTime.cpu);
    // Against one raw query per ray: the figure of the Whitted goal (docs/performance.md).
    std::printf("pipeline/raw ratio: %.3f\n", rawTime.cpu / pipelineTime.cpu);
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
