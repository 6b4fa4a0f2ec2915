// Camera rays traced as one Embree packet (WhittedIntegrator::radiance of a RayPacket, the
// tile loop's path) give every pixel the value its ray traced alone gives, to the last bit:
// the packet changes how the queries are issued, never what is summed or in which order.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "snell/shading/pixel_footprint.h"
#include "test_support.h"

namespace snell {
namespace {

// Every pixel centre of a width x height image, in packets of `lanes` consecutive pixels
// of a row (inactive lanes between them when `holes`), against radiance() ray by ray.
void expectPacketsEqualSingleRays(const Scene& scene, bool holes, bool shadowed = true) {
    const Plan plan = makePlan(scene);
    const Accel accel(scene);
    const WhittedIntegrator integrator(scene, accel, plan);
    const ProjectiveCamera camera(scene.camera);
    TraceContext single, packets;
    int compared = 0, lit = 0;
    for (int y = 0; y < scene.camera.height; ++y) {
        for (int x0 = 0; x0 < scene.camera.width; x0 += kPacketSize) {
            RayPacket packet;
            std::array<PixelCorners, kPacketSize> corners;
            for (int i = 0; i < kPacketSize && x0 + i < scene.camera.width; ++i) {
                if (holes && (x0 + i + y) % 3 == 0) continue;
                const CameraRay ray = camera.ray(x0 + i + 0.5, y + 0.5);
                packet.set(i, ray.origin, ray.direction, std::numeric_limits<double>::infinity());
                if (plan.footprints) corners[static_cast<std::size_t>(i)] = pixelCorners(camera, x0 + i, y);
            }
            std::array<Color, kPacketSize> out;
            integrator.radiance(packet, packets, plan.footprints ? corners.data() : nullptr, out);
            for (int i = 0; i < kPacketSize; ++i) {
                if (!((packet.active >> i) & 1u)) continue;
                const auto k = static_cast<std::size_t>(i);
                const Color alone =
                    integrator.radiance(packet.origin[k], packet.direction[k], single, corners[k]);
                ASSERT_EQ(0, std::memcmp(&alone, &out[k], sizeof(Color)))
                    << "pixel " << x0 + i << "," << y << ": " << alone.r << " vs " << out[k].r;
                ++compared;
                lit += maxComponent(alone) > 0.0;
            }
        }
    }
    // The same rays by kind and the same shadow rays blocked, however they were queried.
    for (int k = 0; k < kRayKinds; ++k)
        EXPECT_EQ(single.counts.byKind[static_cast<std::size_t>(k)],
                  packets.counts.byKind[static_cast<std::size_t>(k)]) << kRayKindNames[k];
    EXPECT_EQ(single.shadowsBlocked, packets.shadowsBlocked);
    if (shadowed) {
        EXPECT_GT(single.shadowsBlocked, 0u);  // blocked lanes are part of the test
    }
    EXPECT_GT(lit, compared / 2);
}

Scene sceneAt(const std::string& path, int width, int height) {
    Scene scene = loadScene(std::string(SNELL_SOURCE_DIR) + "/" + path);
    scene.camera.width = width;
    scene.camera.height = height;
    return scene;
}

TEST(WhittedPackets, DefaultSceneEqualsSingleRays) {
    Scene scene = defaultScene();  // point, spot and distant light, a mirror
    scene.camera.width = 101;      // not a multiple of the packet size: a short last packet
    scene.camera.height = 57;
    expectPacketsEqualSingleRays(scene, false);
    expectPacketsEqualSingleRays(scene, true);
}

TEST(WhittedPackets, GlassBenchEqualsSingleRays) {
    expectPacketsEqualSingleRays(sceneAt("scenes/glass_bench.json", 96, 54), true);
}

TEST(WhittedPackets, DecalsAndTexturesEqualSingleRays) {
    // Decals (the shadow rays go ray by ray) and textures read over the pixel footprint.
    expectPacketsEqualSingleRays(sceneAt("scenes/decal_wall.json", 64, 36), true, false);
    expectPacketsEqualSingleRays(sceneAt("scenes/checker_floor.json", 64, 36), true);
}

}  // namespace
}  // namespace snell
