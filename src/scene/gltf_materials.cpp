#include "gltf_materials.h"

// Debian ships tinygltf as a shared library: declarations only (see gltf_loader.cpp).
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "snell/core/error.h"

namespace snell::gltf {

namespace {

// glTF sampler constants (glTF 2.0, "Samplers"; the OpenGL enums).
constexpr int kNearest = 9728, kLinear = 9729;
constexpr int kRepeat = 10497, kClampToEdge = 33071, kMirroredRepeat = 33648;

std::string num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return buffer;
}

Color factor3(const std::vector<double>& v, Color fallback) {
    return v.size() >= 3 ? Color(v[0], v[1], v[2]) : fallback;
}

const tinygltf::Value* extension(const tinygltf::ExtensionMap& extensions, const char* name) {
    const auto it = extensions.find(name);
    return it != extensions.end() && it->second.IsObject() ? &it->second : nullptr;
}

double number(const tinygltf::Value* object, const char* key, double fallback) {
    if (!object || !object->Has(key)) return fallback;
    const tinygltf::Value& v = object->Get(key);
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

// An integer member (an index, a texCoord): `fallback` unless a whole number in int's range.
int integer(const tinygltf::Value* object, const char* key, int fallback) {
    const double v = number(object, key, fallback);
    if (!(v >= -1.0 && v <= 1e9) || v != std::floor(v)) return fallback;
    return static_cast<int>(v);
}

Color color3(const tinygltf::Value* object, const char* key, Color fallback) {
    if (!object || !object->Has(key)) return fallback;
    const tinygltf::Value& v = object->Get(key);
    if (!v.IsArray() || v.ArrayLen() != 3) return fallback;
    Color c;
    for (int i = 0; i < 3; ++i) {
        if (!v.Get(i).IsNumber()) return fallback;
        c[i] = v.Get(i).GetNumberAsDouble();
    }
    return c;
}

TextureWrap wrapOf(int mode) {
    switch (mode) {
        case kClampToEdge:
            return TextureWrap::Clamp;
        case kMirroredRepeat:
            return TextureWrap::Mirror;
        default:
            return TextureWrap::Repeat;
    }
}

// glTF's magnification and minification filters onto snell's one filter per texture: a
// NEAREST magnification keeps texels sharp (Point); a mip-mapped or unspecified
// minification is filtered over the pixel footprint (Trilinear, as viewers do with
// mipmaps); LINEAR or NEAREST minification without mipmaps is Bilinear or Point.
TextureFilter filterOf(const tinygltf::Sampler* sampler) {
    if (!sampler) return TextureFilter::Trilinear;
    if (sampler->magFilter == kNearest) return TextureFilter::Point;
    if (sampler->minFilter == kNearest) return TextureFilter::Point;
    if (sampler->minFilter == kLinear) return TextureFilter::Bilinear;
    return TextureFilter::Trilinear;
}

}  // namespace

bool captureImage(tinygltf::Image* image, const int imageIndex, std::string*, std::string*, int,
                  int, const unsigned char* bytes, int size, void* userData) {
    // Buffer-view images: tinygltf passes a pointer into a buffer it has not checked; they
    // are read by MaterialReader once the bufferViews are.
    if (image->bufferView >= 0 || !bytes || size <= 0) return true;
    auto& images = *static_cast<ImageBytes*>(userData);
    images.byImage[imageIndex] = std::make_shared<const std::string>(
        reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(size));
    return true;
}

// A textureInfo: which texture, which uv set, and its KHR_texture_transform (or null).
struct MaterialReader::TextureRef {
    int index = -1;
    int texCoord = 0;
    const tinygltf::Value* transform = nullptr;
    std::string slot;  // "baseColorTexture" ...

