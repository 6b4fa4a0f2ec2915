#include "snell/scene/scene_loader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "json_locations.h"
#include "json_reader.h"
#include "relief_json.h"
#include "snell/core/error.h"
#include "snell/scene/gltf_loader.h"
#include "snell/scene/scene_limits.h"
#include "snell/scene/scene_textures.h"

namespace snell {

namespace {

using nlohmann::json;

using json_detail::describe;
using json_detail::joinKeys;
using json_detail::ObjectReader;
using json_detail::ParseContext;

constexpr double kHuge = 1e30;

void readCamera(ObjectReader r, Camera& camera) {
    camera.position = r.vec3("position", camera.position, "a point in metres");
    const bool hasTarget = r.has("target");
    const bool hasDirection = r.has("direction");
    if (hasTarget && hasDirection) r.fail("give either \"target\" or \"direction\", not both");
    if (hasDirection) {
        const Vec3 d = r.vec3("direction", Vec3(0, 0, -1), "a direction");
        if (glm::length(d) == 0.0) r.failAt("direction", "the direction must not be zero");
        camera.target = camera.position + glm::normalize(d);
    } else {
        camera.target = r.vec3("target", camera.target, "a point in metres");
    }
    camera.up = r.vec3("up", camera.up, "a direction");
    camera.name = r.string("name", camera.name);
    camera.projection = r.choice<Projection>(
        "projection", camera.projection,
        {{"perspective", Projection::Perspective}, {"orthographic", Projection::Orthographic}});
    const bool orthographic = camera.projection == Projection::Orthographic;
    if (orthographic && r.has("fov"))
        r.failAt("fov",
                 "\"fov\" needs \"projection\": \"perspective\" (an orthographic camera "
                 "takes \"ortho_height\")");
    if (!orthographic && r.has("ortho_height"))
        r.failAt("ortho_height", "\"ortho_height\" needs \"projection\": \"orthographic\"");
    camera.verticalFov = radians(r.number("fov", degrees(camera.verticalFov), 0.0, 179.0,
                                          "a vertical field of view in degrees", true));
    camera.orthoHeight =
        r.number("ortho_height", camera.orthoHeight, 0.0, kHuge, "a view height in metres", true);
    camera.width =
        r.integer("width", camera.width, 1, limits::kMaxImageSide, "an image width in pixels");
    camera.height =
        r.integer("height", camera.height, 1, limits::kMaxImageSide, "an image height in pixels");
    camera.samplesPerPixel =
        r.integer("spp", camera.samplesPerPixel, 1, limits::kMaxSpp, "samples per pixel");
    camera.sampler = r.choice<SamplerType>(
        "sampler", camera.sampler,
        {{"sobol", SamplerType::Sobol}, {"independent", SamplerType::Independent}});
    const Vec3 view = camera.target - camera.position;
    if (glm::length(view) == 0.0) r.fail("the camera's target equals its position");
    if (glm::length(glm::cross(view, camera.up)) <=
        1e-12 * glm::length(view) * glm::length(camera.up))
        r.failAt("up", "\"up\" must not be parallel to the viewing direction");
    r.finish();
}

// [a, b] of two numbers; `positive` requires both > 0.
Vec2 readVec2(ObjectReader& r, const std::string& key, const Vec2& fallback, bool positive,
              const std::string& what) {
    if (!r.has(key)) return fallback;
    const json& v = r.raw(key);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
        (positive && !(v[0].get<double>() > 0.0 && v[1].get<double>() > 0.0)))
        r.failAt(key, "expected " + what + " [" + (positive ? "su, sv] > 0" : "u, v]") + ", got " +
                          describe(v));
    return {v[0].get<double>(), v[1].get<double>()};
}

// Where relative texture paths start: the scene file's folder.
std::filesystem::path sceneFolder(const ParseContext& context) {
    const std::filesystem::path parent = std::filesystem::path(context.source).parent_path();
    return parent.empty() ? std::filesystem::path(".") : parent;
}

const std::map<std::string, TextureFilter> kTextureFilters = {
    {"point", TextureFilter::Point},
    {"bilinear", TextureFilter::Bilinear},
    {"footprint", TextureFilter::Footprint},
    {"trilinear", TextureFilter::Trilinear},
    {"ewa", TextureFilter::Ewa}};

// "wrap": one mode for both axes, or [u, v] (docs/scene-format.md, "textures").
TextureWrapUv readWrap(ObjectReader& t, const TextureWrapUv& fallback) {
    if (!t.has("wrap")) return fallback;
    const std::map<std::string, TextureWrap> modes = {{"repeat", TextureWrap::Repeat},
                                                      {"clamp", TextureWrap::Clamp},
                                                      {"mirror", TextureWrap::Mirror}};
    const json& value = t.raw("wrap");
    if (!value.is_array()) return t.choice<TextureWrap>("wrap", fallback.u, modes);
    if (value.size() != 2)
        t.failAt("wrap", "expected one wrap mode or two [u, v], got " + describe(value));
    TextureWrap axes[2];
    for (std::size_t i = 0; i < 2; ++i) {
        const json& mode = value[i];
        const auto it = mode.is_string() ? modes.find(mode.get<std::string>()) : modes.end();
        if (it == modes.end())
            t.context().fail(t.pathOf("wrap") + "[" + std::to_string(i) + "]",
                             "unknown wrap mode " + describe(mode) +
                                 " (known: clamp, mirror, repeat)");
        axes[i] = it->second;
    }
    return {axes[0], axes[1]};
}

// An image file texture's keys shared by material textures and the environment.
void readTextureFile(ObjectReader& t, TextureSpec& spec) {
    if (!t.has("file")) t.fail("an image texture needs \"file\"");
    const std::string file = t.string("file", "");
    std::filesystem::path path(file);
    if (path.is_relative()) path = sceneFolder(t.context()) / path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        t.failAt("file", "cannot open the texture file \"" + path.string() + "\"");
    spec.file = path.string();
    spec.colorspace = t.choice<TextureColorspace>(
        "colorspace", textureColorspaceFor(spec.file),
        {{"srgb", TextureColorspace::Srgb}, {"linear", TextureColorspace::Linear}});
    spec.filter = t.choice<TextureFilter>("filter", spec.filter, kTextureFilters);
}

// {"texture": "image" | "checker", ...} (docs/scene-format.md, "textures"). `channel`: -1 for
// a colour key; for a scalar key the channel it reads unless the texture says "channel".
TextureSpec readTexture(ObjectReader t, const std::string& origin, int channel = -1) {
    TextureSpec spec;
    spec.origin = origin;
    if (channel >= 0)
        spec.channel = t.choice<int>("channel", channel, {{"r", 0}, {"g", 1}, {"b", 2}, {"a", 3}});
    else if (t.has("channel"))
        t.failAt("channel", "\"channel\" is for the scalar keys (metallic, roughness) only");
    if (!t.has("texture"))
        t.fail("a texture needs \"texture\": \"image\", \"checker\", \"fbm\" or \"ridged\"");
    spec.source = t.choice<TextureSpec::Source>("texture", spec.source,
                                                {{"image", TextureSpec::Source::Image},
                                                 {"checker", TextureSpec::Source::Checker},
                                                 {"fbm", TextureSpec::Source::Noise},
                                                 {"ridged", TextureSpec::Source::Noise}});
    spec.noise.ridged = t.string("texture", "") == "ridged";
    spec.uvScale = readVec2(t, "uv_scale", spec.uvScale, true, "a uv scale");
    spec.uvOffset = readVec2(t, "uv_offset", spec.uvOffset, false, "a uv offset");
    if (spec.source == TextureSpec::Source::Image) {
        readTextureFile(t, spec);
        spec.wrap = readWrap(t, spec.wrap);
    } else {
        if (spec.source == TextureSpec::Source::Noise) json_detail::readNoiseTexture(t, spec);
        if (!spec.analytic()) {
            spec.filter = t.choice<TextureFilter>("filter", spec.filter, kTextureFilters);
            if (spec.source == TextureSpec::Source::Noise)
                spec.wrap = readWrap(t, spec.wrap);
        }
        if (spec.source == TextureSpec::Source::Noise && !t.has("colors")) {
            t.finish();
            return spec;  // grey from 0 to 1
        }
        if (!t.has("colors")) t.fail("a checker needs \"colors\": [c0, c1]");
        const json& colors = t.raw("colors");
        if (!colors.is_array() || colors.size() != 2)
            t.failAt("colors", "expected two colours [c0, c1], got " + describe(colors));
        for (std::size_t i = 0; i < 2; ++i) {
            const json& c = colors[i];
            const std::string path = t.pathOf("colors") + "[" + std::to_string(i) + "]";
            spec.colors[i] = c.is_number()
                                 ? Color(t.checkedNumber(c, path, 0.0, kHuge, "a colour", false))
                                 : t.checkedVec3(c, path, "a colour [r, g, b]");
            if (glm::any(glm::lessThan(spec.colors[i], Color(0.0))))
                t.context().fail(path, "colour channels must not be negative");
        }
    }
    t.finish();
    return spec;
}

// A colour-valued material key: a colour, or a texture object, which then multiplies 1.
Color readColorParam(ObjectReader& r, const std::string& key, const Color& fallback, double hi,
                     ColorSlot slot, Material& m, std::vector<TextureSpec>& textures) {
    if (!r.has(key) || !r.raw(key).is_object()) return r.color(key, fallback, hi);
    m.textures[static_cast<std::size_t>(slot)] = static_cast<int>(textures.size());
    textures.push_back(
        readTexture(ObjectReader(r.context(), r.raw(key), r.pathOf(key)), r.pathOf(key)));
    return Color(1.0);
}

// A scalar material key: a number in [lo, hi], or a texture object whose `channel` (default
// `channel`) then multiplies 1.
double readScalarParam(ObjectReader& r, const std::string& key, double fallback, double lo,
                       double hi, const char* what, int channel, ColorSlot slot, Material& m,
                       std::vector<TextureSpec>& textures) {
    if (!r.has(key) || !r.raw(key).is_object()) return r.number(key, fallback, lo, hi, what);
    m.textures[static_cast<std::size_t>(slot)] = static_cast<int>(textures.size());
    textures.push_back(
        readTexture(ObjectReader(r.context(), r.raw(key), r.pathOf(key)), r.pathOf(key), channel));
    return 1.0;
}

// "opacity": a number in [0, 1], or an image texture whose alpha channel multiplies 1, and
// "opacity_cutoff", a threshold in [0, 1] that makes it all or nothing (docs/scene-format.md,
// "opacity").
void readOpacity(ObjectReader& r, Material& m, std::vector<TextureSpec>& textures) {
    m.opacityCutoff =
        r.number("opacity_cutoff", m.opacityCutoff, 0.0, 1.0, "a cutoff in [0, 1] (0: none)");
    if (m.opacityCutoff > 0.0 && !r.has("opacity"))
        r.failAt("opacity_cutoff", "\"opacity_cutoff\" needs an \"opacity\" to threshold");
    if (!r.has("opacity")) return;
    if (!r.raw("opacity").is_object()) {
        m.opacity = r.number("opacity", m.opacity, 0.0, 1.0, "an opacity in [0, 1]");
        return;
    }
    TextureSpec spec = readTexture(ObjectReader(r.context(), r.raw("opacity"), r.pathOf("opacity")),
                                   r.pathOf("opacity"));
    if (spec.source != TextureSpec::Source::Image)
        r.failAt("opacity", "an opacity texture must be an image (its alpha channel is read)");
    m.opacityTexture = static_cast<int>(textures.size());
    textures.push_back(std::move(spec));
}

// `shadowTransmissionDefault`: the scene's top-level "shadow_transmission" (false if absent),
// which glass materials take unless they set their own. Defaults come from material.h.
Material readMaterial(ObjectReader r, const std::string& name, bool shadowTransmissionDefault,
                      std::vector<TextureSpec>& textures) {
    const MaterialType type =
        r.choice<MaterialType>("type", MaterialType::Opaque,
                               {{"opaque", MaterialType::Opaque},
                                {"glass", MaterialType::Glass},
                                {"rough_glass", MaterialType::RoughGlass},
                                {"diffuse_transmission", MaterialType::DiffuseTransmission},
                                {"pbr", MaterialType::Pbr}});
    MaterialKind kind;
    switch (type) {
        case MaterialType::Opaque:
            kind = OpaqueMaterial{};
            break;
        case MaterialType::Glass:
            kind = GlassMaterial{};
            break;
        case MaterialType::RoughGlass:
            kind = RoughGlassMaterial{};
            break;
        case MaterialType::DiffuseTransmission:
            kind = DiffuseTransmissionMaterial{};
            break;
        case MaterialType::Pbr:
            kind = PbrMaterial{};
            break;
    }
    Material m = makeMaterial(std::move(kind));
    m.name = name;
    LocalTerms& local = m.local;
    auto color = [&](const char* key, const Color& fallback, double hi, ColorSlot slot) {
        return readColorParam(r, key, fallback, hi, slot, m, textures);
    };
    // Keys of one type given to another are errors, not silently ignored.
    auto only = [&](const char* key, bool allowed, const char* types) {
        if (!allowed && r.has(key))
            r.failAt(key, std::string("\"") + key + "\" needs \"type\": " + types);
    };
    const bool pbr = type == MaterialType::Pbr;
    for (const char* key : {"kd", "ks", "n"})
        only(key, !pbr, "other than \"pbr\" (pbr has base_color, metallic, roughness)");
    local.ka = color("ka", local.ka, 1.0, ColorSlot::Ka);
    local.kd = color("kd", local.kd, 1.0, ColorSlot::Kd);
    local.ks = r.number("ks", local.ks, 0.0, 1.0, "a scalar specular reflectance");
    local.exponent = r.number("n", local.exponent, 0.0, 1e6, "a Phong exponent");
    m.emission = color("emission", m.emission, 1e30, ColorSlot::Emission);
    readOpacity(r, m, textures);
    m.light = r.boolean("light", m.light);
    if (m.light && !(maxComponent(m.emission) > 0.0))
        r.failAt("light", "\"light\": true needs an \"emission\" greater than 0");
    only("kr", type == MaterialType::Opaque, "\"opaque\" (glass reflects by Fresnel)");
    only("ior", m.isDielectric() || pbr, "\"glass\", \"rough_glass\" or \"pbr\"");
    only("roughness", type == MaterialType::RoughGlass || pbr, "\"rough_glass\" or \"pbr\"");
    for (const char* key : {"base_color", "metallic", "transmission"}) only(key, pbr, "\"pbr\"");
    if (auto* p = m.as<PbrMaterial>()) {
        if (r.has("ka") && r.raw("ka").is_object())
            r.failAt("ka", "the ambient fraction of a pbr material is a colour, not a texture");
        p->baseColor = color("base_color", p->baseColor, 1.0, ColorSlot::BaseColor);
        // glTF's packing by default: metallic in the blue channel, roughness in the green.
        p->metallic = readScalarParam(r, "metallic", p->metallic, 0.0, 1.0, "a metalness", 2,
                                      ColorSlot::Metallic, m, textures);
        p->roughness = readScalarParam(r, "roughness", p->roughness, 0.0, 1.0,
                                       "a roughness (GGX alpha = roughness^2)", 1,
                                       ColorSlot::Roughness, m, textures);
        p->ior = r.number("ior", p->ior, 1.0, 100.0, "an index of refraction");
        // KHR_materials_transmission: a number, or a texture whose red channel multiplies 1.
        p->transmission = readScalarParam(r, "transmission", p->transmission, 0.0, 1.0,
                                          "a transmitted fraction in [0, 1]", 0,
                                          ColorSlot::Transmission, m, textures);
        for (const char* key : {"thin_walled", "attenuation_color", "attenuation_distance"})
            if (r.has(key) && !p->transmits())
                r.failAt(key, std::string("\"") + key +
                                  "\" needs a \"transmission\" greater than 0 (an opaque pbr "
                                  "surface has no inside)");
    }
    only("reflectance", type == MaterialType::DiffuseTransmission, "\"diffuse_transmission\"");
    only("shadow_transmission", m.isDielectric(), "\"glass\" or \"rough_glass\"");
    only("thin_walled", type == MaterialType::Glass || pbr,
         "\"glass\" or \"pbr\" (a thin sheet of rough_glass is pbr with transmission)");
    for (const char* key : {"attenuation_color", "attenuation_distance"})
        only(key, m.isDielectric() || pbr, "\"glass\", \"rough_glass\" or \"pbr\"");
    only("transmittance", type != MaterialType::Opaque && !pbr,
         "\"glass\", \"rough_glass\" or \"diffuse_transmission\" (pbr's transmitted light "
         "is tinted by its base_color)");
    if (auto* opaque = m.as<OpaqueMaterial>())
        opaque->kr = color("kr", opaque->kr, 1.0, ColorSlot::Kr);
    GlassMaterial* glass = m.as<GlassMaterial>();
    if (auto* rough = m.as<RoughGlassMaterial>()) {
        rough->roughness = r.number("roughness", rough->roughness, 0.0, 1.0,
                                    "a roughness (GGX alpha = roughness^2)");
        glass = rough;
    }
    // Thin or solid, and Beer-Lambert absorption inside (KHR_materials_volume's parameters):
    // glass's and transmitting pbr's.
    auto readVolume = [&](bool& thinWalled, Color& attenuationColor, double& attenuationDistance) {
        thinWalled = r.boolean("thin_walled", thinWalled);
        if (thinWalled && (r.has("attenuation_color") || r.has("attenuation_distance")))
            r.failAt("thin_walled",
                     "a thin-walled surface has no inside to absorb light in "
                     "(attenuation_color, attenuation_distance)");
        attenuationColor = r.color("attenuation_color", attenuationColor, 1.0);
        if (glm::any(glm::lessThanEqual(attenuationColor, Color(0.0))))
            r.failAt("attenuation_color", "attenuation colour channels must lie in (0, 1]");
        if (r.has("attenuation_distance"))
            attenuationDistance =
                r.number("attenuation_distance", 1.0, 0.0, kHuge, "a distance in metres > 0", true);
    };
    if (glass) {
        glass->ior = r.number("ior", glass->ior, 1.0, 100.0, "an index of refraction");
        glass->tint = color("transmittance", glass->tint, 1.0, ColorSlot::Transmittance);
        glass->shadowTransmission = r.boolean("shadow_transmission", shadowTransmissionDefault);
        readVolume(glass->thinWalled, glass->attenuationColor, glass->attenuationDistance);
    }
    if (auto* p = m.as<PbrMaterial>(); p && p->transmits())
        readVolume(p->thinWalled, p->attenuationColor, p->attenuationDistance);
    if (r.has("relief"))
        m.relief =
            json_detail::readRelief(ObjectReader(r.context(), r.raw("relief"), r.pathOf("relief")),
                                    textures, [](ObjectReader t, const std::string& where) {
                                        return readTexture(std::move(t), where);
                                    });
    if (auto* milk = m.as<DiffuseTransmissionMaterial>()) {
        milk->transmittedFraction =
            color("transmittance", milk->transmittedFraction, 1.0, ColorSlot::Transmittance);
        milk->reflectedFraction =
            color("reflectance", milk->reflectedFraction, 1.0, ColorSlot::Reflectance);
        for (int c = 0; c < 3; ++c)
            if (milk->transmittedFraction[c] + milk->reflectedFraction[c] > 1.0)
                r.failAt("reflectance",
                         "transmittance + reflectance must not exceed 1 in any channel");
    }
    r.finish();
    return m;
}

// transform: {"translate": [x,y,z], "rotate": [rx,ry,rz] degrees (X, then Y, then Z),
// "scale": s or [sx,sy,sz]}; worldFromObject = T * Rz * Ry * Rx * S.
struct Transform {
    Vec3 translate{0.0};
    Mat3 rotation{1.0};
    Vec3 scale{1.0};

