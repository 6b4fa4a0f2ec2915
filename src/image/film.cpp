#include "snell/image/film.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "exr_file.h"
#include "exr_header.h"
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
    // A film is always OpenEXR (writeFilm), so only the EXR reader sees the file. The header
    // is checked first: OpenEXR allocates whatever a header declares.
    const ExrHeaderFacts facts = checkExrHeader(path);
    auto fail = [&](const std::string& why) {
        throw UserError(SourceLocation{path, "", 0, 0}, why);
    };
    // Before allocating: pixel data the file cannot hold is a corrupt file, not a request
    // for gigabytes.
    auto checkLayout = [&](const ExrLayout& layout) {
        if (layout.width != facts.width || layout.height != facts.height ||
            layout.storedBytes > maxExrPixelBytes(facts.compression, facts.fileSize))
            fail("corrupt EXR: " + std::to_string(layout.width) + " x " +
                 std::to_string(layout.height) + " pixels of " + std::to_string(layout.channels) +
                 " channels cannot be stored in its " + std::to_string(facts.fileSize) + " bytes");
    };
    DecodedImage decoded;
    try {
        decoded = decodeExr(path, checkLayout);
    } catch (const UserError&) {
        throw;
    } catch (const std::exception& e) {
        fail(std::string("cannot read the image: ") + e.what());
    }
    // Every channel by name: EXR stores channels sorted by name.
    int index[kChannelCount];
    for (int k = 0; k < kChannelCount; ++k) {
        index[k] = decoded.channelIndex(kChannels[k]);
        if (index[k] < 0)
            fail(std::string("not a partial render: no \"") + kChannels[k] +
                 "\" channel (render it with --sample-range A:B to an .exr)");
    }
    Film film(decoded.width, decoded.height);
    const auto stride = static_cast<std::size_t>(decoded.channels);
    for (std::size_t i = 0; i < film.pixelCount(); ++i) {
        const float* px = &decoded.values[i * stride];
        PixelStats& p = film.pixel(i);
        for (int c = 0; c < 3; ++c) {
            p.mean[c] = static_cast<double>(px[index[c]]) + static_cast<double>(px[index[3 + c]]);
            p.m2[c] = px[index[6 + c]];
        }
        const float n = px[index[9]];
        // In range before the conversion: a float beyond 2^32 (or infinite) converted to
        // uint32 is undefined behaviour (found by fuzzing).
        if (!(n >= 0.0f && n < 4294967296.0f) || n != std::floor(n))
            fail("corrupt film: a sample count is not a whole number in [0, 2^32)");
        p.n = static_cast<std::uint32_t>(n);
    }
    if (metadata) {
        metadata->attributes.insert(metadata->attributes.end(), decoded.metadata.attributes.begin(),
                                    decoded.metadata.attributes.end());
        metadata->crop = decoded.metadata.crop;
    }
    return film;
}

}  // namespace snell
