#pragma once
// The result of sampling a BSDF, and which quantity a BSDF value transports.
//
// Conventions (DESIGN.md): local shading frame, z = the outward normal; wo and wi
// point away from the surface. Light travels from wi to wo when tracing radiance
// (camera paths), so wo is the direction the path arrived from.
#include <ostream>

#include "snell/core/math.h"

namespace snell {

// Which way the transported quantity flows (pbrt-v4 TransportMode, Veach 1997 ch. 5).
// Radiance: camera paths; a BTDF includes the (n_wo / n_wi)^2 = 1 / etaRelative^2
// factor by which radiance changes when it crosses into another medium.
// Importance: light paths (the adjoint BSDF); no such factor.
enum class TransportMode { Radiance, Importance };

struct BsdfSample {
    Vec3 wi;                      // sampled direction, unit, pointing away from the surface
    double f = 0.0;               // BSDF value f(wo, wi) (1/sr), without the cosine
    double pdf = 0.0;             // density of wi per unit solid angle (1/sr), > 0
    double weight = 0.0;          // f |wi.z| / pdf: the path throughput factor
    bool isTransmission = false;  // wi is on the other side of the surface than wo
    // n(wi side) / n(wo side): 1 for reflection; for transmission the eta with which a
    // camera path refracts (pbrt-v4 BSDFSample::eta), e.g. for Russian roulette scaling.
    double etaRelative = 1.0;
};

inline std::ostream& operator<<(std::ostream& os, const BsdfSample& s) {
    return os << "BsdfSample{wi=" << s.wi << " f=" << s.f << " pdf=" << s.pdf
              << " weight=" << s.weight << (s.isTransmission ? " transmission" : " reflection")
              << " etaRelative=" << s.etaRelative << "}";
}

}  // namespace snell
