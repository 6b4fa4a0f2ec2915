#pragma once
// Line:column of every value in a JSON text, keyed by its JSON path ("a.b[2].c").
// nlohmann::json does not keep positions, so after it has parsed (and so validated)
// the text, this small scanner walks the same text once more to recover them.
#include <string>
#include <string_view>
#include <unordered_map>

namespace snell {

struct TextPosition {
    int line = 0;
    int column = 0;
};

using JsonLocations = std::unordered_map<std::string, TextPosition>;

// Where the key of an object member stands (for "unknown key" errors), as opposed
// to its value, which is stored under the plain path.
inline std::string keyLocationPath(const std::string& path) {
    return "key:" + path;
}

// Requires syntactically valid JSON (call after a successful parse).
JsonLocations locateJsonValues(std::string_view text);

// Position of byte `offset` in `text` (1-based line and column).
TextPosition positionOfOffset(std::string_view text, std::size_t offset);

// The deepest nesting of arrays and objects a scene or glTF file may have: far beyond any
// real file (snell scenes nest 4 deep), far below what the recursive readers of a parsed
// value (the scanner above, nlohmann's dump, tinygltf's extras) can take on any stack.
inline constexpr int kMaxJsonDepth = 256;

// A UserError at `file`:line:column of the first '[' or '{' nested deeper than
// kMaxJsonDepth. A linear scan without recursion that skips strings: any text, valid
// JSON or not, is safe to give it, before a parser sees it.
void checkJsonNesting(std::string_view text, const std::string& file);

}  // namespace snell
