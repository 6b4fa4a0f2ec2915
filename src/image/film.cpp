#include "snell/image/film.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "exr_header.h"
#include "oiio_metadata.h"
#include "snell/core/error.h"
#include "snell/core/file_names.h"

namespace snell {

namespace {

// Channel layout of the film EXR, in the order written.
constexpr const char* kChannels[] = {
    "R",         "G",         "B",         "film.mean_lo.R", "film.mean_lo.G", "film.mean_lo.B",
    "film.M2.R", "film.M2.G", "film.M2.B", "film.n"};
constexpr int kChannelCount = 10;

}  // namespace

void PixelStats::merge(const PixelStats& other) {
    if (other.n == 0) return;
    if (n == 0) {
        *this = other;
        return;
    }
    const double nA = n, nB = other.n, total = nA + nB;
    const Vec3 delta = other.mean - mean;
    mean += delta * (nB / total);
    m2 += other.m2 + delta * delta * (nA * nB / total);
    n += other.n;
}

Film::Film(int width, int height)
    : width_(width),
      height_(height),
      pixels_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {}

void Film::merge(const Film& other) {
    SNELL_CHECK(other.width_ == width_ && other.height_ == height_);
    for (std::size_t i = 0; i < pixels_.size(); ++i) pixels_[i].merge(other.pixels_[i]);
}

std::uint64_t Film::totalSamples() const {
    std::uint64_t total = 0;
    for (const PixelStats& p : pixels_) total += p.n;
    return total;
}

std::uint32_t Film::minSamples() const {
    std::uint32_t least = std::numeric_limits<std::uint32_t>::max();
    for (const PixelStats& p : pixels_) least = std::min(least, p.n);
    return pixels_.empty() ? 0 : least;
}

Image Film::image() const {
    Image image(width_, height_);
    for (std::size_t i = 0; i < pixels_.size(); ++i)
        for (int c = 0; c < 3; ++c)
            image.pixels[3 * i + c] = static_cast<float>(pixels_[i].mean[c]);
    return image;
}

FilmError Film::estimateError() const {
    FilmError e;
    if (pixels_.empty()) return e;
    double sumVariance = 0.0, sumMean = 0.0;
    bool complete = true;
    std::vector<double> relative;
    relative.reserve(pixels_.size());
    for (const PixelStats& p : pixels_) {
        if (p.n < 2) complete = false;
        const Vec3 v = p.varianceOfMean();
        sumVariance += v.x + v.y + v.z;
        sumMean += p.mean.x + p.mean.y + p.mean.z;
        const double m = (std::abs(p.mean.x) + std::abs(p.mean.y) + std::abs(p.mean.z)) / 3.0;
        relative.push_back(m > 0.0 ? std::sqrt((v.x + v.y + v.z) / 3.0) / m : 0.0);
    }
    const double count = 3.0 * static_cast<double>(pixels_.size());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    e.imageMean = sumMean / count;
    e.rmse = complete ? std::sqrt(sumVariance / count) : nan;
    e.relativeRmse = complete && e.imageMean > 0.0 ? e.rmse / e.imageMean : nan;
    auto middle = relative.begin() + static_cast<std::ptrdiff_t>(relative.size() / 2);
    std::nth_element(relative.begin(), middle, relative.end());
    e.medianPixelRelativeError = complete ? *middle : nan;
    return e;
}

void writeFilm(const std::string& path, const Film& film, const ImageMetadata& metadata) {
    if (lowercaseExtension(path) != ".exr")
        throw UserError(SourceLocation{path, "", 0, 0},
                        "a partial render (--sample-range) must be written as .exr: it keeps the "
                        "film statistics");
    std::vector<float> data(film.pixelCount() * kChannelCount);
    for (std::size_t i = 0; i < film.pixelCount(); ++i) {
        const PixelStats& p = film.pixel(i);
        float* out = &data[i * kChannelCount];
        for (int c = 0; c < 3; ++c) {
            const float hi = static_cast<float>(p.mean[c]);
            out[c] = hi;
            out[3 + c] = static_cast<float>(p.mean[c] - static_cast<double>(hi));
            out[6 + c] = static_cast<float>(p.m2[c]);
        }
        out[9] = static_cast<float>(p.n);  // exact below 2^24 samples per pixel
    }
    writeExrChannels(path, film.width(), film.height(),
                     std::vector<std::string>(std::begin(kChannels), std::end(kChannels)), data,
                     metadata);
}

Film readFilm(const std::string& path, ImageMetadata* metadata) {
    // A film is always OpenEXR (writeFilm), so only the EXR reader sees the file: OIIO's
    // open() would hand a file that is not EXR to each of its ~30 other readers in turn
    // (movie decoders among them), a needless exposure for `snell merge` of foreign files.
    // The header is checked first: OpenEXR allocates whatever a header declares.
    const ExrHeaderFacts facts = checkExrHeader(path);
    auto in = OIIO::ImageInput::create("openexr");
    OIIO::ImageSpec opened;
    if (!in || !in->open(path, opened))
        throw UserError(SourceLocation{path, "", 0, 0},
                        "cannot read the image: " + (in ? in->geterror() : OIIO::geterror()));
    const OIIO::ImageSpec& spec = in->spec();
    // Find every channel by name: EXR stores channels sorted, readers may reorder them.
    int index[kChannelCount];
    for (int k = 0; k < kChannelCount; ++k) {
        auto it = std::find(spec.channelnames.begin(), spec.channelnames.end(), kChannels[k]);
        if (it == spec.channelnames.end())
            throw UserError(SourceLocation{path, "", 0, 0},
                            std::string("not a partial render: no \"") + kChannels[k] +
                                "\" channel (render it with --sample-range A:B to an .exr)");
        index[k] = static_cast<int>(it - spec.channelnames.begin());
    }
    // Before allocating: pixel data the file cannot hold is a corrupt file, not a request
    // for gigabytes.
    std::uint64_t pixelBytes = 0;
    for (int c = 0; c < spec.nchannels; ++c)
        pixelBytes += static_cast<std::uint64_t>(spec.channelformat(c).size()) *
                      static_cast<std::uint64_t>(spec.width) *
                      static_cast<std::uint64_t>(spec.height);
    if (spec.width != facts.width || spec.height != facts.height ||
        pixelBytes > maxExrPixelBytes(facts.compression, facts.fileSize))
        throw UserError(SourceLocation{path, "", 0, 0},
                        "corrupt EXR: " + std::to_string(spec.width) + " x " +
                            std::to_string(spec.height) + " pixels of " +
                            std::to_string(spec.nchannels) + " channels cannot be stored in its " +
                            std::to_string(facts.fileSize) + " bytes");
    std::vector<float> all(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
        throw UserError(SourceLocation{path, "", 0, 0}, "cannot read the image: " + in->geterror());
    Film film(spec.width, spec.height);
    for (std::size_t i = 0; i < film.pixelCount(); ++i) {
        const float* px = &all[i * static_cast<std::size_t>(spec.nchannels)];
        PixelStats& p = film.pixel(i);
        for (int c = 0; c < 3; ++c) {
            p.mean[c] = static_cast<double>(px[index[c]]) + static_cast<double>(px[index[3 + c]]);
            p.m2[c] = px[index[6 + c]];
        }
        const float n = px[index[9]];
        // In range before the conversion: a float beyond 2^32 (or infinite) converted to
        // uint32 is undefined behaviour (found by fuzzing).
        if (!(n >= 0.0f && n < 4294967296.0f) || n != std::floor(n))
            throw UserError(SourceLocation{path, "", 0, 0},
                            "corrupt film: a sample count is not a whole number in [0, 2^32)");
        p.n = static_cast<std::uint32_t>(n);
    }
    appendStringAttributes(spec, metadata);
    in->close();
    return film;
}

}  // namespace snell
