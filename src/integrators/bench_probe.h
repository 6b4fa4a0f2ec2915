#pragma once
// What `snell bench` measures inside a Whitted render: every ray traced (for the replay
// through raw Embree) and the time spent on each ray kind (its query and its shading,
// nested rays excluded). The tracer is instantiated with BenchProbe for the bench and with
// NoProbe for every other render, so none of this is on the normal hot path.
#include <array>
#include <chrono>
#include <cstdint>
#include <vector>
#if defined(__x86_64__)
#include <x86intrin.h>
#endif

#include "snell/accel/accel.h"
#include "snell/integrators/ray_counts.h"

namespace snell {

// A cheap monotonic tick counter (TSC on x86-64).
inline std::uint64_t readTicks() {
#if defined(__x86_64__)
    return __rdtsc();
#else
    return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

struct NoProbe {
    struct Scope {};
    Scope time(RayKind) { return {}; }
    void record(const Vec3&, const Vec3&, double, bool, RayKind, int = 0, int = 0) {}
    void record(const RayPacket&, bool, RayKind) {}
};

struct BenchProbe {
    std::vector<RecordedRay>* recorded = nullptr;  // when non-null, every ray is appended
    bool timed = false;
    std::array<std::uint64_t, kRayKinds> ticksByKind{};
    std::uint64_t childTicks = 0;  // ticks of the nested rays of the ray being timed

    // Times one ray of `kind` from construction to destruction, minus its nested rays.
    class Scope {
      public:
        Scope(BenchProbe& probe, RayKind kind) : probe_(probe), kind_(kind) {
            if (!probe_.timed) return;
            savedChildTicks_ = probe_.childTicks;
            probe_.childTicks = 0;
            start_ = readTicks();
        }
        ~Scope() {
            if (!probe_.timed) return;
            const std::uint64_t total = readTicks() - start_;
            probe_.ticksByKind[static_cast<int>(kind_)] +=
                total - std::min(total, probe_.childTicks);
            probe_.childTicks = savedChildTicks_ + total;
        }
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;

      private:
        BenchProbe& probe_;
        RayKind kind_;
        std::uint64_t start_ = 0, savedChildTicks_ = 0;
    };
    Scope time(RayKind kind) { return Scope(*this, kind); }
    // One query; a ray of a packet of `packetRays` rays (RecordedRay) is recorded with its place.
    void record(const Vec3& origin, const Vec3& dir, double tMax, bool shadow, RayKind kind,
                int packetRays = 0, int packetIndex = 0) {
        if (recorded)
            recorded->push_back({origin, dir, tMax, shadow, static_cast<std::uint8_t>(packetRays),
                                 static_cast<std::uint8_t>(packetIndex), static_cast<int>(kind)});
    }
    // The active lanes of one packet query, in lane order.
    void record(const RayPacket& rays, bool shadow, RayKind kind) {
        if (!recorded) return;
        int n = 0, index = 0;
        for (int i = 0; i < kPacketSize; ++i) n += (rays.active >> i) & 1u;
        for (int i = 0; i < kPacketSize; ++i) {
            if (!((rays.active >> i) & 1u)) continue;
            const auto k = static_cast<std::size_t>(i);
            record(rays.origin[k], rays.direction[k], rays.tMax[k], shadow, kind, n, index++);
        }
    }
};

}  // namespace snell
