// snell render [SCENE] [-o OUT] [--width W] [--height H] [--spp N] [--threads N] [--seed S]
//              [--mode whitted|raster] [--shading flat|gouraud|phong] [--interp screen|perspective]
//              ...
//              [--mode mc] [--time-limit S] [--target-error E] [--adaptive] [--sample-range A:B]
//              [--sampler sobol|independent] [--log FILE.csv] [--reference REF.exr]
//              [--crop X0:X1,Y0:Y1]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.h"
#include "interrupt.h"
#include "memory_check.h"
#include "progress.h"
#include "scene_input.h"
#include "snell/core/error.h"
#include "snell/core/file_names.h"
#include "snell/core/limits.h"
#include "snell/integrators/progressive.h"
#include "snell/integrators/render.h"
#include "snell/integrators/render_parts.h"
#include "snell/raster/rasterizer.h"

namespace snell::cli {

namespace {

struct RenderArgs {
    SceneInput scene;
    std::string output = "snell.png";
    int width = 0, height = 0, spp = 0, threads = 0;
    std::uint64_t seed = 0;
    std::string mode = "whitted";
    bool modeGiven = false;
    RasterOptions raster;
    std::vector<std::string> rasterOptionsGiven;  // of addRasterOptions, on the command line
    // Monte Carlo options: stopping rules, adaptive sampling, sample ranges, error log
    // (integrators/progressive.h, docs/progressive.md).
    double timeLimit = 0.0, targetError = 0.0;
    bool adaptive = false;
    std::string sampleRange, log, reference;
    std::string emitterSampling;  // --emitter-sampling: empty is mis
    std::string sampler;          // --sampler: empty keeps the scene's (camera "sampler")
    std::string textureFilter;    // --texture-filter: empty keeps each texture's own
    DisplayTransform display;     // --exposure, --tonemap: PNG only
    bool listCameras = false;     // --list-cameras: print the scene's cameras, render nothing
    std::string memoryLimit;      // --memory-limit: empty for the available memory
    std::string crop;             // --crop X0:X1,Y0:Y1: empty for the whole image

