#include "snell/scene/plan.h"

#include <ostream>

#include "snell/lights/area_light.h"
#include "snell/materials/microfacet.h"
#include "snell/scene/scene_textures.h"

namespace snell {

namespace {

// Which materials the scene's objects use.
std::vector<bool> materialsInUse(const Scene& scene) {
    std::vector<bool> used(scene.materials.size(), false);
    for (const Object& o : scene.objects) used[static_cast<std::size_t>(o.material)] = true;
    return used;
}

// A pbr material whose specular lobe may be an ideal mirror somewhere (materials/pbr.h): its
// roughness is effectively smooth, or a texture may make it so.
// Transmitting pbr (KHR_materials_transmission): its glass lobe needs rays.
bool pbrTransmits(const Material& m) {
    const auto* pbr = m.as<PbrMaterial>();
    return pbr && pbr->transmits();
}

// Transmitting pbr whose glass lobe may be rough (frosted, like rough_glass): Monte Carlo.
bool pbrRoughTransmission(const Material& m) {
    const auto* pbr = m.as<PbrMaterial>();
    return pbr && pbr->transmits() &&
           (m.texture(ColorSlot::Roughness) >= 0 ||
            !effectivelySmooth(roughnessToAlpha(pbr->roughness)));
}

bool pbrMirror(const Material& m) {
    const auto* pbr = m.as<PbrMaterial>();
    return pbr && (effectivelySmooth(roughnessToAlpha(pbr->roughness)) ||
                   m.texture(ColorSlot::Roughness) >= 0);
}

}  // namespace

const char* toString(Renderer r) {
    switch (r) {
        case Renderer::Whitted:
            return "whitted";
        case Renderer::Raster:
            return "raster";
        case Renderer::MonteCarlo:
            return "mc";
    }
    return "?";
}

bool materialsReadSurfaceFrames(const Scene& scene) {
    const std::vector<bool> used = materialsInUse(scene);
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
        if (used[i] && (scene.materials[i].textured() ||
                        scene.materials[i].relief.method != ReliefMethod::None))
            return true;
    return false;
}

bool texturesNeedFootprints(const Scene& scene) {
    const std::vector<bool> used = texturesInUse(scene);
    for (std::size_t i = 0; i < scene.textures.size(); ++i)
        if (used[i] && scene.textures[i].needsFootprint()) return true;
    const std::vector<bool> materialUsed = materialsInUse(scene);
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
        if (materialUsed[i] && scene.materials[i].relief.method == ReliefMethod::Bump) return true;
    return false;
}

bool usesPriorities(const Scene& scene) {
    for (const Object& o : scene.objects)
        if (o.priority != 0) return true;
    return false;
}

bool usesOpacity(const Scene& scene) {
    const std::vector<bool> used = materialsInUse(scene);
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
        if (used[i] && scene.materials[i].partlyTransparent()) return true;
    return false;
}

std::vector<std::string> rendererLimitations(const Scene& scene, Renderer renderer) {
    std::vector<std::string> notes;
    const std::vector<bool> used = materialsInUse(scene);
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        if (!used[i]) continue;
        const Material& m = scene.materials[i];
        const std::string name = "material \"" + m.name + "\"";
        const GlassMaterial* glass = m.glass();
        if (renderer == Renderer::Raster && m.relief.method != ReliefMethod::None)
            notes.push_back(name + " has " + toString(m.relief.method) +
                            " relief: Phong shading applies it at every pixel as the tracers do; "
                            "Gouraud shading only at the vertices and flat shading only at the "
                            "face centroids, so relief finer than the mesh is lost there");
        // A cut-out (opacity_cutoff) is drawn and casts shadow-map shadows texel by texel as
        // the tracers draw it; coverage in between is thresholded in the shadow maps.
        if (renderer == Renderer::Raster && m.partlyTransparent() && m.opacityCutoff <= 0.0)
            notes.push_back(name +
                            " is partly transparent (opacity): the rasterizer blends it over "
                            "what lies behind (its fragments sorted by depth at each pixel), but "
                            "its shadow maps threshold its coverage at 0.5, a full shadow where "
                            "it is at least that and none elsewhere (the tracers pass 1 - "
                            "opacity)");
        switch (renderer) {
            case Renderer::Raster:
                if (glass) {
                    notes.push_back(name + " is " +
                                    (m.type() == MaterialType::RoughGlass ? "rough " : "") +
                                    (glass->thinWalled ? "thin-walled " : "") +
                                    "glass: refraction and Fresnel reflection need rays, so the "
                                    "rasterizer draws it as an opaque surface with its own Ka, "
                                    "Kd, Ks" +
                                    (glass->shadowTransmission
                                         ? ", and it casts no shadow (shadow_transmission)"
                                         : ""));
                } else if (m.type() == MaterialType::DiffuseTransmission) {
                    notes.push_back(name +
                                    " is diffuse transmission (milk glass): light through it "
                                    "needs rays, so the rasterizer draws only its own Ka, Kd, Ks" +
                                    (maxComponent(m.local.ka + m.local.kd) + m.local.ks > 0.0
                                         ? ""
                                         : ", which are zero: it is drawn black"));
                } else if (maxComponent(m.mirror()) > 0.0) {
                    notes.push_back(name +
                                    " is a mirror (kr > 0): mirror recursion needs rays, so the "
                                    "rasterizer draws only its local Ka, Kd, Ks terms");
                } else if (pbrTransmits(m)) {
                    notes.push_back(name +
                                    " is transmitting pbr: its glass lobe (refraction and "
                                    "Fresnel reflection) needs rays, so the rasterizer draws "
                                    "only the direct light of the rest, (1 - metallic) (1 - "
                                    "transmission) diffuse and the metal, and nothing behind it");
                } else if (pbrMirror(m)) {
                    notes.push_back(name +
                                    " is smooth pbr: its mirror reflection needs rays, so the "
                                    "rasterizer draws only the direct light it reflects");
                }
                break;
            case Renderer::Whitted:
                if (m.type() == MaterialType::RoughGlass)
                    notes.push_back(name +
                                    " is rough glass: the Whitted tracer draws it as smooth "
                                    "glass (the microfacet spread needs --mode mc)");
                else if (m.type() == MaterialType::DiffuseTransmission)
                    notes.push_back(name +
                                    " is diffuse transmission (milk glass): the Whitted tracer "
                                    "draws the direct light it reflects and transmits, not the "
                                    "light of other surfaces seen through it (needs --mode mc)");
                else if (pbrTransmits(m) && !pbrMirror(m))
                    notes.push_back(name +
                                    " is rough transmitting pbr: the Whitted tracer draws its "
                                    "glass lobe as smooth glass and, of the rest, the direct "
                                    "light it reflects (the microfacet spread needs --mode mc)");
                else if (m.type() == MaterialType::Pbr && !pbrMirror(m))
                    notes.push_back(name +
                                    " is rough pbr: the Whitted tracer draws the direct light it "
                                    "reflects (GGX and Lambert lobes), not other surfaces seen "
                                    "in its glossy reflection (needs --mode mc)");
                break;
            case Renderer::MonteCarlo:
                break;
        }
    }
    for (const AreaLight& l : areaLightsFor(scene, /*everyEmitter=*/false)) {
        const std::string name =
            "area light \"" + scene.objects[static_cast<std::size_t>(l.object)].name + "\"";
        if (renderer == Renderer::Raster)
            notes.push_back(name +
                            ": the rasterizer draws it as a point light of the same power at its "
                            "centroid (hard shadows, emission texture not read; docs/raster.md)");
        if (renderer == Renderer::MonteCarlo)
            notes.push_back(name + ": \"samples\" (" + std::to_string(l.samples) +
                            ") is the Whitted tracer's shadow-ray count; Monte Carlo takes one "
                            "light sample per path vertex, like every emitter");
    }
    if (renderer == Renderer::Raster && scene.camera.samplesPerPixel > 1)
        notes.push_back("spp = " + std::to_string(scene.camera.samplesPerPixel) +
                        ": the rasterizer samples each pixel centre once (no antialiasing)");
    if (renderer == Renderer::MonteCarlo && scene.model == ReflectionModel::Lecture)
        notes.push_back(
            "reflection_model \"lecture\": Monte Carlo evaluates opaque surfaces with the "
            "physical model (Lambert and normalised Phong), which needs a radiometric BSDF");
    return notes;
}

