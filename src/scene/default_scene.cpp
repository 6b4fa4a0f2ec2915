#include "snell/scene/scene_loader.h"

namespace snell {

// The built-in scene: the lecture's four light types (ambient, point, spot, distant),
// each casting its own shadow, a mirror sphere, a glossy sphere and a box on a floor.
std::string_view defaultSceneText() {
    return R"({
  "camera": {"position": [0, 2.2, 7.5], "target": [0, 0.8, 0], "fov": 40,
             "width": 960, "height": 540, "spp": 4},
  "reflection_model": "lecture",
  "background": [0.05, 0.06, 0.09],
  "materials": {
    "floor":  {"ka": [0.2, 0.2, 0.2], "kd": [0.75, 0.75, 0.7], "ks": 0.1, "n": 16},
    "red":    {"ka": [0.2, 0.05, 0.05], "kd": [0.8, 0.15, 0.1], "ks": 0.6, "n": 60},
    "blue":   {"ka": [0.05, 0.05, 0.2], "kd": [0.15, 0.25, 0.8], "ks": 0.3, "n": 20},
    "mirror": {"ka": [0.02, 0.02, 0.02], "kd": [0.05, 0.05, 0.05], "ks": 0.8, "n": 200,
               "kr": [0.85, 0.85, 0.85]}
  },
  "objects": [
    {"type": "quad", "size": [14, 14], "material": "floor"},
    {"type": "sphere", "center": [-1.6, 0.8, 0], "radius": 0.8, "material": "red"},
    {"type": "sphere", "center": [0.4, 1.0, -0.8], "radius": 1.0, "material": "mirror"},
    {"type": "box", "size": [1, 1, 1], "material": "blue",
     "transform": {"translate": [2.1, 0.5, 0.6], "rotate": [0, 30, 0]}}
  ],
  "lights": [
    {"type": "ambient", "intensity": 0.12},
    {"type": "point", "position": [-3, 4, 3], "intensity": [3.2, 3.0, 2.8],
     "attenuation": "lecture", "k": 1},
    {"type": "spot", "position": [2.5, 4.5, 2.5], "direction": [-0.35, -1, -0.3],
     "cutoff": 28, "exponent": 8, "intensity": [3.6, 3.1, 2.0], "attenuation": "lecture", "k": 1},
    {"type": "distant", "direction": [0.4, -1, -0.6], "irradiance": [0.25, 0.3, 0.45]}
  ]
})";
}

Scene defaultScene() {
    return parseScene(defaultSceneText(), "<default scene>");
}

}  // namespace snell
