#include "snell/image/image.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "exr_file.h"
#include "exr_header.h"
#include "png_file.h"
#include "snell/core/error.h"
#include "snell/core/file_names.h"
#include "snell/image/image_file.h"

namespace snell {

namespace {

enum class FileKind { Png, Exr };

FileKind kindOf(const std::string& path) {
    const std::string ext = lowercaseExtension(path);
    if (ext == ".png") return FileKind::Png;
    if (ext == ".exr") return FileKind::Exr;
    throw UserError(
        SourceLocation{path, "", 0, 0},
        "unknown image format \"" + ext + "\" (use .png for viewing or .exr for linear data)");
}

std::filesystem::path folderOf(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    return parent.empty() ? std::filesystem::path(".") : parent;
}

}  // namespace

double srgbEncode(double linear) {
    if (linear <= 0.0031308) return 12.92 * linear;
    return 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

double srgbDecode(double encoded) {
    if (encoded <= 0.04045) return encoded / 12.92;
    return std::pow((encoded + 0.055) / 1.055, 2.4);
}

Image cropImage(const Image& image, const PixelRect& rect) {
    SNELL_CHECK(!rect.empty() && PixelRect::whole(image.width, image.height).contains(rect));
    Image out(rect.width(), rect.height());
    for (int y = rect.y0; y < rect.y1; ++y)
        std::copy_n(
            image.pixels.begin() + 3 * (static_cast<std::ptrdiff_t>(y) * image.width + rect.x0),
            3 * rect.width(),
            out.pixels.begin() + 3 * static_cast<std::ptrdiff_t>(y - rect.y0) * out.width);
    return out;
}

void checkWritableImagePath(const std::string& path) {
    kindOf(path);
    const std::filesystem::path folder = folderOf(path);
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec))
        throw UserError(SourceLocation{path, "", 0, 0}, "cannot write the image: folder \"" +
                                                            folder.string() + "\" does not exist");
    if (access(folder.c_str(), W_OK) != 0)
        throw UserError(SourceLocation{path, "", 0, 0}, "cannot write the image: folder \"" +
                                                            folder.string() + "\" is not writable");
}

namespace {

// Flushes the file at `path` to the disk: a full disk can surface only when the data
// reaches it (delayed allocation), and fsync reports it while the previous image is still
// untouched. False with errno set.
bool syncToDisk(const std::string& path) {
    const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    if (fsync(fd) != 0) {
        const int error = errno;
        close(fd);
        errno = error;
        return false;
    }
    return close(fd) == 0;
}

// Writes the file through `write` to a temporary name in the target's folder (libpng and
// OpenEXR check every write: tests/fault_test.cpp), flushes it to the disk, then renames it
// over the target: the rename is atomic, so a failure never leaves a truncated image behind,
// nor touches an image already there.
template <typename Write>
void writeViaTemporary(const std::string& path, Write&& write) {
    checkWritableImagePath(path);
    const std::filesystem::path target(path);
    std::string temporaryName =
        ".";  // built by appending: GCC 12 warns falsely on operator+ chains
    temporaryName += target.stem().string();
    temporaryName += ".tmp-" + std::to_string(getpid());
    temporaryName += target.extension().string();
    const std::string temporary = (folderOf(path) / temporaryName).string();
    auto fail = [&](const std::string& why) {
        std::remove(temporary.c_str());
        throw UserError(SourceLocation{path, "", 0, 0}, "cannot write the image: " + why);
    };
    try {
        write(temporary);
    } catch (const std::exception& e) {
        fail(e.what());
    }
    if (!syncToDisk(temporary)) fail(std::strerror(errno));
    std::error_code ec;
    std::filesystem::rename(temporary, target, ec);
    if (ec) fail(ec.message());
}

}  // namespace

