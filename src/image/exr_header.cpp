#include "exr_header.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <vector>

#include "snell/core/error.h"

namespace snell {

namespace {

constexpr const char* kCompressionNames[] = {"none",  "rle", "zips", "zip",  "piz",
                                             "pxr24", "b44", "b44a", "dwaa", "dwab"};

// Scanlines per chunk by compression (OpenEXR's ImfCompression.h).
int linesPerChunk(int compression) {
    switch (compression) {
        case 3:  // zip
            return 16;
        case 4:  // piz
            return 32;
        default:  // none, rle, zips
            return 1;
    }
}

// The sizes of OpenEXR's fixed-size attribute types ("OpenEXR File Layout", attribute
// types). OpenEXR reads such a value with its own size whatever the file declares, so a
// wrong declared size would desynchronise it from the header: it must match.
std::int64_t fixedSizeOf(const std::string& type) {
    static const std::pair<const char*, int> sizes[] = {{"box2i", 16},
                                                        {"box2f", 16},
                                                        {"chromaticities", 32},
                                                        {"compression", 1},
                                                        {"deepImageState", 1},
                                                        {"double", 8},
                                                        {"envmap", 1},
                                                        {"float", 4},
                                                        {"int", 4},
                                                        {"keycode", 28},
                                                        {"lineOrder", 1},
                                                        {"m33f", 36},
                                                        {"m33d", 72},
                                                        {"m44f", 64},
                                                        {"m44d", 128},
                                                        {"rational", 8},
                                                        {"tiledesc", 9},
                                                        {"timecode", 8},
                                                        {"v2i", 8},
                                                        {"v2f", 8},
                                                        {"v2d", 16},
                                                        {"v3i", 12},
                                                        {"v3f", 12},
                                                        {"v3d", 24}};
    for (const auto& [name, size] : sizes)
        if (type == name) return size;
    return -1;
}

std::int64_t littleEndian(const unsigned char* bytes, int size) {
    std::uint64_t v = 0;
    for (int i = size - 1; i >= 0; --i) v = (v << 8) | bytes[i];
    if (size == 4) return static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
    return static_cast<std::int64_t>(v);
}

class HeaderReader;
void checkVariableValue(const HeaderReader& r, const std::string& name, const std::string& type,
                        const std::vector<unsigned char>& value);

class HeaderReader {
  public:
    HeaderReader(const std::string& path, std::uint64_t size)
        : path_(path), in_(path, std::ios::binary), size_(size) {
        if (!in_) fail("cannot open the image");
    }

    [[noreturn]] void fail(const std::string& message) const {
        throw UserError(SourceLocation{path_, "", 0, 0}, message);
    }
    std::uint64_t position() const { return position_; }
    std::uint64_t remaining() const { return size_ - position_; }

    void read(unsigned char* out, std::uint64_t n, const char* what) {
        if (n > remaining())
            fail(std::string("not a valid EXR file: truncated in the header (") + what + ")");
        in_.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n));
        if (!in_) fail("cannot read the image");
        position_ += n;
    }
    void skip(std::uint64_t n) {
        in_.seekg(static_cast<std::streamoff>(n), std::ios::cur);
        position_ += n;
    }
    // A NUL-terminated name of at most `limit` characters.
    std::string name(std::size_t limit, const char* what) {
        std::string out;
        unsigned char c = 0;
        for (read(&c, 1, what); c != 0; read(&c, 1, what)) {
            if (out.size() == limit)
                fail(std::string("not a valid EXR file: a ") + what + " longer than " +
                     std::to_string(limit) + " characters");
            out += static_cast<char>(c);
        }
        return out;
    }

  private:
    std::string path_;
    std::ifstream in_;
    std::uint64_t size_ = 0;
    std::uint64_t position_ = 0;
};

