#pragma once
// The plan: which stages a scene needs, computed once after loading (DESIGN.md).
// Only the stages listed as used are built and run; `snell info` prints the plan.
#include <iosfwd>
#include <string>
#include <vector>

#include "snell/scene/scene.h"

namespace snell {

struct Stage {
    std::string name;
    bool used = false;
    std::string reason;  // why it runs, or why it is left out
};

struct Plan {
    bool bvh = false;               // Embree BVH (only ray-traced modes)
    bool shadowRays = false;        // a point, spot or distant light and some geometry
    bool mirrorReflection = false;  // some material has kr > 0 and max_depth > 0
    bool refraction = false;        // some material is glass and max_depth > 0
    bool antialiasing = false;      // spp > 1
    bool ambient = false;           // some ambient light
    bool emission = false;          // some material emits
    bool monteCarlo = false;        // some material in use is stochastic (rough glass, milk glass)
    int lightsByType[4] = {0, 0, 0, 0};  // indexed by LightType
    std::vector<Stage> stages;           // the above, with reasons, in pipeline order
};

Plan makePlan(const Scene& scene);

// The scene summary and plan as `snell info` prints them.
void printPlan(std::ostream& os, const Scene& scene, const Plan& plan);

}  // namespace snell
