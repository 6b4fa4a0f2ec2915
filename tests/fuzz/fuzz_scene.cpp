// libFuzzer target: the snell JSON scene loader. Every input must load (and be planned)
// or be a snell::UserError; a crash, a sanitizer report, any other exception or a leak is
// a finding. Run with tools/fuzz.sh (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "snell/core/error.h"
#include "snell/scene/plan.h"
#include "snell/scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const snell::Scene scene = snell::parseScene(text, "fuzz.json");
        const snell::Plan plan = snell::makePlan(scene);
        (void)plan;
    } catch (const snell::UserError&) {
        // the expected answer to a bad scene
    }
    return 0;
}