Plan makePlan(const Scene& scene) {
    Plan plan;
    for (const Light& l : scene.lights) ++plan.lightsByType[static_cast<int>(l.type())];
    const int directLights = plan.lightsByType[static_cast<int>(LightType::Point)] +
                             plan.lightsByType[static_cast<int>(LightType::Spot)] +
                             plan.lightsByType[static_cast<int>(LightType::Distant)];
    const int areaLights = static_cast<int>(areaLightsFor(scene, /*everyEmitter=*/false).size());
    const std::vector<bool> materialUsed = materialsInUse(scene);
    bool anyMirror = false, anyGlass = false;
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        if (!materialUsed[i]) continue;
        const Material& m = scene.materials[i];
        anyMirror |= maxComponent(m.mirror()) > 0.0 || pbrMirror(m);
        anyGlass |= m.isDielectric() || pbrTransmits(m);
        plan.monteCarlo |= m.type() == MaterialType::RoughGlass ||
                           m.type() == MaterialType::DiffuseTransmission || pbrRoughTransmission(m);
        plan.emission |= maxComponent(m.emission) > 0.0;
    }
    plan.surfaceFrames = materialsReadSurfaceFrames(scene);
    plan.footprints = texturesNeedFootprints(scene);
    plan.priorities = usesPriorities(scene);
    plan.opacity = usesOpacity(scene);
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
                          " Monte Carlo samples per pixel, each jittered over the pixel (" +
                          toString(scene.camera.sampler) + " sampler)"
         : plan.antialiasing
             ? std::to_string(scene.camera.samplesPerPixel) + " stratified samples per pixel"
             : "spp = 1: one ray through each pixel centre"});
    plan.ambient = plan.lightsByType[static_cast<int>(LightType::Ambient)] > 0;
    plan.stages.push_back({"ambient", plan.ambient, plan.ambient ? "Ka * Ia" : "no ambient light"});
    plan.shadowRays = geometry && directLights + areaLights > 0;
    plan.stages.push_back(
        {"shadow rays", plan.shadowRays,
         plan.shadowRays
             ? std::string(directLights > 0
                               ? "one per point, spot and distant light at every shaded hit"
                               : "") +
                   (directLights > 0 && areaLights > 0 ? "; " : "") +
                   (areaLights > 0 ? "`samples` per area light (Whitted), one (Monte Carlo)" : "")
             : (directLights + areaLights == 0 ? "no point, spot, distant or area light"
                                               : "no geometry")});
    plan.mirrorReflection = geometry && anyMirror && recursion;
    plan.stages.push_back(
        {"mirror reflection", plan.mirrorReflection,
         plan.mirrorReflection
             ? "a material has kr > 0 or is smooth pbr"
             : (!anyMirror ? "no material in use has kr > 0 or is smooth pbr" : "max_depth = 0")});
    plan.refraction = geometry && anyGlass && recursion;
    plan.stages.push_back({"refraction", plan.refraction,
                           plan.refraction
                               ? "a material is glass or transmitting pbr (Snell + Fresnel)"
                               : (!anyGlass ? "no glass material in use" : "max_depth = 0")});
    plan.stages.push_back(
        {"emission", plan.emission, plan.emission ? "a material emits" : "no emitting material"});
    plan.stages.push_back(
        {"textures", plan.surfaceFrames || scene.environment.has_value(),
         plan.surfaceFrames || scene.environment
             ? std::string("uv at every hit") +
                   (plan.footprints ? ", pixel footprints (ray differentials)" : "") +
                   (scene.environment ? ", environment map" : "")
             : "no material in use is textured"});
    int reliefs = 0;
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
        reliefs += materialUsed[i] && scene.materials[i].relief.method != ReliefMethod::None;
    plan.stages.push_back({"relief", reliefs > 0,
                           reliefs > 0 ? std::to_string(reliefs) +
                                             " material(s) bend the shading normal (emboss, "
                                             "bump or normal map: docs/relief.md)"
                                       : "no material in use has a relief"});
    plan.stages.push_back(
        {"decals", plan.priorities || plan.opacity,
         plan.priorities || plan.opacity
             ? std::string(plan.priorities
                               ? "priorities: coincident surfaces show the higher priority "
                                 "(raster: priority-aware depth test; tracers: coincident hits)"
                               : "") +
                   (plan.priorities && plan.opacity ? "; " : "") +
                   (plan.opacity ? "opacity: partly transparent surfaces let what lies behind "
                                   "show through"
                                 : "")
             : "every priority is 0 and every material in use is opaque"});
    plan.monteCarlo = geometry && plan.monteCarlo;
    plan.stages.push_back(
        {"monte carlo", plan.monteCarlo,
         plan.monteCarlo
             ? "a material is rough glass, rough transmitting pbr or diffuse transmission: "
               "progressive path tracing"
             : "no stochastic material in use (force with --mode mc)"});
    return plan;
}

