#include "gltf_accessors.h"

// Debian ships tinygltf as a shared library: declarations only (no TINYGLTF_IMPLEMENTATION).
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "snell/core/error.h"

namespace snell::gltf {

namespace {

// Bytes of one component, 0 for a component type glTF 2.0 does not have (tinygltf also
// knows INT and DOUBLE, which the specification does not allow).
std::size_t componentBytes(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

std::string componentName(int componentType, bool normalized) {
    std::string name = normalized ? "normalised " : "";
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return name.append("byte");
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return name.append("unsigned byte");
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return name.append("short");
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return name.append("unsigned short");
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return name.append("unsigned int");
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return name.append("float");
        default:
            return name.append("componentType ").append(std::to_string(componentType));
    }
}

std::string typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "type " + std::to_string(type);
    }
}

int componentsOf(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
        case TINYGLTF_TYPE_MAT2:
            return 4;
        case TINYGLTF_TYPE_MAT3:
            return 9;
        case TINYGLTF_TYPE_MAT4:
            return 16;
        default:
            return 0;
    }
}

// Bytes of one element: matrix columns of 1- and 2-byte components start on 4-byte
// boundaries ("Accessors: Data Alignment"), so MAT2 of bytes is 8 bytes, not 4.
std::size_t elementBytes(int type, std::size_t componentSize) {
    const auto columns = [&](std::size_t n) {
        const std::size_t column = (n * componentSize + 3) / 4 * 4;
        return n * column;
    };
    if (type == TINYGLTF_TYPE_MAT2) return columns(2);
    if (type == TINYGLTF_TYPE_MAT3) return columns(3);
    if (type == TINYGLTF_TYPE_MAT4) return columns(4);
    return static_cast<std::size_t>(componentsOf(type)) * componentSize;
}

// One row of the specification's attribute table ("Meshes: Overview").
struct Format {
    int componentType;
    bool normalized;
};
struct AttributeRule {
    std::vector<int> types;
    std::vector<Format> formats;
};

bool isIndexedSemantic(const std::string& semantic, const std::string& prefix) {
    if (semantic.size() <= prefix.size() || semantic.compare(0, prefix.size(), prefix) != 0)
        return false;
    return std::all_of(semantic.begin() + static_cast<std::ptrdiff_t>(prefix.size()),
                       semantic.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The rule for `semantic`, or nullptr for application-specific attributes ("_FOO") and
// others the table does not list: those only get the general checks.
const AttributeRule* ruleFor(const std::string& semantic) {
    constexpr int kByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    constexpr int kShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    constexpr int kInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
    static const AttributeRule vec3Float{{TINYGLTF_TYPE_VEC3}, {{kFloat, false}}};
    static const AttributeRule tangent{{TINYGLTF_TYPE_VEC4}, {{kFloat, false}}};
    static const AttributeRule texcoord{{TINYGLTF_TYPE_VEC2},
                                        {{kFloat, false}, {kByte, true}, {kShort, true}}};
    static const AttributeRule color{{TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                                     {{kFloat, false}, {kByte, true}, {kShort, true}}};
    static const AttributeRule joints{{TINYGLTF_TYPE_VEC4}, {{kByte, false}, {kShort, false}}};
    static const AttributeRule weights{{TINYGLTF_TYPE_VEC4},
                                       {{kFloat, false}, {kByte, true}, {kShort, true}}};
    static const AttributeRule indices{{TINYGLTF_TYPE_SCALAR},
                                       {{kByte, false}, {kShort, false}, {kInt, false}}};
    if (semantic == "POSITION" || semantic == "NORMAL") return &vec3Float;
    if (semantic == "TANGENT") return &tangent;
    if (semantic == "indices") return &indices;
    if (isIndexedSemantic(semantic, "TEXCOORD_")) return &texcoord;
    if (isIndexedSemantic(semantic, "COLOR_")) return &color;
    if (isIndexedSemantic(semantic, "JOINTS_")) return &joints;
    if (isIndexedSemantic(semantic, "WEIGHTS_")) return &weights;
    return nullptr;
}

std::string describeRule(const AttributeRule& rule) {
    std::string out;
    for (std::size_t i = 0; i < rule.types.size(); ++i)
        out += (i ? " or " : "") + typeName(rule.types[i]);
    out += " of ";
    for (std::size_t i = 0; i < rule.formats.size(); ++i)
        out += (i == 0                         ? ""
                : i + 1 == rule.formats.size() ? " or "
                                               : ", ") +
               componentName(rule.formats[i].componentType, rule.formats[i].normalized);
    return out;
}

std::string str(std::size_t v) {
    return std::to_string(v);
}

}  // namespace

struct AccessorReader::Layout {
    const unsigned char* first = nullptr;  // the first element; nullptr: all zeros
    std::size_t count = 0;
    std::size_t stride = 0;
    std::size_t componentSize = 0;
    int components = 0;
    int componentType = 0;
    bool normalized = false;
    std::string where;  // "accessors[3] (POSITION of meshes[0].primitives[0])"
};

AccessorReader::AccessorReader(const tinygltf::Model& model, std::string file)
    : model_(model), file_(std::move(file)) {}

void AccessorReader::fail(const std::string& where, const std::string& message) const {
    throw UserError(SourceLocation{file_, where, 0, 0}, message);
}

void AccessorReader::checkBufferViews() const {
    for (std::size_t i = 0; i < model_.bufferViews.size(); ++i)
        checkBufferView(static_cast<int>(i), "bufferViews[" + str(i) + "]");
}

void AccessorReader::checkBufferView(int index, const std::string& where) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.bufferViews.size())
        fail(where, "bufferView " + std::to_string(index) + " does not exist (the file has " +
                        str(model_.bufferViews.size()) + ")");
    const std::string self = "bufferViews[" + std::to_string(index) + "]";
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<std::size_t>(index)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size())
        fail(self, "buffer " + std::to_string(view.buffer) + " does not exist (the file has " +
                       str(model_.buffers.size()) + ")");
    if (view.byteLength == 0) fail(self, "byteLength 0 (at least 1 byte)");
    if (view.byteStride != 0 &&
        (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % 4 != 0))
        fail(self, "byteStride " + str(view.byteStride) +
                       " is not allowed (4 to 252 bytes, a multiple of 4)");
    const std::size_t size = model_.buffers[static_cast<std::size_t>(view.buffer)].data.size();
    if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
        fail(self, "byteOffset " + str(view.byteOffset) + " + byteLength " + str(view.byteLength) +
                       " exceeds buffer " + std::to_string(view.buffer) + "'s " + str(size) +
                       " bytes");
}

