#include "snell/validate/plate.h"

#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include "snell/core/error.h"
#include "snell/materials/fresnel.h"

namespace snell {

namespace {

// Error-free and compensated primitives. Correct only without value-changing optimisations
// (-ffast-math would fold them away); std::fma is exact by definition.

// s + e = a + b exactly (Knuth's TwoSum).
void twoSum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bVirtual = s - a;
    e = (a - (s - bVirtual)) + (b - bVirtual);
}

// a*b - c*d to within 2u of the exact result, also when the two products nearly cancel
// (Kahan's algorithm; Jeannerod, Louvet and Muller, Math. Comp. 82, 2013).
double differenceOfProducts(double a, double b, double c, double d) {
    const double cd = c * d;
    const double roundoff = std::fma(-c, d, cd);  // cd - c*d exactly
    const double diff = std::fma(a, b, -cd);
    return diff + roundoff;
}

Vec3 crossAccurate(const Vec3& a, const Vec3& b) {
    return {differenceOfProducts(a.y, b.z, a.z, b.y), differenceOfProducts(a.z, b.x, a.x, b.z),
            differenceOfProducts(a.x, b.y, a.y, b.x)};
}

// a . b + extra as accurately as if computed in twice the precision, then rounded
// (Dot2 of Ogita, Rump and Oishi, SIAM J. Sci. Comput. 26, 2005).
double dotAccurate(const Vec3& a, const Vec3& b, double extra = 0.0) {
    double sum = extra;
    double compensation = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double product = a[i] * b[i];
        const double productError = std::fma(a[i], b[i], -product);
        double sumError = 0.0;
        twoSum(sum, product, sum, sumError);
        compensation += sumError + productError;
    }
    return sum + compensation;
}

double normAccurate(const Vec3& v) {
    return std::sqrt(dotAccurate(v, v));
}

// The signed distance of the point origin + a + b from the line (origin, dir), positive toward
// the inward normal -frontNormal. a and b are relative vectors, so nothing absolute is rounded;
// cross(v, dir) has the length of v's part perpendicular to dir (times |dir|), and the two
// cross products are taken separately so that a (nearly parallel to dir) adds no rounding of b.
double signedOffset(const Vec3& a, const Vec3& b, const Vec3& dir, const Vec3& frontNormal) {
    const Vec3 perpendicular = crossAccurate(a, dir) + crossAccurate(b, dir);
    const double magnitude = normAccurate(perpendicular) / normAccurate(dir);
    // Lagrange: cross(v, d) . cross(-n, d) = (v_perp . (-n)_perp) |d|^2, so its sign is the side.
    const Vec3 inward = crossAccurate(-frontNormal, dir);
    return glm::dot(perpendicular, inward) < 0.0 ? -magnitude : magnitude;
}

}  // namespace

std::vector<std::string> validatePlate(const Plate& plate) {
    std::vector<std::string> problems;
    const auto finite = [](double x) { return std::isfinite(x); };
    if (!isFinite(plate.center)) problems.push_back("center must be finite");
    const double normalLength = isFinite(plate.normal) ? normAccurate(plate.normal) : 0.0;
    if (!(std::abs(normalLength - 1.0) <= 1e-12))
        problems.push_back("normal must be a unit vector (length " + std::to_string(normalLength) +
                           ")");
    if (!finite(plate.thickness) || !(plate.thickness > 0.0))
        problems.push_back("thickness must be > 0 metres");
    if (!finite(plate.ior) || !(plate.ior > 0.0)) problems.push_back("ior must be > 0");
    if (!finite(plate.outsideIor) || !(plate.outsideIor > 0.0))
        problems.push_back("outsideIor must be > 0");
    return problems;
}

Incidence incidenceOf(const Vec3& dir, const Vec3& normal) {
    const double lengths = normAccurate(dir) * normAccurate(normal);
    SNELL_CHECK(lengths > 0.0);
    Incidence incidence;
    incidence.cosA1 = std::min(1.0, std::abs(dotAccurate(dir, normal)) / lengths);
    incidence.sinA1 = std::min(1.0, normAccurate(crossAccurate(dir, normal)) / lengths);
    return incidence;
}

double lateralOffsetClosedForm(double cosA1, double sinA1, double n, double t) {
    SNELL_DCHECK(cosA1 >= 0.0 && cosA1 <= 1.0 && sinA1 >= 0.0 && sinA1 <= 1.0);
    SNELL_DCHECK(n > 0.0 && t >= 0.0);
    const double q = (n - 1.0) * (n + 1.0);  // n - 1 is exact for n in [0.5, 2] (Sterbenz)
    if (q == 0.0 || sinA1 == 0.0) return 0.0;
    const double nCosA2Squared = q + cosA1 * cosA1;  // n^2 cos^2(a2); <= 0 means TIR (n < 1)
    if (nCosA2Squared <= 0.0) return std::numeric_limits<double>::quiet_NaN();
    const double s = std::sqrt(nCosA2Squared);
    return t * sinA1 * q / (s * (s + cosA1));
}

