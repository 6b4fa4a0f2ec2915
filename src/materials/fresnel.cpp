#include "snell/materials/fresnel.h"

#include <algorithm>

namespace snell {

namespace {
// Total internal reflection iff eta^2 cos^2(theta_t) < 0; exactly at the critical angle
// it is 0 and the light is still totally reflected, except at eta = 1 (no interface).
bool totallyReflected(double etaCosT2, double q) {
    return etaCosT2 < 0.0 || (etaCosT2 == 0.0 && q < 0.0);
}
}  // namespace

std::optional<double> cosThetaTransmitted(double cosThetaI, double eta) {
    const double c = std::clamp(cosThetaI, 0.0, 1.0);
    const double q = (eta - 1.0) * (eta + 1.0);
    const double etaCosT2 = c * c + q;  // eta^2 cos^2(theta_t), no cancellation at eta = 1
    if (totallyReflected(etaCosT2, q)) return std::nullopt;
    return std::sqrt(etaCosT2) / eta;
}

double fresnelDielectric(double cosThetaI, double eta) {
    const double c = std::clamp(cosThetaI, 0.0, 1.0);
    const double q = (eta - 1.0) * (eta + 1.0);
    const double etaCosT2 = c * c + q;
    if (q == 0.0) return 0.0;
    if (totallyReflected(etaCosT2, q)) return 1.0;
    const double g = std::sqrt(etaCosT2);  // eta cos(theta_t)
    // r_s = (c - g)/(c + g) and r_p = (eta^2 c - g)/(eta^2 c + g). Both numerators are
    // differences that vanish at eta = 1; multiplying by their conjugates turns them into
    // multiples of q, so they vanish exactly instead of by cancellation:
    //   c - g = -q / (c + g),   eta^2 c - g = q ((eta^2 + 1) c^2 - 1) / (eta^2 c + g).
    const double cPlusG = c + g;
    const double rs = -q / (cPlusG * cPlusG);
    const double eta2 = eta * eta;
    const double pDen = eta2 * c + g;
    // The q form of r_p cancels in (eta^2 + 1) c^2 - 1 when light leaves a much denser
    // medium (eta well below 1, c near 1): 288 ulps at n = 10. There the direct form has
    // no cancellation (eta^2 c << g), and near eta = 1 the q form is the exact one.
    const double rp =
        q < -0.25 ? (eta2 * c - g) / pDen : q * ((eta2 + 1.0) * c * c - 1.0) / (pDen * pDen);
    return std::clamp(0.5 * (rs * rs + rp * rp), 0.0, 1.0);
}

double fresnelTransmittance(double cosThetaI, double eta) {
    const double c = std::clamp(cosThetaI, 0.0, 1.0);
    const auto cosT = cosThetaTransmitted(c, eta);
    if (!cosT || c == 0.0) return 0.0;
    // Amplitude transmission coefficients (Born & Wolf 1.5.2), relative index eta:
    // t_s = 2c / (c + eta cos_t), t_p = 2c / (eta c + cos_t).
    const double ts = 2.0 * c / (c + eta * *cosT);
    const double tp = 2.0 * c / (eta * c + *cosT);
    return (eta * *cosT / c) * 0.5 * (ts * ts + tp * tp);
}

std::optional<Vec3> refract(const Vec3& wi, const Vec3& n, double eta) {
    const double cosI = glm::dot(wi, n);
    const auto cosT = cosThetaTransmitted(cosI, eta);
    if (!cosT) return std::nullopt;
    // wt = -wi/eta + (cosI/eta - cosT) n  (pbrt-v4, Refract()).
    return glm::normalize(-wi / eta + (cosI / eta - *cosT) * n);
}

}  // namespace snell
