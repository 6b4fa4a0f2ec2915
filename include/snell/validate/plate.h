#pragma once
// A thick parallel plate with an exact double definition, the analytic path of a ray through
// it, and the interface a ray tracer implements to be validated against that path.
//
// Conventions (DESIGN.md): units are metres, angles radians. `dir` is the direction the ray
// travels (not a `wi` pointing away from a surface); it need not be exactly unit, every function
// normalises it. The plate's stored `normal` may point to either side: the face the ray meets
// first is the "front" face and `frontNormal` is the unit normal on the incoming side. The
// relative index is n = ior / outsideIor (n < 1 is allowed: the plate is the rarer medium and
// can totally reflect at the entry face).
//
// Formulas and their derivations: docs/validation.md.
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "snell/core/math.h"

namespace snell {

// Two parallel planes: the points p with |dot(p - center, normal)| <= thickness / 2.
struct Plate {
    Vec3 center{0.0};            // a point midway between the faces, metres
    Vec3 normal{0.0, 0.0, 1.0};  // unit normal of the faces (either side), unitless
    double thickness = 1.0;      // distance between the faces, metres, > 0
    double ior = 1.5;            // refractive index inside the plate, > 0
    double outsideIor = 1.0;     // refractive index of the medium around it, > 0
};

// Messages for every contradictory or invalid field; empty when the plate is valid.
std::vector<std::string> validatePlate(const Plate& plate);

// Cosine and sine of the angle between a direction and a normal line, accurate to a few ulps at
// every angle (including a1 -> 0 and grazing), computed from the double vectors with compensated
// arithmetic (FMA cross and dot products): the inputs of the closed form must come from the
// direction vector, not from a rounded angle (docs/numerics.md, "Incidence from the
// direction vector").
struct Incidence {
    double cosA1 = 1.0;  // |dot(dir, n)| / (|dir| |n|), in [0, 1]
    double sinA1 = 0.0;  // |cross(dir, n)| / (|dir| |n|), in [0, 1]
};
Incidence incidenceOf(const Vec3& dir, const Vec3& normal);

// Lateral offset of a ray through a plate of thickness t and relative index n, in the stable form
//   d = t s1 q / (s (s + c)),   q = (n - 1)(n + 1),   s = sqrt(q + c^2) = n cos(a2),
// algebraically equal to t sin(a1 - a2) / cos(a2) with sin(a1) = n sin(a2) (docs/numerics.md,
// "Lateral offset").
// For n >= 1 every term is non-negative, so nothing cancels: for exact inputs the relative error
// is at most 14u (u = 2^-53; docs/validation.md derives it), uniformly in a1 in [0, pi/2] and in
// n >= 1 (including n -> 1 and grazing). For n < 1 the offset is negative (the ray bends away
// from the normal) and q + c^2 cancels near the critical angle: the bound grows by
// kappaTIR = (c^2 + |q|) / (c^2 + q). Input errors in c and s1 propagate with relative condition
// numbers c^2/s^2 + c/s (<= 2 for n >= 1) and 1. Returns 0 for n = 1 or s1 = 0, and NaN when the
// ray is totally reflected (q + c^2 <= 0 with n < 1).
double lateralOffsetClosedForm(double cosA1, double sinA1, double n, double t);

// The critical angle theta_c (radians) for light inside a medium of index nInside meeting one of
// index nOutside: sin(theta_c) = nOutside / nInside, computed as
// atan2(nOutside, sqrt((nInside - nOutside)(nInside + nOutside))) so it keeps its digits when the
// indices are close. nullopt when nInside <= nOutside (no total internal reflection).
std::optional<double> criticalAngle(double nInside, double nOutside);

// Fresnel power coefficients at one face, R and T computed independently (fresnel.h).
struct FresnelFace {
    double cosThetaI = 1.0;  // cosine of the angle of incidence at this face
    double eta = 1.0;        // n_transmitted / n_incident at this face
    double R = 0.0;          // reflectance (Born & Wolf 1.5.2)
    double T = 1.0;          // transmittance from the amplitude coefficients; 0 on TIR
};

// The analytic double-precision path through the plate, computed geometrically: plane
// intersection, refract() at each face, far-plane intersection. All lengths that decide the
// offset are kept relative to the entry point (entryFromOrigin, exitFromEntry), so a plate far
// from the world origin keeps its digits; the absolute points are there for comparison.
struct PlatePath {
    bool hit = false;       // the ray meets the front face (false: parallel to it or moving away)
    bool entryTIR = false;  // totally reflected at the entry face (possible only for n < 1)
    bool exitTIR = false;   // refract() failed at the exit face: never physical for a parallel
                            // plate (sin a3 = sin a1), so always a numerical artefact near grazing
    Vec3 dir{0.0};          // the incident direction, normalised
    Vec3 frontNormal{0.0};  // unit plate normal on the incoming side
    double eta = 1.0;       // relative index at the entry face, ior / outsideIor
    Incidence incidence;    // of dir on the front face

