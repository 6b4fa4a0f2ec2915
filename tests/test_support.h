#pragma once
// Shared helpers for tests: render a scene given as JSON text, run the snell binary.
// Header-only so the one test binary needs no extra sources.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "snell/accel/accel.h"
#include "snell/camera/camera.h"
#include "snell/image/image.h"
#include "snell/integrators/path_tracer.h"
#include "snell/integrators/render.h"
#include "snell/scene/plan.h"
#include "snell/scene/scene_loader.h"

namespace snell::test {

// Plans, builds the BVH and renders with the Whitted tracer.
inline Image renderWhittedScene(const Scene& scene, int threads = 0, std::uint64_t seed = 0) {
    const Plan plan = makePlan(scene);
    const Accel accel(scene);
    RenderOptions options;
    options.threads = threads;
    options.seed = seed;
    return renderWhitted(scene, accel, plan, options).image;
}

// One Monte Carlo path per pixel centre, seeded by (seed, pixel index): an image a test can
// compare pixel by pixel with the Whitted and raster ones (no jitter, no film).
inline Image traceOneSamplePerPixel(const Scene& scene, std::uint64_t seed) {
    const Accel accel(scene);
    const PathTracer tracer(scene, accel);
    const ProjectiveCamera camera(scene.camera);
    const int width = scene.camera.width, height = scene.camera.height;
    Image image(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            SampleStream stream(seed, static_cast<std::uint64_t>(y * width + x), 0);
            PathContext context;
            const CameraRay ray = camera.ray(x + 0.5, y + 0.5);
            image.set(x, y, tracer.radiance(ray.origin, ray.direction, stream, context));
        }
    return image;
}

inline Image renderWhittedText(const std::string& json) {
    return renderWhittedScene(parseScene(json, "test.json"));
}

// The world point seen through the centre of pixel (x, y), on the plane y = planeY.
inline Vec3 pointOnPlaneY(const Scene& scene, int x, int y, double planeY) {
    const ProjectiveCamera camera(scene.camera);
    const Vec3 d = camera.ray(x + 0.5, y + 0.5).direction;
    const double t = (planeY - camera.position.y) / d.y;
    return camera.position + t * d;
}

struct CommandResult {
    int exitCode = 0;
    std::string output;  // stdout and stderr together
};

// Runs a shell command line and collects its stdout, with stderr merged into it unless
// `withStderr` is false (then the command line says where stderr goes).
inline CommandResult runCommand(const std::string& commandLine, bool withStderr = true) {
    const std::string command = withStderr ? commandLine + " 2>&1" : commandLine;
    CommandResult result;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return {-1, "popen failed"};
    std::array<char, 4096> buffer;
    while (std::fgets(buffer.data(), buffer.size(), pipe)) result.output += buffer.data();
    const int status = pclose(pipe);
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

// Runs the snell binary with `arguments` (already shell-quoted).
inline CommandResult runSnell(const std::string& arguments) {
    return runCommand(std::string(SNELL_BINARY) + " " + arguments);
}

// A fresh empty folder under the system temporary folder.
inline std::string makeTempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "snell-test-XXXXXX").string();
    return mkdtemp(pattern.data());
}

}  // namespace snell::test
