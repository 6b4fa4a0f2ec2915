#include "snell/scene/scene_textures.h"

#include <map>
#include <ostream>
#include <tuple>

#include "snell/core/error.h"

namespace snell {

std::vector<bool> texturesInUse(const Scene& scene) {
    std::vector<bool> used(scene.textures.size(), false);
    std::vector<bool> materialUsed(scene.materials.size(), false);
    for (const Object& o : scene.objects) materialUsed[static_cast<std::size_t>(o.material)] = true;
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
        if (!materialUsed[m]) continue;
        for (int t : scene.materials[m].textures)
            if (t >= 0) used[static_cast<std::size_t>(t)] = true;
        if (const int t = scene.materials[m].relief.texture; t >= 0)
            used[static_cast<std::size_t>(t)] = true;
        if (scene.materials[m].opacityTexture >= 0)
            used[static_cast<std::size_t>(scene.materials[m].opacityTexture)] = true;
    }
    if (scene.environment) used[static_cast<std::size_t>(scene.environment->texture)] = true;
    return used;
}

namespace {

// What decides an image's texels: the file (or, for files held in memory by glTF, the
// address of their bytes) and the colour space it is decoded with. Filter, wrap, uv transform
// and channel are each texture's own and read the same texels.
using TexelKey = std::tuple<std::string, const std::string*, TextureColorspace>;

TexelKey texelKey(const TextureSpec& t) {
    return {t.file, t.encoded.get(), t.colorspace};
}

// An image texture whose texels came from elsewhere (a program's own TexelImage) names no
// image to share.
bool namesImage(const TextureSpec& t) {
    return t.source == TextureSpec::Source::Image && (!t.file.empty() || t.encoded);
}

// What the textures of one image need built beside its texels.
struct TexelNeeds {
    bool mipmaps = false, areaTables = false;

    void add(const TextureSpec& t) {
        mipmaps |= t.needsMipmaps();
        areaTables |= t.needsAreaTables();
    }
    bool metBy(const TexelPyramid& texels) const {
        return (texels.hasMipmaps() || !mipmaps) && (texels.hasAreaTables() || !areaTables);
    }
};

std::shared_ptr<const TexelPyramid> buildTexels(TexelImage image, const TexelNeeds& needs) {
    return std::make_shared<const TexelPyramid>(std::move(image), needs.mipmaps,
                                                needs.areaTables);
}

}  // namespace

void decodeTextures(Scene& scene) {
    const std::vector<bool> used = texturesInUse(scene);
    // One decode per (image, colour space), with the mip pyramid and the area tables when
    // any of its textures needs them; texels decoded before (an earlier call) are kept when
    // they suffice, and every texture of the image then reads the same ones.
    std::map<TexelKey, TexelNeeds> needs;
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        const TextureSpec& t = scene.textures[i];
        if (namesImage(t) && (used[i] || t.texels)) needs[texelKey(t)].add(t);
    }
    std::map<TexelKey, std::shared_ptr<const TexelPyramid>> decoded;
    for (const TextureSpec& t : scene.textures)
        if (t.texels && namesImage(t) && needs[texelKey(t)].metBy(*t.texels->texels()))
            decoded[texelKey(t)] = t.texels->texels();
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        TextureSpec& t = scene.textures[i];
        if (t.analytic() || !(used[i] || t.texels)) continue;
        if (namesImage(t)) {
            const TexelKey key = texelKey(t);
            auto& texels = decoded[key];
            if (!texels) {
                try {
                    texels = buildTexels(loadTexelImage(t.file, t.colorspace, t.encoded.get()),
                                         needs[key]);
                } catch (const UserError& e) {
                    throw UserError(SourceLocation{scene.source, t.origin, 0, 0}, e.what());
                }
            }
            if (!t.texels || t.texels->texels() != texels)
                t.texels = std::make_shared<const ImageTexture>(texels, t.wrap);
            continue;
        }
        if (t.source == TextureSpec::Source::Image) continue;  // texels given, no image named
        // Generated texels (baked noise, the checker), per texture.
        TexelNeeds own;
        own.add(t);
        if (t.texels && own.metBy(*t.texels->texels())) continue;
        if (t.source == TextureSpec::Source::Noise)
            t.texels = std::make_shared<const ImageTexture>(buildTexels(bakeNoiseTexels(t), own),
                                                            t.wrap);
        else
            t.texels = std::make_shared<const ImageTexture>(
                buildTexels(checkerTexels(t.colors[0], t.colors[1]), own), TextureWrap::Repeat);
    }
}

void overrideTextureFilter(Scene& scene, TextureFilter filter) {
    for (TextureSpec& t : scene.textures) t.filter = filter;
    decodeTextures(scene);  // builds the pyramids and tables the filter needs
}

void printTextures(std::ostream& os, const Scene& scene) {
    const std::vector<bool> used = texturesInUse(scene);
    std::size_t count = 0, bytes = 0;
    std::vector<const TexelPyramid*> counted;  // shared texels count once
    for (std::size_t i = 0; i < scene.textures.size(); ++i) count += used[i];
    os << "textures: " << count << " in use";
    if (count < scene.textures.size())
        os << ", " << scene.textures.size() - count << " not decoded (no object uses them)";
    os << "\n";
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        if (!used[i]) continue;
        const TextureSpec& t = scene.textures[i];
        os << "  " << t.origin << ": ";
        switch (t.source) {
            case TextureSpec::Source::Image:
                os << t.file;
                break;
            case TextureSpec::Source::Checker:
                os << "checker";
                break;
            case TextureSpec::Source::Noise:
                os << (t.noise.ridged ? "ridged" : "fbm") << " noise, " << t.noise.octaves
                   << " octaves, seed " << t.noise.seed;
                if (t.analytic()) {
                    os << ", analytic (band-limited by the pixel footprint)\n";
                    continue;
                }
                os << ", baked";
                break;
        }
        if (t.texels) {
            os << ", " << t.texels->width() << "x" << t.texels->height() << " texels";
            if (std::find(counted.begin(), counted.end(), t.texels->texels().get()) ==
                counted.end()) {
                counted.push_back(t.texels->texels().get());
                bytes += t.texels->bytes();
            }
        }
        os << ", filter " << toString(t.filter) << ", wrap " << toString(t.wrap)
           << (t.texels && t.texels->hasMipmaps() ? ", mip-mapped" : "");
        if (t.uvSet > 0) os << ", uv set " << t.uvSet;
        os << "\n";
    }
    if (count > 0) os << "  texel memory: " << bytes << " bytes\n";
}

}  // namespace snell
