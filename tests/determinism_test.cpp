// The image does not depend on the thread count (DESIGN.md, "Deterministic sampling").
#include <gtest/gtest.h>

#include <cstring>

#include "test_support.h"

namespace snell {
namespace {

TEST(Determinism, SameSeedSameImageWithOneAndTwoThreads) {
    Scene scene = defaultScene();
    scene.camera.width = 96;
    scene.camera.height = 54;
    scene.camera.samplesPerPixel = 5;  // not a square: the N-rooks path
    const Image one = test::renderWhittedScene(scene, 1, 7);
    const Image two = test::renderWhittedScene(scene, 2, 7);
    ASSERT_EQ(one.pixels.size(), two.pixels.size());
    EXPECT_EQ(0,
              std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(float)));
    const Image otherSeed = test::renderWhittedScene(scene, 2, 8);
    EXPECT_NE(0, std::memcmp(one.pixels.data(), otherSeed.pixels.data(),
                             one.pixels.size() * sizeof(float)));
}

}  // namespace
}  // namespace snell
