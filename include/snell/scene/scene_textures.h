#pragma once
// Decoding the textures a scene uses, and only those (docs/design.md, "The plan"): a
// texture referenced by no material in use is never read, mip pyramids and the area filter's
// tables are built only for filters that need them, and every texture of one image and
// colour space shares its texels (TexelPyramid), whatever its filter, wrap, uv transform or
// channel: an image is decoded once.
#include <iosfwd>

#include "snell/scene/scene.h"

namespace snell {

// Decodes every texture referenced by a material some object uses, or by the environment,
// that is not decoded yet. Throws UserError naming the scene and the texture's key.
void decodeTextures(Scene& scene);

// Sets every texture's filter (`snell render --texture-filter`) and builds the mip pyramids
// and area tables the filter now needs.
void overrideTextureFilter(Scene& scene, TextureFilter filter);

// Whether a texture is in use (referenced by a used material or the environment).
std::vector<bool> texturesInUse(const Scene& scene);

// One line per texture in use: where it is defined, file or checker, size, filter, memory.
void printTextures(std::ostream& os, const Scene& scene);

}  // namespace snell
