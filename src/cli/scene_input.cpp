#include "scene_input.h"

#include "snell/scene/scene_loader.h"

namespace snell::cli {

Scene loadSceneOrDefault(const std::string& path) {
    return path.empty() ? defaultScene() : loadScene(path);
}

}  // namespace snell::cli