    bool timings = false;  // --timings: one line of where the time went
};

// Seconds since `start` on the steady clock.
double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// --timings: where a render's time went, one line on stderr (docs/scale-out.md measures the
// parts of a farm render with it; the process start-up before main is not in it).
void printTimings(const RenderArgs& args, double sceneLoad, double bvh, double render,
                  double write) {
    if (!args.timings) return;
    std::fprintf(stderr,
                 "timings: scene load %.3f s, BVH %.3f s, render %.3f s, write %.3f s, total %.3f "
                 "s\n",
                 sceneLoad, bvh, render, write, sceneLoad + bvh + render + write);
}

// The render's crop (image/crop.h), checked against the image size; none without --crop.
std::optional<PixelRect> cropOf(const RenderArgs& args, const Scene& scene) {
    if (args.crop.empty()) return std::nullopt;
    const PixelRect crop = parseCrop(args.crop);
    checkCropInside(crop, scene.camera.width, scene.camera.height);
    return crop;
}

// The size the summary line names: "64x48", or "32x16 crop 0:32,0:16 of 64x48".
std::string sizeText(const Scene& scene, const std::optional<PixelRect>& crop) {
    const std::string full =
        std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height);
    if (!crop) return full;
    return std::to_string(crop->width()) + "x" + std::to_string(crop->height()) + " crop " +
           toString(*crop) + " of " + full;
}

// Where a crop's EXR says it lies (its data and display windows); PNG output ignores it.
void recordCrop(const std::optional<PixelRect>& crop, const Scene& scene, ImageMetadata& metadata) {
    if (crop) metadata.crop = CropWindow{*crop, scene.camera.width, scene.camera.height};
}

// The scene hash (kMetaSceneHash) that snell merge compares between parts: the scene file's
// bytes, the renderer's `settings` (every option that changes its pixels; not --crop,
// --sample-range, --threads or the output) and the scene options of the command line.
std::string sceneHash(const RenderArgs& args, const std::string& settings) {
    std::ostringstream key;
    if (!args.scene.path.empty()) key << std::ifstream(args.scene.path, std::ios::binary).rdbuf();
    key << settings << "|camera " << args.scene.camera << "|background " << args.scene.background
        << (args.textureFilter.empty() ? "" : "|filter " + args.textureFilter);
    return hashHex(args.scene.path.empty() ? key.str() + "<default>" : key.str());
}

// The memory check before the renderer allocates (scene/memory_estimate.h).
void checkMemoryFor(const RenderArgs& args, const Scene& scene, Renderer renderer,
                    const std::optional<PixelRect>& crop) {
    RenderShape shape;
    shape.renderer = renderer;
    if (crop) shape.pixels = crop->pixelCount();
    shape.exrOutput = lowercaseExtension(args.output) == ".exr";
    shape.reference = !args.reference.empty();
    shape.tessellation = args.raster.tessellation;
    shape.shadowMapSize = args.raster.shadowMaps.size;
    shape.shadows = args.raster.shadows;
    checkRenderMemory(scene, shape, args.memoryLimit);
}

// What the chosen renderer draws differently (the plan's rendererLimitations), said once
// before it runs, never silently.
void printLimitations(const Scene& scene, Renderer renderer) {
    for (const std::string& note : rendererLimitations(scene, renderer))
        std::fprintf(stderr, "snell: %s: %s\n", toString(renderer), note.c_str());
}

int runMonteCarloRender(const RenderArgs& args, const Scene& scene,
                        const std::optional<PixelRect>& crop, double sceneLoadSeconds) {
    printLimitations(scene, Renderer::MonteCarlo);
    checkMemoryFor(args, scene, Renderer::MonteCarlo, crop);
    if (crop && args.adaptive)
        throw UserError(
            "--adaptive cannot be combined with --crop: a crop would spend its samples by its own "
            "variance, not as the full render does, and adaptive renders do not merge");
    ProgressiveOptions options;
    options.crop = crop;
    options.threads = args.threads;
    options.seed = args.seed;
    options.timeLimit = args.timeLimit;
    options.targetError = args.targetError;
    options.adaptive = args.adaptive;
    options.sampler = args.sampler.empty()      ? scene.camera.sampler
                      : args.sampler == "sobol" ? SamplerType::Sobol
                                                : SamplerType::Independent;
    if (args.emitterSampling == "mis-all") options.path.emitters = EmitterSampling::MisEveryVertex;
    if (args.emitterSampling == "light") options.path.emitters = EmitterSampling::LightsOnly;
    if (args.emitterSampling == "bsdf") options.path.emitters = EmitterSampling::BsdfOnly;
    const bool openEnded = args.timeLimit > 0.0 || args.targetError > 0.0;
    options.maxSpp = args.spp > 0 ? static_cast<std::uint64_t>(args.spp)
                     : openEnded  ? (std::uint64_t{1} << 32)
                                  : monteCarloSpp(scene.camera.samplesPerPixel);
    if (!args.sampleRange.empty()) {
        const SampleRange range = parseSampleRange(args.sampleRange);
        if (args.spp > 0 && static_cast<std::uint64_t>(args.spp) != range.end - range.begin)
            throw UserError("give either --spp or --sample-range, not both");
        if (args.adaptive)
            throw UserError(
                "--adaptive cannot be combined with --sample-range: adaptive renders do not merge");
        options.sampleBegin = range.begin;
        options.maxSpp = range.end - range.begin;
    }
    Image reference;
    if (!args.reference.empty()) {
        reference = readImage(args.reference);
        compareToReference(Image(scene.camera.width, scene.camera.height),
                           reference);  // size check up front: the full image's
        if (crop) reference = cropImage(reference, *crop);
        options.reference = &reference;
    }
    std::ofstream log;
    if (!args.log.empty()) {
        log.open(args.log);
        if (!log) throw UserError(SourceLocation{args.log, "", 0, 0}, "cannot write the log file");
        log << passLogHeader(options.reference != nullptr) << "\n" << std::flush;
    }
    std::ostringstream settings;  // every setting that changes the samples
    settings << "|mc1|" << scene.camera.width << "x" << scene.camera.height << "|seed " << args.seed
             << "|depth " << options.path.maxDepth << "|rr " << options.path.rouletteDepth
             << (args.emitterSampling.empty() ? "" : "|emitters " + args.emitterSampling)
             << "|sampler " << toString(options.sampler);

    const InterruptScope interrupt;
    const Accel accel(scene);
    options.cancel = interrupt.flag();
    const ProgressiveResult result =
        renderProgressive(scene, accel, options, [&](const PassReport& r) {
            if (std::isnan(r.estimate.rmse))  // one sample a pixel: no variance yet
                std::fprintf(stderr, "pass %3d: %9.3f s, %9.2f spp, est. RMSE %s", r.pass,
                             r.seconds, r.spp,
                             relativeErrorText(r.estimate.relativeRmse, 0).c_str());
            else
                std::fprintf(stderr, "pass %3d: %9.3f s, %9.2f spp, est. RMSE %.4g, rel. %s",
                             r.pass, r.seconds, r.spp, r.estimate.rmse,
                             relativeErrorText(r.estimate.relativeRmse, 3).c_str());
            if (r.truth)
                std::fprintf(stderr, " | true RMSE %.4g, relMSE %.4g, MAE %.4g", r.truth->rmse,
                             r.truth->relativeMse, r.truth->mae);
            std::fprintf(stderr, "\n");
            if (log.is_open()) log << passLogRow(r) << "\n" << std::flush;
        });

    const PassReport& last = result.passes.back();
    ImageMetadata metadata;
    metadata.attributes = {
        {"snell:integrator", "mc"},
        {"snell:scene", scene.source},
        {kMetaSceneHash, sceneHash(args, settings.str())},
        {"snell:seed", std::to_string(args.seed)},
        {"snell:sampler", toString(options.sampler)},
        {kMetaSpp, std::to_string(last.spp)},
        {kMetaEstimatedRelRmse, std::to_string(last.estimate.relativeRmse)},
        {kMetaSampleRange, args.adaptive
                               ? std::string("adaptive")
                               : toString(SampleRange{result.sampleBegin, result.sampleEnd})},
        {"snell:stop", toString(result.stopReason)}};
    if (result.stopReason == StopReason::Cancelled)
        noteInterruption(interrupt,
                         "stopped after pass " + std::to_string(last.pass) + " at " +
                             std::to_string(last.spp) + " spp",
                         metadata);
    const bool exr = lowercaseExtension(args.output) == ".exr";
    recordCrop(crop, scene, metadata);
    const auto writeStart = std::chrono::steady_clock::now();
    if (exr) {
        recordDisplayTransform(args.display, false, metadata);
        writeFilm(args.output, result.film, metadata);  // with the statistics channels, mergeable
    } else {
        if (!args.sampleRange.empty())
            throw UserError("--sample-range needs an .exr output (snell merge reads it)");
        writeRender(args.output, result.film.image(), args.display, metadata);
    }
    printTimings(args, sceneLoadSeconds, accel.stats().buildSeconds, result.seconds,
                 secondsSince(writeStart));
    const RayCounts& c = result.counts;
    std::fprintf(
        stderr,
        "wrote %s (%s, mc, samples %s, stopped by %s): rays %llu (primary %llu, shadow %llu, "
        "reflection "
        "%llu, refraction %llu), BVH %.3f s%s%s\n",
        args.output.c_str(), sizeText(scene, crop).c_str(),
        args.adaptive ? "adaptive"
                      : toString(SampleRange{result.sampleBegin, result.sampleEnd}).c_str(),
        toString(result.stopReason), static_cast<unsigned long long>(c.total()),
        static_cast<unsigned long long>(c.byKind[0]), static_cast<unsigned long long>(c.byKind[1]),
        static_cast<unsigned long long>(c.byKind[2]), static_cast<unsigned long long>(c.byKind[3]),
        accel.stats().buildSeconds,
        result.nonFiniteSamples
            ? (", " + std::to_string(result.nonFiniteSamples) + " NaN/Inf samples dropped").c_str()
            : "",
        result.lostSamples
            ? (", " + std::to_string(result.lostSamples) + " BSDF samples lost").c_str()
            : "");
    std::printf("summary: %.2f spp, %.3f s, estimated relative RMSE %s\n", last.spp, result.seconds,
                relativeErrorText(last.estimate.relativeRmse, 4).c_str());
    return interrupt.exitStatus();
}

// The rasterizer's settings for the scene hash: every option that changes its pixels.
std::string rasterSettings(const RasterOptions& o, const Scene& scene) {
    std::ostringstream settings;
    settings << std::setprecision(17) << "|raster1|" << scene.camera.width << "x"
             << scene.camera.height << "|" << toString(o.shading) << "|"
             << toString(o.interpolation) << "|sphere " << o.tessellation.sphereRings << "x"
             << o.tessellation.sphereSegments << "|normals "
             << static_cast<int>(o.tessellation.normals) << "|crease " << o.tessellation.creaseAngle
             << "|shadows " << o.shadows << "|map " << o.shadowMaps.size << " "
             << o.shadowMaps.normalOffset << " " << o.shadowMaps.depthBias << "|cull "
             << o.backFaceCulling << "|near " << o.zNear << "|far " << o.zFar;
    return settings.str();
}

int runRasterRender(const RenderArgs& args, Scene& scene, const std::optional<PixelRect>& crop,
                    double sceneLoadSeconds) {
    RasterOptions options = args.raster;
    options.threads = args.threads;
    printLimitations(scene, Renderer::Raster);
    checkMemoryFor(args, scene, Renderer::Raster, crop);
    options.crop = crop;
    const InterruptScope interrupt;  // a frame is short: a signal lets it finish, then exits
    const RasterResult result = renderRaster(scene, options);
    ImageMetadata metadata;
    metadata.attributes = {{"snell:integrator", "raster"},
                           {"snell:scene", scene.source},
                           {kMetaSceneHash, sceneHash(args, rasterSettings(options, scene))}};
    recordCrop(crop, scene, metadata);
    if (interrupt.interrupted())
        noteInterruption(interrupt, "arrived during the frame, which was finished", metadata);
    const auto writeStart = std::chrono::steady_clock::now();
    writeRender(args.output, result.image, args.display, metadata);
    const RasterStats& s = result.stats;
    printTimings(args, sceneLoadSeconds, 0.0, s.tessellateSeconds + s.frameSeconds(),
                 secondsSince(writeStart));
    std::fprintf(stderr,
                 "wrote %s (%s, raster, %s shading, %s interpolation): %.3f s (tessellation "
                 "%.3f s, %d shadow views %.3f s, draw %.3f s), %lld triangles (%lld culled, "
                 "%lld clipped, %lld outside), %lld fragments\n",
                 args.output.c_str(), sizeText(scene, crop).c_str(), toString(options.shading),
                 toString(options.interpolation), s.tessellateSeconds + s.frameSeconds(),
                 s.tessellateSeconds, s.shadowViews, s.shadowSeconds, s.drawSeconds, s.triangles,
                 s.culled, s.clipped, s.outside, s.fragments);
    // The one-line summary on stdout, as the whitted and mc renders print theirs.
    std::printf("summary: raster, %s shading, %.3f s, %lld fragments\n", toString(options.shading),
                s.tessellateSeconds + s.frameSeconds(), s.fragments);
    return interrupt.exitStatus();
}

int runRender(const RenderArgs& args) {
    const auto loadStart = std::chrono::steady_clock::now();
    Scene scene = loadSceneOrDefault(args.scene);
    const double sceneLoadSeconds = secondsSince(loadStart);
    if (args.listCameras) {
        printCameras(std::cout, scene);
        return 0;
    }
    if (args.width > 0) scene.camera.width = args.width;
    if (args.height > 0) scene.camera.height = args.height;
    if (args.spp > 0) scene.camera.samplesPerPixel = args.spp;
    applyTextureFilter(scene, args.textureFilter);
    checkWritableImagePath(args.output);  // fail before rendering, not after
    const std::optional<PixelRect> crop = cropOf(args, scene);
    if (args.mode == "raster")
        return runRasterRender(args, scene, crop, sceneLoadSeconds);  // no plan stages, no BVH

    const Plan plan = makePlan(scene);
    const bool monteCarlo = args.mode == "mc" || (!args.modeGiven && plan.monteCarlo);
    if (!args.rasterOptionsGiven.empty()) {
        std::string names;
        for (const std::string& name : args.rasterOptionsGiven)
            names += (names.empty() ? "" : ", ") + name;
        throw UserError(names + (args.rasterOptionsGiven.size() == 1 ? " applies" : " apply") +
                        " only to the rasterizer (--mode raster); the " +
                        (monteCarlo ? "Monte Carlo" : "Whitted") +
                        " renderer traces the scene's own geometry, normals and shadow rays");
    }
    if (monteCarlo) return runMonteCarloRender(args, scene, crop, sceneLoadSeconds);
    printLimitations(scene, Renderer::Whitted);
    if (args.timeLimit > 0.0 || args.targetError > 0.0 || args.adaptive ||
        !args.sampleRange.empty() || !args.log.empty() || !args.reference.empty() ||
        !args.emitterSampling.empty() || !args.sampler.empty())
        throw UserError(
            "--time-limit, --target-error, --adaptive, --sample-range, --log, --reference, "
            "--emitter-sampling and --sampler need the "
            "Monte Carlo renderer (--mode mc, chosen by itself for rough or milk glass)");
    checkMemoryFor(args, scene, Renderer::Whitted, crop);
    const InterruptScope interrupt;
    const Accel accel(scene);
    ProgressBar bar("rendering");
    RenderOptions options;
    options.crop = crop;
    options.threads = args.threads;
    options.seed = args.seed;
    options.progress = [&bar](double f) { bar.update(f); };
    options.cancel = interrupt.flag();
    const RenderResult result = renderWhitted(scene, accel, plan, options);
    bar.finish();
    std::ostringstream settings;  // every setting that changes the pixels
    settings << "|whitted1|" << scene.camera.width << "x" << scene.camera.height << "|spp "
             << scene.camera.samplesPerPixel << "|seed " << args.seed;
    ImageMetadata metadata;
    metadata.attributes = {{"snell:integrator", "whitted"},
                           {"snell:scene", scene.source},
                           {kMetaSceneHash, sceneHash(args, settings.str())}};
    recordCrop(crop, scene, metadata);
    if (interrupt.interrupted()) {
        if (result.tilesRendered == 0) {
            std::fprintf(stderr, "snell: %s before the first tile: nothing written\n",
                         interrupt.signalName().c_str());
            return interrupt.exitStatus();
        }
        noteInterruption(interrupt,
                         result.complete()
                             ? std::string("arrived after the last tile: the image is complete")
                             : std::to_string(result.tilesRendered) + " of " +
                                   std::to_string(result.tileCount) +
                                   " 16x16 tiles rendered, the others are black",
                         metadata);
        if (!result.complete())  // snell merge refuses it
            metadata.attributes.emplace_back(kMetaIncomplete,
                                             std::to_string(result.tilesRendered) + " of " +
                                                 std::to_string(result.tileCount) + " tiles");
    }
    const auto writeStart = std::chrono::steady_clock::now();
    writeRender(args.output, result.image, args.display, metadata);
    printTimings(args, sceneLoadSeconds, accel.stats().buildSeconds, result.seconds,
                 secondsSince(writeStart));

    const RayCounts& c = result.counts;
    std::fprintf(
        stderr,
        "wrote %s (%s, %d spp): %.3f s (BVH %.3f s), rays %llu (primary %llu, shadow %llu, "
        "reflection %llu, refraction %llu), %.2f Mrays/s, %llu total internal reflections, "
        "%llu self-hits%s\n",
        args.output.c_str(), sizeText(scene, crop).c_str(), scene.camera.samplesPerPixel,
        result.seconds, accel.stats().buildSeconds, static_cast<unsigned long long>(c.total()),
        static_cast<unsigned long long>(c.byKind[0]), static_cast<unsigned long long>(c.byKind[1]),
        static_cast<unsigned long long>(c.byKind[2]), static_cast<unsigned long long>(c.byKind[3]),
        c.total() / result.seconds * 1e-6,
        static_cast<unsigned long long>(result.totalInternalReflections),
        static_cast<unsigned long long>(result.selfHits),
        result.nonFiniteSamples
            ? (", " + std::to_string(result.nonFiniteSamples) + " NaN/Inf samples dropped").c_str()
            : "");
    // The one-line summary on stdout, like the mc render's (details above, on stderr).
    std::printf("summary: whitted, %d spp, %.3f s, %.2f Mrays/s%s\n", scene.camera.samplesPerPixel,
                result.seconds, c.total() / result.seconds * 1e-6,
                result.complete() ? "" : ", interrupted");
    return interrupt.exitStatus();
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* sub = app.add_subcommand(
        "render", "Render a scene (or the built-in default scene) to PNG or EXR");
    addSceneArgument(sub, args->scene);
    sub->add_option("-o,--output", args->output,
                    "Output image: .png (sRGB 8-bit) or .exr (linear float32)")
        ->capture_default_str();
    addSizeOptions(sub, args->width, args->height, "Image", false);
    sub->add_option("--spp", args->spp, "Samples per pixel (overrides the scene)")
        ->check(CLI::Range(1, limits::kMaxSpp));
    addThreadsOption(sub, args->threads);
    sub->add_option("--seed", args->seed, "Seed of the pixel jitter")->capture_default_str();
    CLI::Option* mode =
        sub->add_option(
               "--mode", args->mode,
               "Renderer: whitted (ray tracer), raster (scanline + z-buffer) or mc (progressive "
               "Monte Carlo; the default when a material is rough_glass or diffuse_transmission)")
            ->check(CLI::IsMember({"whitted", "raster", "mc"}))
            ->capture_default_str();
    addRasterOptions(sub, args->raster, &args->rasterOptionsGiven);
    addTextureFilterOption(sub, args->textureFilter);
    addDisplayOptions(sub, args->display);
    sub->add_flag("--list-cameras", args->listCameras,
                  "List the scene's cameras (index, name, projection, size, position) and exit");
    addMemoryLimitOption(sub, args->memoryLimit);
    sub->add_flag("--timings", args->timings,
                  "Print one line: scene load, BVH build, render and write, in seconds");
    sub->add_option("--time-limit", args->timeLimit, "mc: stop after this many seconds")
        ->check(CLI::PositiveNumber);
    sub->add_option(
           "--target-error", args->targetError,
           "mc: stop when the estimated relative RMSE of the image falls to this (e.g. 0.01)")
        ->check(CLI::PositiveNumber);
    sub->add_flag("--adaptive", args->adaptive,
                  "mc: more samples where the per-pixel variance is largest");
    sub->add_option("--emitter-sampling", args->emitterSampling,
                    "mc: how emitters are found: mis (light and BSDF samples, power heuristic, "
                    "except where a narrow lobe leaves a large emitter to the BSDF sample; the "
                    "default), mis-all (both at every vertex), light or bsdf (one technique "
                    "alone, for comparisons)")
        ->check(CLI::IsMember({"mis", "mis-all", "light", "bsdf"}));
    sub->add_option("--sampler", args->sampler,
                    "mc: where each path's numbers come from: sobol (Owen-scrambled Sobol, "
                    "stratified; the default) or independent (white noise); overrides the "
                    "camera's \"sampler\"")
        ->check(CLI::IsMember({"sobol", "independent"}));
    sub->add_option("--sample-range", args->sampleRange,
                    "mc: render samples A..B-1 of every pixel to an .exr, for `snell merge`");
    sub->add_option(
        "--crop", args->crop,
        "Render only columns X0..X1-1 and rows Y0..Y1-1 of the full image (X0:X1,Y0:Y1, "
        "any mode), pixel for pixel as the full render; an .exr records the window "
        "(data window in the display window) for `snell merge`, a .png holds just the "
        "crop's pixels");
    sub->add_option("--log", args->log,
                    "mc: CSV with one row per pass (time, spp, estimated and true errors)");
    sub->add_option("--reference", args->reference,
                    "mc: reference image; adds true RMSE, relMSE and MAE to the log")
        ->check(CLI::ExistingFile);
    return [args, mode] {
        args->modeGiven = mode->count() > 0;
        return runRender(*args);
    };
}

}  // namespace snell::cli
