#include "gltf_resources.h"

// Debian ships tinygltf as a shared library: declarations only (no TINYGLTF_IMPLEMENTATION).
#include <sys/stat.h>
#include <tiny_gltf.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "snell/core/error.h"
#include "snell/scene/gltf_loader.h"

namespace snell::gltf {

namespace fs = std::filesystem;

namespace {

std::uint32_t littleEndian32(std::string_view bytes, std::size_t offset) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
        v = (v << 8) | static_cast<unsigned char>(bytes[offset + static_cast<std::size_t>(i)]);
    return v;
}

// The percent-decoding tinygltf 2.7 applies to a URI before opening it (dlib's
// urldecode: "+" is a space, "%XY" a byte), so the check sees the path that is opened.
std::string decodeUriLikeTinygltf(const std::string& uri) {
    const auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;  // as tinygltf: a bad digit counts as 0
    };
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

// RFC 3986 scheme ("http:", "file:"): a letter, then letters, digits, "+", "-", ".".
bool hasScheme(const std::string& uri) {
    const std::size_t colon = uri.find(':');
    if (colon == std::string::npos || colon == 0) return false;
    if (!std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
    for (std::size_t i = 1; i < colon; ++i) {
        const char c = uri[i];
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.')
            return false;
    }
    return true;
}

// Where `payload` stops being base64 (RFC 4648 alphabet, "=" padding only at the end,
// no whitespace), or npos when it is valid.
std::size_t firstBadBase64(std::string_view payload) {
    std::size_t end = payload.size();
    std::size_t padding = 0;
    while (end > 0 && payload[end - 1] == '=' && padding < 2) {
        --end;
        ++padding;
    }
    for (std::size_t i = 0; i < end; ++i) {
        const char c = payload[i];
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '/') return i;
    }
    if (padding > 0 && payload.size() % 4 != 0) return payload.size();
    if (padding == 0 && payload.size() % 4 == 1) return payload.size();  // 6 bits left over
    return std::string_view::npos;
}

// The data: URI media types tinygltf 2.7 decodes (IsDataURI); any other is read as a
// file name by tinygltf.
bool tinygltfDecodes(std::string_view header) {
    for (const char* known :
         {"data:application/octet-stream;base64,", "data:application/gltf-buffer;base64,",
          "data:image/jpeg;base64,", "data:image/png;base64,", "data:image/bmp;base64,",
          "data:image/gif;base64,", "data:text/plain;base64,"})
        if (header == known) return true;
    return false;
}

// A URI as quoted in a message: a hostile one can be megabytes long.
std::string clippedUri(const std::string& uri) {
    constexpr std::size_t kMax = 200;
    return uri.size() <= kMax ? uri : uri.substr(0, kMax) + "...";
}

// A declared non-negative byte count; 1e15 written as a float counts too (capped where
// uint64 ends).
std::uint64_t byteCount(const nlohmann::json& value) {
    if (!value.is_number_float()) return value.get<std::uint64_t>();
    const double d = value.get<double>();
    return d >= 1.8e19 ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(d);
}

bool isInside(const fs::path& path, const fs::path& folder) {
    const fs::path relative = path.lexically_relative(folder);
    return !relative.empty() && *relative.begin() != "..";
}

}  // namespace

std::string limitText() {
    return std::to_string(kMaxGltfBytes >> 30) + " GiB";
}

std::string readGltfFile(const std::string& path) {
    const SourceLocation where{path, "", 0, 0};
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0)
        throw UserError(where, std::string("cannot open the glTF file: ") + std::strerror(errno));
    if (!S_ISREG(info.st_mode)) throw UserError(where, "cannot open the glTF file: not a file");
    const std::uint64_t size = static_cast<std::uint64_t>(info.st_size);
    // tinygltf 2.7 takes 32-bit sizes: a file of 4 GiB or more cannot be passed on whole.
    if (size >= kMaxGltfBytes || size > std::numeric_limits<std::uint32_t>::max())
        throw UserError(where, "the glTF file is " + std::to_string(size) +
                                   " bytes, more than snell's limit of " + limitText());
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw UserError(where, std::string("cannot open the glTF file: ") + std::strerror(errno));
    std::string bytes(static_cast<std::size_t>(size), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    if (static_cast<std::uint64_t>(in.gcount()) != size)
        throw UserError(where, "cannot read the glTF file");
    return bytes;
}

