#include "snell/validate/plate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "snell/materials/fresnel.h"

namespace snell {
namespace {

constexpr double kU = 0x1p-53;  // unit roundoff of double

// ---- A 113-bit reference (GCC's __float128; only +-*/ are used, which libgcc provides, so the
// test needs no libquadmath). Products of two doubles are exact in it, sums keep ~34 digits, so
// the naive, cancelling formulas below are still accurate to ~1e-22 even at n = 1 + 1e-6.
__extension__ typedef __float128 Quad;

Quad qsqrt(Quad x) {
    if (x <= 0) return 0;
    Quad y = std::sqrt(static_cast<double>(x));  // 53 bits, then Newton doubles them each step
    for (int i = 0; i < 3; ++i) y = (y + x / y) / 2;
    return y;
}
Quad qabs(Quad x) {
    return x < 0 ? -x : x;
}

struct QVec {
    Quad x, y, z;
};
QVec toQuad(const Vec3& v) {
    return {v.x, v.y, v.z};
}
Quad dot(const QVec& a, const QVec& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
QVec cross(const QVec& a, const QVec& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// The offset in the naive form d = t sin(a1) (1 - cos(a1) / (n cos(a2))), n cos(a2) =
// sqrt(n^2 - 1 + cos^2 a1): the same function of (c, s1, n, t) as the stable form
// (docs/numerics.md, "Lateral offset": t sin(a1 - a2)/cos(a2) = t s1 (s - c)/s), evaluated with
// its cancellation in quad precision.
Quad offsetReference(Quad c, Quad s1, Quad n, Quad t) {
    const Quad s = qsqrt(n * n - 1 + c * c);
    return t * s1 * (1 - c / s);
}

struct QIncidence {
    Quad c, s1;
};
// Exact cos and sin of the angle between two double vectors, to quad precision.
QIncidence incidenceReference(const Vec3& dir, const Vec3& normal) {
    const QVec d = toQuad(dir), n = toQuad(normal);
    const Quad lengths = qsqrt(dot(d, d) * dot(n, n));
    const QVec x = cross(d, n);
    return {qabs(dot(d, n)) / lengths, qsqrt(dot(x, x)) / lengths};
}

std::string sci(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
    return buffer;
}

double relativeError(double value, Quad reference) {
    return static_cast<double>(qabs(static_cast<Quad>(value) - reference) / qabs(reference));
}

// ---- The sweep used by the geometric tests: the validation's default orientations (axis-aligned
// from either side, tilted, nearly axis-aligned), both positions, four thicknesses.
struct Orientation {
    Vec3 normal;
    double azimuth;
};
const std::vector<Orientation> kOrientations{
    {{0, 0, 1}, 0.0},
    {{0, -1, 0}, 0.0},
    {glm::normalize(Vec3(1, 2, 3)), 0.7},
    {glm::normalize(Vec3(-0.48, 0.6, 0.64)), 2.1},
    {glm::normalize(Vec3(0.01, -1, 0.02)), 0.3},
};
const std::vector<Vec3> kCenters{Vec3(0.0), Vec3(6e4, -4.8e4, 6.4e4)};  // |second| = 1e5
const std::vector<double> kThicknesses{1e-4, 1e-2, 1.0, 1e3};
const std::vector<double> kAngles{0.0,         1e-6,        radians(30),   radians(60),
                                  radians(80), radians(89), radians(89.9), radians(89.999)};

struct Ray {
    Plate plate;
    Vec3 origin, dir;
};
Ray makeRay(const Orientation& o, const Vec3& center, double t, double n, double a1) {
    const Frame frame = Frame::fromNormal(o.normal);
    const Vec3 tangent = std::cos(o.azimuth) * frame.s + std::sin(o.azimuth) * frame.t;
    const Vec3 dir = glm::normalize(-std::cos(a1) * o.normal + std::sin(a1) * tangent);
    const Plate plate{center, o.normal, t, n, 1.0};
    return {plate, center + (0.5 * t) * o.normal - t * dir, dir};
}

// ============================ closed form ============================

// The stable form against the naive one in quad precision, for exact double inputs (c, s1).
// Stated bound (docs/validation.md, derived term by term): 14u relative for n >= 1, any angle.
TEST(PlateClosedForm, WithinFourteenUlpsOfQuadReference) {
    double worst = 0.0;
    for (double n : {1.0 + 1e-12, 1.0 + 1e-6, 1.0001, 1.333, 1.5, 2.42, 4.0, 10.0}) {
        for (double a1 : {1e-12, 1e-9, 1e-6, 1e-3, 0.1, 0.5, 1.0, 1.3, 1.5, radians(89.9),
                          radians(89.999), radians(89.99999), kPi / 2 - 1e-12}) {
            const double c = std::cos(a1), s1 = std::sin(a1);
            for (double t : {1e-4, 1.0, 1e3}) {
                const double d = lateralOffsetClosedForm(c, s1, n, t);
                const double rel = relativeError(d, offsetReference(c, s1, n, t));
                worst = std::max(worst, rel);
                EXPECT_LE(rel, 14 * kU) << "n=" << n << " a1=" << a1 << " t=" << t;
            }
        }
    }
    RecordProperty("worstRelativeErrorInUlps", sci(worst / kU));
}

// n < 1 (plate rarer than its surroundings): negative offset; the bound grows by
// kappaTIR = (c^2 + |q|)/(c^2 + q) from the cancellation in q + c^2 near the critical angle.
TEST(PlateClosedForm, RarerPlateBendsAwayWithinConditionedBound) {
    const double n = 1.0 / 1.5;
    for (double a1 : {0.1, 0.5, 0.7, 0.72, 0.7297}) {  // theta_c = asin(1/1.5) = 0.7297276562
        const double c = std::cos(a1), s1 = std::sin(a1);
        const double d = lateralOffsetClosedForm(c, s1, n, 1.0);
        EXPECT_LT(d, 0.0);
        const double q = (n - 1) * (n + 1);
        const double kappaTIR = (c * c + std::abs(q)) / (c * c + q);
        EXPECT_LE(relativeError(d, offsetReference(c, s1, n, 1.0)), 14 * kU * kappaTIR) << a1;
    }
    EXPECT_TRUE(std::isnan(lateralOffsetClosedForm(std::cos(0.8), std::sin(0.8), n, 1.0)));
}

// Small angles: d = t a1 (1 - 1/n) (1 + O(a1^2)) (Taylor expansion of t s1 (1 - c/s);
// the relative a1^2 term is (1 + 1/n)/(2n) - 1/6 < 1). At a1 = 1e-8 the O(a1^2) term is 1e-16.
TEST(PlateClosedForm, SmallAngleLimit) {
    for (double n : {1.0001, 1.5, 4.0}) {
        for (double a1 : {1e-8, 1e-10, 1e-200}) {
            const double t = 2.0;
            // (n - 1)/n, not 1 - 1/n: the latter cancels (1e-12 relative at n = 1.0001).
            const double expected = t * a1 * ((n - 1.0) / n);
            const double d = lateralOffsetClosedForm(std::cos(a1), std::sin(a1), n, t);
            EXPECT_NEAR(d, expected, expected * (a1 * a1 + 8 * kU)) << n << " " << a1;
        }
    }
}

// Grazing: d -> t for n > 1; at c = 0, d = t q / sqrt(q)^2, t within 4u (sqrt, two products
// and a quotient); d = t (1 - c/sqrt(q) + O(c^2)) close to it.
TEST(PlateClosedForm, GrazingLimit) {
    for (double n : {1.0001, 1.333, 1.5, 4.0}) {
        const double t = 3.0;
        EXPECT_NEAR(lateralOffsetClosedForm(0.0, 1.0, n, t), t, 4 * kU * t) << n;
        const double c = 1e-9;
        const double sqrtQ = std::sqrt((n - 1) * (n + 1));
        EXPECT_NEAR(lateralOffsetClosedForm(c, std::sqrt(1 - c * c), n, t), t * (1 - c / sqrtQ),
                    t * (c * c / (sqrtQ * sqrtQ) + 4 * kU))
            << n;
    }
}

// Index-matched plate: no bending, so exactly no offset, at every angle including grazing; and
// normal incidence never shifts the ray.
TEST(PlateClosedForm, ZeroAtIndexMatchAndNormalIncidence) {
    for (double a1 : {0.0, 1e-6, 0.5, 1.5, kPi / 2}) {
        EXPECT_EQ(lateralOffsetClosedForm(std::cos(a1), std::sin(a1), 1.0, 1.0), 0.0) << a1;
    }
    for (double n : {1.0001, 1.5, 10.0}) EXPECT_EQ(lateralOffsetClosedForm(1.0, 0.0, n, 1.0), 0.0);
}

// ============================ incidence and critical angle ============================

// cos and sin of the incidence from the vectors, against the quad values: a few ulps at every
// angle, also sin at 1e-6 rad between tilted vectors and cos at 89.999 deg, where plain dot and
// cross products would lose 10 and 5 digits respectively.
TEST(PlateIncidence, AccurateAtAllAnglesFromTiltedVectors) {
    for (const Orientation& o : kOrientations) {
        for (double a1 : kAngles) {
            if (a1 == 0.0) continue;
            const Ray ray = makeRay(o, Vec3(0.0), 1.0, 1.5, a1);
            const Incidence got = incidenceOf(ray.dir, o.normal);
            const QIncidence ref = incidenceReference(ray.dir, o.normal);
            EXPECT_LE(relativeError(got.cosA1, ref.c), 4 * kU) << a1;
            EXPECT_LE(relativeError(got.sinA1, ref.s1), 4 * kU) << a1;
        }
    }
}

// sin(theta_c) = nOut/nIn (Snell at 90 deg); no critical angle from the rarer side.
TEST(PlateCriticalAngle, MatchesSnellAndIsAbsentFromRarerSide) {
    EXPECT_NEAR(*criticalAngle(1.5, 1.0), std::asin(1.0 / 1.5), 4 * kU);
    EXPECT_NEAR(*criticalAngle(1.5, 1.333), std::asin(1.333 / 1.5), 8 * kU);
    EXPECT_FALSE(criticalAngle(1.0, 1.5).has_value());
    EXPECT_FALSE(criticalAngle(1.333, 1.333).has_value());
    // Close indices: cos(theta_c) = sqrt(nIn^2 - nOut^2)/nIn, which asin(nOut/nIn) cannot resolve.
    const double n = 1.0 + 1e-12;
    const double cosC = std::sqrt((n - 1) * (n + 1)) / n;
    EXPECT_NEAR(kPi / 2 - *criticalAngle(n, 1.0), std::asin(cosC), 1e-15);
}

// A ray inside the glass meeting the face at theta_c + 1e-9 is totally reflected, at
// theta_c - 1e-9 it is transmitted. The margin changes cos^2(theta_t) by ~sin(2 theta_c) 1e-9,
// >= 2.8e-12 here, far above the ~8u rounding, so the outcome is decided exactly.
TEST(PlateCriticalAngle, TotalInternalReflectionOneNanoradianEitherSide) {
    const Vec3 n = glm::normalize(Vec3(-0.48, 0.6, 0.64));  // the inner side of the exit face
    const Frame frame = Frame::fromNormal(n);
    for (double ior : {1.0 + 1e-6, 1.0001, 1.333, 1.5, 2.42, 4.0, 10.0}) {
        const double thetaC = *criticalAngle(ior, 1.0);
        const double eta = 1.0 / ior;
        const auto ray = [&](double theta) {  // travelling toward the face, from inside
            return glm::normalize(-std::cos(theta) * n + std::sin(theta) * frame.s);
        };
        const Vec3 above = ray(thetaC + 1e-9), below = ray(thetaC - 1e-9);
        EXPECT_FALSE(refract(-above, n, eta).has_value()) << ior;
        EXPECT_EQ(fresnelDielectric(incidenceOf(above, n).cosA1, eta), 1.0) << ior;
        EXPECT_TRUE(refract(-below, n, eta).has_value()) << ior;
        EXPECT_GT(fresnelTransmittance(incidenceOf(below, n).cosA1, eta), 0.0) << ior;
    }
}

// ============================ the geometric analytic path ============================

// The geometric offset (plane intersection, refract(), far plane, FMA cross product) against the
// quad closed form of the same double vectors. Derived bound (docs/validation.md): a double unit
// vector holds a direction to ~u, so |error| <= u L2 (4 + 8 cos a1 / cos a2), L2 = t / cos a2
// the path length inside; relative that is ~4u / sin(a1 - a2), which is <= 1e-12 except where
// a1 - a2 < ~5e-4 rad (a1 -> 0, n -> 1). Near grazing (d -> t, L2 -> t n / sqrt(n^2 - 1)) the
// bound is 4u n / sqrt(n^2 - 1) relative: 3.1e-14 for n = 1.0001, 4e-16 for n = 1.5 (and
// 3.1e-13 for n = 1 + 1e-6). Asserted here with a factor 2.
TEST(PlateAnalyticPath, OffsetMatchesClosedFormWithinDerivedBound) {
    double worstInUL2 = 0.0, worstGrazingRel = 0.0, worstConditionedRel = 0.0;
    for (double n : {1.0 + 1e-6, 1.0001, 1.333, 1.5, 2.42, 4.0, 10.0})
        for (double a1 : kAngles)
            for (const Orientation& o : kOrientations)
                for (const Vec3& center : kCenters)
                    for (double t : kThicknesses) {
                        const Ray ray = makeRay(o, center, t, n, a1);
                        const PlatePath path = tracePlateAnalytic(ray.plate, ray.origin, ray.dir);
                        ASSERT_TRUE(path.hit && !path.entryTIR && !path.exitTIR);
                        const QIncidence inc = incidenceReference(path.dir, o.normal);
                        const Quad ref = offsetReference(inc.c, inc.s1, n, t);
                        const double err =
                            static_cast<double>(qabs(static_cast<Quad>(path.lateralOffset) - ref));
                        const double c = path.incidence.cosA1;
                        const double bound = kU * path.insideLength * (4 + 8 * c / path.cosA2);
                        EXPECT_LE(err, 2 * bound) << path;
                        worstInUL2 = std::max(worstInUL2, err / (kU * path.insideLength));
                        if (ref == 0) continue;
                        const double rel = err / static_cast<double>(qabs(ref));
                        if (a1 >= radians(89) && n >= 1.0001)
                            worstGrazingRel = std::max(worstGrazingRel, rel);
                        // Where conditioning allows: the derived bound is under 1e-12 relative.
                        if (2 * bound <= 1e-12 * static_cast<double>(qabs(ref))) {
                            EXPECT_LE(rel, 1e-12) << path;
                            worstConditionedRel = std::max(worstConditionedRel, rel);
                        }
                    }
    EXPECT_LE(worstGrazingRel, 3.2e-14);
    RecordProperty("worstErrorOverUL2", sci(worstInUL2));
    RecordProperty("worstGrazingRelative", sci(worstGrazingRel));
    RecordProperty("worstConditionedRelative", sci(worstConditionedRel));
}

// The exit ray is parallel to the incident one (sin a3 = sin a1). Derived bound on the computed
// angle: u (4 + 8 kappa + 4 n^2 sin a1 / cos a1), kappa = sqrt(n^2 - sin^2 a1)/cos a1 carrying
// the in-plate direction error through the exit face, n^2 s1/c from the exit face's own
// cancellation in cos^2 a2 - (1 - 1/n^2) = cos^2 a1 / n^2. Below 1e-14 rad up to 30 deg for
// n <= 2.42 (bound 8.7e-15); 1.7e-10 rad at 89.999 deg for n = 4 (bound 4.7e-10).
TEST(PlateAnalyticPath, ExitDirectionParallelToEntry) {
    for (double n : {1.0 + 1e-6, 1.0001, 1.333, 1.5, 2.42, 4.0, 10.0})
        for (double a1 : kAngles)
            for (const Orientation& o : kOrientations) {
                const Ray ray = makeRay(o, Vec3(0.0), 1.0, n, a1);
                const PlatePath path = tracePlateAnalytic(ray.plate, ray.origin, ray.dir);
                const double c = path.incidence.cosA1, s1 = path.incidence.sinA1;
                const double kappa = std::sqrt((n - 1) * (n + 1) + c * c) / c;
                const double bound = kU * (4 + 8 * kappa + 4 * n * n * s1 / c);
                EXPECT_LE(path.exitAngle, 2 * bound) << path;
                if (a1 <= radians(30) && n <= 2.42) {
                    EXPECT_LT(path.exitAngle, 1e-14) << path;
                }
            }
}

// R + T = 1 at both faces with T from the amplitude coefficients (Born & Wolf 1.5.2), and
// Stokes reciprocity T_exit = T_entry. The exit face (eta < 1) is the harder one: fresnel.cpp's
// r_p numerator (eta^2+1)c^2 - 1 is divided by (eta^2 c + g)^2, small when eta << 1; bound
// u (16 + |q| (3 (eta^2+1) c^2 + 1) / (eta^2 c + g)^2). Up to n = 4 that stays below 1e-13.
TEST(PlateAnalyticPath, FresnelConservesEnergyAtBothFaces) {
    for (double n : {1.0 + 1e-6, 1.0001, 1.333, 1.5, 2.42, 4.0, 10.0})
        for (double a1 : kAngles) {
            const Ray ray = makeRay(kOrientations[2], Vec3(0.0), 1.0, n, a1);
            const PlatePath path = tracePlateAnalytic(ray.plate, ray.origin, ray.dir);
            for (const FresnelFace& f : {path.entryFresnel, path.exitFresnel}) {
                const double q = (f.eta - 1) * (f.eta + 1), c = f.cosThetaI;
                const double g = std::sqrt(c * c + q), e2 = f.eta * f.eta, den = e2 * c + g;
                const double bound =
                    kU * (16 + std::abs(q) * (3 * (e2 + 1) * c * c + 1) / (den * den));
                EXPECT_LE(std::abs(f.R + f.T - 1), 2 * bound) << path;
                if (n <= 4.0) {
                    EXPECT_LE(std::abs(f.R + f.T - 1), 1e-13) << path;
                }
            }
            // T_exit depends on g' = sqrt(cos^2 a2 + q') = cos(a1)/n, whose argument has absolute
            // error ~4u: relative error of T <= u (8 + 4 / g'^2) (with c^2 + |q| + eta^2 <= 1).
            const double g2 = path.incidence.cosA1 * path.incidence.cosA1 / (n * n);
            EXPECT_NEAR(path.exitFresnel.T, path.entryFresnel.T,
                        2 * kU * (8 + 4 / g2) * path.entryFresnel.T + 16 * kU)
                << path;
        }
}

// A plate 1e5 m from the origin keeps the digits of one at the origin: every length that decides
// the offset is relative to the entry point. Measured from the absolute points instead, the
// offset carries their quantisation, ulp(1e5) = 1.5e-11 m, bounded by 4u|P|.
TEST(PlateAnalyticPath, FarPlateKeepsItsDigits) {
    for (double t : {1e-4, 1.0}) {
        const Ray nearRay = makeRay(kOrientations[2], kCenters[0], t, 1.5, radians(30));
        const Ray farRay = makeRay(kOrientations[2], kCenters[1], t, 1.5, radians(30));
        const PlatePath nearPath = tracePlateAnalytic(nearRay.plate, nearRay.origin, nearRay.dir);
        const PlatePath farPath = tracePlateAnalytic(farRay.plate, farRay.origin, farRay.dir);
        const QIncidence inc = incidenceReference(farPath.dir, farRay.plate.normal);
        const Quad ref = offsetReference(inc.c, inc.s1, 1.5, t);
        EXPECT_LE(relativeError(farPath.lateralOffset, ref), 16 * kU);
        EXPECT_LE(relativeError(nearPath.lateralOffset, ref), 16 * kU);

        TracedPlatePath absoluteOnly;
        absoluteOnly.entry = farPath.entry;
        absoluteOnly.exit = farPath.exit;
        absoluteOnly.ok = true;
        const double fromAbsolute =
            measuredLateralOffset(farRay.plate, farRay.origin, farRay.dir, absoluteOnly);
        EXPECT_LE(std::abs(fromAbsolute - farPath.lateralOffset),
                  4 * kU * glm::length(farPath.exit));
    }
}

// The offset scales with t: relative accuracy is the same for t = 1e-4 m and t = 1e3 m.
TEST(PlateAnalyticPath, ThinAndThickPlates) {
    for (double t : {1e-4, 1e3}) {
        for (const Orientation& o : kOrientations) {
            const Ray ray = makeRay(o, kCenters[1], t, 1.5, radians(60));
            const PlatePath path = tracePlateAnalytic(ray.plate, ray.origin, ray.dir);
            const QIncidence inc = incidenceReference(path.dir, o.normal);
            EXPECT_LE(relativeError(path.lateralOffset, offsetReference(inc.c, inc.s1, 1.5, t)),
                      16 * kU)
                << path;
            // The exit lies on the back face: one thickness along -nF from the entry.
            EXPECT_NEAR(-glm::dot(path.exitFromEntry, path.frontNormal), t, 4 * kU * t);
        }
    }
}

// IOR 1: the ray goes straight through (refract() with eta = 1 returns the incident direction),
// closed form exactly 0, geometric offset within u L2. IOR 1 + 1e-6: the offset is ~1e-6 of the
// path, the closed form keeps 14u, the geometric path ~u / sin(a1 - a2) = 2e-10 relative at
// 30 deg. IOR 10: strong bending, ordinary accuracy.
TEST(PlateAnalyticPath, ExtremeIndices) {
    for (const Orientation& o : kOrientations) {
        const Ray matched = makeRay(o, Vec3(0.0), 1.0, 1.0, radians(60));
        const PlatePath straight = tracePlateAnalytic(matched.plate, matched.origin, matched.dir);
        EXPECT_EQ(
            lateralOffsetClosedForm(straight.incidence.cosA1, straight.incidence.sinA1, 1.0, 1.0),
            0.0);
        EXPECT_LE(std::abs(straight.lateralOffset), 2 * kU * straight.insideLength) << straight;
        EXPECT_LE(straight.exitAngle, 4 * kU);
        EXPECT_EQ(straight.entryFresnel.R, 0.0);

        const double n = 1.0 + 1e-6;
        const Ray close = makeRay(o, Vec3(0.0), 1.0, n, radians(30));
        const PlatePath path = tracePlateAnalytic(close.plate, close.origin, close.dir);
        const QIncidence inc = incidenceReference(path.dir, o.normal);
        const Quad ref = offsetReference(inc.c, inc.s1, n, 1.0);
        EXPECT_LE(relativeError(lateralOffsetClosedForm(static_cast<double>(inc.c),
                                                        static_cast<double>(inc.s1), n, 1.0),
                                ref),
                  14 * kU);
        const double bound = kU * path.insideLength * (4 + 8 * path.incidence.cosA1 / path.cosA2);
        EXPECT_LE(relativeError(path.lateralOffset, ref), 2 * bound / static_cast<double>(ref));
        EXPECT_GT(relativeError(path.lateralOffset, ref), 1e-12);  // conditioning, not a bug

        const Ray dense = makeRay(o, Vec3(0.0), 1.0, 10.0, radians(80));
        const PlatePath bent = tracePlateAnalytic(dense.plate, dense.origin, dense.dir);
        const QIncidence incDense = incidenceReference(bent.dir, o.normal);
        EXPECT_LE(
            relativeError(bent.lateralOffset, offsetReference(incDense.c, incDense.s1, 10.0, 1.0)),
            16 * kU);
    }
}

// The outside index is folded into n = ior / outsideIor: glass 1.5 in water 1.333 bends like
// n = 1.5/1.333; a plate of 1.0001 in water totally reflects beyond asin(1.0001/1.333).
TEST(PlateAnalyticPath, OutsideIndexAndEntryTIR) {
    const Orientation& o = kOrientations[3];
    Ray ray = makeRay(o, Vec3(0.0), 1.0, 1.5, radians(30));
    ray.plate.outsideIor = 1.333;
    const PlatePath path = tracePlateAnalytic(ray.plate, ray.origin, ray.dir);
    const QIncidence inc = incidenceReference(path.dir, o.normal);
    EXPECT_LE(relativeError(path.lateralOffset, offsetReference(inc.c, inc.s1, 1.5 / 1.333, 1.0)),
              16 * kU);

    Ray rare = makeRay(o, Vec3(0.0), 1.0, 1.0001, radians(60));
    rare.plate.outsideIor = 1.333;
    const PlatePath reflected = tracePlateAnalytic(rare.plate, rare.origin, rare.dir);
    EXPECT_TRUE(reflected.hit);
    EXPECT_TRUE(reflected.entryTIR);
    EXPECT_EQ(reflected.entryFresnel.R, 1.0);
    EXPECT_TRUE(plateReference(rare.plate, rare.origin, rare.dir).entryTIR);
}

// The closed-form reference points (compensated, no refract()) agree with the geometric path:
// entry within u ((7 L0 + 2t) / cos a1 + L0), exit within that + u L2 (4 + 4 / cos a2)
// (docs/validation.md), here with a factor 2.
TEST(PlateReference, AgreesWithGeometricPath) {
    for (double n : {1.0001, 1.5, 4.0})
        for (double a1 : kAngles)
            for (const Orientation& o : kOrientations)
                for (const Vec3& center : kCenters) {
                    const double t = 1e-2;
                    const Ray ray = makeRay(o, center, t, n, a1);
                    const PlatePath path = tracePlateAnalytic(ray.plate, ray.origin, ray.dir);
                    const PlateReference ref = plateReference(ray.plate, ray.origin, ray.dir);
                    const double c = ref.incidence.cosA1;
                    const double L0 = glm::length(ref.entryFromOrigin);
                    const double entryBound = kU * ((7 * L0 + 2 * t) / c + L0);
                    const Vec3 entryDelta = path.entryFromOrigin - ref.entryFromOrigin;
                    EXPECT_LE(glm::length(entryDelta), 2 * entryBound) << path;
                    const double exitBound =
                        entryBound + kU * ref.insideLength * (4 + 4 / ref.cosA2);
                    EXPECT_LE(glm::length(entryDelta + path.exitFromEntry - ref.exitFromEntry),
                              2 * exitBound)
                        << path;
                    EXPECT_EQ(ref.lateralOffset,
                              lateralOffsetClosedForm(c, ref.incidence.sinA1, n, t));
                }
}

// The PlateTracer interface: the analytic tracer fills the relative fields, and measuring its
// output reproduces the path's own offset bit for bit; a ray moving away misses.
TEST(PlateTracerInterface, AnalyticTracerRoundTrips) {
    const Ray ray = makeRay(kOrientations[2], kCenters[1], 0.5, 1.5, radians(45));
    const PlateTracer tracer = analyticPlateTracer();
    const TracedPlatePath traced = tracer(ray.plate, ray.origin, ray.dir);
    ASSERT_TRUE(traced.ok) << traced;
    ASSERT_TRUE(traced.entryFromOrigin && traced.exitFromEntry);
    const PlatePath path = tracePlateAnalytic(ray.plate, ray.origin, ray.dir);
    EXPECT_EQ(measuredLateralOffset(ray.plate, ray.origin, ray.dir, traced), path.lateralOffset);
    EXPECT_GT(path.lateralOffset, 0.0);  // toward the inward normal for n > 1

    const TracedPlatePath away = tracer(ray.plate, ray.origin - 10.0 * ray.dir, -ray.dir);
    EXPECT_FALSE(away.ok);
    EXPECT_EQ(away.failure, "missed the plate");
}

TEST(PlateValidation, RejectsInvalidPlates) {
    EXPECT_TRUE(validatePlate(Plate{}).empty());
    Plate bad;
    bad.normal = Vec3(0, 0, 2);
    bad.thickness = 0.0;
    bad.ior = -1.0;
    EXPECT_EQ(validatePlate(bad).size(), 3u);
}

}  // namespace
}  // namespace snell