    Mat4 worldFromObject() const {
        Mat4 m(rotation);
        m[0] *= scale.x;
        m[1] *= scale.y;
        m[2] *= scale.z;
        m[3] = Vec4(translate, 1.0);
        return m;
    }
    Vec3 point(const Vec3& p) const { return translate + rotation * (scale * p); }
};

// Rz * Ry * Rx: Euler angles in degrees, applied X, then Y, then Z.
Mat3 rotationFromDegrees(const Vec3& rotate) {
    const Mat4 rx = glm::rotate(Mat4(1.0), radians(rotate.x), Vec3(1, 0, 0));
    const Mat4 ry = glm::rotate(Mat4(1.0), radians(rotate.y), Vec3(0, 1, 0));
    const Mat4 rz = glm::rotate(Mat4(1.0), radians(rotate.z), Vec3(0, 0, 1));
    return Mat3(rz * ry * rx);
}

Transform readTransform(ObjectReader r) {
    Transform t;
    t.translate = r.vec3("translate", t.translate, "a translation in metres");
    t.rotation = rotationFromDegrees(r.vec3("rotate", Vec3(0.0), "Euler angles in degrees"));
    if (r.has("scale")) {
        const json& s = r.raw("scale");
        t.scale =
            s.is_number()
                ? Vec3(r.checkedNumber(s, r.pathOf("scale"), 0.0, kHuge, "a positive scale", true))
                : r.checkedVec3(s, r.pathOf("scale"), "a scale");
        for (int i = 0; i < 3; ++i)
            if (!(t.scale[i] > 0.0))
                r.failAt("scale", "scale factors must be positive, got " + describe(s));
    }
    r.finish();
    return t;
}

// Before tessellating: rings and segments each within range can still ask for billions of
// triangles (2 x rings x segments).
void checkGeneratedTriangles(const ObjectReader& g, int rings, int segments) {
    const std::uint64_t triangles =
        2 * static_cast<std::uint64_t>(rings) * static_cast<std::uint64_t>(segments);
    if (triangles > limits::kMaxMeshTriangles)
        g.fail(limitMessage("a sphere of " + std::to_string(rings) + " rings x " +
                                std::to_string(segments) + " segments",
                            triangles, limits::kMaxMeshTriangles, "triangles"));
}

Mesh readMeshData(ObjectReader& r) {
    Mesh mesh;
    if (r.has("generate")) {
        ObjectReader g(r.context(), r.raw("generate"), r.pathOf("generate"));
        const std::string shape = g.choice<std::string>("shape", "sphere",
                                                        {{"sphere", "sphere"},
                                                         {"fractal_terrain", "fractal_terrain"},
                                                         {"displaced_plate", "displaced_plate"}});
        if (json_detail::isReliefShape(shape)) {
            Mesh generated = json_detail::generateReliefMesh(
                g, shape, [](ObjectReader t, const std::string& where) {
                    return readTexture(std::move(t), where);
                });
            g.finish();
            if (r.has("positions"))
                r.failAt("positions", "give either \"generate\" or \"positions\", not both");
            return generated;
        }
        const int rings = g.integer("rings", 32, 2, 1 << 15, "a ring count");
        const int segments = g.integer("segments", 64, 3, 1 << 16, "a segment count");
        g.finish();
        checkGeneratedTriangles(g, rings, segments);
        if (r.has("positions"))
            r.failAt("positions", "give either \"generate\" or \"positions\", not both");
        return tessellateSphere(Sphere{Vec3(0.0), 1.0}, rings, segments);
    }
    if (!r.has("positions")) r.fail("a mesh needs \"positions\" (or \"generate\")");
    const json& positions = r.raw("positions");
    if (!positions.is_array() || positions.size() < 3)
        r.failAt("positions", "expected an array of at least 3 points [x, y, z]");
    for (std::size_t i = 0; i < positions.size(); ++i)
        mesh.positions.push_back(r.checkedVec3(
            positions[i], r.pathOf("positions") + "[" + std::to_string(i) + "]", "a point"));
    if (r.has("normals")) {
        const json& normals = r.raw("normals");
        if (!normals.is_array() || normals.size() != positions.size())
            r.failAt("normals",
                     "expected one normal per position (" + std::to_string(positions.size()) + ")");
        for (std::size_t i = 0; i < normals.size(); ++i) {
            const std::string p = r.pathOf("normals") + "[" + std::to_string(i) + "]";
            const Vec3 n = r.checkedVec3(normals[i], p, "a normal");
            if (glm::length(n) == 0.0) r.context().fail(p, "a normal must not be zero");
            mesh.normals.push_back(glm::normalize(n));
        }
    }
    if (r.has("uvs")) {
        const json& uvs = r.raw("uvs");
        if (!uvs.is_array() || uvs.size() != positions.size())
            r.failAt("uvs",
                     "expected one [u, v] per position (" + std::to_string(positions.size()) + ")");
        for (std::size_t i = 0; i < uvs.size(); ++i) {
            const json& uv = uvs[i];
            if (!uv.is_array() || uv.size() != 2 || !uv[0].is_number() || !uv[1].is_number() ||
                !std::isfinite(uv[0].get<double>()) || !std::isfinite(uv[1].get<double>()))
                r.context().fail(r.pathOf("uvs") + "[" + std::to_string(i) + "]",
                                 "expected a texture coordinate [u, v], got " + describe(uv));
            mesh.uvs.push_back({uv[0].get<double>(), uv[1].get<double>()});
        }
    }
    if (r.has("tangents")) mesh.tangents = json_detail::readMeshTangents(r, positions.size());
    if (r.has("colors")) {
        const json& colors = r.raw("colors");
        if (!colors.is_array() || colors.size() != positions.size())
            r.failAt("colors", "expected one colour [r, g, b] per position (" +
                                   std::to_string(positions.size()) + ")");
        for (std::size_t i = 0; i < colors.size(); ++i) {
            const std::string p = r.pathOf("colors") + "[" + std::to_string(i) + "]";
            const Color c = r.checkedVec3(colors[i], p, "a colour [r, g, b]");
            if (glm::any(glm::lessThan(c, Color(0.0))) || glm::any(glm::greaterThan(c, Color(1.0))))
                r.context().fail(p, "vertex colour channels must lie in [0, 1]");
            mesh.colors.push_back(c);
        }
    }
    if (r.has("indices")) {
        const json& indices = r.raw("indices");
        if (!indices.is_array() || indices.empty() || indices.size() % 3 != 0)
            r.failAt("indices", "expected a flat array of vertex indices, 3 per triangle");
        for (std::size_t i = 0; i < indices.size(); i += 3) {
            glm::uvec3 tri;
            for (int k = 0; k < 3; ++k) {
                const json& v = indices[i + k];
                const std::string p = r.pathOf("indices") + "[" + std::to_string(i + k) + "]";
                if (!v.is_number_integer() || v.get<long long>() < 0 ||
                    v.get<long long>() >= static_cast<long long>(positions.size()))
                    r.context().fail(p, "expected a vertex index in [0, " +
                                            std::to_string(positions.size() - 1) + "], got " +
                                            describe(v));
                tri[k] = v.get<unsigned>();
            }
            mesh.triangles.push_back(tri);
        }
    } else {
        if (positions.size() % 3 != 0)
            r.failAt("positions", "without \"indices\", positions come 3 per triangle");
        for (unsigned i = 0; i < positions.size(); i += 3)
            mesh.triangles.push_back({i, i + 1, i + 2});
    }
    return mesh;
}

Object readObject(ObjectReader r, const std::map<std::string, int>& materialIndex) {
    Object o;
    o.shape = r.choice<ShapeType>("type", ShapeType::Sphere,
                                  {{"sphere", ShapeType::Sphere},
                                   {"box", ShapeType::Box},
                                   {"quad", ShapeType::Quad},
                                   {"mesh", ShapeType::Mesh}});
    if (!r.has("type")) r.fail("an object needs a \"type\" (sphere, box, quad or mesh)");
    o.name = r.string("name", "");
    o.priority = r.integer("priority", o.priority, -1000000, 1000000, "a decal priority");
    const std::string material = r.string("material", "default");
    if (auto it = materialIndex.find(material); it != materialIndex.end()) {
        o.material = it->second;
    } else {
        std::set<std::string> names;
        for (const auto& [n, _] : materialIndex) names.insert(n);
        r.failAt("material",
                 "unknown material \"" + material + "\" (known: " + joinKeys(names) + ")");
    }
    const Transform t =
        r.has("transform")
            ? readTransform(ObjectReader(r.context(), r.raw("transform"), r.pathOf("transform")))
            : Transform{};
    switch (o.shape) {
        case ShapeType::Sphere: {
            const Vec3 center = r.vec3("center", Vec3(0.0), "a centre in metres");
            const double radius = r.number("radius", 1.0, 0.0, kHuge, "a radius in metres", true);
            if (t.scale.x != t.scale.y || t.scale.y != t.scale.z)
                r.failAt("transform", "a sphere takes only a uniform scale");
            o.sphere = {t.point(center), radius * t.scale.x};
            break;
        }
        case ShapeType::Box: {
            const Vec3 size = r.vec3("size", Vec3(1.0), "a size in metres");
            const Vec3 center = r.vec3("center", Vec3(0.0), "a centre in metres");
            for (int i = 0; i < 3; ++i)
                if (!(size[i] > 0.0)) r.failAt("size", "box sizes must be positive");
            o.box = {t.point(center), t.rotation, 0.5 * size * t.scale};
            break;
        }
        case ShapeType::Quad: {
            // A quad in its object's xz-plane, centred, normal +y (a floor when untransformed).
            const json sizeDefault = json::array({1.0, 1.0});
            Vec2 size(1.0);
            if (r.has("size")) {
                const json& s = r.raw("size");
                if (!s.is_array() || s.size() != 2 || !s[0].is_number() || !s[1].is_number() ||
                    !(s[0].get<double>() > 0) || !(s[1].get<double>() > 0))
                    r.failAt("size",
                             "expected a positive [width, depth] in metres, got " + describe(s));
                size = {s[0].get<double>(), s[1].get<double>()};
            }
            const Vec3 corner = t.point(Vec3(-0.5 * size.x, 0.0, 0.5 * size.y));
            o.quad = {corner, t.point(Vec3(0.5 * size.x, 0.0, 0.5 * size.y)) - corner,
                      t.point(Vec3(-0.5 * size.x, 0.0, -0.5 * size.y)) - corner};
            break;
        }
        case ShapeType::Mesh: {
            o.mesh = readMeshData(r);
            const Mat4 m = t.worldFromObject();
            const Mat3 normalMatrix = glm::transpose(glm::inverse(Mat3(m)));
            for (auto& p : o.mesh.positions) p = Vec3(m * Vec4(p, 1.0));
            for (auto& n : o.mesh.normals) n = glm::normalize(normalMatrix * n);
            // Tangents lie in the surface: they transform as positions do, without the
            // translation (scales are positive, so the handedness w stays).
            for (auto& tangent : o.mesh.tangents)
                tangent = Vec4(glm::normalize(Mat3(m) * Vec3(tangent)), tangent.w);
            break;
        }
    }
    r.finish();
    return o;
}

// Defaults come from light.h; "color" tints the intensity or irradiance.
Light readLight(ObjectReader r) {
    if (!r.has("type")) r.fail("a light needs a \"type\" (ambient, point, spot, distant or area)");
    const LightType type = r.choice<LightType>("type", LightType::Point,
                                               {{"ambient", LightType::Ambient},
                                                {"point", LightType::Point},
                                                {"spot", LightType::Spot},
                                                {"distant", LightType::Distant}});
    Light l;
    l.name = r.string("name", "");
    const Color tint = r.color("color", Color(1.0));
    auto direction = [&](const Vec3& fallback) {
        const Vec3 d = r.vec3("direction", fallback, "a direction");
        if (glm::length(d) == 0.0) r.failAt("direction", "the direction must not be zero");
        return glm::normalize(d);
    };
    auto readPoint = [&](PointLight& p) {
        p.radiantIntensity = tint * r.color("intensity", p.radiantIntensity);
        p.position = r.vec3("position", p.position, "a position in metres");
        p.attenuation = r.choice<Attenuation>("attenuation", p.attenuation,
                                              {{"inverse_square", Attenuation::InverseSquare},
                                               {"lecture", Attenuation::Lecture},
                                               {"none", Attenuation::None}});
        p.lectureK = r.number("k", p.lectureK, 0.0, kHuge, "a length K in metres");
        p.range = r.number("range", p.range, 0.0, kHuge, "a range in metres (0: unlimited)");
    };
    switch (type) {
        case LightType::Ambient: {
            AmbientLight a;
            a.intensity = tint * r.color("intensity", a.intensity);
            l.kind = a;
            break;
        }
        case LightType::Point: {
            PointLight p;
            readPoint(p);
            l.kind = p;
            break;
        }
        case LightType::Spot: {
            SpotLight s;
            readPoint(s);
            s.direction = direction(s.direction);
            s.cutoff = radians(
                r.number("cutoff", degrees(s.cutoff), 0.0, 90.0, "a number of degrees", true));
            s.falloff = r.choice<SpotFalloff>(
                "falloff", s.falloff,
                {{"lecture", SpotFalloff::Lecture}, {"gltf", SpotFalloff::Gltf}});
            s.falloffExponent =
                r.number("exponent", s.falloffExponent, 0.0, 1e6, "a falloff exponent p");
            s.innerCone = radians(
                r.number("inner_cone", degrees(s.innerCone), 0.0, 90.0, "a number of degrees"));
            if (s.innerCone >= s.cutoff && s.falloff == SpotFalloff::Gltf)
                r.failAt("inner_cone", "the inner cone must be narrower than the cutoff");
            l.kind = s;
            break;
        }
        case LightType::Distant: {
            DistantLight d;
            d.irradiance = tint * r.color("irradiance", d.irradiance);
            d.direction = direction(d.direction);
            l.kind = d;
            break;
        }
    }
    // Keys of another light type are errors that say which type takes them (and so every
    // light key appears in the "known" list of an unknown-key error).
    auto only = [&](const char* key, std::initializer_list<LightType> types, const char* names) {
        if (r.has(key) && std::find(types.begin(), types.end(), type) == types.end())
            r.failAt(key, std::string("\"") + key + "\" needs \"type\": " + names);
    };
    using LT = LightType;
    for (const char* key : {"position", "attenuation", "k"})
        only(key, {LT::Point, LT::Spot}, "\"point\" or \"spot\"");
    only("intensity", {LT::Ambient, LT::Point, LT::Spot}, "\"ambient\", \"point\" or \"spot\"");
    only("direction", {LT::Spot, LT::Distant}, "\"spot\" or \"distant\"");
    for (const char* key : {"cutoff", "falloff", "exponent", "inner_cone"})
        only(key, {LT::Spot}, "\"spot\"");
    only("irradiance", {LT::Distant}, "\"distant\"");
    r.finish();
    return l;
}

// {"type": "area", "object": NAME, "samples": N}: the named object, which must emit, is a
// light (lights/area_light.h). `objects` are the scene's, already read.
AreaLight readAreaLight(ObjectReader r, const std::vector<Object>& objects,
                        const std::vector<Material>& materials,
                        const std::vector<AreaLight>& earlier) {
    r.string("type", "area");
    AreaLight l;
    l.name = r.string("name", "");
    if (!r.has("object")) r.fail("an area light needs an \"object\": the name of an emitter");
    const std::string object = r.string("object", "");
    for (std::size_t i = 0; i < objects.size(); ++i)
        if (objects[i].name == object) {
            if (l.object >= 0)
                r.failAt("object", "two objects are named \"" + object + "\": name one uniquely");
            l.object = static_cast<int>(i);
        }
    if (l.object < 0) r.failAt("object", "no object is named \"" + object + "\"");
    const Material& m =
        materials[static_cast<std::size_t>(objects[static_cast<std::size_t>(l.object)].material)];
    if (!(maxComponent(m.emission) > 0.0))
        r.failAt("object", "object \"" + object + "\" has material \"" + m.name +
                               "\", which does not emit (give it an \"emission\")");
    for (const AreaLight& e : earlier)
        if (e.object == l.object)
            r.failAt("object", "object \"" + object + "\" is already an area light");
    l.samples = r.integer("samples", l.samples, 1, 65536, "a number of shadow rays");
    r.finish();
    return l;
}

// {"type": "gltf", "file": "model.glb", "transform": {...}, "lights": false, "camera": false,
// "name": ""}: a glTF model's meshes and materials (optionally its lights and cameras) placed
// in this scene under the object's transform (docs/scene-format.md, "gltf objects"). The
// model's URIs resolve against its own folder and stay confined to it (docs/gltf.md).
void readGltfObject(ObjectReader r, Scene& scene, bool jsonCamera, std::vector<Camera>& cameras,
                    const SceneLoadOptions& options) {
    r.string("type", "gltf");
    if (!r.has("file")) r.fail("a gltf object needs \"file\": a .gltf or .glb file");
    const std::string file = r.string("file", "");
    std::filesystem::path path(file);
    if (path.is_relative()) path = sceneFolder(r.context()) / path;
    if (!isGltfPath(path.string()))
        r.failAt("file", "expected a .gltf or .glb file, got \"" + file + "\"");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        r.failAt("file", "cannot open the glTF file \"" + path.string() + "\"");
    const std::string name = r.string("name", "");
    const bool withLights = r.boolean("lights", false);
    const bool withCamera = r.boolean("camera", false);
    if (withCamera && jsonCamera)
        r.failAt("camera", "the scene has its own \"camera\": give either it or \"camera\": true");
    if (withCamera && !cameras.empty())
        r.failAt("camera", "another gltf object already supplies the camera");
    const Transform t =
        r.has("transform")
            ? readTransform(ObjectReader(r.context(), r.raw("transform"), r.pathOf("transform")))
            : Transform{};
    r.finish();

    GltfImportOptions gltfOptions;
    gltfOptions.allowExternalUris = options.allowExternalUris;
    gltfOptions.worldFromFile = t.worldFromObject();
    gltfOptions.standalone = false;  // this scene has its own camera and lights
    GltfImport model = importGltfScene(path.string(), gltfOptions);
    auto warn = [&](const std::string& message) {
        if (options.warnings)
            options.warnings->push_back(r.pathOf("file") + " (" + path.string() + "): " + message);
    };
    for (const std::string& w : model.warnings) warn(w);
    if (scene.model != ReflectionModel::Physical)
        warn("its materials are physically based, but the scene's reflection_model is " +
             std::string(toString(scene.model)) + " (set \"reflection_model\": \"physical\")");
    if (withLights && model.scene.lights.empty()) warn("\"lights\": true, but it has no lights");
    if (withCamera && model.scene.cameras.empty())
        r.failAt("camera", "\"camera\": true, but the glTF file has no camera");
    if (withCamera) cameras = model.scene.cameras;
    appendModel(scene, std::move(model.scene), name, withLights);
}

Scene readScene(const json& root, const ParseContext& context, const SceneLoadOptions& options) {
    ObjectReader r(context, root, "");
    Scene scene;
    scene.source = context.source;
    if (r.has("camera")) readCamera(ObjectReader(context, r.raw("camera"), "camera"), scene.camera);
    scene.model = r.choice<ReflectionModel>(
        "reflection_model", scene.model,
        {{"lecture", ReflectionModel::Lecture}, {"physical", ReflectionModel::Physical}});
    scene.background = r.color("background", scene.background);
    if (r.has("environment")) {
        if (r.has("background"))
            r.failAt("environment", "give either \"environment\" or \"background\", not both");
        ObjectReader e(context, r.raw("environment"), "environment");
        TextureSpec spec;
        spec.origin = "environment";
        // u repeats across the seam (a footprint there reads both sides); v clamps at the poles.
        spec.wrap = TextureWrapUv(TextureWrap::Repeat, TextureWrap::Clamp);
        readTextureFile(e, spec);
        EnvironmentMap environment;
        environment.intensity =
            e.number("intensity", environment.intensity, 0.0, kHuge, "a radiance scale");
        environment.worldFromMap =
            rotationFromDegrees(e.vec3("rotate", Vec3(0.0), "Euler angles in degrees"));
        e.finish();
        environment.texture = static_cast<int>(scene.textures.size());
        scene.textures.push_back(spec);
        scene.environment = environment;
    }
    scene.outsideIor =
        r.number("outside_ior", scene.outsideIor, 1.0, 100.0, "an index of refraction");
    scene.limits.maxDepth =
        r.integer("max_depth", scene.limits.maxDepth, 0, limits::kMaxDepth, "a recursion depth");
    scene.limits.minContribution =
        r.number("min_contribution", scene.limits.minContribution, 0.0, 1.0, "a throughput cutoff");

    // Read before the materials: it is the default of every glass material's own key.
    const bool shadowTransmission = r.boolean("shadow_transmission", false);

    std::map<std::string, int> materialIndex;
    if (r.has("materials")) {
        const json& materials = r.raw("materials");
        if (!materials.is_object()) r.failAt("materials", "expected an object of named materials");
        for (const auto& [name, value] : materials.items()) {
            materialIndex[name] = static_cast<int>(scene.materials.size());
            scene.materials.push_back(
                readMaterial(ObjectReader(context, value, "materials." + name), name,
                             shadowTransmission, scene.textures));
        }
    }
    if (!materialIndex.count("default")) {
        materialIndex["default"] = static_cast<int>(scene.materials.size());
        Material m;  // material.h's defaults: opaque, grey
        m.name = "default";
        scene.materials.push_back(m);
    }
    auto readArray = [&](const char* key, auto&& readOne) {
        if (!r.has(key)) return;
        const json& array = r.raw(key);
        if (!array.is_array()) r.failAt(key, "expected an array");
        for (std::size_t i = 0; i < array.size(); ++i)
            readOne(
                ObjectReader(context, array[i], std::string(key) + "[" + std::to_string(i) + "]"));
    };
    const bool jsonCamera = r.has("camera");
    std::vector<Camera> modelCameras;  // of a "gltf" object with "camera": true
    readArray("objects", [&](ObjectReader o) {
        if (o.has("type") && o.raw("type") == "gltf")
            readGltfObject(std::move(o), scene, jsonCamera, modelCameras, options);
        else
            scene.objects.push_back(readObject(std::move(o), materialIndex));
    });
    json_detail::prepareReliefMeshes(scene, context);
    readArray("lights", [&](ObjectReader l) {
        if (l.has("type") && l.raw("type") == "area")
            scene.areaLights.push_back(
                readAreaLight(std::move(l), scene.objects, scene.materials, scene.areaLights));
        else
            scene.lights.push_back(readLight(std::move(l)));
    });
    r.finish();
    if (!modelCameras.empty()) scene.camera = modelCameras.front();
    scene.cameras = modelCameras.empty() ? std::vector<Camera>{scene.camera} : modelCameras;
    checkSceneLimits(scene);
    decodeTextures(scene);
    return scene;
}

}  // namespace

