#pragma once
// Progressive Monte Carlo rendering (docs/progressive.md): passes over the whole image, each adding
// samples to every pixel's Welford statistics (image/film.h), until a stopping rule
// holds: a maximum sample count, a time limit, or a target estimated relative RMSE,
// whichever comes first; or a cancel flag (SIGINT) set between passes.
//
// Determinism: sample k of pixel p is the pure function SampleStream(seed, p, k, sampler) of
// its key (sampling/rng.h; the Sobol sampler's points too never depend on the sample count)
// and each pixel's samples are added to its statistics in
// order of k by one thread, so the film is bitwise identical at any thread count and
// tile order. With uniform sampling every pixel holds samples [sampleBegin, sampleEnd),
// so films of disjoint ranges merge into the film of their union (snell merge).
//
// Adaptive sampling (option): after a uniform warm-up, each pass gives a quarter of its
// budget uniformly and three quarters in proportion to each pixel's estimated standard
// deviation, the allocation n_p ~ sigma_p that minimises sum_p sigma_p^2 / n_p (the
// image's estimated MSE) for a fixed total. The error estimate stays honest: it is
// computed from every pixel's own variance and count, whatever the allocation.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "snell/camera/camera.h"
#include "snell/image/error_metrics.h"
#include "snell/image/film.h"
#include "snell/integrators/path_tracer.h"

namespace snell {

struct ProgressiveOptions {
    int threads = 0;         // 0: all hardware threads
    std::uint64_t seed = 0;  // keys every random number
    // Where the path's numbers come from (sampling/rng.h). Sobol wins on the frosted scenes:
    // RMSE^2 at equal spp in docs/performance.md, "Sampler".
    SamplerType sampler = SamplerType::Sobol;
    // Samples [sampleBegin, sampleBegin + maxSpp) of every pixel (uniform sampling); with
    // adaptive sampling, maxSpp bounds the average samples per pixel.
    std::uint64_t sampleBegin = 0;
    std::uint64_t maxSpp = 64;
    double timeLimit = 0.0;    // seconds; 0: none
    double targetError = 0.0;  // estimated relative RMSE of the image; 0: none
    bool adaptive = false;
    int adaptiveWarmupSpp = 16;        // uniform samples per pixel before adapting
    int maxPassSpp = 32;               // largest pass, samples per pixel (passes double up to it)
    const Image* reference = nullptr;  // adds true errors to every pass report (the film's size)
    const std::atomic<bool>* cancel = nullptr;  // checked between passes
    // Only these pixels of the full image (image/crop.h; inside it, checked); none: all. The
    // film is then the crop's size; with uniform sampling each pixel holds the samples, with the
    // same keys, of the full render. (Adaptive sampling allocates from the crop's own variance.)
    std::optional<PixelRect> crop;
    PathOptions path;
};

struct PassReport {
    int pass = 0;
    double seconds = 0.0;              // elapsed since the render started (BVH excluded)
    double spp = 0.0;                  // average samples per pixel so far
    FilmError estimate;                // from the film's variance
    std::optional<ImageErrors> truth;  // against ProgressiveOptions::reference
};

enum class StopReason { SampleCount, TimeLimit, TargetError, Cancelled };
const char* toString(StopReason reason);

struct ProgressiveResult {
    Film film;  // the full image's, or the crop's
    std::vector<PassReport> passes;
    double seconds = 0.0;
    StopReason stopReason = StopReason::SampleCount;
    std::uint64_t sampleBegin = 0;  // uniform sampling: every pixel holds [sampleBegin, sampleEnd)
    std::uint64_t sampleEnd = 0;
    std::uint64_t nonFiniteSamples = 0;  // NaN/Inf path samples dropped before the film
    std::uint64_t lostSamples = 0;       // BSDF samples lost (energy loss of the model)
    RayCounts counts;
};

// The samples per pixel of a Monte Carlo render given none on the command line: the scene's
// `spp`, but at least 64 (a Whitted scene's spp 1 would be one noisy path a pixel).
inline std::uint64_t monteCarloSpp(int sceneSpp) {
    return static_cast<std::uint64_t>(sceneSpp > 64 ? sceneSpp : 64);
}

// `onPass` is called after each pass, on the calling thread.
ProgressiveResult renderProgressive(const Scene& scene, const Accel& accel,
                                    const ProgressiveOptions& options,
                                    const std::function<void(const PassReport&)>& onPass = {});

// One sample of pixel (x, y): film position jittered inside the pixel by the stream's first
// two dimensions (integrators/sample_dimensions.h), then a path. Exposed for tests.
Color renderPixelSample(const PathTracer& tracer, const ProjectiveCamera& camera, int x, int y,
                        std::uint64_t sampleIndex, std::uint64_t seed, PathContext& context,
                        SamplerType sampler);

// The per-pass log (`snell render --log FILE.csv`): a header and one row per pass.
// Columns: pass, seconds, spp, est_rmse, est_rel_rmse, median_pixel_rel_error and, with a
// reference, true_rmse, rel_mse, mae.
std::string passLogHeader(bool withTruth);
std::string passLogRow(const PassReport& report);

// Samples [begin, end) of every pixel, written "A:B" (`--sample-range`, EXR metadata).
struct SampleRange {
    std::uint64_t begin = 0;
    std::uint64_t end = 0;
    bool operator==(const SampleRange&) const = default;
};
// UserError unless `text` is "A:B" with whole numbers 0 <= A < B.
SampleRange parseSampleRange(const std::string& text);
std::string toString(const SampleRange& range);

// EXR metadata keys of Monte Carlo renders (snell merge reads them).
inline constexpr const char* kMetaSampleRange = "snell:sample_range";  // "A:B", or "adaptive"
inline constexpr const char* kMetaSceneHash = "snell:scene_hash";  // hashHex of scene + settings
inline constexpr const char* kMetaSpp = "snell:spp";               // average samples per pixel
inline constexpr const char* kMetaEstimatedRelRmse = "snell:estimated_rel_rmse";

// A 64-bit FNV-1a hash, printed as 16 hex digits: the "scene hash" stored in partial
// renders (the scene text plus every setting that changes the samples).
std::string hashHex(const std::string& text);

}  // namespace snell