void writeImage(const std::string& path, const Image& image, const ImageMetadata& metadata) {
    if (kindOf(path) == FileKind::Exr) {
        writeExrChannels(path, image.width, image.height, {"R", "G", "B"}, image.pixels, metadata);
        return;
    }
    std::vector<std::uint8_t> encoded(image.pixels.size());
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        const double v =
            std::isfinite(image.pixels[i]) ? srgbEncode(std::max(0.0f, image.pixels[i])) : 0.0;
        encoded[i] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
    }
    writeViaTemporary(path, [&](const std::string& temporary) {
        writePng(temporary, image.width, image.height, encoded.data(), metadata);
    });
}

Image displayImage(const Image& image, const DisplayTransform& display) {
    if (display.identity()) return image;
    Image out(image.width, image.height);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) out.set(x, y, displayColor(display, image.at(x, y)));
    return out;
}

void recordDisplayTransform(const DisplayTransform& display, bool applied,
                            ImageMetadata& metadata) {
    if (display.identity()) return;
    char ev[32];
    std::snprintf(ev, sizeof ev, "%g", display.exposure);
    metadata.attributes.emplace_back("snell:exposure", ev);
    metadata.attributes.emplace_back("snell:tonemap", toString(display.curve));
    metadata.attributes.emplace_back(
        "snell:display",
        applied ? "applied to these pixels" : "not applied: the pixels are linear scene values");
}

bool isDisplayImagePath(const std::string& path) {
    return kindOf(path) == FileKind::Png;
}

Image displayImageFor(const std::string& path, const Image& image,
                      const DisplayTransform& display) {
    return isDisplayImagePath(path) ? displayImage(image, display) : image;
}

void writeRender(const std::string& path, const Image& image, const DisplayTransform& display,
                 ImageMetadata metadata) {
    recordDisplayTransform(display, isDisplayImagePath(path), metadata);
    writeImage(path, displayImageFor(path, image, display), metadata);
}

void writeExrChannels(const std::string& path, int width, int height,
                      const std::vector<std::string>& channelNames, const std::vector<float>& data,
                      const ImageMetadata& metadata) {
    if (kindOf(path) != FileKind::Exr)
        throw UserError(SourceLocation{path, "", 0, 0},
                        "this image must be written as .exr: it holds more than RGB");
    SNELL_CHECK(data.size() == static_cast<std::size_t>(width) * height * channelNames.size());
    writeViaTemporary(path, [&](const std::string& temporary) {
        writeExr(temporary, width, height, channelNames, data.data(), metadata);
    });
}

ImageMetadata readExrMetadata(const std::string& path, int* width, int* height) {
    checkExrHeader(path);  // OpenEXR allocates what a header declares: check it first
    try {
        return decodeExrMetadata(path, width, height);
    } catch (const std::exception& e) {
        throw UserError(SourceLocation{path, "", 0, 0},
                        std::string("cannot read the image: ") + e.what());
    }
}

Image readImage(const std::string& path, ImageMetadata* metadata) {
    const DecodedImage decoded = decodeImageFile(path);
    // R, G, B by name (EXR stores channels sorted by name), else grey from Y or the first
    // channel.
    int source[3] = {decoded.channelIndex("R"), decoded.channelIndex("G"),
                     decoded.channelIndex("B")};
    if (source[0] < 0 || source[1] < 0 || source[2] < 0) {
        const int grey = std::max(decoded.channelIndex("Y"), 0);
        source[0] = source[1] = source[2] = grey;
    }
    Image image(decoded.width, decoded.height);
    const auto pixels = static_cast<std::size_t>(decoded.width) * decoded.height;
    for (std::size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 3; ++c) {
            const float v = decoded.values[p * decoded.channels + source[c]];
            image.pixels[3 * p + c] =
                decoded.displayEncoded ? static_cast<float>(srgbDecode(v)) : v;
        }
    }
    if (metadata) {
        metadata->attributes.insert(metadata->attributes.end(), decoded.metadata.attributes.begin(),
                                    decoded.metadata.attributes.end());
        metadata->crop = decoded.metadata.crop;
    }
    return image;
}

}  // namespace snell