Scene parseScene(std::string_view text, const std::string& sourceName,
                 const SceneLoadOptions& options) {
    checkJsonNesting(text, sourceName);  // before anything recursive sees the text
    ParseContext context{sourceName, {}};
    json root;
    try {
        root = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        const TextPosition p = positionOfOffset(text, e.byte > 0 ? e.byte - 1 : 0);
        std::string what = e.what();
        // nlohmann's message reads "[json.exception.parse_error.101] parse error at line ..., ...:
        // <reason>"
        if (auto colon = what.rfind(": "); colon != std::string::npos)
            what = what.substr(colon + 2);
        throw UserError(SourceLocation{sourceName, "", p.line, p.column}, "invalid JSON: " + what);
    } catch (const json::exception& e) {
        // Not a syntax error but a value nlohmann cannot hold (e.g. 1e999 overflows a
        // double); it gives no position.
        std::string what = e.what();
        if (auto bracket = what.find("] "); bracket != std::string::npos)
            what = what.substr(bracket + 2);
        throw UserError(SourceLocation{sourceName, "", 0, 0}, "invalid JSON: " + what);
    }
    context.locations = locateJsonValues(text);
    return readScene(root, context, options);
}

Scene loadScene(const std::string& path, const SceneLoadOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw UserError(SourceLocation{path, "", 0, 0}, "cannot open the scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw UserError(SourceLocation{path, "", 0, 0}, "cannot read the scene file");
    return parseScene(text.str(), path, options);
}

}  // namespace snell
