#pragma once
// What a glTF import may read (private to the glTF importer): the file's own bytes, its
// base64 data: URIs, and the buffer and image files its URIs name inside the glTF
// file's own folder, nothing else.
//
// A render service that accepts user files must not read outside them. A URI that is
// absolute (/etc/passwd, file:///etc/passwd), climbs out of the folder (../../x, also
// percent-encoded as tinygltf decodes it) or leaves it through a symbolic link is refused
// with a UserError, unless `allowExternalUris` (snell's --allow-external-uris).
// Enforcement is in tinygltf's own file-system callbacks (tinygltf::FsCallbacks): tinygltf
// is given no base folder, so it asks for each URI as written (percent-decoded); the
// callbacks map it to the file the check resolved it to, open nothing else (not even
// tinygltf's second guess in the working folder), only regular files, and never write.
//
// Sizes: the glTF file and every file it reads are held to kMaxGltfBytes in total,
// checked against the real file size before a byte is read; the buffers' declared
// byteLength must fit the same limit. Data URIs must be valid base64 (tinygltf's decoder
// stops silently at the first bad character).
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace tinygltf {
struct FsCallbacks;
}

namespace snell::gltf {

// "4 GiB": the limit as written in messages.
std::string limitText();

// The whole file at `path` (a regular file of less than kMaxGltfBytes); UserError otherwise.
std::string readGltfFile(const std::string& path);

// The JSON chunk of a GLB container, after checking the container's layout (magic,
// version 2, total length equal to the data's, chunks within it: tinygltf 2.7 trusts
// the BIN chunk's length and could read 8 bytes past the end).
std::string_view glbJsonChunk(std::string_view bytes, const std::string& file);

class ResourceGuard {
  public:
    // Checks the URIs and declared sizes in `json` (the glTF JSON of `file`, whose
    // `bytesRead` bytes count against the limit) and remembers the files they may read.
    ResourceGuard(const std::string& file, std::string_view json, bool allowExternalUris,
                  std::uint64_t bytesRead);
    ResourceGuard(const ResourceGuard&) = delete;
    ResourceGuard& operator=(const ResourceGuard&) = delete;

    // tinygltf's file-system callbacks, bound to this guard (which must outlive the load);
    // pass tinygltf an empty base_dir.
    tinygltf::FsCallbacks callbacks();
    // Throws the first read the callbacks refused during the load, if any (tinygltf only
    // warns about an unreadable image, and words a refusal as "file not found").
    void throwIfRefused() const;

  private:
    [[noreturn]] void fail(const std::string& where, const std::string& message) const;
    void checkUri(const std::string& where, const std::string& uri);
    static bool fileExists(const std::string& path, void* self);
    static std::string expandFilePath(const std::string& path, void* self);
    static bool readWholeFile(std::vector<unsigned char>* out, std::string* err,
                              const std::string& path, void* self);
    static bool writeWholeFile(std::string* err, const std::string& path,
                               const std::vector<unsigned char>& contents, void* self);

    std::string file_;
    std::string baseDir_;  // the glTF file's folder ("" for the working folder)
    bool allowExternal_ = false;
    std::uint64_t bytesRead_ = 0;
    std::map<std::string, std::string> targets_;   // decoded URI -> the file it resolved to
    std::map<std::string, std::string> readable_;  // that file -> "buffers[1].uri"
    std::string refusal_;                          // the first refused read, if any
};

}  // namespace snell::gltf
