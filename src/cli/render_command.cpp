// snell render [SCENE] [-o OUT] [--width W] [--height H] [--spp N] [--threads N] [--seed S]
//              [--mode whitted|raster] [--shading flat|gouraud|phong] [--interp screen|perspective]
//              ...
#include <cstdio>
#include <memory>

#include "commands.h"
#include "progress.h"
#include "scene_input.h"
#include "snell/integrators/render.h"
#include "snell/raster/rasterizer.h"

namespace snell::cli {

namespace {

struct RenderArgs {
    std::string scene;
    std::string output = "snell.png";
    int width = 0, height = 0, spp = 0, threads = 0;
    std::uint64_t seed = 0;
    std::string mode = "whitted";
    RasterOptions raster;
};

int runRasterRender(const RenderArgs& args, Scene& scene) {
    RasterOptions options = args.raster;
    options.threads = args.threads;
    for (const std::string& note : rasterLimitations(scene))
        std::fprintf(stderr, "snell: raster: %s\n", note.c_str());
    const RasterResult result = renderRaster(scene, options);
    writeImage(args.output, result.image);
    const RasterStats& s = result.stats;
    std::fprintf(stderr,
                 "wrote %s (%dx%d, raster, %s shading, %s interpolation): %.3f s (tessellation "
                 "%.3f s, %d shadow views %.3f s, draw %.3f s), %lld triangles (%lld culled, "
                 "%lld clipped, %lld outside), %lld fragments\n",
                 args.output.c_str(), scene.camera.width, scene.camera.height,
                 toString(options.shading), toString(options.interpolation),
                 s.tessellateSeconds + s.frameSeconds(), s.tessellateSeconds, s.shadowViews,
                 s.shadowSeconds, s.drawSeconds, s.triangles, s.culled, s.clipped, s.outside,
                 s.fragments);
    return 0;
}

int runRender(const RenderArgs& args) {
    Scene scene = loadSceneOrDefault(args.scene);
    if (args.width > 0) scene.camera.width = args.width;
    if (args.height > 0) scene.camera.height = args.height;
    if (args.spp > 0) scene.camera.samplesPerPixel = args.spp;
    checkWritableImagePath(args.output);  // fail before rendering, not after
    if (args.mode == "raster") return runRasterRender(args, scene);  // no plan stages, no BVH

    const Plan plan = makePlan(scene);
    const Accel accel(scene);
    ProgressBar bar("rendering");
    RenderOptions options;
    options.threads = args.threads;
    options.seed = args.seed;
    options.progress = [&bar](double f) { bar.update(f); };
    const RenderResult result = renderWhitted(scene, accel, plan, options);
    bar.finish();
    writeImage(args.output, result.image);

    const RayCounts& c = result.counts;
    std::fprintf(stderr,
                 "wrote %s (%dx%d, %d spp): %.3f s (BVH %.3f s), rays %llu (primary %llu, shadow %llu, "
                 "reflection %llu, refraction %llu), %.2f Mrays/s%s\n",
                 args.output.c_str(), scene.camera.width, scene.camera.height, scene.camera.samplesPerPixel,
                 result.seconds, accel.stats().buildSeconds, static_cast<unsigned long long>(c.total()),
                 static_cast<unsigned long long>(c.byKind[0]), static_cast<unsigned long long>(c.byKind[1]),
                 static_cast<unsigned long long>(c.byKind[2]), static_cast<unsigned long long>(c.byKind[3]),
                 c.total() / result.seconds * 1e-6,
                 result.nonFiniteSamples ? (", " + std::to_string(result.nonFiniteSamples) + " NaN/Inf samples dropped").c_str() : "");
    return 0;
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* sub = app.add_subcommand("render", "Render a scene (or the built-in default scene) to PNG or EXR");
    sub->add_option("scene", args->scene, "Scene file (snell JSON); omit for the built-in default scene");
    sub->add_option("-o,--output", args->output, "Output image: .png (sRGB 8-bit) or .exr (linear float32)")
        ->capture_default_str();
    sub->add_option("--width", args->width, "Image width in pixels (overrides the scene)")->check(CLI::Range(1, 16384));
    sub->add_option("--height", args->height, "Image height in pixels (overrides the scene)")->check(CLI::Range(1, 16384));
    sub->add_option("--spp", args->spp, "Samples per pixel (overrides the scene)")->check(CLI::Range(1, 1 << 16));
    sub->add_option("--threads", args->threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 1024));
    sub->add_option("--seed", args->seed, "Seed of the pixel jitter")->capture_default_str();
    sub->add_option("--mode", args->mode,
                    "Renderer: whitted (ray tracer) or raster (scanline + z-buffer)")
        ->check(CLI::IsMember({"whitted", "raster"}))
        ->capture_default_str();
    addRasterOptions(sub, args->raster);
    return [args] { return runRender(*args); };
}

}  // namespace snell::cli
