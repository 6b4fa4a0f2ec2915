#include "snell/scene/scene_loader.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "json_locations.h"
#include "snell/core/error.h"

namespace snell {

namespace {

using nlohmann::json;

std::string describe(const json& value) {
    std::string dumped = value.dump();
    if (dumped.size() > 40) dumped = dumped.substr(0, 37) + "...";
    return dumped;
}

std::string joinKeys(const std::set<std::string>& keys) {
    std::string out;
    for (const auto& k : keys) out += (out.empty() ? "" : ", ") + k;
    return out;
}

// Everything one parse shares: the file name and the position of every value.
struct ParseContext {
    std::string source;
    JsonLocations locations;

    // Fails at the value at `path`, or at its key when `atKey`.
    [[noreturn]] void fail(const std::string& path, const std::string& message,
                           bool atKey = false) const {
        SourceLocation where{source, path, 0, 0};
        if (auto it = locations.find(atKey ? keyLocationPath(path) : path); it != locations.end()) {
            where.line = it->second.line;
            where.column = it->second.column;
        }
        throw UserError(where, message);
    }
};

// A JSON object being read: typed getters with defaults and range checks, and a
// final check that every key present was one the reader asked for.
class ObjectReader {
  public:
    ObjectReader(const ParseContext& context, const json& value, std::string path)
        : context_(context), value_(value), path_(std::move(path)) {
        if (!value_.is_object()) fail("expected an object, got " + describe(value_));
    }
    ~ObjectReader() = default;

    bool has(const std::string& key) {
        known_.insert(key);
        return value_.contains(key);
    }
    const json& raw(const std::string& key) {
        known_.insert(key);
        return value_.at(key);
    }
    std::string pathOf(const std::string& key) const {
        return path_.empty() ? key : path_ + "." + key;
    }
    [[noreturn]] void failAt(const std::string& key, const std::string& message) const {
        context_.fail(pathOf(key), message);
    }
    [[noreturn]] void fail(const std::string& message) const { context_.fail(path_, message); }
    const ParseContext& context() const { return context_; }

    double number(const std::string& key, double fallback, double lo, double hi,
                  const std::string& what, bool loOpen = false) {
        if (!has(key)) return fallback;
        return checkedNumber(raw(key), pathOf(key), lo, hi, what, loOpen);
    }
    int integer(const std::string& key, int fallback, int lo, int hi, const std::string& what) {
        if (!has(key)) return fallback;
        const json& v = raw(key);
        if (!v.is_number_integer() &&
            !(v.is_number() && v.get<double>() == std::floor(v.get<double>())))
            failAt(key, "expected " + what + ", got " + describe(v));
        const double d = v.get<double>();
        if (d < lo || d > hi)
            failAt(key, "expected " + what + " in [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "], got " + describe(v));
        return static_cast<int>(d);
    }
    bool boolean(const std::string& key, bool fallback) {
        if (!has(key)) return fallback;
        const json& v = raw(key);
        if (!v.is_boolean()) failAt(key, "expected true or false, got " + describe(v));
        return v.get<bool>();
    }
    std::string string(const std::string& key, const std::string& fallback) {
        if (!has(key)) return fallback;
        const json& v = raw(key);
        if (!v.is_string()) failAt(key, "expected a string, got " + describe(v));
        return v.get<std::string>();
    }
    template <typename Enum>
    Enum choice(const std::string& key, Enum fallback, const std::map<std::string, Enum>& options) {
        if (!has(key)) return fallback;
        const std::string name = string(key, "");
        if (auto it = options.find(name); it != options.end()) return it->second;
        std::set<std::string> names;
        for (const auto& [n, _] : options) names.insert(n);
        failAt(key, "unknown value \"" + name + "\" (known: " + joinKeys(names) + ")");
    }
    Vec3 vec3(const std::string& key, const Vec3& fallback, const std::string& what) {
        if (!has(key)) return fallback;
        return checkedVec3(raw(key), pathOf(key), what);
    }
    // A colour: [r, g, b] or one number for grey; each channel in [lo, hi].
    Color color(const std::string& key, const Color& fallback, double hi = 1e30) {
        if (!has(key)) return fallback;
        const json& v = raw(key);
        const std::string what = hi >= 1e30 ? "a non-negative number or [r, g, b]"
                                            : "a number in [0, " + trim(hi) + "] or [r, g, b]";
        if (v.is_number()) {
            const double g = checkedNumber(v, pathOf(key), 0.0, hi, what, false);
            return Color(g);
        }
        const Vec3 c = checkedVec3(v, pathOf(key), what);
        for (int i = 0; i < 3; ++i)
            if (!(c[i] >= 0.0 && c[i] <= hi))
                failAt(key, "expected " + what + ", got " + describe(v));
        return c;
    }
    // Rejects any key no getter asked for, naming the ones that are known.
    void finish() const {
        for (const auto& [key, _] : value_.items()) {
            if (!known_.count(key))
                context_.fail(pathOf(key),
                              "unknown key \"" + key + "\" (known: " + joinKeys(known_) + ")",
                              true);
        }
    }

