#pragma once
// Reading snell JSON scenes (docs/scene-format.md) into a validated Scene.
//
// Every error is a UserError naming the file, the JSON path and line:column, e.g.
//   scene.json:14:21: lights[2].cutoff: expected a number of degrees in (0, 90], got -5
// Unknown keys are errors; omitted keys take the documented defaults.
#include <string>
#include <string_view>

#include "snell/scene/scene.h"

namespace snell {

// Parses scene text; `sourceName` is used in error messages and relative paths.
Scene parseScene(std::string_view text, const std::string& sourceName);

// Reads and parses a scene file; a missing or unreadable file is a UserError.
Scene loadScene(const std::string& path);

// The built-in default scene: the lecture's four light types, shadows and a mirror.
Scene defaultScene();
std::string_view defaultSceneText();

}  // namespace snell