AccessorReader::Layout AccessorReader::check(int index, const AccessorUse& use) const {
    Layout layout;
    layout.where =
        "accessors[" + std::to_string(index) + "] (" + use.semantic + " of " + use.user + ")";
    const std::string& where = layout.where;
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
        fail(where,
             "the accessor does not exist (the file has " + str(model_.accessors.size()) + ")");
    const tinygltf::Accessor& a = model_.accessors[static_cast<std::size_t>(index)];
    if (a.sparse.isSparse) fail(where, "sparse accessors are not supported");
    layout.componentSize = componentBytes(a.componentType);
    if (layout.componentSize == 0)
        fail(where, "componentType " + std::to_string(a.componentType) +
                        " is not a glTF 2.0 component type (5120, 5121, 5122, 5123, 5125, 5126)");
    layout.components = componentsOf(a.type);
    if (layout.components == 0) fail(where, typeName(a.type) + " is not a glTF 2.0 accessor type");
    layout.componentType = a.componentType;
    layout.normalized = a.normalized;
    if (a.normalized && (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                         a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        fail(where, "normalized is not allowed on " + componentName(a.componentType, false) +
                        " components");
    if (const AttributeRule* rule = ruleFor(use.semantic)) {
        const bool typeOk =
            std::find(rule->types.begin(), rule->types.end(), a.type) != rule->types.end();
        const bool formatOk =
            std::any_of(rule->formats.begin(), rule->formats.end(), [&](const Format& f) {
                return f.componentType == a.componentType && f.normalized == a.normalized;
            });
        if (!typeOk || !formatOk)
            fail(where, use.semantic + " must be " + describeRule(*rule) + ", got " +
                            typeName(a.type) + " of " +
                            componentName(a.componentType, a.normalized));
    }
    if (a.count == 0) fail(where, "count 0 (at least 1 element)");
    layout.count = a.count;
    const std::size_t element = elementBytes(a.type, layout.componentSize);

    if (a.bufferView < 0) {
        // All zeros by the spec: nothing is read, but the decoded values still take memory,
        // so the count is held to the data the file really has.
        std::size_t bufferBytes = 0;
        for (const tinygltf::Buffer& b : model_.buffers) bufferBytes += b.data.size();
        if (a.count > bufferBytes / element)
            fail(where, "count " + str(a.count) + " x " + str(element) +
                            " bytes without a bufferView (all zeros) exceeds the file's " +
                            str(bufferBytes) + " bytes of buffer data");
        layout.stride = element;
        return layout;
    }
    checkBufferView(a.bufferView, where);
    const tinygltf::BufferView& view = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const std::string viewName = "bufferView " + std::to_string(a.bufferView) + "'s";
    layout.stride = view.byteStride != 0 ? view.byteStride : element;
    if (layout.stride < element)
        fail(where, viewName + " byteStride " + str(layout.stride) + " is less than the " +
                        str(element) + "-byte element");
    if (a.byteOffset % layout.componentSize != 0)
        fail(where, "byteOffset " + str(a.byteOffset) + " is not a multiple of the " +
                        str(layout.componentSize) + "-byte component");
    if ((view.byteOffset + a.byteOffset) % layout.componentSize != 0)
        fail(where, "byteOffset " + str(a.byteOffset) + " + " + viewName + " byteOffset " +
                        str(view.byteOffset) + " is not a multiple of the " +
                        str(layout.componentSize) + "-byte component");
    if (layout.stride % layout.componentSize != 0)
        fail(where, viewName + " byteStride " + str(layout.stride) + " is not a multiple of the " +
                        str(layout.componentSize) + "-byte component");
    // offset + stride (count - 1) + element <= byteLength, without overflow.
    std::size_t span = 0;
    const bool overflow = __builtin_mul_overflow(layout.stride, a.count - 1, &span) ||
                          __builtin_add_overflow(span, element, &span) ||
                          __builtin_add_overflow(span, a.byteOffset, &span);
    if (overflow || span > view.byteLength)
        fail(where, "offset " + str(a.byteOffset) + " + stride " + str(layout.stride) +
                        " x (count " + str(a.count) + " - 1) + element " + str(element) + " = " +
                        (overflow ? std::string("more than 2^64") : str(span)) +
                        " bytes exceeds bufferView " + std::to_string(a.bufferView) + "'s " +
                        str(view.byteLength) + " bytes");
    const tinygltf::Buffer& buffer = model_.buffers[static_cast<std::size_t>(view.buffer)];
    layout.first = buffer.data.data() + view.byteOffset + a.byteOffset;
    return layout;
}

std::size_t AccessorReader::checkPrimitive(const tinygltf::Primitive& primitive,
                                           const std::string& user) const {
    // Counts are compared with POSITION's when there is one (std::map order otherwise).
    std::string reference;
    std::size_t count = 0;
    if (auto it = primitive.attributes.find("POSITION"); it != primitive.attributes.end()) {
        reference = it->first;
        count = check(it->second, {it->first, user}).count;
    }
    for (const auto& [semantic, index] : primitive.attributes) {
        const Layout layout = check(index, {semantic, user});
        if (reference.empty()) {
            reference = semantic;
            count = layout.count;
        } else if (layout.count != count) {
            fail(layout.where, "count " + str(layout.count) + " differs from " + reference + "'s " +
                                   str(count) +
                                   " (all attributes of a primitive have the same count)");
        }
    }
    if (primitive.indices >= 0) check(primitive.indices, {"indices", user});
    return count;
}

std::vector<double> AccessorReader::readFloats(int index, const AccessorUse& use) const {
    const Layout layout = check(index, use);
    const std::size_t components = static_cast<std::size_t>(layout.components);
    std::vector<double> values(layout.count * components, 0.0);
    if (!layout.first) return values;
    for (std::size_t i = 0; i < layout.count; ++i) {
        const unsigned char* element = layout.first + i * layout.stride;
        for (std::size_t c = 0; c < components; ++c) {
            const unsigned char* q = element + c * layout.componentSize;
            double v = 0.0;
            switch (layout.componentType) {
                case TINYGLTF_COMPONENT_TYPE_BYTE: {
                    std::int8_t x;
                    std::memcpy(&x, q, 1);
                    v = layout.normalized ? std::max(x / 127.0, -1.0) : x;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
                    std::uint8_t x;
                    std::memcpy(&x, q, 1);
                    v = layout.normalized ? x / 255.0 : x;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_SHORT: {
                    std::int16_t x;
                    std::memcpy(&x, q, 2);
                    v = layout.normalized ? std::max(x / 32767.0, -1.0) : x;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                    std::uint16_t x;
                    std::memcpy(&x, q, 2);
                    v = layout.normalized ? x / 65535.0 : x;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
                    std::uint32_t x;
                    std::memcpy(&x, q, 4);
                    v = x;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_FLOAT: {
                    float x;
                    std::memcpy(&x, q, 4);
                    v = x;
                    break;
                }
                default:
                    SNELL_CHECK_MSG(false, "component type left unchecked");
            }
            if (!std::isfinite(v))
                fail(layout.where, "element " + str(i) + " component " + str(c) +
                                       " is not finite (NaN or infinity)");
            values[i * components + c] = v;
        }
    }
    return values;
}

std::vector<std::uint32_t> AccessorReader::readIndices(int index, const AccessorUse& use,
                                                       std::size_t vertexCount) const {
    SNELL_CHECK(use.semantic == "indices");  // so check() applies the indices rule
    const Layout layout = check(index, use);
    SNELL_CHECK(layout.components == 1);
    std::vector<std::uint32_t> indices(layout.count, 0);
    for (std::size_t i = 0; i < layout.count; ++i) {
        std::uint32_t v = 0;
        if (layout.first) {
            const unsigned char* q = layout.first + i * layout.stride;
            if (layout.componentSize == 1) {
                v = *q;
            } else if (layout.componentSize == 2) {
                std::uint16_t x;
                std::memcpy(&x, q, 2);
                v = x;
            } else {
                std::memcpy(&v, q, 4);
            }
        }
        if (v >= vertexCount)
            fail(layout.where, "index " + std::to_string(v) + " (element " + str(i) +
                                   ") is out of range (" + str(vertexCount) + " vertices)");
        indices[i] = v;
    }
    return indices;
}

}  // namespace snell::gltf
