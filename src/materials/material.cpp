#include "snell/materials/material.h"

namespace snell {

Color absorptionCoefficient(const Color& attenuationColor, double attenuationDistance) {
    if (!(attenuationDistance < std::numeric_limits<double>::infinity())) return Color(0.0);
    return -glm::log(glm::max(attenuationColor, 1e-300)) / attenuationDistance;
}

Color GlassMaterial::absorption() const {
    return absorptionCoefficient(attenuationColor, attenuationDistance);
}

Material makeMaterial(MaterialKind kind) {
    Material m;
    m.kind = std::move(kind);
    if (m.type() != MaterialType::Opaque) {
        m.local.ka = Color(0.0);
        m.local.kd = Color(0.0);
    }
    return m;
}

const char* toString(MaterialType t) {
    switch (t) {
        case MaterialType::Opaque:
            return "opaque";
        case MaterialType::Glass:
            return "glass";
        case MaterialType::RoughGlass:
            return "rough_glass";
        case MaterialType::DiffuseTransmission:
            return "diffuse_transmission";
        case MaterialType::Pbr:
            return "pbr";
    }
    return "?";
}

const char* toString(ReliefMethod m) {
    switch (m) {
        case ReliefMethod::None:
            return "none";
        case ReliefMethod::Emboss:
            return "emboss";
        case ReliefMethod::Bump:
            return "bump";
        case ReliefMethod::NormalMap:
            return "normal_map";
    }
    return "?";
}

const char* toString(ReflectionModel m) {
    return m == ReflectionModel::Lecture ? "lecture" : "physical";
}

}  // namespace snell
