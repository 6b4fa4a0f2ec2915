#pragma once
// Validated reading of glTF 2.0 accessors (private to the glTF importer).
//
// Nothing in a glTF file is trusted: before a byte is read, the accessor, the bufferView it
// reads and the buffer behind it are checked against the data actually loaded, following
// the glTF 2.0 specification (Khronos, 2.0.1) section by section:
//   - "Buffers and Buffer Views": byteOffset + byteLength within the buffer; byteStride,
//     when defined, in [4, 252] and a multiple of 4 (bufferView.schema.json);
//   - "Accessors: Data Alignment": accessor.byteOffset and accessor.byteOffset +
//     bufferView.byteOffset multiples of the component size, byteStride too, and
//         accessor.byteOffset + stride * (count - 1) + element size <= bufferView.byteLength;
//   - accessor.schema.json: the six component types, count >= 1, `normalized` never on
//     FLOAT or UNSIGNED_INT;
//   - "Meshes: Overview", the attribute table (POSITION and NORMAL VEC3 float, TEXCOORD_n
//     VEC2 float or normalised unsigned byte/short, ...); indices SCALAR unsigned
//     byte/short/int, each below the vertex count; all attributes of a primitive with the
//     same count.
// Each failure is a UserError naming the file, the accessor and what uses it, e.g.
//   Box.gltf: accessors[3] (POSITION of meshes[0].primitives[0]): offset 0 + stride 12 x
//   (count 24 - 1) + element 12 = 288 bytes exceeds bufferView 2's 200 bytes
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
struct Primitive;
}  // namespace tinygltf

namespace snell::gltf {

// What an accessor is read as: an attribute semantic ("POSITION", "TEXCOORD_0") or
// "indices", and who reads it ("meshes[0].primitives[0]"); both appear in messages.
struct AccessorUse {
    std::string semantic;
    std::string user;
};

class AccessorReader {
  public:
    // `file` names the glTF file in messages; `model` must outlive the reader.
    AccessorReader(const tinygltf::Model& model, std::string file);

    // Checks every bufferView against its buffer's data.
    void checkBufferViews() const;

    // Checks every attribute accessor of `primitive` (used by `user`) and its indices
    // accessor, and that all attributes have the same count: returns that vertex count.
    std::size_t checkPrimitive(const tinygltf::Primitive& primitive, const std::string& user) const;

    // Checks accessor `index` for `use` and reads it as count x components doubles,
    // normalised integers mapped to [0, 1] or [-1, 1] by the spec's equations (e.g.
    // max(c / 127, -1) for a signed byte, "Animations"); an accessor without
    // a bufferView reads as zeros. Every value is finite.
    std::vector<double> readFloats(int index, const AccessorUse& use) const;

    // Checks index accessor `index` and reads it; every index is below `vertexCount`.
    std::vector<std::uint32_t> readIndices(int index, const AccessorUse& use,
                                           std::size_t vertexCount) const;

  private:
    struct Layout;  // a checked accessor: where its elements are

    [[noreturn]] void fail(const std::string& where, const std::string& message) const;
    void checkBufferView(int index, const std::string& where) const;
    Layout check(int index, const AccessorUse& use) const;

    const tinygltf::Model& model_;
    std::string file_;
};

}  // namespace snell::gltf
