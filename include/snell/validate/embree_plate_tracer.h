#pragma once
// The thick-plate validation's Embree tracer: the plate as a box in a real Scene and Accel,
// the ray traced through it with Accel::intersect (plate.h defines the interface).
//
// Two variants, so users see both numbers:
// - Refined: Embree only says which face is hit; each distance is recomputed against the
//   face's exact double plane (refineDistance) from the exact previous point, and directions
//   come from refract() in double. This is the path the renderer's refraction takes.
// - Float32: entry and exit points from Embree's float t alone, along float directions from
//   the float triangles' normals, as a plain float32 tracer would report them.
// Units: metres (Plate's). Rays that miss the plate, leave it through a side face or are
// totally reflected come back with ok = false and the reason in `failure`.
#include "snell/validate/plate.h"

namespace snell {

enum class PlateTraceMode {
    Refined,  // exact double planes and refract() in double
    Float32,  // Embree's float hits and float directions only
};

struct EmbreePlateOptions {
    PlateTraceMode mode = PlateTraceMode::Refined;
    // Half the plate's side, as a multiple of the larger of its thickness and the distance
    // of the ray's entry and exit from the plate centre (the plate must look infinite to the
    // ray, yet not so large that its float triangles lose the digits of a thin plate).
    double lateralMargin = 4.0;
};

// A PlateTracer that builds a one-box Scene and an Accel for each plate it is given (the
// last one is cached, so sweeps over rays through one plate build once).
PlateTracer embreePlateTracer(const EmbreePlateOptions& options = {});

}  // namespace snell