    Vec3 entryFromOrigin{0.0};  // entry - origin, along dir, metres
    Vec3 entry{0.0};            // entry point on the front face (absolute), metres
    Vec3 insideDir{0.0};        // refracted direction inside the plate, unit
    double cosA2 = 1.0;         // cosine of the angle of insideDir with the normal
    double insideLength = 0.0;  // length of the path inside the plate, metres
    Vec3 exitFromEntry{0.0};    // exit - entry, metres
    Vec3 exit{0.0};             // exit point on the back face (absolute), metres
    Vec3 exitDir{0.0};          // direction after the back face, unit (parallel to dir ideally)

    double lateralOffset = 0.0;  // signed distance of the exit point from the incident line,
                                 // metres; > 0 when displaced toward the inward normal (n > 1)
    double exitAngle = 0.0;      // angle between exitDir and dir, radians (0 ideally)
    FresnelFace entryFresnel;    // at the front face, from outside
    FresnelFace exitFresnel;     // at the back face, from inside
};

PlatePath tracePlateAnalytic(const Plate& plate, const Vec3& origin, const Vec3& dir);

// What any tracer reports for one ray through a plate, so that the validation can measure it the
// same way for every tracer (the analytic one here; the Embree one, refined or not, later).
struct TracedPlatePath {
    Vec3 entry{0.0};      // entry point on the front face, absolute, metres
    Vec3 exit{0.0};       // exit point on the back face, absolute, metres
    Vec3 exitDir{0.0};    // direction after leaving the plate, unit
    bool ok = false;      // entry, exit and exitDir are valid
    std::string failure;  // why not, when !ok (e.g. "missed the plate", "TIR at exit face")

    bool entryTIR = false;  // !ok because the ray was totally reflected at the entry face
    // Optional, for tracers that keep them: the same points relative to the origin and the entry.
    // With them the offset is measured without the quantisation of absolute coordinates
    // (ulp(|P|) ~ 1.5e-11 m at |P| = 1e5 m); without them it is measured from entry and exit.
    std::optional<Vec3> entryFromOrigin;  // entry - origin, metres
    std::optional<Vec3> exitFromEntry;    // exit - entry, metres
};

using PlateTracer =
    std::function<TracedPlatePath(const Plate& plate, const Vec3& origin, const Vec3& dir)>;

// The closed-form reference for the same ray, built without refract() or plain-double plane
// intersection: every quantity from compensated arithmetic on the exact inputs, so that it is
// accurate to a few ulps of its own magnitude and can judge any tracer, the analytic one included.
struct PlateReference {
    bool hit = false;           // as PlatePath::hit
    bool entryTIR = false;      // q + c^2 <= 0 with n < 1: totally reflected at the entry face
    Vec3 dir{0.0};              // the incident direction, normalised
    Vec3 frontNormal{0.0};      // unit plate normal on the incoming side
    double eta = 1.0;           // ior / outsideIor
    Incidence incidence;        // of dir on the front face
    Vec3 entryFromOrigin{0.0};  // (h0 / cos a1) dir, h0 = height of the origin above the front face
    Vec3 exitFromEntry{0.0};    // -t nF + (t / s)(dir + cos(a1) nF), s = n cos(a2)
    double cosA2 = 1.0;         // s / n
    double insideLength = 0.0;  // t / cos(a2), metres
    double lateralOffset = 0.0;  // lateralOffsetClosedForm(cos a1, sin a1, n, t), metres
};

PlateReference plateReference(const Plate& plate, const Vec3& origin, const Vec3& dir);

// tracePlateAnalytic() as a PlateTracer (fills the relative fields).
PlateTracer analyticPlateTracer();

// The signed lateral offset measured from a traced path: the distance of the exit point from the
// incident line (origin, dir), positive toward the inward normal. Uses the relative fields when
// present, else entry - origin and exit - entry. The perpendicular part is taken with FMA cross
// products of the relative vectors, so the measurement itself adds only a few ulps of the offset.
double measuredLateralOffset(const Plate& plate, const Vec3& origin, const Vec3& dir,
                             const TracedPlatePath& path);

// Angle between two directions (radians), atan2(|a x b|, a . b) with an FMA cross product:
// accurate for nearly parallel vectors, where acos(dot) loses half the digits.
double angleBetween(const Vec3& a, const Vec3& b);

// The unit normal of the plate on the side the ray comes from (dot(frontNormal, dir) < 0);
// nullopt when dir is parallel to the faces.
std::optional<Vec3> frontNormalOf(const Plate& plate, const Vec3& dir);

std::ostream& operator<<(std::ostream& os, const Plate& plate);
std::ostream& operator<<(std::ostream& os, const PlatePath& path);
std::ostream& operator<<(std::ostream& os, const TracedPlatePath& path);

}  // namespace snell
