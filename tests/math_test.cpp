// Core math helpers against their definitions.
#include "snell/core/math.h"

#include <gtest/gtest.h>

namespace snell {
namespace {

// powExponent: repeated squaring for whole exponents, std::pow otherwise; the bound
// stated in math.h is (n + 2 log2 n) ulps relative, so (n + 22) u covers n <= 1024.
TEST(Math, PowExponentMatchesPow) {
    constexpr double u = 0x1.0p-53;
    for (double x : {0.0, 1e-3, 0.31, 0.5, 0.999, 1.0}) {
        for (double n : {0.0, 1.0, 2.0, 7.0, 32.0, 60.0, 200.0, 1000.0, 1024.0, 2.5, 1500.0}) {
            const double expected = std::pow(x, n);
            EXPECT_LE(std::abs(powExponent(x, n) - expected), (n + 22.0) * u * expected)
                << x << "^" << n;
        }
    }
}

// An orthonormal right-handed frame for any unit normal, including the z = -1 seam.
TEST(Math, FrameIsOrthonormal) {
    for (const Vec3 n : {Vec3(0, 0, 1), Vec3(0, 0, -1), glm::normalize(Vec3(1, 2, 3)),
                         glm::normalize(Vec3(-1e-9, 0, -1))}) {
        const Frame f = Frame::fromNormal(n);
        EXPECT_NEAR(glm::dot(f.s, f.t), 0.0, 1e-15);
        EXPECT_NEAR(glm::dot(f.s, f.n), 0.0, 1e-15);
        EXPECT_NEAR(glm::length(f.s), 1.0, 1e-15);
        EXPECT_NEAR(glm::length(f.t), 1.0, 1e-15);
        EXPECT_NEAR(glm::length(glm::cross(f.s, f.t) - n), 0.0, 1e-15);
        const Vec3 v(0.3, -0.4, 0.5);
        EXPECT_NEAR(glm::length(f.toWorld(f.toLocal(v)) - v), 0.0, 1e-15);
    }
}

}  // namespace
}  // namespace snell
