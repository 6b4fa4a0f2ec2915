#include "snell/materials/rough_dielectric.h"

#include <cmath>

#include "snell/materials/fresnel.h"
#include "snell/materials/microfacet.h"

namespace snell {

namespace {

// The configuration mirrored so that wo is on the upper side (wo.z > 0), with
// eta = n(other side) / n(wo side). The GGX microsurface is symmetric under z -> -z
// (microfacet.h), so this is exact.
struct LocalFrame {
    bool mirrored = false;
    double eta = 1.0;
    Vec3 toLocal(const Vec3& w) const { return mirrored ? Vec3(w.x, w.y, -w.z) : w; }
};

LocalFrame localFrame(const RoughDielectric& bsdf, const Vec3& wo) {
    LocalFrame frame;
    frame.mirrored = wo.z < 0.0;
    frame.eta =
        frame.mirrored ? bsdf.etaOutside / bsdf.etaInside : bsdf.etaInside / bsdf.etaOutside;
    return frame;
}

bool validParameters(const RoughDielectric& bsdf) {
    return bsdf.alpha > 0.0 && std::isfinite(bsdf.alpha) && bsdf.etaInside > 0.0 &&
           bsdf.etaOutside > 0.0 && std::isfinite(bsdf.etaInside) && std::isfinite(bsdf.etaOutside);
}

// A generalised half vector shorter than this (relative to 1 + eta) has no reliable
// direction: its components come from a cancellation of O(1) terms, so the relative
// error of m would exceed ~1e-6. Only an index-matched interface (|eta - 1| < 1e-10,
// since |wo + eta wi| >= |1 - eta|) with wi ~ -wo gets here.
constexpr double kMinHalfVectorLength = 1e-10;

struct Evaluation {
    double f = 0.0;
    double pdf = 0.0;
};

// The microfacet terms f and pdf share, each computed once: D(m), G2(wo, wi) and the
// visible-normal density G1(wo) (wo.m) D(m) / wo.z, whose G1 shares Lambda(wo) with G2. The
// same operations as ggxG2 and ggxVisibleNormalPdf (microfacet.h) for wo.z > 0, wi.z != 0 and
// wo.m > 0, which evaluateLocal has checked, so the same values to the bit.
struct Shared {
    double D = 0.0;
    double G2 = 0.0;
    double visibleNormalPdf = 0.0;
};

Shared shared(double alpha, const Vec3& wo, const Vec3& wi, const Vec3& m, double cosOM) {
    Shared g;
    g.D = ggxD(m, alpha);
    const double lambdaO = ggxLambda(wo, alpha);
    g.G2 = 1.0 / (1.0 + lambdaO + ggxLambda(wi, alpha));
    g.visibleNormalPdf = 1.0 / (1.0 + lambdaO) * cosOM * g.D / wo.z;
    return g;
}

// f and pdf for wo.z > 0 (mirrored frame), eta = n(wi side if transmitted) / n(wo side).
Evaluation evaluateLocal(double alpha, double eta, const Vec3& wo, const Vec3& wi,
                         TransportMode mode) {
    if (!(wo.z > 0.0) || wi.z == 0.0 || !isFinite(wi)) return {};
    if (wi.z > 0.0) {
        // Reflection (Walter 2007 eq. 20): f = F D G / (4 |wo.z| |wi.z|), h = wo + wi.
        const Vec3 h = wo + wi;
        const double len = glm::length(h);
        if (!(len > kMinHalfVectorLength)) return {};
        const Vec3 m = h / len;
        const double cosOM = glm::dot(wo, m);
        if (!(cosOM > 0.0) || !(m.z > 0.0)) return {};
        const double F = fresnelDielectric(cosOM, eta);
        const Shared g = shared(alpha, wo, wi, m, cosOM);
        Evaluation e;
        e.f = F * g.D * g.G2 / (4.0 * wo.z * wi.z);
        // Jacobian of the reflection map: dwm/dwi = 1 / (4 |wi.m|) (Walter eq. 14),
        // times the probability F of choosing reflection.
        e.pdf = g.visibleNormalPdf * F / (4.0 * cosOM);
        return e;
    }
    // Transmission (Walter 2007 eqs. 16, 21). Generalised half vector
    // h = n_o wo + n_t wi, divided by n_o; flipped to the upper side.
    const Vec3 h = wo + eta * wi;
    const double len = glm::length(h);
    if (!(len > kMinHalfVectorLength * (1.0 + eta))) return {};
    Vec3 m = h / len;
    if (m.z < 0.0) m = -m;
    if (!(m.z > 0.0)) return {};
    const double cosOM = glm::dot(wo, m);
    const double cosIM = glm::dot(wi, m);
    // Back-facing microfacet: wo must see its front, wi its back.
    if (!(cosOM > 0.0) || !(cosIM < 0.0)) return {};
    // T from the amplitude transmission coefficients rather than 1 - R: near the
    // critical angle T -> 0 and 1 - R would keep only its absolute digits.
    const double T = fresnelTransmittance(cosOM, eta);
    if (!(T > 0.0)) return {};
    // (wo.m + eta wi.m)^2 = |h|^2, since m = +-h / |h|: no cancellation-prone sum.
    const double denom2 = len * len;
    const Shared g = shared(alpha, wo, wi, m, cosOM);
    Evaluation e;
    // Radiance form: n_o^2 T D G |wo.m| |wi.m| / (|wo.z| |wi.z| (n_o wo.m + n_t wi.m)^2),
    // with the indices divided by n_o. Importance form: n_t^2 instead of n_o^2.
    const double fRadiance = T * g.D * g.G2 * cosOM * -cosIM / (wo.z * -wi.z * denom2);
    e.f = mode == TransportMode::Radiance ? fRadiance : fRadiance * eta * eta;
    // Jacobian of the refraction map: dwm/dwi = n_t^2 |wi.m| / (n_o wo.m + n_t wi.m)^2
    // (Walter eq. 17), times the probability T of choosing refraction.
    e.pdf = g.visibleNormalPdf * T * eta * eta * -cosIM / denom2;
    return e;
}

}  // namespace

double evalRoughDielectric(const RoughDielectric& bsdf, const Vec3& wo, const Vec3& wi,
                           TransportMode mode) {
    if (!validParameters(bsdf) || wo.z == 0.0 || !isFinite(wo)) return 0.0;
    const LocalFrame frame = localFrame(bsdf, wo);
    const double f =
        evaluateLocal(bsdf.alpha, frame.eta, frame.toLocal(wo), frame.toLocal(wi), mode).f;
    return std::isfinite(f) ? f : 0.0;
}

double pdfRoughDielectric(const RoughDielectric& bsdf, const Vec3& wo, const Vec3& wi) {
    if (!validParameters(bsdf) || wo.z == 0.0 || !isFinite(wo)) return 0.0;
    const LocalFrame frame = localFrame(bsdf, wo);
    const double pdf = evaluateLocal(bsdf.alpha, frame.eta, frame.toLocal(wo), frame.toLocal(wi),
                                     TransportMode::Radiance)
                           .pdf;
    return std::isfinite(pdf) ? pdf : 0.0;
}

std::optional<BsdfSample> sampleRoughDielectric(const RoughDielectric& bsdf, const Vec3& wo,
                                                double uc, const Vec2& u, TransportMode mode) {
    if (!validParameters(bsdf) || wo.z == 0.0 || !isFinite(wo)) return std::nullopt;
    const LocalFrame frame = localFrame(bsdf, wo);
    const Vec3 woLocal = frame.toLocal(wo);
    const Vec3 m = sampleGgxVisibleNormal(woLocal, bsdf.alpha, u);
    const double cosOM = glm::dot(woLocal, m);
    if (!(cosOM > 0.0)) return std::nullopt;
    const double F = fresnelDielectric(cosOM, frame.eta);

    BsdfSample s;
    Vec3 wiLocal;
    if (uc < F) {
        wiLocal = reflect(woLocal, m);
        // A microfacet reflection that leaves below the macro surface would need a
        // second bounce on the microsurface, which this model does not trace: lost.
        if (!(wiLocal.z > 0.0)) return std::nullopt;
    } else {
        const auto refracted = refract(woLocal, m, frame.eta);
        if (!refracted || !((*refracted).z < 0.0)) return std::nullopt;
        wiLocal = *refracted;
        s.isTransmission = true;
        s.etaRelative = frame.eta;
    }
    // f and pdf from the same code as evalRoughDielectric / pdfRoughDielectric, so the
    // sample is consistent with them (multiple importance sampling relies on that).
    const Evaluation e = evaluateLocal(bsdf.alpha, frame.eta, woLocal, wiLocal, mode);
    if (!(e.pdf > 0.0) || !(e.f > 0.0) || !std::isfinite(e.pdf) || !std::isfinite(e.f)) {
        return std::nullopt;
    }
    s.wi = frame.toLocal(wiLocal);  // mirroring is its own inverse
    s.f = e.f;
    s.pdf = e.pdf;
    s.weight = e.f * std::abs(wiLocal.z) / e.pdf;
    if (!std::isfinite(s.weight)) return std::nullopt;
    return s;
}

std::ostream& operator<<(std::ostream& os, const RoughDielectric& bsdf) {
    return os << "RoughDielectric{alpha=" << bsdf.alpha << " etaInside=" << bsdf.etaInside
              << " etaOutside=" << bsdf.etaOutside << "}";
}

}  // namespace snell
