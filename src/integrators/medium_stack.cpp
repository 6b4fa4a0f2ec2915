#include "snell/integrators/medium_stack.h"

#include <algorithm>

namespace snell {

bool MediumStack::contains(int object) const {
    for (int i = 0; i < size; ++i)
        if (entries[static_cast<std::size_t>(i)].object == object) return true;
    return false;
}

MediumStack MediumStack::entered(int object, double ior) const {
    MediumStack out = *this;
    if (out.size == kCapacity) {  // drop the outermost: the innermost media decide
        std::copy(out.entries.begin() + 1, out.entries.end(), out.entries.begin());
        --out.size;
    }
    out.entries[static_cast<std::size_t>(out.size++)] = {object, ior};
    return out;
}

MediumStack MediumStack::left(int object) const {
    MediumStack out = *this;
    for (int i = out.size - 1; i >= 0; --i) {
        if (out.entries[static_cast<std::size_t>(i)].object != object) continue;
        std::copy(out.entries.begin() + i + 1, out.entries.begin() + out.size,
                  out.entries.begin() + i);
        --out.size;
        break;
    }
    return out;
}

}  // namespace snell
