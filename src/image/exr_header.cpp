#include "exr_header.h"

#include <array>
#include <filesystem>
#include <fstream>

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

std::int64_t littleEndian(const unsigned char* bytes, int size) {
    std::uint64_t v = 0;
    for (int i = size - 1; i >= 0; --i) v = (v << 8) | bytes[i];
    if (size == 4) return static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
    return static_cast<std::int64_t>(v);
}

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