// The structure inside a variable-size value must end exactly at its declared size:
// OpenEXR reads channel names up to a NUL, and string and preview sizes from the value.
void checkVariableValue(const HeaderReader& r, const std::string& name, const std::string& type,
                        const std::vector<unsigned char>& value) {
    const auto fail = [&](const std::string& what) {
        r.fail("not a valid EXR file: attribute \"" + name + "\" (" + type + "): " + what);
    };
    const std::size_t size = value.size();
    std::size_t pos = 0;
    if (type == "chlist") {
        // Entries of name\0, int32 pixel type, uchar linear, 3 reserved, int32 x and y
        // sampling; a NUL ends the list.
        for (;;) {
            if (pos >= size) fail("the channel list has no end");
            if (value[pos] == 0) break;
            const std::size_t end = static_cast<std::size_t>(
                std::find(value.begin() + static_cast<std::ptrdiff_t>(pos), value.end(), 0) -
                value.begin());
            if (end == size || end - pos > 255 || size - end - 1 < 16)
                fail("a channel entry runs past the value");
            const unsigned char* entry = value.data() + end + 1;
            const std::int64_t pixelType = littleEndian(entry, 4);
            if (pixelType < 0 || pixelType > 2) fail("pixel type " + std::to_string(pixelType));
            if (littleEndian(entry + 8, 4) < 1 || littleEndian(entry + 12, 4) < 1)
                fail("a sampling rate below 1");
            pos = end + 17;
        }
        if (pos + 1 != size) fail("bytes after the end of the channel list");
    } else if (type == "stringvector") {
        while (pos < size) {
            if (size - pos < 4) fail("a string length runs past the value");
            const std::int64_t length = littleEndian(value.data() + pos, 4);
            pos += 4;
            if (length < 0 || static_cast<std::uint64_t>(length) > size - pos)
                fail("a string of " + std::to_string(length) + " bytes runs past the value");
            pos += static_cast<std::size_t>(length);
        }
    } else {  // preview: uint32 width, height, then 4 bytes a pixel
        if (size < 8) fail("shorter than its width and height");
        const std::uint64_t w = static_cast<std::uint32_t>(littleEndian(value.data(), 4));
        const std::uint64_t h = static_cast<std::uint32_t>(littleEndian(value.data() + 4, 4));
        const std::uint64_t pixels = size - 8;
        const bool fits =
            w == 0 || h == 0 ? pixels == 0 : h <= pixels / 4 / w && w * h * 4 == pixels;
        if (!fits)
            fail(std::to_string(w) + " x " + std::to_string(h) + " pixels in " +
                 std::to_string(size - 8) + " bytes");
    }
}

}  // namespace

