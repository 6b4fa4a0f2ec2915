// libFuzzer target: the glTF importer from memory. An input starting with "glTF" is read
// as a GLB container, any other as glTF JSON. It stands for a file in a folder that does
// not exist, so a URI that passes the folder rule finds no file, and one that does not is
// refused: no input can make the target read a real file. Every input must import or be
// a snell::UserError (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "snell/core/error.h"
#include "snell/scene/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    const bool binary = bytes.substr(0, 4) == "glTF";
    try {
        const snell::GltfImport imported = snell::importGltfFromMemory(
            bytes,
            binary ? "/nonexistent-snell-fuzz/fuzz.glb" : "/nonexistent-snell-fuzz/fuzz.gltf",
            binary);
        (void)imported;
    } catch (const snell::UserError&) {
        // the expected answer to a bad file
    }
    return 0;
}
