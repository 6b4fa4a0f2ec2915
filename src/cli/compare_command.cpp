// snell compare-shading SCENE -o OUT.png: flat, Gouraud, Phong and the ray tracer side
// by side, plus |Phong - ray traced|.
// snell raster-bench [SCENE]: milliseconds per raster frame and triangles per second,
// against the ray tracer on the same scene.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.h"
#include "panel_renders.h"
#include "scene_input.h"
#include "snell/core/error.h"
#include "snell/integrators/render.h"

namespace snell::cli {

namespace {

struct RasterCliArgs {
    std::string shading = "phong", interp = "perspective", normals = "mesh";
    int sphereResolution = 0;
    double creaseAngle = 60.0;
    bool noShadows = false, noCull = false;
};

const char* const kRasterOptionNames[] = {
    "--shading",         "--interp",       "--sphere-resolution",
    "--normals",         "--crease-angle", "--no-shadows",
    "--shadow-map-size", "--near",         "--no-cull"};

}  // namespace

void addRasterOptions(CLI::App* sub, RasterOptions& options, std::vector<std::string>* given) {
    // CLI11 writes into these when parsing; the callback copies them into `options`.
    auto cli = std::make_shared<RasterCliArgs>();
    sub->add_option("--shading", cli->shading, "Raster shading: flat, gouraud or phong")
        ->check(CLI::IsMember({"flat", "gouraud", "phong"}))
        ->capture_default_str();
    sub->add_option("--interp", cli->interp,
                    "Raster interpolation: screen (the lecture's linear) or perspective")
        ->check(CLI::IsMember({"screen", "perspective"}))
        ->capture_default_str();
    sub->add_option("--sphere-resolution", cli->sphereResolution,
                    "Rings of a tessellated analytic sphere (segments = 2 x rings; default 32)")
        ->check(CLI::Range(2, 1 << 14));
    sub->add_option("--normals", cli->normals,
                    "Vertex normals: mesh (the mesh's own, else averaged), average (N_v = sum N_i "
                    "/ k), area, angle")
        ->check(CLI::IsMember({"mesh", "average", "area", "angle"}))
        ->capture_default_str();
    sub->add_option("--crease-angle", cli->creaseAngle,
                    "Faces meeting at more than this keep separate normals, degrees")
        ->check(CLI::Range(0.0, 180.0))
        ->capture_default_str();
    sub->add_flag("--no-shadows", cli->noShadows, "Raster: no shadow maps");
    sub->add_option("--shadow-map-size", options.shadowMaps.size,
                    "Shadow map texels per side (cube faces: half)")
        ->check(CLI::Range(16, 16384))
        ->capture_default_str();
    sub->add_option("--near", options.zNear,
                    "Raster camera near plane in metres (default: from the scene bounds)")
        ->check(CLI::PositiveNumber);
    sub->add_flag("--no-cull", cli->noCull, "Raster: draw back faces of closed objects too");
    sub->callback([cli, &options, sub, given] {
        if (given)
            for (const char* name : kRasterOptionNames)
                if (sub->get_option(name)->count() > 0) given->push_back(name);
        options.shading = cli->shading == "flat"      ? Shading::Flat
                          : cli->shading == "gouraud" ? Shading::Gouraud
                                                      : Shading::Phong;
        options.interpolation =
            cli->interp == "screen" ? Interpolation::Screen : Interpolation::Perspective;
        if (cli->sphereResolution > 0) {
            options.tessellation.sphereRings = cli->sphereResolution;
            options.tessellation.sphereSegments = 2 * cli->sphereResolution;
        }
        options.tessellation.normals = cli->normals == "average" ? VertexNormals::Average
                                       : cli->normals == "area"  ? VertexNormals::AreaWeighted
                                       : cli->normals == "angle" ? VertexNormals::AngleWeighted
                                                                 : VertexNormals::FromMesh;
        options.tessellation.creaseAngle = radians(cli->creaseAngle);
        options.shadows = !cli->noShadows;
        options.backFaceCulling = !cli->noCull;
    });
}

namespace {

struct CompareArgs {
    SceneInput scene;
    std::string output = "compare.png";
    int width = 0, height = 0, threads = 0, profileRow = -1;
    double diffGain = 10.0;
    std::string profileCsv;
    RasterOptions raster;
    DisplayTransform display;  // --exposure, --tonemap: the rendered panels of a PNG figure
    std::vector<std::string> rasterOptionsGiven;
};

// The figure draws all three shadings, and its ray-traced panel takes none of the raster
// options: say so instead of ignoring them.
void checkCompareOptions(const std::vector<std::string>& given) {
    std::string rasterOnly;
    for (const std::string& name : given) {
        if (name == "--shading")
            throw UserError(
                "--shading has no effect in compare-shading: it draws flat, gouraud and phong "
                "side by side (use `snell render --mode raster --shading ...` for one)");
        rasterOnly += (rasterOnly.empty() ? "" : ", ") + name;
    }
    if (!rasterOnly.empty())
        std::fprintf(stderr,
                     "snell: note: %s apply to the raster panels (flat, gouraud, phong) only; the "
                     "ray-traced panel and the difference use the scene's own geometry and "
                     "normals and shadow rays\n",
                     rasterOnly.c_str());
}

int runCompare(const CompareArgs& args) {
    checkCompareOptions(args.rasterOptionsGiven);
    Scene scene = loadSceneOrDefault(args.scene);
    if (args.width > 0) scene.camera.width = args.width;
    if (args.height > 0) scene.camera.height = args.height;
    checkWritableImagePath(args.output);
    if (args.profileRow >= scene.camera.height)
        throw UserError("--profile-row " + std::to_string(args.profileRow) +
                        " is outside the image (height " + std::to_string(scene.camera.height) +
                        ")");
    for (const std::string& note : rendererLimitations(scene, Renderer::Raster))
        std::fprintf(stderr, "snell: raster: %s\n", note.c_str());

    RasterOptions options = args.raster;
    options.threads = args.threads;
    const ShadingComparison comparison = compareShading(scene, options, args.diffGain);
    const std::vector<Panel>& panels = comparison.panels;
    const Image& phong = comparison.phong;
    const Image difference = absoluteDifference(phong, comparison.traced, 1.0);

    // The rendered panels as the figure's format shows them; the difference panel stays linear.
    std::vector<Panel> shown = panels;
    for (std::size_t p = 0; p + 1 < shown.size(); ++p)
        shown[p].image = displayImageFor(args.output, shown[p].image, args.display);
    ImageMetadata metadata;
    recordDisplayTransform(args.display, isDisplayImagePath(args.output), metadata);
    writeImage(args.output, composePanels(shown), metadata);
    const std::filesystem::path out(args.output);
    const std::string diffPath =
        (out.parent_path() / (out.stem().string() + "-phong-vs-traced.exr")).string();
    writeImage(diffPath, difference);

    // Phong vs ray traced, over pixels where both see a surface of similar brightness.
    double sum = 0.0, worst = 0.0;
    std::size_t count = 0, above = 0;
    for (int y = 0; y < phong.height; ++y) {
        for (int x = 0; x < phong.width; ++x) {
            const double a = luminance(phong.at(x, y)), b = luminance(comparison.traced.at(x, y));
            const double d = std::abs(a - b);
            sum += d;
            worst = std::max(worst, d);
            above += d > 1e-3 * std::max(b, 1e-3);
            ++count;
        }
    }
    std::fprintf(
        stderr,
        "wrote %s (flat | gouraud | phong | ray traced | difference) and %s; phong vs traced "
        "luminance: "
        "mean |d| %.4g, max %.4g, %.2f%% of pixels differ by more than 1e-3 relative (silhouettes, "
        "shadow-map edges, facets)\n",
        args.output.c_str(), diffPath.c_str(), sum / std::max<std::size_t>(count, 1), worst,
        100.0 * above / std::max<std::size_t>(count, 1));

    if (args.profileRow >= 0 && !args.profileCsv.empty()) {
        std::ofstream csv(args.profileCsv);
        if (!csv)
            throw UserError(SourceLocation{args.profileCsv, "", 0, 0}, "cannot write the profile");
        csv << "x,flat,gouraud,phong,traced\n";
        for (int x = 0; x < scene.camera.width; ++x) {
            csv << x;
            for (int p = 0; p < 4; ++p)
                csv << ","
                    << luminance(panels[static_cast<std::size_t>(p)].image.at(x, args.profileRow));
            csv << "\n";
        }
        std::fprintf(stderr, "wrote the luminance profile of row %d to %s\n", args.profileRow,
                     args.profileCsv.c_str());
    }
    return 0;
}

struct BenchArgs {
    SceneInput scene;
    int width = 1920, height = 1080, threads = 0, repeats = 3;
    bool whitted = true;
    RasterOptions raster;
};

int runRasterBench(const BenchArgs& args) {
    Scene scene = loadSceneOrDefault(args.scene);
    scene.camera.width = args.width;
    scene.camera.height = args.height;
    scene.camera.samplesPerPixel = 1;
    RasterOptions options = args.raster;
    options.threads = args.threads;
    const auto start = std::chrono::steady_clock::now();
    const std::vector<RasterMesh> meshes = tessellateScene(scene, options.tessellation);
    const double tessellate =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::size_t triangles = 0;
    for (const RasterMesh& m : meshes) triangles += m.triangles.size();
    const int lights = static_cast<int>(directLights(scene.lights).size());
    std::printf(
        "scene %s at %dx%d: %zu triangles, %d direct lights, %s shading, %s interpolation; "
        "tessellation "
        "%.3f s (once, not in the frame)\n",
        scene.source.c_str(), args.width, args.height, triangles, lights, toString(options.shading),
        toString(options.interpolation), tessellate);

    // Each stage's median over the frames (the machine is shared, so single frames vary),
    // and the process CPU time of a frame beside its wall-clock time.
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    auto cpuSeconds = [] {
        timespec t{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
        return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    };
    auto bench = [&](bool shadows) {
        RasterOptions o = options;
        o.shadows = shadows;
        std::vector<double> frame, cpu, shadow, vertex, setup, fragment, shadowCpu, vertexCpu,
            setupCpu, fragmentCpu;
        RasterStats last;
        for (int i = 0; i < args.repeats; ++i) {
            const double cpuStart = cpuSeconds();
            const RasterResult r = renderRaster(scene, meshes, o);
            cpu.push_back(cpuSeconds() - cpuStart);
            last = r.stats;
            frame.push_back(r.stats.frameSeconds());
            shadow.push_back(r.stats.shadowSeconds);
            vertex.push_back(r.stats.vertexSeconds);
            setup.push_back(r.stats.setupSeconds);
            fragment.push_back(r.stats.fragmentSeconds);
            shadowCpu.push_back(r.stats.shadowCpuSeconds);
            vertexCpu.push_back(r.stats.vertexCpuSeconds);
            setupCpu.push_back(r.stats.setupCpuSeconds);
            fragmentCpu.push_back(r.stats.fragmentCpuSeconds);
        }
        const double ms = 1e3 * median(frame);
        std::printf(
            "raster %-12s %8.1f ms/frame (median of %d; best %.1f ms; CPU %.1f ms), %.2f M "
            "triangles/s\n"
            "  stages (median ms): shadow maps %.1f over %d views, vertex %.1f, setup %.1f, "
            "fragments %.1f\n"
            "  stages (median CPU ms, all threads): shadow maps %.1f, vertex %.1f, setup %.1f, "
            "fragments %.1f\n"
            "  %lld culled, %lld clipped, %lld outside, %lld fragments, %lld in front when "
            "drawn, %lld shaded\n"
            "  overdraw %.3f fragments per shaded pixel; shading each fragment in front when "
            "drawn would shade %.3f per pixel\n",
            shadows ? "with shadows" : "no shadows", ms, args.repeats,
            1e3 * *std::min_element(frame.begin(), frame.end()), 1e3 * median(cpu),
            triangles / median(frame) * 1e-6, 1e3 * median(shadow), last.shadowViews,
            1e3 * median(vertex), 1e3 * median(setup), 1e3 * median(fragment),
            1e3 * median(shadowCpu), 1e3 * median(vertexCpu), 1e3 * median(setupCpu),
            1e3 * median(fragmentCpu), last.culled, last.clipped, last.outside, last.fragments,
            last.inFront, last.shaded,
            static_cast<double>(last.fragments) / std::max(1LL, last.shaded),
            static_cast<double>(last.inFront) / std::max(1LL, last.shaded));
        return median(frame);
    };
    // --no-shadows times the frame without shadow maps only; otherwise both are timed.
    const double withShadows = options.shadows ? bench(true) : 0.0;
    const double withoutShadows = bench(false);
    if (args.whitted) {
        const Plan plan = makePlan(scene);
        const Accel accel(scene);
        RenderOptions ro;
        ro.threads = args.threads;
        double best = 1e300;
        for (int i = 0; i < std::min(args.repeats, 2); ++i)
            best = std::min(best, renderWhitted(scene, accel, plan, ro).seconds);
        std::printf(
            "whitted ray tracer    %8.1f ms/frame (BVH build %.3f s, not in the frame); raster "
            "%s is %.1fx faster\n",
            1e3 * best, accel.stats().buildSeconds,
            options.shadows ? "with shadows" : "without shadows",
            best / (options.shadows ? withShadows : withoutShadows));
    }
    return 0;
}

}  // namespace

Command addCompareShadingCommand(CLI::App& app) {
    auto args = std::make_shared<CompareArgs>();
    CLI::App* sub = app.add_subcommand(
        "compare-shading",
        "Render flat, Gouraud, Phong (rasterizer) and the ray tracer side by side, labelled, "
        "plus |Phong - ray traced|");
    addSceneArgument(sub, args->scene);
    sub->add_option("-o,--output", args->output,
                    "Output figure (.png or .exr); the raw difference goes beside it "
                    "as <name>-phong-vs-traced.exr")
        ->capture_default_str();
    addSizeOptions(sub, args->width, args->height, "Panel", false);
    addThreadsOption(sub, args->threads);
    sub->add_option("--diff-gain", args->diffGain, "Gain of the difference panel")
        ->capture_default_str();
    sub->add_option("--profile-row", args->profileRow,
                    "Write the luminance of this row of every panel ...")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--profile-csv", args->profileCsv,
                    "... to this CSV file (x, flat, gouraud, phong, traced)");
    addRasterOptions(sub, args->raster, &args->rasterOptionsGiven);
    addDisplayOptions(sub, args->display);
    return [args] { return runCompare(*args); };
}

Command addRasterBenchCommand(CLI::App& app) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* sub = app.add_subcommand(
        "raster-bench",
        "Time raster frames (ms/frame, triangles/s, with and without shadow maps) against the ray "
        "tracer on the same scene");
    addSceneArgument(sub, args->scene);
    addSizeOptions(sub, args->width, args->height, "Image", true);
    addThreadsOption(sub, args->threads);
    sub->add_option("--repeats", args->repeats,
                    "Frames timed; the median is reported, stage by stage")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    sub->add_flag("!--no-whitted", args->whitted, "Skip the ray tracer comparison");
    addRasterOptions(sub, args->raster);
    return [args] { return runRasterBench(*args); };
}

}  // namespace snell::cli
