// snell merge PART.exr... -o OUT.exr: assembles the parts of a split render into the
// single render: crops (`snell render --crop X0:X1,Y0:Y1`) of any renderer, Monte Carlo
// sample ranges (`--sample-range A:B`), or both (integrators/render_parts.h).
//
// A crop is an EXR whose data window is the crop inside the full image's display window
// (image/crop.h). A Monte Carlo part is written by writeFilm (image/film.h): the mean image
// plus the per-pixel Welford statistics as extra channels, and in its metadata the sample
// range and the scene hash. Whitted and raster crops are copied into place, so the result is
// bitwise the single render; each pixel's sample ranges are merged in the order of the ranges
// with the pairwise Welford update, as films of whole ranges are, so the result is within one
// float32 ulp per channel of the single run (tests/merge_test.cpp, tests/crop_test.cpp).
#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "progress.h"
#include "snell/core/error.h"
#include "snell/core/file_names.h"
#include "snell/image/film.h"
#include "snell/integrators/progressive.h"
#include "snell/integrators/render_parts.h"

namespace snell::cli {

namespace {

struct MergeArgs {
    std::vector<std::string> parts;
    std::string output;
};

// What a part's header says; its pixels are read only when they are merged, one part at a
// time, so the merge holds the result and one part (docs/scale-out.md, "The merge").
struct Part {
    std::string path;
    std::string integrator;  // "whitted", "raster" or "mc"
    CropWindow window;       // the whole image when the part is not a crop
    SampleRange range;       // mc
    std::string sceneHash;
    std::string seed;
    std::string sampler;
    std::string scene;
    ImageMetadata header;
};

std::string attribute(const ImageMetadata& metadata, const std::string& key) {
    for (const auto& [k, v] : metadata.attributes)
        if (k == key) return v;
    return {};
}

Part readPart(const std::string& path) {
    Part part;
    part.path = path;
    const auto fail = [&](const std::string& message) {
        throw UserError(SourceLocation{path, "", 0, 0}, message);
    };
    int width = 0, height = 0;
    part.header = readExrMetadata(path, &width, &height);
    const ImageMetadata& header = part.header;
    part.integrator = attribute(header, "snell:integrator");
    if (part.integrator == "mc") {
        const std::string range = attribute(header, kMetaSampleRange);
        if (range.empty()) fail("not a Monte Carlo render: no sample range in its metadata");
        if (range == "adaptive")
            fail("an adaptive render cannot be merged: its pixels hold different sample counts");
        try {
            part.range = parseSampleRange(range);
        } catch (const UserError&) {
            fail("corrupt sample range \"" + range + "\" in its metadata");
        }
    } else if (part.integrator == "whitted" || part.integrator == "raster") {
        part.range = {0, 1};  // no samples to split: every pixel once
        if (const std::string missing = attribute(header, kMetaIncomplete); !missing.empty())
            fail("an incomplete render (" + missing + " rendered) cannot be merged");
    } else {
        fail(part.integrator.empty()
                 ? "not a part of a snell render: no snell:integrator in its metadata (parts are "
                   "written by snell render --crop or --sample-range to .exr)"
                 : "unknown snell:integrator \"" + part.integrator + "\" in its metadata");
    }
    part.sceneHash = attribute(header, kMetaSceneHash);
    if (part.sceneHash.empty())
        fail(
            "no snell:scene_hash in its metadata: it was written by an older snell; render it "
            "again");
    part.seed = attribute(header, "snell:seed");
    part.sampler = attribute(header, "snell:sampler");
    part.scene = attribute(header, "snell:scene");
    part.window = header.crop.value_or(CropWindow{PixelRect::whole(width, height), width, height});
    return part;
}

// A part's pixels are read when it is merged; their size must be the window its header named.
void checkPixelSize(const Part& part, int width, int height) {
    if (width != part.window.rect.width() || height != part.window.rect.height())
        throw UserError(SourceLocation{part.path, "", 0, 0},
                        "its pixels are not the size of its data window");
}

std::string sizeText(const CropWindow& window) {
    return std::to_string(window.fullWidth) + "x" + std::to_string(window.fullHeight);
}

// Every part of the same render: renderer, image size and scene hash (scene and settings).
void checkSameRender(const std::vector<Part>& parts) {
    const Part& first = parts.front();
    for (const Part& p : parts) {
        const auto fail = [&](const std::string& message) {
            throw UserError(SourceLocation{p.path, "", 0, 0}, message);
        };
        if (p.integrator != first.integrator)
            fail("a " + p.integrator + " render, but " + first.path + " is a " + first.integrator +
                 " render: parts of one render are merged");
        if (p.window.fullWidth != first.window.fullWidth ||
            p.window.fullHeight != first.window.fullHeight)
            fail("the image size differs from " + first.path + " (" + sizeText(p.window) + " vs " +
                 sizeText(first.window) + ")");
        if (p.sceneHash != first.sceneHash)
            fail("rendered from a different scene or settings than " + first.path +
                 " (scene hash " + p.sceneHash + " vs " + first.sceneHash + ", scene \"" + p.scene +
                 "\" vs \"" + first.scene + "\", seed " + p.seed + " vs " + first.seed +
                 ", sampler " + p.sampler + " vs " + first.sampler + ")");
    }
}

int runMerge(const MergeArgs& args) {
    if (lowercaseExtension(args.output) != ".exr")
        throw UserError(SourceLocation{args.output, "", 0, 0},
                        "the merged image is written as .exr (linear, and itself mergeable)");
    checkWritableImagePath(args.output);
    std::vector<Part> parts;
    for (const std::string& path : args.parts) parts.push_back(readPart(path));
    checkSameRender(parts);
    const Part& first = parts.front();
    const int width = first.window.fullWidth, height = first.window.fullHeight;
    const bool monteCarlo = first.integrator == "mc";
    std::vector<RenderPart> layout;
    for (const Part& p : parts) layout.push_back({p.path, p.window.rect, p.range});
    const SampleRange range = checkPartCoverage(layout, width, height, monteCarlo);
    const bool crops = std::any_of(parts.begin(), parts.end(),
                                   [](const Part& p) { return p.header.crop.has_value(); });
    const std::string mergedFrom = std::to_string(parts.size()) + " parts";

    if (!monteCarlo) {  // crops of one image: each pixel copied from the one part holding it
        Image merged(width, height);
        for (const Part& p : parts) {
            const Image image = readImage(p.path);
            checkPixelSize(p, image.width, image.height);
            const PixelRect& rect = p.window.rect;
            for (int y = rect.y0; y < rect.y1; ++y)
                for (int x = rect.x0; x < rect.x1; ++x)
                    merged.set(x, y, image.at(x - rect.x0, y - rect.y0));
        }
        ImageMetadata metadata;
        metadata.attributes = first.header.attributes;
        metadata.attributes.emplace_back("snell:merged_from", mergedFrom);
        writeImage(args.output, merged, metadata);
        std::fprintf(stderr, "wrote %s: %zu crops of the %dx%d %s render\n", args.output.c_str(),
                     parts.size(), width, height, first.integrator.c_str());
        std::printf("summary: %s, %dx%d, %zu parts\n", first.integrator.c_str(), width, height,
                    parts.size());
        return 0;
    }

    // Each pixel's ranges in increasing order, as the single run added its samples: parts sorted
    // by range, merged pixel by pixel into an empty film (PixelStats::merge of an empty pixel
    // is a copy).
    std::vector<const Part*> sorted;
    for (const Part& p : parts) sorted.push_back(&p);
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const Part* a, const Part* b) { return a->range.begin < b->range.begin; });
    Film merged(width, height);
    for (const Part* p : sorted) {
        const Film film = readFilm(p->path);
        checkPixelSize(*p, film.width(), film.height());
        const PixelRect& rect = p->window.rect;
        for (int y = rect.y0; y < rect.y1; ++y)
            for (int x = rect.x0; x < rect.x1; ++x)
                merged.pixel(static_cast<std::size_t>(y) * width + x)
                    .merge(film.pixel(static_cast<std::size_t>(y - rect.y0) * rect.width() +
                                      (x - rect.x0)));
    }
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
                           {"snell:merged_from", mergedFrom}};
    writeFilm(args.output, merged, metadata);
    std::fprintf(stderr, "wrote %s: %zu parts%s, samples %s%s\n", args.output.c_str(), parts.size(),
                 crops ? " (crops)" : "", toString(range).c_str(),
                 range.begin != 0 ? " (not starting at 0)" : "");
    std::printf("summary: %.2f spp, estimated relative RMSE %s\n", spp,
                relativeErrorText(estimate.relativeRmse, 4).c_str());
    return 0;
}

}  // namespace

Command addMergeCommand(CLI::App& app) {
    auto args = std::make_shared<MergeArgs>();
    CLI::App* sub = app.add_subcommand(
        "merge",
        "Assemble the parts of a split render into the single render: crops (render --crop "
        "X0:X1,Y0:Y1) of any renderer and Monte Carlo sample ranges (render --sample-range A:B), "
        "in any mix that gives every pixel each sample exactly once");
    sub->add_option("parts", args->parts,
                    "Parts (.exr written by snell render with --crop and/or --sample-range)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("-o,--output", args->output,
                    "Merged image (.exr; a Monte Carlo one is itself mergeable)")
        ->required();
    return [args] { return runMerge(*args); };
}

}  // namespace snell::cli
