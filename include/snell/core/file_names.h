#pragma once
// File-name helpers shared by the loaders and writers.
#include <algorithm>
#include <filesystem>
#include <string>

namespace snell {

// The extension of `path`, with its dot, in lower case: "scene.GLTF" -> ".gltf"; "" if none.
inline std::string lowercaseExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace snell