void printPlan(std::ostream& os, const Scene& scene, const Plan& plan) {
    const Camera& c = scene.camera;
    os << "scene: " << scene.source << "\n";
    os << "camera: " << c.width << "x" << c.height << ", " << describeProjection(c) << ", spp "
       << c.samplesPerPixel;
    if (scene.cameras.size() > 1)
        os << " (" << scene.cameras.size() << " cameras: snell render --list-cameras, --camera N)";
    os << "\n";
    os << "reflection model: " << toString(scene.model) << "\n";
    os << "objects: " << scene.objects.size() << "\n";
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        os << "  [" << i << "] " << toString(o.shape);
        if (!o.name.empty()) os << " \"" << o.name << "\"";
        if (o.shape == ShapeType::Mesh) os << " (" << o.mesh.triangles.size() << " triangles)";
        os << ", material " << scene.materials[static_cast<std::size_t>(o.material)].name;
        if (o.priority != 0) os << ", priority " << o.priority;
        os << "\n";
    }
    os << "lights: " << scene.lights.size() << " (";
    for (int t = 0; t < kLightTypes; ++t)
        os << (t ? ", " : "") << plan.lightsByType[t] << " " << toString(static_cast<LightType>(t));
    os << ")\n";
    for (const Light& l : scene.lights) {
        os << "  " << toString(l.type());
        const PointLight* positional = l.as<PointLight>();
        if (!positional) positional = l.as<SpotLight>();
        if (positional) {
            os << ", attenuation " << toString(positional->attenuation);
            if (positional->range > 0.0) os << ", range " << positional->range << " m";
        }
        os << "\n";
    }
    const std::vector<AreaLight> named = areaLightsFor(scene, /*everyEmitter=*/false);
    const std::vector<AreaLight> every = areaLightsFor(scene, /*everyEmitter=*/true);
    if (!every.empty())
        os << "area lights: " << named.size() << " (every renderer), " << every.size()
           << " emitters sampled by Monte Carlo\n";
    for (const AreaLight& l : named)
        os << "  area, object [" << l.object << "] \""
           << scene.objects[static_cast<std::size_t>(l.object)].name << "\", " << l.samples
           << " samples\n";
    os << "materials: " << scene.materials.size() << "\n";
    for (const Material& m : scene.materials) {
        os << "  " << m.name << ": ";
        if (const auto* g = m.as<GlassMaterial>())
            os << (g->thinWalled ? "thin-walled glass" : "glass") << ", ior "
               << std::to_string(g->ior);
        if (const auto* r = m.as<RoughGlassMaterial>())
            os << "rough glass, ior " << std::to_string(r->ior) << ", roughness "
               << std::to_string(r->roughness);
        if (m.type() == MaterialType::DiffuseTransmission) os << "diffuse transmission";
        if (m.type() == MaterialType::Opaque) os << "opaque";
        if (const auto* p = m.as<PbrMaterial>())
            os << "pbr, base colour " << p->baseColor << ", metallic " << p->metallic
               << ", roughness " << p->roughness << ", ior " << p->ior;
        if (const auto* p = m.as<PbrMaterial>(); p && p->transmits())
            os << ", transmission " << p->transmission << (p->thinWalled ? " (thin-walled)" : "");
        os << ", kd " << m.local.kd << ", ks " << m.local.ks << ", n " << m.local.exponent
           << ", kr " << m.mirror();
        if (m.relief.method != ReliefMethod::None)
            os << ", relief " << toString(m.relief.method) << " "
               << (m.relief.method == ReliefMethod::NormalMap ? "scale " : "strength ")
               << m.relief.strength << " ("
               << scene.textures[static_cast<std::size_t>(m.relief.texture)].origin << ")";
        if (m.opacity < 1.0) os << ", opacity " << m.opacity;
        if (m.opacityTexture >= 0) os << ", opacity x texture alpha";
        if (m.opacityFromVertexAlpha) os << " x vertex alpha";
        if (m.opacityCutoff > 0.0) os << ", opacity cutoff " << m.opacityCutoff;
        os << "\n";
    }
    printTextures(os, scene);
    os << "stages:\n";
    for (const Stage& s : plan.stages)
        os << "  " << (s.used ? "[run]  " : "[skip] ") << s.name << ": " << s.reason << "\n";
    for (Renderer r : {Renderer::Whitted, Renderer::Raster, Renderer::MonteCarlo}) {
        const std::vector<std::string> notes = rendererLimitations(scene, r);
        if (notes.empty()) continue;
        os << "--mode " << toString(r) << " draws differently:\n";
        for (const std::string& note : notes) os << "  " << note << "\n";
    }
}

}  // namespace snell
