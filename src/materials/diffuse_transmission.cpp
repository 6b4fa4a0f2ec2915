#include "snell/materials/diffuse_transmission.h"

#include <algorithm>
#include <cmath>

#include "snell/sampling/warps.h"

namespace snell {

namespace {
// Inputs are clamped to [0, 1] so that an unvalidated struct still gives a bounded,
// finite BSDF.
double clamp01(double x) {
    return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0;
}

// Probability of choosing the reflected hemisphere; nullopt if nothing scatters.
std::optional<double> reflectionProbability(double reflectance, double transmittance) {
    const double total = reflectance + transmittance;
    if (!(total > 0.0)) return std::nullopt;
    return reflectance / total;
}
}  // namespace

std::vector<std::string> validateDiffuseTransmission(const DiffuseTransmission& bsdf) {
    std::vector<std::string> errors;
    auto checkFraction = [&](const char* name, double value) {
        if (!(value >= 0.0 && value <= 1.0)) {
            errors.push_back(std::string(name) + " must be in [0, 1], got " +
                             std::to_string(value));
        }
    };
    checkFraction("transmittance", bsdf.transmittance);
    checkFraction("reflectance", bsdf.reflectance);
    if (errors.empty() && bsdf.transmittance + bsdf.reflectance > 1.0) {
        errors.push_back("transmittance + reflectance must not exceed 1 (energy), got " +
                         std::to_string(bsdf.transmittance) + " + " +
                         std::to_string(bsdf.reflectance));
    }
    return errors;
}

double evalDiffuseTransmission(const DiffuseTransmission& bsdf, const Vec3& wo, const Vec3& wi) {
    if (wo.z == 0.0 || wi.z == 0.0) return 0.0;
    const bool sameSide = (wo.z > 0.0) == (wi.z > 0.0);
    return (sameSide ? clamp01(bsdf.reflectance) : clamp01(bsdf.transmittance)) * kInvPi;
}

double pdfDiffuseTransmission(const DiffuseTransmission& bsdf, const Vec3& wo, const Vec3& wi) {
    if (wo.z == 0.0 || wi.z == 0.0) return 0.0;
    const auto pr = reflectionProbability(clamp01(bsdf.reflectance), clamp01(bsdf.transmittance));
    if (!pr) return 0.0;
    const bool sameSide = (wo.z > 0.0) == (wi.z > 0.0);
    return (sameSide ? *pr : 1.0 - *pr) * std::abs(wi.z) * kInvPi;
}

std::optional<BsdfSample> sampleDiffuseTransmission(const DiffuseTransmission& bsdf, const Vec3& wo,
                                                    double uc, const Vec2& u) {
    if (wo.z == 0.0 || !isFinite(wo)) return std::nullopt;
    const double reflectance = clamp01(bsdf.reflectance);
    const double transmittance = clamp01(bsdf.transmittance);
    const auto pr = reflectionProbability(reflectance, transmittance);
    if (!pr) return std::nullopt;
    Vec3 wi = sampleCosineHemisphere(u);
    if (!(wi.z > 0.0)) return std::nullopt;  // on the rim: f and pdf would be 0
    BsdfSample s;
    s.isTransmission = !(uc < *pr);
    // Cosine lobe on wo's side for reflection, on the far side for transmission.
    const bool below = (wo.z < 0.0) != s.isTransmission;
    if (below) wi.z = -wi.z;
    s.wi = wi;
    s.f = (s.isTransmission ? transmittance : reflectance) * kInvPi;
    s.pdf = (s.isTransmission ? 1.0 - *pr : *pr) * std::abs(wi.z) * kInvPi;
    if (!(s.pdf > 0.0)) return std::nullopt;
    s.weight = reflectance + transmittance;  // f |cos| / pdf, exactly
    s.etaRelative = 1.0;
    return s;
}

std::ostream& operator<<(std::ostream& os, const DiffuseTransmission& bsdf) {
    return os << "DiffuseTransmission{transmittance=" << bsdf.transmittance
              << " reflectance=" << bsdf.reflectance << "}";
}

}  // namespace snell
