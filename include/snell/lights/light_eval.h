#pragma once
// What a light delivers at a surface point (DESIGN.md, "Lights").
//
// `incident` is the light's I_l after distance attenuation and the spot cone, the
// quantity the lecture's formula multiplies by [Kd (L.N) + Ks (R.V)^n]: for a point or
// spot light I * att(r) * cone(theta) (W/m^2 with inverse_square), for a distant light
// its irradiance E (no attenuation: all rays parallel). Ambient lights deliver no
// directional light; their Ia enters through ambientIntensity().
#include <limits>
#include <optional>
#include <vector>

#include "snell/scene/scene.h"

namespace snell {

struct LightSample {
    Vec3 wi;              // unit direction from the surface point toward the light
    double distance = 0;  // to the light, metres; infinity for a distant light
    Color incident{0.0};  // I_l * att * cone, see above
};

// Distance attenuation of a point or spot light at distance r (metres).
double attenuationFactor(const Light& light, double r);

// Spot cone factor for the angle theta between the spot axis and the direction from
// the light to the point, given as cos(theta): lecture cos^p(theta) inside the cutoff,
// or the KHR_lights_punctual inner/outer ramp; 0 outside the cutoff.
double spotConeFactor(const Light& light, double cosTheta);

// The light arriving at p, or nullopt for ambient lights and points outside a spot cone.
std::optional<LightSample> illuminate(const Light& light, const Vec3& p);

// The sum of Ia over the scene's ambient lights.
Color ambientIntensity(const std::vector<Light>& lights);

}  // namespace snell
