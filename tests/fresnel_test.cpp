#include "snell/materials/fresnel.h"

#include <gtest/gtest.h>

namespace snell {
namespace {

// Normal incidence: R = ((eta - 1)/(eta + 1))^2 (Born & Wolf 1.5.2, eq. 52 at theta = 0).
TEST(Fresnel, NormalIncidenceMatchesClosedForm) {
    for (double eta : {1.0001, 1.333, 1.5, 2.42, 4.0}) {
        const double expected = std::pow((eta - 1.0) / (eta + 1.0), 2.0);
        EXPECT_NEAR(fresnelDielectric(1.0, eta), expected, 1e-15 + 1e-13 * expected) << eta;
    }
}

// Index-matched interface: nothing reflects at any angle, even at grazing.
TEST(Fresnel, IndexMatchedReflectsNothing) {
    for (double c : {1.0, 0.5, 1e-3, 1e-9, 0.0}) EXPECT_EQ(fresnelDielectric(c, 1.0), 0.0) << c;
}

// Energy conservation: R + T = 1, T from the amplitude transmission coefficients.
TEST(Fresnel, ReflectancePlusTransmittanceIsOne) {
    for (double eta : {1.0 + 1e-6, 1.333, 1.5, 2.42, 10.0, 1.0 / 1.5}) {
        for (double c = 0.001; c <= 1.0; c += 0.0371) {
            if (!cosThetaTransmitted(c, eta)) continue;
            EXPECT_NEAR(fresnelDielectric(c, eta) + fresnelTransmittance(c, eta), 1.0, 1e-13)
                << "eta=" << eta << " cos=" << c;
        }
    }
}

// Critical angle from inside glass (eta = 1/1.5): sin(theta_c) = 1/1.5.
TEST(Fresnel, TotalInternalReflectionBeyondCriticalAngle) {
    const double eta = 1.0 / 1.5;
    const double thetaC = std::asin(eta);
    EXPECT_FALSE(cosThetaTransmitted(std::cos(thetaC + 1e-9), eta).has_value());
    EXPECT_TRUE(cosThetaTransmitted(std::cos(thetaC - 1e-9), eta).has_value());
    EXPECT_EQ(fresnelDielectric(std::cos(thetaC + 1e-9), eta), 1.0);
}

// Snell's law n1 sin(a1) = n2 sin(a2) and coplanarity of wi, wt and n.
TEST(Fresnel, RefractObeysSnellsLaw) {
    const Vec3 n(0, 0, 1);
    for (double a1deg : {0.0, 10.0, 45.0, 80.0, 89.9}) {
        const double a1 = radians(a1deg);
        const Vec3 wi(std::sin(a1), 0.0, std::cos(a1));
        const auto wt = refract(wi, n, 1.5);
        ASSERT_TRUE(wt.has_value());
        const double sinT = std::hypot(wt->x, wt->y);
        EXPECT_NEAR(std::sin(a1), 1.5 * sinT, 1e-14);
        EXPECT_LT(wt->z, 0.0);
        EXPECT_NEAR(wt->y, 0.0, 1e-16);
        EXPECT_LE(wt->x, 0.0);  // bends to the far side of the normal
    }
}

// The formula's own rounding, against the textbook form in 80-bit long double (11
// more bits): leaving dense glass (eta = 1/10, 1/2.42, 1/1.5) and entering it, R is
// within 16 ulps (u = 2^-53) relative. The reference starts from the same double
// g^2 = c^2 + (eta^2 - 1): near the critical angle that sum's rounding is amplified by
// |eta^2 - 1| / g^2 in any form (R's infinite slope there, docs/numerics.md, "Near the
// critical angle"), so it is an input here. Before the direct r_p form for eta < 1 this was
// 6429 ulps at eta = 1/10.
TEST(Fresnel, AccurateLeavingDenseMediaAgainstLongDouble) {
    for (double eta : {0.1, 1.0 / 2.42, 1.0 / 1.5, 1.5, 10.0}) {
        const double cosCritical = eta < 1.0 ? std::sqrt(1.0 - eta * eta) : 0.0;
        for (int i = 1; i < 200; ++i) {
            const double c = cosCritical + (1.0 - cosCritical) * i / 200.0;
            const double q = (eta - 1.0) * (eta + 1.0);
            const long double g = std::sqrt(static_cast<long double>(c * c + q));
            const long double cl = c, el = eta;
            const long double rs = (cl - g) / (cl + g),
                              rp = (el * el * cl - g) / (el * el * cl + g);
            const long double expected = 0.5L * (rs * rs + rp * rp);
            EXPECT_LE(std::abs(fresnelDielectric(c, eta) - expected), 16.0L * 0x1.0p-53L * expected)
                << "eta=" << eta << " cos=" << c;
        }
    }
}

}  // namespace
}  // namespace snell
