#include "snell/materials/reflection_model.h"

namespace snell {

Color reflectDirect(ReflectionModel model, const LocalTerms& material, const Vec3& n,
                    const Vec3& wo, const Vec3& wi, const Color& incident) {
    const double cosL = glm::dot(n, wi);
    if (cosL <= 0.0) return Color(0.0);
    double specular = 0.0;
    if (material.ks > 0.0) {
        const double cosR = glm::dot(reflect(wi, n), wo);  // R.V
        if (cosR > 0.0) specular = material.ks * powExponent(cosR, material.exponent);
    }
    if (model == ReflectionModel::Lecture) return incident * (material.kd * cosL + specular);
    const double lobeNorm = (material.exponent + 2.0) / (2.0 * kPi);
    return incident * cosL * (material.kd * kInvPi + specular * lobeNorm);
}

}  // namespace snell
