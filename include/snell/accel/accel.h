#pragma once
// The Embree 3 BVH over a Scene: the only place that talks to Embree (STYLE.md #11).
//
// Embree works in float32. To keep digits for geometry far from the world origin,
// all coordinates are taken relative to a frame origin (the centre of the scene's
// bounds) in double before they are rounded to float. Hits come back as a float
// distance plus the primitive; refine.h turns them into exact double hit points.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "snell/core/offsets.h"
#include "snell/scene/scene.h"

namespace snell {

struct RayHit {
    double t = 0.0;         // distance along the unit direction (float32 precision)
    int object = -1;        // index into Scene::objects
    int primitive = 0;      // triangle index within the object (0 for spheres)
    Vec2 barycentric{0.0};  // Embree's (u, v) of the triangle
};

// A ray as Embree sees it, recorded for `snell bench` to replay through raw Embree.
struct RecordedRay {
    Vec3 origin;
    Vec3 direction;
    double tMax;
    bool shadow;  // occlusion query rather than closest hit
    // Rays queried together as one RayPacket: how many (0: a single query) and this ray's
    // place among them; the rays of a packet are recorded one after the other.
    std::uint8_t packetRays = 0, packetIndex = 0;
    int tag = 0;  // the caller's label (the integrators store their RayKind)
};

// Up to kPacketSize rays queried together (rtcIntersect8 / rtcOccluded8): each gets the
// answer its single query would give, for less work per ray when the rays are coherent
// (neighbouring camera rays, their shadow rays toward one light).
inline constexpr int kPacketSize = 8;
struct RayPacket {
    // Set for the active lanes only (not cleared: one is made for every query).
    std::array<Vec3, kPacketSize> origin;
    std::array<Vec3, kPacketSize> direction;  // unit
    std::array<double, kPacketSize> tMax;
    std::uint32_t active = 0;  // bit i: lane i holds a ray

    void set(int lane, const Vec3& o, const Vec3& d, double t) {
        const auto i = static_cast<std::size_t>(lane);
        origin[i] = o;
        direction[i] = d;
        tMax[i] = t;
        active |= 1u << lane;
    }
};
using PacketHits = std::array<std::optional<RayHit>, kPacketSize>;

// How `traceRaw` replays a recording: every ray alone, or the packets as they were recorded.
enum class RawQueries { Single, AsRecorded };

struct AccelStats {
    double buildSeconds = 0.0;
    std::size_t triangles = 0;
    std::size_t spheres = 0;
    std::size_t geometryBytes = 0;  // float vertex and index buffers handed to Embree
};

class Accel {
  public:
    explicit Accel(const Scene& scene);
    ~Accel();
    Accel(const Accel&) = delete;
    Accel& operator=(const Accel&) = delete;

    // Closest hit along origin + t * direction for t in (0, tMax); direction unit length.
    std::optional<RayHit> intersect(const Vec3& origin, const Vec3& direction, double tMax) const;
    // The same, skipping every hit on the objects listed in `ignoreObjects` (found through
    // Embree's context filter): how coincident faces and media probes see past a surface.
    std::optional<RayHit> intersect(const Vec3& origin, const Vec3& direction, double tMax,
                                    std::span<const int> ignoreObjects) const;
    // Every hit along (0, tMax), in no particular order, up to out.size() of them (more are
    // dropped); returns how many were stored. For the few surfaces around a hit (decals,
    // docs/numerics.md "Coincident surfaces"): call it with a short tMax.
    std::size_t collectHits(const Vec3& origin, const Vec3& direction, double tMax,
                            std::span<RayHit> out) const;
    // Whether anything blocks the segment (0, tMax).
    bool occluded(const Vec3& origin, const Vec3& direction, double tMax) const;
    // The packet versions: the closest hit of every active lane (inactive lanes: none), and
    // the active lanes whose segment is blocked (bit i for lane i).
    void intersect(const RayPacket& rays, PacketHits& hits) const;
    std::uint32_t occluded(const RayPacket& rays) const;

    // Moves an exact surface point off its surface, to the side `direction` leaves on,
    // by a few float32 ulps of the point's magnitude in the BVH frame plus the size of
    // the primitive it lies on (after Wächter and Binder, Ray Tracing Gems ch. 6): the
    // smallest offset that keeps a ray from finding its own surface again, never a
    // fixed epsilon. The result is representable in float in the BVH frame.
    Vec3 spawnOrigin(const Vec3& p, const Vec3& geometricNormal, const Vec3& direction,
                     double featureSize) const;
    // The length spawnOrigin moves a point by (before its rounding to float), metres: also
    // the scale below which a second hit on the surface a ray just left is a self-hit.
    double spawnOffset(const Vec3& p, double featureSize) const;
    // The largest coordinate of p in the BVH frame, metres (what the offsets scale with).
    double frameMagnitude(const Vec3& p) const;

    // Traces recorded rays through plain rtcIntersect1 / rtcOccluded1 (RawQueries::Single) or
    // through the packets they were recorded in (rtcIntersect8 / rtcOccluded8 for those, a
    // packet cut short where `rays` ends), with no shading or bookkeeping; returns the number
    // of hits (so the work cannot be optimised away).
    std::size_t traceRaw(std::span<const RecordedRay> rays,
                         RawQueries queries = RawQueries::Single) const;

    const AccelStats& stats() const { return stats_; }
    const Vec3& frameOrigin() const { return frameOrigin_; }

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    Vec3 frameOrigin_{0.0};
    AccelStats stats_;
};

}  // namespace snell
