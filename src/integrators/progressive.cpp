#include "snell/integrators/progressive.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "snell/core/error.h"
#include "snell/integrators/sample_dimensions.h"
#include "snell/integrators/tiles.h"

namespace snell {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Samples per pixel of each pixel in one adaptive pass with `budget` samples in all:
// a quarter uniform, three quarters in proportion to the pixel's standard deviation.
// Fractions are rounded by a deterministic coin keyed by (seed, pixel, pass).
void adaptiveAllocation(const Film& film, double budget, std::uint64_t seed, int pass,
                        std::vector<std::uint32_t>& counts) {
    const std::size_t pixels = film.pixelCount();
    std::vector<double> sigma(pixels);
    double sigmaSum = 0.0;
    for (std::size_t i = 0; i < pixels; ++i) {
        const Vec3 v = film.pixel(i).sampleVariance();
        sigma[i] = std::sqrt((v.x + v.y + v.z) / 3.0);
        sigmaSum += sigma[i];
    }
    const double uniformShare = sigmaSum > 0.0 ? 0.25 : 1.0;
    for (std::size_t i = 0; i < pixels; ++i) {
        double want = budget * uniformShare / static_cast<double>(pixels);
        if (sigmaSum > 0.0) want += budget * 0.75 * sigma[i] / sigmaSum;
        const double whole = std::floor(want);
        SampleStream coin(seed ^ 0xada9717eULL, i, static_cast<std::uint64_t>(pass));
        counts[i] = static_cast<std::uint32_t>(whole) + (coin.next() < want - whole ? 1u : 0u);
    }
}

}  // namespace

const char* toString(StopReason reason) {
    switch (reason) {
        case StopReason::SampleCount:
            return "sample count";
        case StopReason::TimeLimit:
            return "time limit";
        case StopReason::TargetError:
            return "target error";
        case StopReason::Cancelled:
            return "interrupted";
    }
    return "?";
}

std::string hashHex(const std::string& text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) {
        h ^= c;
        h *= 0x100000001b3ULL;
    }
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
    return buffer;
}

std::string passLogHeader(bool withTruth) {
    return std::string("pass,seconds,spp,est_rmse,est_rel_rmse,median_pixel_rel_error") +
           (withTruth ? ",true_rmse,rel_mse,mae" : "");
}

std::string passLogRow(const PassReport& r) {
    char buffer[512];
    int n = std::snprintf(buffer, sizeof buffer, "%d,%.6f,%.4f,%.9g,%.9g,%.9g", r.pass, r.seconds,
                          r.spp, r.estimate.rmse, r.estimate.relativeRmse,
                          r.estimate.medianPixelRelativeError);
    if (r.truth)
        std::snprintf(buffer + n, sizeof buffer - static_cast<std::size_t>(n), ",%.9g,%.9g,%.9g",
                      r.truth->rmse, r.truth->relativeMse, r.truth->mae);
    return buffer;
}

SampleRange parseSampleRange(const std::string& text) {
    const auto colon = text.find(':');
    auto whole = [&](const std::string& part, std::uint64_t& out) {
        if (part.empty() || part.size() > 18 ||
            part.find_first_not_of("0123456789") != std::string::npos)
            return false;
        out = std::stoull(part);
        return true;
    };
    SampleRange range;
    if (colon == std::string::npos || !whole(text.substr(0, colon), range.begin) ||
        !whole(text.substr(colon + 1), range.end) || range.begin >= range.end)
        throw UserError(
            "--sample-range: expected A:B with whole numbers 0 <= A < B (samples A..B-1), got \"" +
            text + "\"");
    return range;
}

std::string toString(const SampleRange& range) {
    return std::to_string(range.begin) + ":" + std::to_string(range.end);
}

Color renderPixelSample(const PathTracer& tracer, const ProjectiveCamera& camera, int x, int y,
                        std::uint64_t sampleIndex, std::uint64_t seed, PathContext& context,
                        SamplerType sampler) {
    const std::uint64_t pixel =
        static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(camera.width) +
        static_cast<std::uint64_t>(x);
    SampleStream stream(seed, pixel, sampleIndex, sampler);
    stream.seek(dims::kPixel);
    const double fx = x + stream.next(), fy = y + stream.next();
    const PixelCorners corners = tracer.footprints() ? pixelCorners(camera, x, y) : PixelCorners{};
    const CameraRay ray = camera.ray(fx, fy);
    return tracer.radiance(ray.origin, ray.direction, stream, context, corners);
}

