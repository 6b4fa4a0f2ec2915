#include "snell/materials/rough_thin_dielectric.h"

#include <cmath>

#include "snell/materials/fresnel.h"
#include "snell/materials/microfacet.h"

namespace snell {

namespace {

struct Evaluation {
    double f = 0.0;
    double pdf = 0.0;
};

// f and pdf with wo mirrored above the plane (the sheet is symmetric); wi on either side.
Evaluation evaluate(const RoughThinDielectric& sheet, Vec3 wo, Vec3 wi) {
    if (!(sheet.alpha > 0.0) || !(sheet.eta > 0.0) || wo.z == 0.0 || wi.z == 0.0 ||
        !isFinite(wo) || !isFinite(wi))
        return {};
    if (wo.z < 0.0) {
        wo.z = -wo.z;
        wi.z = -wi.z;
    }
    const bool transmits = wi.z < 0.0;
    const Vec3 r(wi.x, wi.y, std::abs(wi.z));  // the microfacet reflection that made wi
    const Vec3 sum = wo + r;
    const double length = glm::length(sum);
    if (!(length > 0.0)) return {};
    const Vec3 h = sum / length;
    const double cosOH = glm::dot(wo, h);
    if (!(cosOH > 0.0) || !(h.z > 0.0)) return {};
    const double R = thinSlabReflectance(fresnelDielectric(cosOH, sheet.eta));
    const double side = transmits ? 1.0 - R : R;
    Evaluation e;
    e.f = side * ggxD(h, sheet.alpha) * ggxG2(wo, r, sheet.alpha) / (4.0 * wo.z * r.z);
    // The reflection map's Jacobian dwh/dwi = 1 / (4 wo.h) (Walter et al. 2007, eq. 14); the
    // mirror through the plane keeps solid angle.
    e.pdf = side * ggxVisibleNormalPdf(wo, h, sheet.alpha) / (4.0 * cosOH);
    if (!std::isfinite(e.f) || !std::isfinite(e.pdf)) return {};
    return e;
}

}  // namespace

double evalRoughThinDielectric(const RoughThinDielectric& sheet, const Vec3& wo, const Vec3& wi) {
    return evaluate(sheet, wo, wi).f;
}

double pdfRoughThinDielectric(const RoughThinDielectric& sheet, const Vec3& wo, const Vec3& wi) {
    return evaluate(sheet, wo, wi).pdf;
}

std::optional<BsdfSample> sampleRoughThinDielectric(const RoughThinDielectric& sheet,
                                                    const Vec3& wo, double uc, const Vec2& u) {
    if (!(sheet.alpha > 0.0) || !(sheet.eta > 0.0) || wo.z == 0.0 || !isFinite(wo))
        return std::nullopt;
    const bool below = wo.z < 0.0;
    const Vec3 woUp(wo.x, wo.y, std::abs(wo.z));
    const Vec3 m = sampleGgxVisibleNormal(woUp, sheet.alpha, u);
    const double cosOM = glm::dot(woUp, m);
    if (!(cosOM > 0.0)) return std::nullopt;
    Vec3 wi = reflect(woUp, m);
    // A microfacet reflection below the macro surface would need a second bounce: lost.
    if (!(wi.z > 0.0)) return std::nullopt;
    BsdfSample s;
    if (!(uc < thinSlabReflectance(fresnelDielectric(cosOM, sheet.eta)))) {
        wi.z = -wi.z;  // through the slab, unbent
        s.isTransmission = true;
    }
    if (below) wi.z = -wi.z;
    // f and pdf from the same code as eval and pdf (multiple importance sampling relies on it).
    const Evaluation e = evaluate(sheet, wo, wi);
    if (!(e.pdf > 0.0) || !(e.f > 0.0)) return std::nullopt;
    s.wi = wi;
    s.f = e.f;
    s.pdf = e.pdf;
    s.weight = e.f * std::abs(wi.z) / e.pdf;
    if (!std::isfinite(s.weight)) return std::nullopt;
    return s;
}

}  // namespace snell