std::optional<double> criticalAngle(double nInside, double nOutside) {
    if (!(nInside > nOutside)) return std::nullopt;
    // cos(theta_c) = sqrt(nIn^2 - nOut^2) / nIn; the factored difference keeps it accurate when
    // the indices are close, where asin(nOut / nIn) is ill-conditioned (slope 1 / cos(theta_c)).
    return std::atan2(nOutside, std::sqrt((nInside - nOutside) * (nInside + nOutside)));
}

std::optional<Vec3> frontNormalOf(const Plate& plate, const Vec3& dir) {
    const double cosine = dotAccurate(plate.normal, dir);
    if (cosine == 0.0 || !std::isfinite(cosine)) return std::nullopt;
    return cosine < 0.0 ? plate.normal : -plate.normal;
}

double angleBetween(const Vec3& a, const Vec3& b) {
    return std::atan2(normAccurate(crossAccurate(a, b)), dotAccurate(a, b));
}

PlatePath tracePlateAnalytic(const Plate& plate, const Vec3& origin, const Vec3& dir) {
    PlatePath path;
    path.dir = glm::normalize(dir);
    const auto frontNormal = frontNormalOf(plate, path.dir);
    if (!frontNormal) return path;
    const Vec3 nF = *frontNormal;
    path.frontNormal = nF;
    path.eta = plate.ior / plate.outsideIor;
    path.incidence = incidenceOf(path.dir, nF);

    // Ray-plane intersection in plain double, relative to the plate centre (the exact definition)
    // rather than to a rounded point of the front face. h0 = height of the origin above the face.
    const double h0 = glm::dot(origin - plate.center, nF) - 0.5 * plate.thickness;
    if (!(h0 >= 0.0)) return path;  // the origin is not in front of the front face
    const double cosDir = -glm::dot(path.dir, nF);
    if (!(cosDir > 0.0)) return path;  // grazing beyond what a plain dot product resolves
    path.hit = true;
    path.entryFromOrigin = (h0 / cosDir) * path.dir;
    path.entry = origin + path.entryFromOrigin;

    const double cosA1 = path.incidence.cosA1;
    path.entryFresnel = {cosA1, path.eta, fresnelDielectric(cosA1, path.eta),
                         fresnelTransmittance(cosA1, path.eta)};
    const auto inside = refract(-path.dir, nF, path.eta);
    if (!inside) {
        path.entryTIR = true;
        return path;
    }
    path.insideDir = *inside;
    path.cosA2 = -glm::dot(path.insideDir, nF);
    // Far-plane intersection from the entry point, which lies on the front face by construction:
    // the path covers exactly one thickness along -nF whatever the rounding of the absolute point.
    path.insideLength = plate.thickness / path.cosA2;
    path.exitFromEntry = path.insideLength * path.insideDir;
    path.exit = path.entry + path.exitFromEntry;

    // The exit face sees eta' = outsideIor / ior, rounded once (not 1 / eta, rounded twice).
    const double etaExit = plate.outsideIor / plate.ior;
    path.exitFresnel = {path.cosA2, etaExit, fresnelDielectric(path.cosA2, etaExit),
                        fresnelTransmittance(path.cosA2, etaExit)};
    path.lateralOffset = signedOffset(path.entryFromOrigin, path.exitFromEntry, path.dir, nF);
    const auto out = refract(-path.insideDir, nF, etaExit);
    if (!out) {
        path.exitTIR = true;
        return path;
    }
    path.exitDir = *out;
    path.exitAngle = angleBetween(path.exitDir, path.dir);
    return path;
}

