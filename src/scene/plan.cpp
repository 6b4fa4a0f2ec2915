#include "snell/scene/plan.h"

#include <ostream>

namespace snell {

Plan makePlan(const Scene& scene) {
    Plan plan;
    for (const Light& l : scene.lights) ++plan.lightsByType[static_cast<int>(l.type)];
    const int directLights = plan.lightsByType[static_cast<int>(LightType::Point)] +
                             plan.lightsByType[static_cast<int>(LightType::Spot)] +
                             plan.lightsByType[static_cast<int>(LightType::Distant)];
    std::vector<bool> materialUsed(scene.materials.size(), false);
    for (const Object& o : scene.objects) materialUsed[static_cast<std::size_t>(o.material)] = true;
    bool anyMirror = false, anyGlass = false;
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        if (!materialUsed[i]) continue;
        const Material& m = scene.materials[i];
        anyMirror |= maxComponent(m.kr) > 0.0;
        anyGlass |= m.type == MaterialType::Dielectric || m.type == MaterialType::RoughDielectric;
        plan.monteCarlo |=
            m.type == MaterialType::RoughDielectric || m.type == MaterialType::DiffuseTransmission;
        plan.emission |= maxComponent(m.emission) > 0.0;
    }
    const bool geometry = !scene.objects.empty();
    const bool recursion = scene.limits.maxDepth > 0;

    plan.bvh = geometry;
    plan.stages.push_back(
        {"bvh", plan.bvh,
         geometry ? "Embree BVH over " + std::to_string(scene.objects.size()) + " objects"
                  : "no objects: every ray sees the background"});
    plan.antialiasing = scene.camera.samplesPerPixel > 1;
    const bool stochastic = geometry && plan.monteCarlo;  // every pixel is sampled anyway
    plan.stages.push_back(
        {"antialiasing", plan.antialiasing,
         stochastic ? "up to " + std::to_string(scene.camera.samplesPerPixel) +
                          " Monte Carlo samples per pixel, each jittered over the pixel"
         : plan.antialiasing
             ? std::to_string(scene.camera.samplesPerPixel) + " stratified samples per pixel"
             : "spp = 1: one ray through each pixel centre"});
    plan.ambient = plan.lightsByType[static_cast<int>(LightType::Ambient)] > 0;
    plan.stages.push_back({"ambient", plan.ambient, plan.ambient ? "Ka * Ia" : "no ambient light"});
    plan.shadowRays = geometry && directLights > 0;
    plan.stages.push_back(
        {"shadow rays", plan.shadowRays,
         plan.shadowRays
             ? "one per point, spot and distant light at every shaded hit"
             : (directLights == 0 ? "no point, spot or distant light" : "no geometry")});
    plan.mirrorReflection = geometry && anyMirror && recursion;
    plan.stages.push_back({"mirror reflection", plan.mirrorReflection,
                           plan.mirrorReflection
                               ? "a material has kr > 0"
                               : (!anyMirror ? "no material in use has kr > 0" : "max_depth = 0")});
    plan.refraction = geometry && anyGlass && recursion;
    plan.stages.push_back({"refraction", plan.refraction,
                           plan.refraction
                               ? "a material is glass (Snell + Fresnel)"
                               : (!anyGlass ? "no glass material in use" : "max_depth = 0")});
    plan.stages.push_back(
        {"emission", plan.emission, plan.emission ? "a material emits" : "no emitting material"});
    plan.monteCarlo = geometry && plan.monteCarlo;
    plan.stages.push_back(
        {"monte carlo", plan.monteCarlo,
         plan.monteCarlo
             ? "a material is rough glass or diffuse transmission: progressive path tracing"
             : "no stochastic material in use (force with --mode mc)"});
    return plan;
}

void printPlan(std::ostream& os, const Scene& scene, const Plan& plan) {
    const Camera& c = scene.camera;
    os << "scene: " << scene.source << "\n";
    os << "camera: " << c.width << "x" << c.height << ", fov " << degrees(c.verticalFov)
       << " deg, spp " << c.samplesPerPixel << "\n";
    os << "reflection model: " << toString(scene.model) << "\n";
    os << "objects: " << scene.objects.size() << "\n";
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        os << "  [" << i << "] " << toString(o.shape);
        if (!o.name.empty()) os << " \"" << o.name << "\"";
        if (o.shape == ShapeType::Mesh) os << " (" << o.mesh.triangles.size() << " triangles)";
        os << ", material " << scene.materials[static_cast<std::size_t>(o.material)].name << "\n";
    }
    os << "lights: " << scene.lights.size() << " (";
    const char* names[] = {"ambient", "point", "spot", "distant"};
    for (int t = 0; t < 4; ++t) os << (t ? ", " : "") << plan.lightsByType[t] << " " << names[t];
    os << ")\n";
    for (const Light& l : scene.lights) {
        os << "  " << toString(l.type);
        if (l.type == LightType::Point || l.type == LightType::Spot)
            os << ", attenuation " << toString(l.attenuation);
        os << "\n";
    }
    os << "materials: " << scene.materials.size() << "\n";
    for (const Material& m : scene.materials) {
        os << "  " << m.name << ": "
           << (m.type == MaterialType::Dielectric ? "glass, ior " + std::to_string(m.ior)
               : m.type == MaterialType::RoughDielectric
                   ? "rough glass, ior " + std::to_string(m.ior) + ", roughness " +
                         std::to_string(m.roughness)
               : m.type == MaterialType::DiffuseTransmission ? std::string("diffuse transmission")
                                                             : std::string("opaque"))
           << ", kd " << m.kd << ", ks " << m.ks << ", n " << m.exponent << ", kr " << m.kr << "\n";
    }
    os << "stages:\n";
    for (const Stage& s : plan.stages)
        os << "  " << (s.used ? "[run]  " : "[skip] ") << s.name << ": " << s.reason << "\n";
    // The rasterizer (render --mode raster) has no rays: docs/raster.md.
    if (plan.mirrorReflection || plan.refraction)
        os << "raster mode cannot draw:"
           << (plan.mirrorReflection ? " mirror reflection (kr: local terms only)" : "")
           << (plan.refraction ? " refraction (glass: drawn opaque with its Ka, Kd, Ks)" : "")
           << "\n";
}

}  // namespace snell