ProgressiveResult renderProgressive(const Scene& scene, const Accel& accel,
                                    const ProgressiveOptions& options,
                                    const std::function<void(const PassReport&)>& onPass) {
    const auto start = std::chrono::steady_clock::now();
    const ProjectiveCamera camera(scene.camera);
    const PathTracer tracer(scene, accel, options.path);
    const PixelRect window =
        options.crop.value_or(PixelRect::whole(scene.camera.width, scene.camera.height));
    SNELL_CHECK(!window.empty() &&
                PixelRect::whole(scene.camera.width, scene.camera.height).contains(window));
    const int width = window.width(), height = window.height();  // of the film
    const std::size_t pixels = window.pixelCount();
    const TileGrid tiles(window);
    const int tileCount = tiles.count();
    SNELL_CHECK(options.maxSpp > 0);

    ProgressiveResult result;
    result.film = Film(width, height);
    result.sampleBegin = options.sampleBegin;
    std::vector<std::uint64_t> nextIndex(pixels,
                                         options.sampleBegin);  // next sample index per pixel
    std::vector<std::uint32_t> counts(pixels, 0);               // samples of this pass per pixel
    std::vector<PathContext> tileContexts(static_cast<std::size_t>(tileCount));
    std::vector<std::uint64_t> tileNonFinite(static_cast<std::size_t>(tileCount), 0);
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);

    std::uint64_t samplesTaken = 0;  // over all pixels, including dropped NaN/Inf ones
    auto averageSpp = [&] {
        return static_cast<double>(samplesTaken) / static_cast<double>(pixels);
    };
    double lastRelative = std::numeric_limits<double>::quiet_NaN();
    for (int pass = 0;; ++pass) {
        // Pass size: doubling up to maxPassSpp, no more than what is left, and shrunk so
        // that neither the time limit nor the target error is overshot by much.
        const double done = averageSpp();
        double size = std::clamp(std::floor(done), 1.0, static_cast<double>(options.maxPassSpp));
        size = std::min(size, static_cast<double>(options.maxSpp) - done);
        const double elapsed = secondsSince(start);
        if (options.timeLimit > 0.0 && done > 0.0) {
            const double secondsPerSpp = elapsed / done;
            size = std::min(
                size, std::max(1.0, std::floor((options.timeLimit - elapsed) / secondsPerSpp)));
        }
        if (options.targetError > 0.0 && std::isfinite(lastRelative) && done > 0.0) {
            // The error falls as 1/sqrt(N): N_needed = N (E / target)^2.
            const double needed =
                done * (lastRelative / options.targetError) * (lastRelative / options.targetError);
            size = std::min(size, std::max(1.0, std::ceil(needed - done)));
        }
        const bool adaptiveNow = options.adaptive && done >= options.adaptiveWarmupSpp;
        if (adaptiveNow) {
            adaptiveAllocation(result.film, size * static_cast<double>(pixels), options.seed, pass,
                               counts);
        } else {
            std::fill(counts.begin(), counts.end(), static_cast<std::uint32_t>(size));
        }

        tiles.forEach(arena, [&](const Tile& tile) {
            PathContext& context = tileContexts[static_cast<std::size_t>(tile.index)];
            for (int y = tile.y0; y < tile.y1; ++y) {
                for (int x = tile.x0; x < tile.x1; ++x) {
                    // The film's pixel; the sample keys use (x, y) of the full image.
                    const std::size_t p = static_cast<std::size_t>(y - window.y0) * width +
                                          static_cast<std::size_t>(x - window.x0);
                    for (std::uint32_t k = 0; k < counts[p]; ++k) {
                        const Color L = renderPixelSample(tracer, camera, x, y, nextIndex[p]++,
                                                          options.seed, context, options.sampler);
                        if (!isFinite(L)) {  // guard: NaN/Inf never reaches the film
                            ++tileNonFinite[static_cast<std::size_t>(tile.index)];
                            continue;
                        }
                        result.film.add(p, L);
                    }
                }
            }
        });
        for (std::uint32_t c : counts) samplesTaken += c;

        PassReport report;
        report.pass = pass;
        report.seconds = secondsSince(start);
        report.spp = averageSpp();
        report.estimate = result.film.estimateError();
        if (options.reference)
            report.truth = compareToReference(result.film.image(), *options.reference);
        lastRelative = report.estimate.relativeRmse;
        result.passes.push_back(report);
        if (onPass) onPass(report);

        if (report.spp >= static_cast<double>(options.maxSpp)) {
            result.stopReason = StopReason::SampleCount;
            break;
        }
        if (options.targetError > 0.0 && lastRelative <= options.targetError) {
            result.stopReason = StopReason::TargetError;
            break;
        }
        if (options.timeLimit > 0.0 && report.seconds + 0.5 * report.seconds / report.spp >=
                                           options.timeLimit) {  // not half an spp left
            result.stopReason = StopReason::TimeLimit;
            break;
        }
        if (options.cancel && options.cancel->load()) {
            result.stopReason = StopReason::Cancelled;
            break;
        }
    }
    for (int t = 0; t < tileCount; ++t) {
        result.counts += tileContexts[static_cast<std::size_t>(t)].counts;
        result.lostSamples += tileContexts[static_cast<std::size_t>(t)].lostSamples;
        result.nonFiniteSamples += tileNonFinite[static_cast<std::size_t>(t)];
    }
    result.sampleEnd =
        options.sampleBegin + (options.adaptive ? 0 : static_cast<std::uint64_t>(averageSpp()));
    if (options.adaptive) result.sampleEnd = 0;  // no common range: counts differ per pixel
    result.seconds = secondsSince(start);
    return result;
}

}  // namespace snell