std::string_view glbJsonChunk(std::string_view bytes, const std::string& file) {
    const auto fail = [&](const std::string& message) {
        throw UserError(SourceLocation{file, "", 0, 0}, "invalid GLB: " + message);
    };
    // Binary glTF layout (spec "GLB File Format Specification"): a 12-byte header (magic,
    // version, length), then chunks of (length, type, data); the first is JSON, the
    // optional second BIN.
    if (bytes.size() < 20) fail(std::to_string(bytes.size()) + " bytes, shorter than a GLB header");
    if (bytes.substr(0, 4) != "glTF") fail("no \"glTF\" magic at the start");
    const std::uint32_t version = littleEndian32(bytes, 4);
    if (version != 2) fail("version " + std::to_string(version) + ", snell reads version 2");
    const std::uint64_t length = littleEndian32(bytes, 8);
    if (length != bytes.size())
        fail("the header says " + std::to_string(length) + " bytes, the data has " +
             std::to_string(bytes.size()));
    const std::uint64_t jsonLength = littleEndian32(bytes, 12);
    if (littleEndian32(bytes, 16) != 0x4E4F534Au) fail("the first chunk is not JSON");
    const std::uint64_t jsonEnd = 20 + jsonLength;
    if (jsonEnd > length)
        fail("the JSON chunk (" + std::to_string(jsonLength) + " bytes) runs past the end");
    if (jsonEnd + 8 <= length) {
        const std::uint64_t binLength = littleEndian32(bytes, static_cast<std::size_t>(jsonEnd));
        if (jsonEnd + 8 + binLength > length)
            fail("the second chunk (" + std::to_string(binLength) + " bytes) runs past the end");
    }
    return bytes.substr(20, static_cast<std::size_t>(jsonLength));
}

ResourceGuard::ResourceGuard(const std::string& file, std::string_view json, bool allowExternalUris,
                             std::uint64_t bytesRead)
    : file_(file),
      baseDir_(fs::path(file).parent_path().string()),
      allowExternal_(allowExternalUris),
      bytesRead_(bytesRead) {
    // tinygltf parses the same text next; a text it cannot parse is its error to report,
    // and without checked URIs no file can be read.
    const nlohmann::json root = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
    if (!root.is_object()) return;
    std::uint64_t declared = 0;
    if (auto buffers = root.find("buffers"); buffers != root.end() && buffers->is_array()) {
        for (std::size_t i = 0; i < buffers->size(); ++i) {
            const nlohmann::json& b = (*buffers)[i];
            if (!b.is_object()) continue;
            const std::string where = "buffers[" + std::to_string(i) + "]";
            if (auto n = b.find("byteLength"); n != b.end() && n->is_number() && *n >= 0) {
                const std::uint64_t length = byteCount(*n);
                if (length > kMaxGltfBytes - declared)
                    fail(where + ".byteLength", std::to_string(length) +
                                                    " bytes would bring the buffers to more than "
                                                    "snell's limit of " +
                                                    limitText());
                declared += length;
            }
            if (auto uri = b.find("uri"); uri != b.end() && uri->is_string())
                checkUri(where + ".uri", uri->get<std::string>());
        }
    }
    if (auto images = root.find("images"); images != root.end() && images->is_array()) {
        for (std::size_t i = 0; i < images->size(); ++i) {
            const nlohmann::json& image = (*images)[i];
            if (!image.is_object()) continue;
            if (auto uri = image.find("uri"); uri != image.end() && uri->is_string())
                checkUri("images[" + std::to_string(i) + "].uri", uri->get<std::string>());
        }
    }
}

void ResourceGuard::fail(const std::string& where, const std::string& message) const {
    throw UserError(SourceLocation{file_, where, 0, 0}, message);
}

