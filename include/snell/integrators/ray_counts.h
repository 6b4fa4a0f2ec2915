#pragma once
// Rays traced by kind, for the render summary and `snell bench`.
#include <array>
#include <cstdint>

namespace snell {

enum class RayKind { Primary, Shadow, Reflection, Refraction };
inline constexpr int kRayKinds = 4;
inline constexpr const char* kRayKindNames[kRayKinds] = {"primary", "shadow", "reflection",
                                                         "refraction"};

struct RayCounts {
    std::array<std::uint64_t, kRayKinds> byKind{};

    void add(RayKind kind) { ++byKind[static_cast<int>(kind)]; }
    std::uint64_t total() const { return byKind[0] + byKind[1] + byKind[2] + byKind[3]; }
    RayCounts& operator+=(const RayCounts& o) {
        for (int i = 0; i < kRayKinds; ++i) byKind[i] += o.byKind[i];
        return *this;
    }
};

}  // namespace snell
