#pragma once
// Importing glTF 2.0 scenes (.gltf and .glb) into the same plain Scene as a snell JSON
// file (docs/gltf.md lists what is imported and how materials and lights are mapped).
//
// Everything snell cannot represent is skipped or approximated with a warning, never
// silently: other primitive modes, textures, vertex colours, skins, orthographic
// cameras, light ranges. A missing file, malformed glTF or an unsupported required
// extension is a UserError naming the file.
#include <string>
#include <vector>

#include "snell/scene/scene.h"

namespace snell {

struct GltfImport {
    Scene scene;
    std::vector<std::string> warnings;  // one line each, without a "warning:" prefix
};

// Reads `path` (.glb: binary container, anything else: JSON glTF) into a Scene in world
// space with the physical reflection model.
GltfImport importGltfScene(const std::string& path);

// The scene of importGltfScene(path); its warnings are dropped.
Scene loadGltfScene(const std::string& path);

// Whether `path` names a glTF file by its extension (.gltf or .glb, any case).
bool isGltfPath(const std::string& path);

}  // namespace snell