ExrHeaderFacts checkExrHeader(const std::string& path) {
    std::error_code error;
    const std::uint64_t size = std::filesystem::file_size(path, error);
    if (error)
        throw UserError(SourceLocation{path, "", 0, 0},
                        "cannot read the image: " + error.message());
    HeaderReader r(path, size);
    std::array<unsigned char, 16> word{};
    r.read(word.data(), 8, "magic number");
    if (word[0] != 0x76 || word[1] != 0x2f || word[2] != 0x31 || word[3] != 0x01)
        r.fail("not an EXR file (no OpenEXR magic number)");
    const std::int64_t version = littleEndian(word.data() + 4, 4);
    if ((version & 0xff) != 2)
        r.fail("unsupported EXR version " + std::to_string(version & 0xff) + " (2 expected)");
    if (version & (0x800 | 0x1000))
        r.fail("a deep or multi-part EXR file: a film is a single-part image");
    const bool tiled = (version & 0x200) != 0;
    const std::size_t nameLimit = (version & 0x400) ? 255 : 31;

    ExrHeaderFacts facts;
    facts.fileSize = size;
    bool hasWindow = false, hasCompression = false, hasTiles = false;
    std::int64_t tileWidth = 0, tileHeight = 0;
    for (;;) {
        const std::string name = r.name(nameLimit, "attribute name");
        if (name.empty()) break;
        const std::string type = r.name(nameLimit, "attribute type");
        r.read(word.data(), 4, "attribute size");
        const std::int64_t bytes = littleEndian(word.data(), 4);
        if (bytes < 0 || static_cast<std::uint64_t>(bytes) > r.remaining())
            r.fail("not a valid EXR file: attribute \"" + name + "\" declares " +
                   std::to_string(bytes) + " bytes, more than the " +
                   std::to_string(r.remaining()) + " left in the file");
        const std::uint64_t n = static_cast<std::uint64_t>(bytes);
        if (const std::int64_t fixed = fixedSizeOf(type); fixed >= 0 && fixed != bytes)
            r.fail("not a valid EXR file: attribute \"" + name + "\" of type " + type + " has " +
                   std::to_string(bytes) + " bytes, not " + std::to_string(fixed));
        if (type == "chlist" || type == "stringvector" || type == "preview") {
            std::vector<unsigned char> value(n);
            r.read(value.data(), n, "attribute value");
            checkVariableValue(r, name, type, value);
            continue;
        }
        if (name == "dataWindow" && type == "box2i" && n == 16) {
            r.read(word.data(), 16, "dataWindow");
            const std::int64_t x0 = littleEndian(word.data(), 4);
            const std::int64_t y0 = littleEndian(word.data() + 4, 4);
            const std::int64_t x1 = littleEndian(word.data() + 8, 4);
            const std::int64_t y1 = littleEndian(word.data() + 12, 4);
            const std::int64_t w = x1 - x0 + 1, h = y1 - y0 + 1;
            if (w < 1 || h < 1 || w > kMaxExrSide || h > kMaxExrSide)
                r.fail("the image is " + std::to_string(w) + " x " + std::to_string(h) +
                       " pixels; snell reads 1 to " + std::to_string(kMaxExrSide) +
                       " pixels a side");
            facts.width = static_cast<int>(w);
            facts.height = static_cast<int>(h);
            hasWindow = true;
        } else if (name == "compression" && type == "compression" && n == 1) {
            r.read(word.data(), 1, "compression");
            facts.compression = word[0];
            hasCompression = true;
        } else if (name == "tiles" && type == "tiledesc" && n == 9) {
            r.read(word.data(), 9, "tiles");
            tileWidth =
                static_cast<std::int64_t>(static_cast<std::uint32_t>(littleEndian(word.data(), 4)));
            tileHeight = static_cast<std::int64_t>(
                static_cast<std::uint32_t>(littleEndian(word.data() + 4, 4)));
            if ((word[8] & 0x0f) != 0) r.fail("a mipmapped or ripmapped EXR: a film has one level");
            hasTiles = true;
        } else {
            r.skip(n);
        }
    }
    if (!hasWindow || !hasCompression)
        r.fail("not a valid EXR file: no dataWindow or compression attribute");
    if (facts.compression > 4)
        r.fail(std::string("lossy or unknown EXR compression ") +
               (facts.compression < 10 ? kCompressionNames[facts.compression] : "(unknown)") +
               ": a film's statistics need none, rle, zips, zip or piz");
    std::uint64_t chunks = 0;
    if (tiled) {
        if (!hasTiles || tileWidth < 1 || tileHeight < 1)
            r.fail("not a valid EXR file: a tiled image without a valid tile size");
        chunks = static_cast<std::uint64_t>((facts.width + tileWidth - 1) / tileWidth) *
                 static_cast<std::uint64_t>((facts.height + tileHeight - 1) / tileHeight);
    } else {
        const int lines = linesPerChunk(facts.compression);
        chunks = static_cast<std::uint64_t>((facts.height + lines - 1) / lines);
    }
    if (chunks * 8 > r.remaining())
        r.fail("truncated EXR file: its " + std::to_string(chunks) +
               " chunks need an offset table of " + std::to_string(chunks * 8) + " bytes, " +
               std::to_string(r.remaining()) + " are left");
    return facts;
}

std::uint64_t maxExrPixelBytes(int compression, std::uint64_t fileSize) {
    switch (compression) {
        case 0:  // none: the pixels are the file
            return fileSize;
        case 1:  // rle: a count byte and a value byte stand for a run of at most 127
            return 64 * fileSize;
        default:
            // zips, zip: deflate expands at most 1032:1 (zlib's "technical details"); piz's
            // wavelet + Huffman with run-length codes stays below that.
            return 1032 * fileSize;
    }
}

}  // namespace snell
