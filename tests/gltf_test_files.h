#pragma once
// Hand-built glTF files for the importer's tests: a valid one-triangle glTF whose fields
// a test breaks one at a time. Header-only, like test_support.h.
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

namespace snell::test {

inline std::string base64(const std::string& bytes) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 2]);
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? table[v & 63] : '=';
    }
    return out;
}

template <typename T>
void append(std::string& bytes, T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    bytes.append(raw, sizeof(T));
}

inline nlohmann::json dataBuffer(const std::string& bytes) {
    return {{"byteLength", bytes.size()},
            {"uri", "data:application/octet-stream;base64," + base64(bytes)}};
}

// The triangle's 44-byte buffer: three VEC3 float positions (36 bytes), then three
// unsigned short indices (6 bytes) and 2 bytes of padding.
inline std::string triangleBytes() {
    std::string bytes;
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) append(bytes, v);
    for (std::uint16_t i : {0, 1, 2}) append(bytes, i);
    append(bytes, std::uint16_t{0});
    return bytes;
}

// One triangle: bufferView 0 = the positions, bufferView 1 = the indices of
// triangleBytes() in a data URI; accessors 0 and 1 read them.
inline nlohmann::json triangle() {
    const std::string bytes = triangleBytes();
    return {
        {"asset", {{"version", "2.0"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
        {"buffers", {dataBuffer(bytes)}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
          {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}}}},
        {"accessors",
         {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
          {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}}},
    };
}

// A GLB container: `doc` as the JSON chunk and, when not empty, `bin` as the BIN chunk
// (both padded to 4 bytes as the GLB spec asks).
inline std::string glb(const nlohmann::json& doc, std::string bin = "") {
    std::string text = doc.dump();
    while (text.size() % 4) text += ' ';
    while (bin.size() % 4) bin += '\0';
    std::string out = "glTF";
    append(out, std::uint32_t{2});
    const std::size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
    append(out, static_cast<std::uint32_t>(total));
    append(out, static_cast<std::uint32_t>(text.size()));
    out += "JSON" + text;
    if (!bin.empty()) {
        append(out, static_cast<std::uint32_t>(bin.size()));
        out += std::string("BIN\0", 4) + bin;
    }
    return out;
}

}  // namespace snell::test
