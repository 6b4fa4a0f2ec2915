#pragma once
// glTF 2.0 materials and textures (private to the glTF importer, docs/gltf.md "Materials"):
// pbrMetallicRoughness onto snell's pbr material, KHR_materials_transmission, _volume, _ior and
// _emissive_strength onto glass and emission, textures (images in data URIs, GLB buffer views
// or files beside the glTF file) with their samplers and KHR_texture_transform onto
// TextureSpecs.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "snell/materials/material.h"
#include "snell/textures/texture_spec.h"

namespace tinygltf {
class Model;
struct Image;
struct Material;
}  // namespace tinygltf

namespace snell::gltf {

// The encoded bytes of every image tinygltf read itself (data URIs, and files through the
// guarded file callbacks), by image index. Images in buffer views are read after the
// bufferViews were checked (MaterialReader), since tinygltf hands those over unchecked.
struct ImageBytes {
    std::map<int, std::shared_ptr<const std::string>> byImage;
};

// tinygltf's LoadImageDataFunction: keeps the encoded bytes in the ImageBytes `userData`
// points to, undecoded (decoding happens only for textures a used material references).
bool captureImage(tinygltf::Image* image, const int imageIndex, std::string* err, std::string* warn,
                  int requestedWidth, int requestedHeight, const unsigned char* bytes, int size,
                  void* userData);

class MaterialReader {
  public:
    // `model` must be loaded and its bufferViews checked; textures the materials use are
    // appended to `textures`, warnings to `warnings`.
    MaterialReader(const tinygltf::Model& model, std::string path, const ImageBytes& images,
                   std::vector<TextureSpec>& textures, std::vector<std::string>& warnings);

    // The snell material of glTF material `index`, or of the spec's default material (-1).
    Material convert(int index);

    // The TEXCOORD_n sets the textures of material `index` read, in the order of snell's uv
    // sets (TextureSpec::uvSet, Mesh::uvs then Mesh::extraUvs): the normal texture's first,
    // then the others' in slot order; {0} without textures. At most kMaxUvSets: a texture
    // asking for a further set is placed by the first, with a warning.
    const std::vector<int>& texCoordSets(int index);

  private:
    struct TextureRef;  // a textureInfo of the file: index, texCoord, transform
    int addTexture(const TextureRef& ref, const std::string& origin, TextureColorspace colorspace,
                   int channel);
    void readAlphaMode(const tinygltf::Material& g, const std::string& label, Material& m);
    void warn(const std::string& message) { warnings_.push_back(message); }

    const tinygltf::Model& model_;
    std::string path_;
    const ImageBytes& images_;
    std::vector<TextureSpec>& textures_;
    std::vector<std::string>& warnings_;
    std::map<int, std::shared_ptr<const std::string>> bufferViewImages_;
    std::map<int, std::vector<int>> texCoordSets_;
    std::vector<int> currentUvSets_ = {0};  // texCoordSets of the material being converted
};

}  // namespace snell::gltf
