#pragma once
// The scene a command works on: a file, or the built-in default scene.
#include <string>

#include "snell/scene/scene.h"

namespace snell::cli {

// Loads `path`, or the default scene when it is empty.
Scene loadSceneOrDefault(const std::string& path);

}  // namespace snell::cli