PlateReference plateReference(const Plate& plate, const Vec3& origin, const Vec3& dir) {
    PlateReference ref;
    ref.dir = glm::normalize(dir);
    const auto frontNormal = frontNormalOf(plate, ref.dir);
    if (!frontNormal) return ref;
    const Vec3 nF = *frontNormal;
    ref.frontNormal = nF;
    ref.eta = plate.ior / plate.outsideIor;
    ref.incidence = incidenceOf(ref.dir, nF);
    const double t = plate.thickness;

    // origin - center is exact (Sterbenz) when the origin is near the plate; the height and the
    // cosine are compensated, so the entry is accurate even at grazing, where a plain dot's
    // absolute error u would move it by u / cos(a1) along the ray.
    const double h0 = dotAccurate(origin - plate.center, nF, -0.5 * t);
    if (!(h0 >= 0.0)) return ref;
    const double cosDir = -dotAccurate(ref.dir, nF);
    if (!(cosDir > 0.0)) return ref;
    ref.hit = true;
    ref.entryFromOrigin = (h0 / cosDir) * ref.dir;

    const double c = ref.incidence.cosA1;
    const double q = (ref.eta - 1.0) * (ref.eta + 1.0);
    const double nCosA2Squared = q + c * c;
    if (nCosA2Squared < 0.0 || (nCosA2Squared == 0.0 && q < 0.0)) {
        ref.entryTIR = true;
        return ref;
    }
    const double s = std::sqrt(nCosA2Squared);
    ref.cosA2 = s / ref.eta;
    ref.insideLength = t / ref.cosA2;
    ref.lateralOffset = lateralOffsetClosedForm(c, ref.incidence.sinA1, ref.eta, t);
    // exit - entry = t (-nF) + t tan(a2) tau, tau = (dir + cos(a1) nF) / sin(a1) the unit
    // tangent of the plane of incidence, and t tan(a2) / sin(a1) = t / s. fma keeps the tangent
    // exact-rounded when dir is nearly -nF (a1 -> 0), where dir + c nF cancels.
    const double tOverS = t / s;
    for (int i = 0; i < 3; ++i) {
        const double tangent = std::fma(cosDir, nF[i], ref.dir[i]);
        ref.exitFromEntry[i] = std::fma(tOverS, tangent, -t * nF[i]);
    }
    return ref;
}

PlateTracer analyticPlateTracer() {
    return [](const Plate& plate, const Vec3& origin, const Vec3& dir) {
        const PlatePath path = tracePlateAnalytic(plate, origin, dir);
        TracedPlatePath traced;
        if (!path.hit) {
            traced.failure = "missed the plate";
            return traced;
        }
        traced.entry = path.entry;
        traced.entryFromOrigin = path.entryFromOrigin;
        if (path.entryTIR) {
            traced.entryTIR = true;
            traced.failure = "total internal reflection at the entry face";
            return traced;
        }
        traced.exit = path.exit;
        traced.exitFromEntry = path.exitFromEntry;
        if (path.exitTIR) {
            traced.failure = "refraction failed at the exit face (spurious TIR)";
            return traced;
        }
        traced.exitDir = path.exitDir;
        traced.ok = true;
        return traced;
    };
}

double measuredLateralOffset(const Plate& plate, const Vec3& origin, const Vec3& dir,
                             const TracedPlatePath& path) {
    const Vec3 dirUnit = glm::normalize(dir);
    const auto frontNormal = frontNormalOf(plate, dirUnit);
    SNELL_CHECK(frontNormal.has_value());
    const Vec3 a = path.entryFromOrigin.value_or(path.entry - origin);
    const Vec3 b = path.exitFromEntry.value_or(path.exit - path.entry);
    return signedOffset(a, b, dirUnit, *frontNormal);
}

std::ostream& operator<<(std::ostream& os, const Plate& plate) {
    return os << "Plate{center " << plate.center << ", normal " << plate.normal << ", thickness "
              << plate.thickness << ", ior " << plate.ior << ", outsideIor " << plate.outsideIor
              << '}';
}

std::ostream& operator<<(std::ostream& os, const PlatePath& path) {
    std::ostringstream out;
    out.precision(17);
    out << "PlatePath{hit " << path.hit << ", entryTIR " << path.entryTIR << ", exitTIR "
        << path.exitTIR << ", cosA1 " << path.incidence.cosA1 << ", sinA1 " << path.incidence.sinA1
        << ", eta " << path.eta << ", entry " << path.entry << ", exit " << path.exit
        << ", exitDir " << path.exitDir << ", lateralOffset " << path.lateralOffset
        << ", exitAngle " << path.exitAngle << ", R1 " << path.entryFresnel.R << ", T1 "
        << path.entryFresnel.T << ", R2 " << path.exitFresnel.R << ", T2 " << path.exitFresnel.T
        << '}';
    return os << out.str();
}

std::ostream& operator<<(std::ostream& os, const TracedPlatePath& path) {
    std::ostringstream out;
    out.precision(17);
    out << "TracedPlatePath{ok " << path.ok;
    if (!path.ok) out << " (" << path.failure << ')';
    out << ", entry " << path.entry << ", exit " << path.exit << ", exitDir " << path.exitDir
        << '}';
    return os << out.str();
}

}  // namespace snell
