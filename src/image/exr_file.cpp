#include "exr_file.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <cstdint>
#include <fstream>
#include <optional>
#include <stdexcept>

namespace snell {

namespace {

// The address OpenEXR's slices want: the buffer's start moved back by the data window's
// origin, so pixel (x, y) of the window lands at base + x * xStride + y * yStride. Computed
// in integers: the moved pointer need not lie inside the buffer.
char* sliceBase(float* buffer, const Imath::Box2i& window, std::size_t xStride,
                std::size_t yStride) {
    const auto start = reinterpret_cast<std::uintptr_t>(buffer);
    const std::uintptr_t offset = static_cast<std::uintptr_t>(
        static_cast<std::intptr_t>(window.min.x * static_cast<std::intptr_t>(xStride) +
                                   window.min.y * static_cast<std::intptr_t>(yStride)));
    return reinterpret_cast<char*>(start - offset);
}

// The crop a data window inside a smaller display window stands for, in pixels from the
// display window's corner; none when the windows agree, or when the data window reaches
// outside the display window (overscan, read as the data window alone).
std::optional<CropWindow> cropOf(const Imath::Box2i& data, const Imath::Box2i& display) {
    if (data == display) return std::nullopt;
    const std::int64_t ox = display.min.x, oy = display.min.y;
    const std::int64_t fullWidth = std::int64_t{display.max.x} - ox + 1;
    const std::int64_t fullHeight = std::int64_t{display.max.y} - oy + 1;
    if (fullWidth < 1 || fullHeight < 1 || fullWidth > (1 << 20) || fullHeight > (1 << 20) ||
        data.min.x < display.min.x || data.min.y < display.min.y || data.max.x > display.max.x ||
        data.max.y > display.max.y)
        return std::nullopt;
    CropWindow crop;
    crop.fullWidth = static_cast<int>(fullWidth);
    crop.fullHeight = static_cast<int>(fullHeight);
    crop.rect = {static_cast<int>(data.min.x - ox), static_cast<int>(data.max.x - ox + 1),
                 static_cast<int>(data.min.y - oy), static_cast<int>(data.max.y - oy + 1)};
    return crop;
}

// Every string attribute of the header, and the crop its windows stand for.
ImageMetadata metadataOf(const Imf::Header& header) {
    ImageMetadata metadata;
    for (auto it = header.begin(); it != header.end(); ++it)
        if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
            metadata.attributes.emplace_back(it.name(), text->value());
    metadata.crop = cropOf(header.dataWindow(), header.displayWindow());
    return metadata;
}

}  // namespace

DecodedImage decodeExr(const std::string& path,
                       const std::function<void(const ExrLayout&)>& check) {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    const Imath::Box2i window = header.dataWindow();
    const std::int64_t width = std::int64_t{window.max.x} - window.min.x + 1;
    const std::int64_t height = std::int64_t{window.max.y} - window.min.y + 1;
    if (width <= 0 || height <= 0 || width > (1 << 20) || height > (1 << 20))
        throw std::runtime_error("a data window of " + std::to_string(width) + " x " +
                                 std::to_string(height) + " pixels");

    DecodedImage image;
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
        image.channelNames.emplace_back(it.name());
    image.channels = static_cast<int>(image.channelNames.size());
    if (image.channels == 0) throw std::runtime_error("the image has no channels");
    image.alphaChannel = image.channelIndex("A");
    if (check) {
        ExrLayout layout{image.width, image.height, image.channels, 0};
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
            layout.storedBytes += (it.channel().type == Imf::HALF ? 2u : 4u) *
                                  static_cast<std::uint64_t>(width) *
                                  static_cast<std::uint64_t>(height);
        check(layout);
    }
    image.values.resize(static_cast<std::size_t>(width * height) *
                        static_cast<std::size_t>(image.channels));

    const std::size_t xStride = sizeof(float) * static_cast<std::size_t>(image.channels);
    const std::size_t yStride = xStride * static_cast<std::size_t>(width);
    Imf::FrameBuffer frame;
    for (int c = 0; c < image.channels; ++c)
        frame.insert(
            image.channelNames[c],
            Imf::Slice(Imf::FLOAT, sliceBase(image.values.data() + c, window, xStride, yStride),
                       xStride, yStride));
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);

    image.metadata = metadataOf(header);
    return image;
}

ImageMetadata decodeExrMetadata(const std::string& path, int* width, int* height) {
    const Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    if (width) *width = window.max.x - window.min.x + 1;
    if (height) *height = window.max.y - window.min.y + 1;
    return metadataOf(file.header());
}

void writeExr(const std::string& path, int width, int height,
              const std::vector<std::string>& channelNames, const float* data,
              const ImageMetadata& metadata) {
    // A crop: its pixels as the data window, the full image as the display window.
    Imath::Box2i dataWindow(Imath::V2i(0, 0), Imath::V2i(width - 1, height - 1));
    Imath::Box2i displayWindow = dataWindow;
    if (metadata.crop) {
        const PixelRect& rect = metadata.crop->rect;
        if (rect.width() != width || rect.height() != height)
            throw std::runtime_error("the crop " + toString(rect) + " is not the image's size");
        dataWindow =
            Imath::Box2i(Imath::V2i(rect.x0, rect.y0), Imath::V2i(rect.x1 - 1, rect.y1 - 1));
        displayWindow = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(metadata.crop->fullWidth - 1,
                                                                  metadata.crop->fullHeight - 1));
    }
    Imf::Header header(displayWindow, dataWindow);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const std::string& name : channelNames)
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    for (const auto& [key, value] : metadata.attributes)
        header.insert(key, Imf::StringAttribute(value));
    const std::size_t xStride = sizeof(float) * channelNames.size();
    const std::size_t yStride = xStride * static_cast<std::size_t>(width);
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < channelNames.size(); ++c)
        // OpenEXR only reads through the slice; its interface has no const pointer.
        frame.insert(channelNames[c], Imf::Slice(Imf::FLOAT,
                                                 sliceBase(const_cast<float*>(data + c), dataWindow,
                                                           xStride, yStride),
                                                 xStride, yStride));
    // Through our own stream: OutputFile writes its line offset table in its destructor,
    // which swallows errors, so a full disk shows only in the stream's state afterwards.
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot create the file");
    {
        Imf::StdOFStream stream(out, path.c_str());
        Imf::OutputFile file(stream, header);
        file.setFrameBuffer(frame);
        file.writePixels(height);  // from the data window's first row
    }
    out.close();
    if (!out) throw std::runtime_error("cannot finish writing the file (disk full?)");
}

}  // namespace snell