    double checkedNumber(const json& v, const std::string& path, double lo, double hi,
                         const std::string& what, bool loOpen) const {
        if (!v.is_number()) context_.fail(path, "expected " + what + ", got " + describe(v));
        const double d = v.get<double>();
        const bool below = loOpen ? !(d > lo) : !(d >= lo);
        if (below || !(d <= hi) || !std::isfinite(d))
            context_.fail(path, "expected " + what + " in " + (loOpen ? "(" : "[") + trim(lo) +
                                    ", " + trim(hi) + "], got " + describe(v));
        return d;
    }
    Vec3 checkedVec3(const json& v, const std::string& path, const std::string& what) const {
        if (!v.is_array() || v.size() != 3)
            context_.fail(path, "expected " + what + " as [x, y, z], got " + describe(v));
        Vec3 out;
        for (int i = 0; i < 3; ++i) {
            const std::string elementPath = path + "[" + std::to_string(i) + "]";
            if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
                context_.fail(elementPath, "expected a finite number, got " + describe(v[i]));
            out[i] = v[i].get<double>();
        }
        return out;
    }
    static std::string trim(double d) {
        std::ostringstream os;
        os << d;
        return os.str();
    }

  private:
    const ParseContext& context_;
    const json& value_;
    std::string path_;
    std::set<std::string> known_;
};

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
    camera.verticalFov = radians(r.number("fov", degrees(camera.verticalFov), 0.0, 179.0,
                                          "a vertical field of view in degrees", true));
    camera.width = r.integer("width", camera.width, 1, 16384, "an image width in pixels");
    camera.height = r.integer("height", camera.height, 1, 16384, "an image height in pixels");
    camera.samplesPerPixel =
        r.integer("spp", camera.samplesPerPixel, 1, 1 << 16, "samples per pixel");
    const Vec3 view = camera.target - camera.position;
    if (glm::length(view) == 0.0) r.fail("the camera's target equals its position");
    if (glm::length(glm::cross(view, camera.up)) <=
        1e-12 * glm::length(view) * glm::length(camera.up))
        r.failAt("up", "\"up\" must not be parallel to the viewing direction");
    r.finish();
}

// `shadowTransmissionDefault`: the scene's top-level "shadow_transmission" (false if absent),
// which glass materials take unless they set their own.
Material readMaterial(ObjectReader r, const std::string& name, bool shadowTransmissionDefault) {
    Material m;
    m.name = name;
    m.shadowTransmission = shadowTransmissionDefault;
    m.type = r.choice<MaterialType>("type", MaterialType::Opaque,
                                    {{"opaque", MaterialType::Opaque},
                                     {"glass", MaterialType::Dielectric},
                                     {"rough_glass", MaterialType::RoughDielectric},
                                     {"diffuse_transmission", MaterialType::DiffuseTransmission}});
    const bool rough = m.type == MaterialType::RoughDielectric;
    const bool milk = m.type == MaterialType::DiffuseTransmission;
    // Rough glass refracts like glass (ior, transmittance, a medium inside); only its
    // interface is a microfacet one (materials/rough_dielectric.h).
    const bool glass = m.type == MaterialType::Dielectric || rough;
    if (glass || milk) {  // glass defaults: no diffuse or ambient term of its own
        m.ka = Color(0.0);
        m.kd = Color(0.0);
    }
    m.ka = r.color("ka", m.ka, 1.0);
    m.kd = r.color("kd", m.kd, 1.0);
    m.ks = r.number("ks", m.ks, 0.0, 1.0, "a scalar specular reflectance");
    m.exponent = r.number("n", m.exponent, 0.0, 1e6, "a Phong exponent");
    m.kr = r.color("kr", m.kr, 1.0);
    m.emission = r.color("emission", m.emission);
    if (glass || r.has("ior")) {
        m.ior = r.number("ior", m.ior, 1.0, 100.0, "an index of refraction");
        m.transmittance = r.color("transmittance", m.transmittance, 1.0);
        m.shadowTransmission = r.boolean("shadow_transmission", m.shadowTransmission);
        if (!glass) r.failAt("ior", "\"ior\" needs \"type\": \"glass\" or \"rough_glass\"");
    }
    if (rough || r.has("roughness")) {
        if (!rough) r.failAt("roughness", "\"roughness\" needs \"type\": \"rough_glass\"");
        m.roughness =
            r.number("roughness", m.roughness, 0.0, 1.0, "a roughness (GGX alpha = roughness^2)");
    }
    if (milk || r.has("reflectance")) {
        if (!milk)
            r.failAt("reflectance", "\"reflectance\" needs \"type\": \"diffuse_transmission\"");
        m.transmittance = r.color("transmittance", Color(0.8), 1.0);
        m.reflectance = r.color("reflectance", m.reflectance, 1.0);
        for (int c = 0; c < 3; ++c)
            if (m.transmittance[c] + m.reflectance[c] > 1.0)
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

Transform readTransform(ObjectReader r) {
    Transform t;
    t.translate = r.vec3("translate", t.translate, "a translation in metres");
    const Vec3 rotate = r.vec3("rotate", Vec3(0.0), "Euler angles in degrees");
    const Mat4 rx = glm::rotate(Mat4(1.0), radians(rotate.x), Vec3(1, 0, 0));
    const Mat4 ry = glm::rotate(Mat4(1.0), radians(rotate.y), Vec3(0, 1, 0));
    const Mat4 rz = glm::rotate(Mat4(1.0), radians(rotate.z), Vec3(0, 0, 1));
    t.rotation = Mat3(rz * ry * rx);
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

Mesh readMeshData(ObjectReader& r) {
    Mesh mesh;
    if (r.has("generate")) {
        ObjectReader g(r.context(), r.raw("generate"), r.pathOf("generate"));
        const std::string shape = g.choice<std::string>("shape", "sphere", {{"sphere", "sphere"}});
        const int rings = g.integer("rings", 32, 2, 1 << 15, "a ring count");
        const int segments = g.integer("segments", 64, 3, 1 << 16, "a segment count");
        g.finish();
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
            break;
        }
    }
    r.finish();
    return o;
}

Light readLight(ObjectReader r) {
    Light l;
    if (!r.has("type")) r.fail("a light needs a \"type\" (ambient, point, spot or distant)");
    l.type = r.choice<LightType>("type", LightType::Point,
                                 {{"ambient", LightType::Ambient},
                                  {"point", LightType::Point},
                                  {"spot", LightType::Spot},
                                  {"distant", LightType::Distant}});
    l.name = r.string("name", "");
    const Color tint = r.color("color", Color(1.0));
    const char* powerKey = l.type == LightType::Distant ? "irradiance" : "intensity";
    l.intensity = tint * r.color(powerKey, Color(1.0));
    if (l.type == LightType::Point || l.type == LightType::Spot) {
        l.position = r.vec3("position", l.position, "a position in metres");
        l.attenuation = r.choice<Attenuation>("attenuation", l.attenuation,
                                              {{"inverse_square", Attenuation::InverseSquare},
                                               {"lecture", Attenuation::Lecture},
                                               {"none", Attenuation::None}});
        l.lectureK = r.number("k", l.lectureK, 0.0, kHuge, "a length K in metres");
    }
    if (l.type == LightType::Spot || l.type == LightType::Distant) {
        const Vec3 d = r.vec3("direction", l.direction, "a direction");
        if (glm::length(d) == 0.0) r.failAt("direction", "the direction must not be zero");
        l.direction = glm::normalize(d);
    }
    if (l.type == LightType::Spot) {
        l.cutoff =
            radians(r.number("cutoff", degrees(l.cutoff), 0.0, 90.0, "a number of degrees", true));
        l.falloff = r.choice<SpotFalloff>(
            "falloff", l.falloff, {{"lecture", SpotFalloff::Lecture}, {"gltf", SpotFalloff::Gltf}});
        l.falloffExponent =
            r.number("exponent", l.falloffExponent, 0.0, 1e6, "a falloff exponent p");
        l.innerCone = radians(r.number("inner_cone", 0.0, 0.0, 90.0, "a number of degrees"));
        if (l.innerCone >= l.cutoff && l.falloff == SpotFalloff::Gltf)
            r.failAt("inner_cone", "the inner cone must be narrower than the cutoff");
    }
    r.finish();
    return l;
}

Scene readScene(const json& root, const ParseContext& context) {
    ObjectReader r(context, root, "");
    Scene scene;
    scene.source = context.source;
    if (r.has("camera")) readCamera(ObjectReader(context, r.raw("camera"), "camera"), scene.camera);
    scene.model = r.choice<ReflectionModel>(
        "reflection_model", scene.model,
        {{"lecture", ReflectionModel::Lecture}, {"physical", ReflectionModel::Physical}});
    scene.background = r.color("background", scene.background);
    scene.outsideIor =
        r.number("outside_ior", scene.outsideIor, 1.0, 100.0, "an index of refraction");
    scene.limits.maxDepth =
        r.integer("max_depth", scene.limits.maxDepth, 0, 1000, "a recursion depth");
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
            scene.materials.push_back(readMaterial(
                ObjectReader(context, value, "materials." + name), name, shadowTransmission));
        }
    }
    if (!materialIndex.count("default")) {
        materialIndex["default"] = static_cast<int>(scene.materials.size());
        Material m;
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
    readArray("objects", [&](ObjectReader o) {
        scene.objects.push_back(readObject(std::move(o), materialIndex));
    });
    readArray("lights", [&](ObjectReader l) { scene.lights.push_back(readLight(std::move(l))); });
    r.finish();
    return scene;
}

}  // namespace

Scene parseScene(std::string_view text, const std::string& sourceName) {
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
    return readScene(root, context);
}

Scene loadScene(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw UserError(SourceLocation{path, "", 0, 0}, "cannot open the scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw UserError(SourceLocation{path, "", 0, 0}, "cannot read the scene file");
    return parseScene(text.str(), path);
}

}  // namespace snell