void ResourceGuard::checkUri(const std::string& where, const std::string& uri) {
    if (uri.rfind("data:", 0) == 0) {
        const std::size_t comma = uri.find(',');
        const std::string_view header = std::string_view(uri).substr(0, comma + 1);
        if (comma == std::string::npos || header.size() < 13 ||
            header.substr(header.size() - 8) != ";base64,")
            fail(where, "data URI without \";base64,\": only base64 data URIs are supported");
        const std::string_view payload = std::string_view(uri).substr(comma + 1);
        if (const std::size_t bad = firstBadBase64(payload); bad != std::string_view::npos)
            fail(where, "data URI: invalid base64 at character " + std::to_string(bad) + " of " +
                            std::to_string(payload.size()));
        if (!tinygltfDecodes(header) && where.rfind("buffers", 0) == 0)
            fail(where, "data URI of media type \"" +
                            std::string(header.substr(5, header.size() - 13)) +
                            "\" (buffers: application/octet-stream or application/gltf-buffer)");
        return;
    }
    const std::string decoded = decodeUriLikeTinygltf(uri);
    if (decoded.find('\0') != std::string::npos) fail(where, "the URI contains a NUL byte");
    if (decoded.empty()) return;  // tinygltf reports the missing file
    const fs::path folder = fs::absolute(baseDir_.empty() ? "." : baseDir_).lexically_normal();
    std::error_code rootError, targetError;
    const fs::path root = fs::weakly_canonical(folder, rootError);
    const fs::path target = fs::weakly_canonical(folder / decoded, targetError);
    const std::string quoted = "\"" + clippedUri(uri) + "\"";
    if (rootError || targetError)
        fail(where, "cannot resolve URI " + quoted + ": " +
                        (rootError ? rootError : targetError).message());
    if (!allowExternal_) {
        const std::string allow = ": a glTF file may only read files in its own folder (" +
                                  root.string() + "); --allow-external-uris allows it";
        if (hasScheme(uri) || fs::path(decoded).is_absolute() || decoded[0] == '\\')
            fail(where, "absolute URI " + quoted + " refused" + allow);
        if (!isInside((folder / decoded).lexically_normal(), folder))
            fail(where, "URI " + quoted + " leads outside the folder" + allow);
        if (!isInside(target, root))
            fail(where, "URI " + quoted + " resolves through a symbolic link to " +
                            target.string() + ", outside the folder" + allow);
    }
    targets_.emplace(decoded, target.string());
    readable_.emplace(target.string(), where);
}

tinygltf::FsCallbacks ResourceGuard::callbacks() {
    return tinygltf::FsCallbacks{&ResourceGuard::fileExists, &ResourceGuard::expandFilePath,
                                 &ResourceGuard::readWholeFile, &ResourceGuard::writeWholeFile,
                                 this};
}

void ResourceGuard::throwIfRefused() const {
    if (!refusal_.empty()) throw UserError(SourceLocation{file_, "", 0, 0}, refusal_);
}

// Only the files the checked URIs resolved to exist for tinygltf.
bool ResourceGuard::fileExists(const std::string& path, void* self) {
    const ResourceGuard& guard = *static_cast<const ResourceGuard*>(self);
    if (!guard.readable_.count(path)) return false;
    std::error_code error;
    return fs::exists(path, error);
}

// tinygltf asks for a URI as written (with no base folder) and then for "./" + URI: the
// first maps to the file the URI was checked to resolve to, anything else to itself
// (which fileExists then denies). No expansion of "~" or variables.
std::string ResourceGuard::expandFilePath(const std::string& path, void* self) {
    const ResourceGuard& guard = *static_cast<const ResourceGuard*>(self);
    const auto it = guard.targets_.find(path);
    return it == guard.targets_.end() ? path : it->second;
}

bool ResourceGuard::readWholeFile(std::vector<unsigned char>* out, std::string* err,
                                  const std::string& path, void* self) {
    ResourceGuard& guard = *static_cast<ResourceGuard*>(self);
    const auto refuse = [&](const std::string& message) {
        if (guard.refusal_.empty()) guard.refusal_ = message;
        if (err) *err += message;
        return false;
    };
    const auto readable = guard.readable_.find(path);
    if (readable == guard.readable_.end())
        return refuse("refused to read " + path + " (no URI of the file resolves to it)");
    const std::string& where = readable->second;
    std::error_code error;
    if (!fs::is_regular_file(path, error))
        return refuse(where + ": " + path + " is not a regular file");
    const std::uint64_t size = fs::file_size(path, error);
    if (error) return refuse(where + ": cannot read " + path + ": " + error.message());
    if (size > kMaxGltfBytes - guard.bytesRead_)
        return refuse(where + ": " + path + " (" + std::to_string(size) +
                      " bytes) would bring the data read to more than snell's limit of " +
                      limitText());
    std::ifstream in(path, std::ios::binary);
    out->assign(static_cast<std::size_t>(size), 0);
    in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size));
    if (!in || static_cast<std::uint64_t>(in.gcount()) != size)
        return refuse(where + ": cannot read " + path);
    guard.bytesRead_ += size;
    return true;
}

bool ResourceGuard::writeWholeFile(std::string* err, const std::string&,
                                   const std::vector<unsigned char>&, void*) {
    if (err) *err += "snell never writes glTF files";
    return false;
}

}  // namespace snell::gltf