    static TextureRef of(const tinygltf::TextureInfo& info, const char* slot) {
        return {info.index, info.texCoord, extension(info.extensions, "KHR_texture_transform"),
                slot};
    }
    static TextureRef of(const tinygltf::NormalTextureInfo& info, const char* slot) {
        return {info.index, info.texCoord, extension(info.extensions, "KHR_texture_transform"),
                slot};
    }
    static TextureRef of(const tinygltf::OcclusionTextureInfo& info, const char* slot) {
        return {info.index, info.texCoord, extension(info.extensions, "KHR_texture_transform"),
                slot};
    }
    // A textureInfo inside an extension object (transmissionTexture).
    static TextureRef of(const tinygltf::Value* object, const char* key) {
        TextureRef ref;
        ref.slot = key;
        if (!object || !object->Has(key) || !object->Get(key).IsObject()) return ref;
        const tinygltf::Value& info = object->Get(key);
        ref.index = integer(&info, "index", -1);
        ref.texCoord = integer(&info, "texCoord", 0);
        if (info.Has("extensions") && info.Get("extensions").Has("KHR_texture_transform"))
            ref.transform = &info.Get("extensions").Get("KHR_texture_transform");
        return ref;
    }
    int uvSet() const { return integer(transform, "texCoord", texCoord); }
};

MaterialReader::MaterialReader(const tinygltf::Model& model, std::string path,
                               const ImageBytes& images, std::vector<TextureSpec>& textures,
                               std::vector<std::string>& warnings)
    : model_(model),
      path_(std::move(path)),
      images_(images),
      textures_(textures),
      warnings_(warnings) {}

int MaterialReader::addTexture(const TextureRef& ref, const std::string& origin,
                               TextureColorspace colorspace, int channel) {
    if (ref.index < 0) return -1;
    if (ref.index >= static_cast<int>(model_.textures.size()))
        throw UserError(SourceLocation{path_, origin + ".index", 0, 0},
                        "texture " + std::to_string(ref.index) + " does not exist");
    const tinygltf::Texture& texture = model_.textures[static_cast<std::size_t>(ref.index)];
    const int source = texture.source;
    if (source < 0 || source >= static_cast<int>(model_.images.size())) {
        warn(origin + ": texture " + std::to_string(ref.index) +
             " has no image snell can read (extension images such as KTX2 or WebP are not "
             "supported), ignored");
        return -1;
    }
    const tinygltf::Image& image = model_.images[static_cast<std::size_t>(source)];
    TextureSpec spec;
    spec.origin = origin;
    spec.colorspace = colorspace;
    spec.channel = channel;
    spec.file = image.uri.empty() || image.uri.rfind("data:", 0) == 0
                    ? path_ + ": images[" + std::to_string(source) + "]"
                    : path_ + ": " + image.uri;
    if (image.bufferView >= 0) {
        // Checked against its buffer already (AccessorReader::checkBufferViews).
        auto& bytes = bufferViewImages_[image.bufferView];
        if (!bytes) {
            const tinygltf::BufferView& view =
                model_.bufferViews[static_cast<std::size_t>(image.bufferView)];
            const auto& data = model_.buffers[static_cast<std::size_t>(view.buffer)].data;
            bytes = std::make_shared<const std::string>(
                reinterpret_cast<const char*>(data.data()) + view.byteOffset, view.byteLength);
        }
        spec.encoded = bytes;
    } else if (auto it = images_.byImage.find(source); it != images_.byImage.end()) {
        spec.encoded = it->second;
    } else {
        warn(origin + ": image " + std::to_string(source) + " (\"" + image.uri +
             "\") could not be read, texture ignored");
        return -1;
    }
    const tinygltf::Sampler* sampler =
        texture.sampler >= 0 && texture.sampler < static_cast<int>(model_.samplers.size())
            ? &model_.samplers[static_cast<std::size_t>(texture.sampler)]
            : nullptr;
    spec.filter = filterOf(sampler);
    // wrapS acts along s = u, wrapT along t, which is v flipped (1 - t): the same axis.
    if (sampler) spec.wrap = TextureWrapUv(wrapOf(sampler->wrapS), wrapOf(sampler->wrapT));
    if (ref.transform) {
        // KHR_texture_transform: uv_t = T R S uv in glTF's uv space (v down). In snell's
        // (u, 1 - v) space that is the scale S, the counter-clockwise rotation by the same
        // angle and the offset (t_x + sin(r) s_y, 1 - t_y - cos(r) s_y): conjugating by the
        // flip v -> 1 - v (docs/gltf.md, "Textures").
        Vec2 offset(0.0), scale(1.0);
        const tinygltf::Value* t = ref.transform;
        if (t->Has("offset") && t->Get("offset").ArrayLen() == 2)
            offset = Vec2(t->Get("offset").Get(0).GetNumberAsDouble(),
                          t->Get("offset").Get(1).GetNumberAsDouble());
        if (t->Has("scale") && t->Get("scale").ArrayLen() == 2)
            scale = Vec2(t->Get("scale").Get(0).GetNumberAsDouble(),
                         t->Get("scale").Get(1).GetNumberAsDouble());
        const double rotation = number(t, "rotation", 0.0);
        if (!std::isfinite(offset.x + offset.y + scale.x + scale.y + rotation))
            throw UserError(SourceLocation{path_, origin, 0, 0},
                            "KHR_texture_transform: offset, rotation and scale must be finite");
        spec.uvScale = scale;
        spec.uvRotation = rotation;
        spec.uvOffset = Vec2(offset.x + std::sin(rotation) * scale.y,
                             1.0 - offset.y - std::cos(rotation) * scale.y);
    }
    if (ref.uvSet() < 0)
        warn(origin + ": texCoord " + std::to_string(ref.uvSet()) +
             " is not a uv set, the texture reads TEXCOORD_0");
    // The mesh's sets are the material's (texCoordSets): this texture's position among them.
    const auto set = std::find(currentUvSets_.begin(), currentUvSets_.end(),
                               std::max(ref.uvSet(), 0));
    spec.uvSet = set == currentUvSets_.end() ? 0 : static_cast<int>(set - currentUvSets_.begin());
    textures_.push_back(std::move(spec));
    return static_cast<int>(textures_.size()) - 1;
}

// glTF 2.0 "Alpha Coverage": the alpha of baseColorFactor x baseColorTexture x COLOR_0 is
// the coverage under BLEND (blended) and MASK (1 where >= alphaCutoff, default 0.5, else 0);
// OPAQUE ignores it. The coverage is snell's opacity (docs/scene-format.md, "opacity"): the
// base colour's own texture, read for its alpha channel, and COLOR_0's alpha on the meshes
// (opacityFromVertexAlpha, set by the loader where a mesh has one).
void MaterialReader::readAlphaMode(const tinygltf::Material& g, const std::string& label,
                                   Material& m) {
    if (g.alphaMode == "OPAQUE") return;
    if (g.alphaMode != "BLEND" && g.alphaMode != "MASK") {
        warn("material \"" + label + "\": alphaMode \"" + g.alphaMode +
             "\" is not OPAQUE, MASK or BLEND; rendered opaque");
        return;
    }
    const std::vector<double>& factor = g.pbrMetallicRoughness.baseColorFactor;
    m.opacity = factor.size() == 4 ? std::clamp(factor[3], 0.0, 1.0) : 1.0;
    m.opacityTexture = m.texture(ColorSlot::BaseColor);
    if (g.alphaMode == "MASK") {
        // A cutoff of 0 or below keeps every point (alpha >= 0): opaque.
        const double cutoff = std::min(g.alphaCutoff, 1.0);
        if (!(cutoff > 0.0)) {
            m.opacity = 1.0;
            m.opacityTexture = -1;
            return;
        }
        m.opacityCutoff = cutoff;
    }
}

const std::vector<int>& MaterialReader::texCoordSets(int index) {
    static const std::vector<int> kFirstSet = {0};
    if (index < 0 || index >= static_cast<int>(model_.materials.size())) return kFirstSet;
    if (auto it = texCoordSets_.find(index); it != texCoordSets_.end()) return it->second;
    const tinygltf::Material& g = model_.materials[static_cast<std::size_t>(index)];
    const tinygltf::Value* transmission = extension(g.extensions, "KHR_materials_transmission");
    // The normal map's set first: snell's set 0 carries the tangent frame relief reads.
    const std::vector<TextureRef> refs = {
        TextureRef::of(g.normalTexture, "normalTexture"),
        TextureRef::of(g.pbrMetallicRoughness.baseColorTexture, "baseColorTexture"),
        TextureRef::of(g.pbrMetallicRoughness.metallicRoughnessTexture, "metallicRoughnessTexture"),
        TextureRef::of(g.emissiveTexture, "emissiveTexture"),
        TextureRef::of(g.occlusionTexture, "occlusionTexture"),
        TextureRef::of(transmission, "transmissionTexture")};
    std::vector<int> sets;
    for (const TextureRef& ref : refs) {
        if (ref.index < 0) continue;
        const int s = std::max(ref.uvSet(), 0);  // any TEXCOORD_n the file has
        if (std::find(sets.begin(), sets.end(), s) != sets.end()) continue;
        if (static_cast<int>(sets.size()) == kMaxUvSets) {
            warn("material \"" +
                 (g.name.empty() ? "materials[" + std::to_string(index) + "]" : g.name) +
                 "\": its textures read more than " + std::to_string(kMaxUvSets) +
                 " uv sets; " + ref.slot + " (TEXCOORD_" + std::to_string(s) +
                 ") is placed by TEXCOORD_" + std::to_string(sets[0]));
            continue;
        }
        sets.push_back(s);
    }
    if (sets.empty()) sets.push_back(0);
    return texCoordSets_[index] = sets;
}

Material MaterialReader::convert(int index) {
    const tinygltf::Material* g =
        index >= 0 ? &model_.materials[static_cast<std::size_t>(index)] : nullptr;
    const std::string label =
        g ? (g->name.empty() ? "materials[" + std::to_string(index) + "]" : g->name)
          : std::string("default");
    const std::string where = "materials[" + std::to_string(index) + "]";
    PbrMaterial pbr;
    // glTF 2.0 "Default Material": base colour 1, metallic 1, roughness 1.
    pbr.baseColor = Color(1.0);
    pbr.metallic = 1.0;
    pbr.roughness = 1.0;
    Material m = makeMaterial(pbr);
    m.name = label;
    // The ambient light (the importer's default Ia = 1, docs/gltf.md) reflects 10 % of the
    // base colour: snell's choice, not from the glTF specification, which has no ambient term.
    m.local.ka = Color(0.1);
    if (!g) return m;
    currentUvSets_ = texCoordSets(index);  // addTexture numbers the textures' uv sets by it
    m.doubleSided = g->doubleSided;
    auto* p = m.as<PbrMaterial>();
    const tinygltf::PbrMetallicRoughness& mr = g->pbrMetallicRoughness;
    p->baseColor = glm::clamp(factor3(mr.baseColorFactor, Color(1.0)), 0.0, 1.0);
    p->metallic = std::clamp(mr.metallicFactor, 0.0, 1.0);
    p->roughness = std::clamp(mr.roughnessFactor, 0.0, 1.0);
    const tinygltf::Value* iorExt = extension(g->extensions, "KHR_materials_ior");
    double ior = number(iorExt, "ior", 1.5);
    // snell's glass and f0 take indices in [1, 100].
    if (!(ior >= 1.0 && ior <= 100.0)) {
        warn("material \"" + label + "\": ior " + num(ior) + " outside [1, 100], using 1.5");
        ior = 1.5;
    }
    p->ior = ior;
    auto slot = [&](ColorSlot s, const TextureRef& ref, TextureColorspace colorspace, int channel) {
        const int t = addTexture(ref, where + "." + ref.slot, colorspace, channel);
        if (t >= 0) m.textures[static_cast<std::size_t>(s)] = t;
    };
    // Colour textures are sRGB-encoded, data textures linear (glTF 2.0, "Materials").
    slot(ColorSlot::BaseColor, TextureRef::of(mr.baseColorTexture, "baseColorTexture"),
         TextureColorspace::Srgb, -1);
    const TextureRef metalRough =
        TextureRef::of(mr.metallicRoughnessTexture, "metallicRoughnessTexture");
    slot(ColorSlot::Metallic, metalRough, TextureColorspace::Linear, 2);   // B = metalness
    slot(ColorSlot::Roughness, metalRough, TextureColorspace::Linear, 1);  // G = roughness
    slot(ColorSlot::Occlusion, TextureRef::of(g->occlusionTexture, "occlusionTexture"),
         TextureColorspace::Linear, 0);  // R = occlusion
    p->occlusionStrength = std::clamp(g->occlusionTexture.strength, 0.0, 1.0);
    // Emission: emissiveFactor x emissiveTexture x KHR_materials_emissive_strength, taken as
    // radiance W/(sr m^2) (docs/gltf.md, "Units").
    const double strength = number(extension(g->extensions, "KHR_materials_emissive_strength"),
                                   "emissiveStrength", 1.0);
    m.emission = glm::max(factor3(g->emissiveFactor, Color(0.0)), 0.0) * std::max(strength, 0.0);
    slot(ColorSlot::Emission, TextureRef::of(g->emissiveTexture, "emissiveTexture"),
         TextureColorspace::Srgb, -1);
    // The normal map: tangent space, +y green (OpenGL), scale on x and y (glTF 2.0,
    // "normalTexture"); shading/relief.h applies it with the mesh's TANGENT or tangents made
    // from the uvs.
    if (const int t = addTexture(TextureRef::of(g->normalTexture, "normalTexture"),
                                 where + ".normalTexture", TextureColorspace::Linear, -1);
        t >= 0)
        m.relief = {ReliefMethod::NormalMap, t, g->normalTexture.scale};
    readAlphaMode(*g, label, m);

    const tinygltf::Value* transmissionExt = extension(g->extensions, "KHR_materials_transmission");
    const double transmission =
        std::clamp(number(transmissionExt, "transmissionFactor", 0.0), 0.0, 1.0);
    const TextureRef transmissionTexture = TextureRef::of(transmissionExt, "transmissionTexture");
    const tinygltf::Value* volume = extension(g->extensions, "KHR_materials_volume");
    if (!(transmission > 0.0)) {
        if (volume)
            warn("material \"" + label +
                 "\": KHR_materials_volume without transmission has no effect (an opaque "
                 "surface), ignored");
        return m;
    }

    // KHR_materials_transmission: the pbr material's transmitted fraction (factor x texture R),
    // drawn as the specification's mixture of the pbr BRDF and a glass lobe of the material's
    // roughness, tinted by the base colour (materials/bsdf.h, PbrTransmissionBsdf;
    // docs/gltf.md, "Transmission").
    p->transmission = transmission;
    slot(ColorSlot::Transmission, transmissionTexture, TextureColorspace::Linear, 0);
    // Without KHR_materials_volume, or with thicknessFactor 0, the surface is thin-walled
    // (KHR_materials_volume, "Overview"); else it bounds a solid of index ior.
    p->thinWalled = true;
    if (volume && number(volume, "thicknessFactor", 0.0) > 0.0) {
        p->thinWalled = false;
        const double distance =
            number(volume, "attenuationDistance", std::numeric_limits<double>::infinity());
        const Color attenuation = color3(volume, "attenuationColor", Color(1.0));
        if (!(distance > 0.0))
            warn("material \"" + label + "\": attenuationDistance " + num(distance) +
                 " must be > 0, no absorption");
        else if (glm::any(glm::lessThanEqual(attenuation, Color(0.0))) ||
                 glm::any(glm::greaterThan(attenuation, Color(1.0))))
            warn("material \"" + label +
                 "\": attenuationColor channels must lie in (0, 1], no absorption");
        else {
            p->attenuationColor = attenuation;
            p->attenuationDistance = distance;
        }
    }
    return m;
}

}  // namespace snell::gltf
