#pragma once
// Decoding the textures a scene uses, and only those (docs/design.md, "The plan"): a
// texture referenced by no material in use is never read, mip pyramids are built only for
// filters that need them, and textures of one file share its texels.
#include <iosfwd>

#include "snell/scene/scene.h"

namespace snell {

// Decodes every texture referenced by a material some object uses, or by the environment,
// that is not decoded yet. Throws UserError naming the scene and the texture's key.
void decodeTextures(Scene& scene);

// Sets every texture's filter (`snell render --texture-filter`) and decodes again those that
// now need a mip pyramid they lack.
void overrideTextureFilter(Scene& scene, TextureFilter filter);

// Whether a texture is in use (referenced by a used material or the environment).
std::vector<bool> texturesInUse(const Scene& scene);

// One line per texture in use: where it is defined, file or checker, size, filter, memory.
void printTextures(std::ostream& os, const Scene& scene);

}  // namespace snell
