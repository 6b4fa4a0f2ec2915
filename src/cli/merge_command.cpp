// snell merge PART.exr... -o OUT.exr: combines Monte Carlo renders of disjoint sample
// ranges (`snell render --sample-range A:B`) into the render of their union.
//
// Each part is an EXR written by writeFilm (image/film.h): the mean image plus the
// per-pixel Welford statistics as extra channels, and in its metadata the sample range
// and the scene hash. The parts are merged in the order of their ranges with the
// pairwise Welford update, so the result is within one float32 ulp per channel of the
// single run (tests/merge_test.cpp).
#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "snell/core/error.h"
#include "snell/image/film.h"
#include "snell/integrators/progressive.h"

namespace snell::cli {

namespace {

struct MergeArgs {
    std::vector<std::string> parts;
    std::string output;
};

struct Part {
    std::string path;
    Film film;
    SampleRange range;
    std::string sceneHash;
    std::string seed;
    std::string sampler;
    std::string scene;
};

std::string attribute(const ImageMetadata& metadata, const std::string& key) {
    for (const auto& [k, v] : metadata.attributes)
        if (k == key) return v;
    return {};
}

Part readPart(const std::string& path) {
    Part part;
    part.path = path;
    ImageMetadata metadata;
    part.film = readFilm(path, &metadata);
    const std::string range = attribute(metadata, kMetaSampleRange);
    if (range.empty())
        throw UserError(SourceLocation{path, "", 0, 0},
                        "not a Monte Carlo render: no sample range in its metadata");
    if (range == "adaptive")
        throw UserError(
            SourceLocation{path, "", 0, 0},
            "an adaptive render cannot be merged: its pixels hold different sample counts");
    try {
        part.range = parseSampleRange(range);
    } catch (const UserError&) {
        throw UserError(SourceLocation{path, "", 0, 0},
                        "corrupt sample range \"" + range + "\" in its metadata");
    }
    part.sceneHash = attribute(metadata, kMetaSceneHash);
    part.seed = attribute(metadata, "snell:seed");
    part.sampler = attribute(metadata, "snell:sampler");
    part.scene = attribute(metadata, "snell:scene");
    return part;
}

int runMerge(const MergeArgs& args) {
    checkWritableImagePath(args.output);
    std::vector<Part> parts;
    for (const std::string& path : args.parts) parts.push_back(readPart(path));
    const Part& first = parts.front();
    for (const Part& p : parts) {
        if (p.sceneHash != first.sceneHash)
            throw UserError(SourceLocation{p.path, "", 0, 0},
                            "rendered from a different scene or settings than " + first.path +
                                " (scene hash " + p.sceneHash + " vs " + first.sceneHash +
                                ", scene \"" + p.scene + "\" vs \"" + first.scene + "\", seed " +
                                p.seed + " vs " + first.seed + ", sampler " + p.sampler + " vs " +
                                first.sampler + ")");
        if (p.film.width() != first.film.width() || p.film.height() != first.film.height())
            throw UserError(SourceLocation{p.path, "", 0, 0},
                            "the image size differs from " + first.path);
    }
    std::sort(parts.begin(), parts.end(),
              [](const Part& a, const Part& b) { return a.range.begin < b.range.begin; });
    for (std::size_t i = 1; i < parts.size(); ++i) {
        const Part& a = parts[i - 1];
        const Part& b = parts[i];
        if (b.range.begin < a.range.end)
            throw UserError("overlapping sample ranges: " + a.path + " has " + toString(a.range) +
                            " and " + b.path + " has " + toString(b.range) +
                            " (each sample may be counted once)");
        if (b.range.begin > a.range.end)
            throw UserError("missing samples " + toString(SampleRange{a.range.end, b.range.begin}) +
                            ": " + a.path + " ends at " + std::to_string(a.range.end) + " but " +
                            b.path + " starts at " + std::to_string(b.range.begin));
    }
    Film merged = parts.front().film;
    for (std::size_t i = 1; i < parts.size(); ++i) merged.merge(parts[i].film);
    const SampleRange range{parts.front().range.begin, parts.back().range.end};
    const FilmError estimate = merged.estimateError();
    const double spp =
        static_cast<double>(merged.totalSamples()) / static_cast<double>(merged.pixelCount());
    ImageMetadata metadata;
    metadata.attributes = {{"snell:integrator", "mc"},
                           {"snell:scene", first.scene},
                           {kMetaSceneHash, first.sceneHash},
                           {"snell:seed", first.seed},
                           {"snell:sampler", first.sampler},
                           {kMetaSpp, std::to_string(spp)},
                           {kMetaEstimatedRelRmse, std::to_string(estimate.relativeRmse)},
                           {kMetaSampleRange, toString(range)},
                           {"snell:merged_from", std::to_string(parts.size()) + " parts"}};
    writeFilm(args.output, merged, metadata);
    std::fprintf(stderr, "wrote %s: %zu parts, samples %s%s\n", args.output.c_str(), parts.size(),
                 toString(range).c_str(), range.begin != 0 ? " (not starting at 0)" : "");
    std::printf("summary: %.2f spp, estimated relative RMSE %.4f%%\n", spp,
                100.0 * estimate.relativeRmse);
    return 0;
}

}  // namespace

Command addMergeCommand(CLI::App& app) {
    auto args = std::make_shared<MergeArgs>();
    CLI::App* sub = app.add_subcommand("merge",
                                       "Merge Monte Carlo renders of disjoint sample ranges "
                                       "(render --sample-range A:B) into one image");
    sub->add_option("parts", args->parts, "Partial renders (.exr written with --sample-range)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("-o,--output", args->output, "Merged image (.exr, itself mergeable)")
        ->required();
    return [args] { return runMerge(*args); };
}

}  // namespace snell::cli
