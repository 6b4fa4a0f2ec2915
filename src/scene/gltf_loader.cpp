#include "snell/scene/gltf_loader.h"

// Debian ships tinygltf as a shared library (libtinygltf.so), so the implementation is
// not compiled here: no TINYGLTF_IMPLEMENTATION, just the declarations.
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <optional>
#include <set>

#include "gltf_accessors.h"
#include "gltf_materials.h"
#include "gltf_resources.h"
#include "json_locations.h"
#include "snell/core/error.h"
#include "snell/core/file_names.h"
#include "snell/scene/mesh_tangents.h"
#include "snell/scene/scene_textures.h"

namespace snell {

namespace {

// The default camera (no camera in the file) looks along -z, pitched down.
constexpr double kDefaultCameraPitchDegrees = 25.0;
// The image height of a glTF camera (the width follows its aspect ratio).
constexpr int kGltfImageHeight = 480;

// Numbers in warnings: shortest round-trip-ish form (0.5, not 0.500000).
std::string num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return buffer;
}

std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
    return s;
}

// tinygltf quotes whole URIs in its messages: a data URI can be megabytes long.
std::string clipped(std::string s) {
    constexpr std::size_t kMaxMessage = 400;
    if (s.size() > kMaxMessage)
        s = s.substr(0, kMaxMessage) + "... (" + std::to_string(s.size()) + " characters)";
    return s;
}

// Everything one import shares.
struct Importer {
    explicit Importer(std::string file) : path(std::move(file)), accessors(model, path) {}

    std::string path;
    tinygltf::Model model;
    gltf::AccessorReader accessors;  // every read of buffer data goes through it
    GltfImport out;
    std::map<int, int> materialIndex;  // glTF material (-1: the default) -> Scene index
    gltf::ImageBytes images;           // encoded images tinygltf read (gltf_materials.h)
    std::optional<gltf::MaterialReader> materials;

    [[noreturn]] void fail(const std::string& where, const std::string& message) const {
        throw UserError(SourceLocation{path, where, 0, 0}, message);
    }
    void warn(const std::string& message) { out.warnings.push_back(message); }

    // Materials and textures are read by gltf::MaterialReader (gltf_materials.cpp).

    static Color factor3(const std::vector<double>& v, Color fallback) {
        return v.size() >= 3 ? Color(v[0], v[1], v[2]) : fallback;
    }

    int sceneMaterial(int gltfIndex) {
        if (gltfIndex >= static_cast<int>(model.materials.size()) || gltfIndex < -1)
            fail("materials", "material " + std::to_string(gltfIndex) + " does not exist");
        if (auto it = materialIndex.find(gltfIndex); it != materialIndex.end()) return it->second;
        const int index = static_cast<int>(out.scene.materials.size());
        out.scene.materials.push_back(materials->convert(gltfIndex));
        materialIndex[gltfIndex] = index;
        return index;
    }

    // ---- nodes -----------------------------------------------------------------------

    Mat4 localTransform(const tinygltf::Node& node, const std::string& where) const {
        if (node.matrix.size() == 16) {
            Mat4 m(1.0);
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    m[c][r] = node.matrix[static_cast<std::size_t>(4 * c + r)];
            return m;
        }
        if (!node.matrix.empty()) fail(where + ".matrix", "expected 16 numbers");
        Mat4 m(1.0);
        if (node.translation.size() == 3)
            m = glm::translate(m,
                               Vec3(node.translation[0], node.translation[1], node.translation[2]));
        if (node.rotation.size() == 4) {
            // glTF stores [x, y, z, w]; glm's constructor takes (w, x, y, z).
            glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
            const double len = glm::length(q);
            if (!(len > 0.0)) fail(where + ".rotation", "the quaternion has zero length");
            m = m * glm::mat4_cast(q / len);
        }
        if (node.scale.size() == 3)
            m = glm::scale(m, Vec3(node.scale[0], node.scale[1], node.scale[2]));
        return m;
    }

    void addPrimitive(const tinygltf::Mesh& mesh, int meshIndex, int primIndex, const Mat4& world,
                      const std::string& nodeName) {
        const tinygltf::Primitive& p = mesh.primitives[static_cast<std::size_t>(primIndex)];
        const std::string meshLabel =
            (mesh.name.empty() ? "meshes[" + std::to_string(meshIndex) + "]" : mesh.name);
        const std::string where = "meshes[" + std::to_string(meshIndex) + "].primitives[" +
                                  std::to_string(primIndex) + "]";
        if (p.mode != TINYGLTF_MODE_TRIANGLES) {
            static const char* names[] = {"POINTS",      "LINES",     "LINE_LOOP",
                                          "LINE_STRIP",  "TRIANGLES", "TRIANGLE_STRIP",
                                          "TRIANGLE_FAN"};
            const std::string mode =
                p.mode >= 0 && p.mode <= 6 ? names[p.mode] : std::to_string(p.mode);
            warn("mesh \"" + meshLabel + "\" primitive " + std::to_string(primIndex) + ": mode " +
                 mode + " not supported (only TRIANGLES), skipped");
            return;
        }
        const auto pos = p.attributes.find("POSITION");
        if (pos == p.attributes.end()) {
            warn("mesh \"" + meshLabel + "\" primitive " + std::to_string(primIndex) +
                 ": no POSITION attribute, skipped");
            return;
        }
        if (!p.targets.empty())
            warn("mesh \"" + meshLabel + "\" primitive " + std::to_string(primIndex) +
                 ": morph targets not supported, using the base shape");

        Object object;
        object.name = nodeName.empty() ? meshLabel : nodeName;
        if (mesh.primitives.size() > 1) object.name += "#" + std::to_string(primIndex);
        object.shape = ShapeType::Mesh;
        Mesh& m = object.mesh;

        const Mat3 linear(world);
        const Mat3 normalMatrix = glm::transpose(glm::inverse(linear));
        // Every accessor of the primitive is checked before any is read.
        const std::size_t vertexCount = accessors.checkPrimitive(p, where);
        const std::vector<double> positions =
            accessors.readFloats(pos->second, {"POSITION", where});
        m.positions.reserve(vertexCount);
        for (std::size_t i = 0; i < vertexCount; ++i)
            m.positions.push_back(Vec3(
                world * Vec4(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2], 1.0)));
        if (auto it = p.attributes.find("NORMAL"); it != p.attributes.end()) {
            const std::vector<double> normals = accessors.readFloats(it->second, {"NORMAL", where});
            m.normals.reserve(vertexCount);
            for (std::size_t i = 0; i < vertexCount; ++i) {
                Vec3 n =
                    normalMatrix * Vec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
                const double len = glm::length(n);
                m.normals.push_back(len > 0.0 ? n / len : Vec3(0.0, 1.0, 0.0));
            }
        }
        // The uv sets the material's textures read, only those (snell's set k is the k-th:
        // MaterialReader::texCoordSets); glTF's (s, t) has t down the image, snell's v points
        // up (textures/texture.h): v = 1 - t.
        const std::vector<int> uvSets = materials->texCoordSets(p.material);
        for (std::size_t k = 0; k < uvSets.size(); ++k) {
            const std::string texcoord = "TEXCOORD_" + std::to_string(uvSets[k]);
            const auto it = p.attributes.find(texcoord);
            if (it == p.attributes.end()) {
                if (uvSets[k] > 0)
                    warn("mesh \"" + meshLabel + "\" primitive " + std::to_string(primIndex) +
                         ": its material's textures read " + texcoord +
                         ", which the primitive does not have; " +
                         (k == 0 ? "the textures cannot be placed"
                                 : "those textures are placed by the first set"));
                if (k == 0) continue;
                break;  // a missing further set: its textures read set 0 (textureLookupPoint)
            }
            const std::vector<double> uvs = accessors.readFloats(it->second, {texcoord, where});
            std::vector<Vec2>& set = k == 0 ? m.uvs : m.extraUvs.emplace_back();
            set.reserve(vertexCount);
            for (std::size_t i = 0; i < vertexCount; ++i)
                set.push_back(Vec2(uvs[2 * i], 1.0 - uvs[2 * i + 1]));
        }
        // COLOR_0's alpha is coverage under alphaMode BLEND and MASK only (glTF 2.0, "Alpha
        // Coverage"); OPAQUE ignores it, and so does MASK with a cutoff of 0.
        bool alphaCoverage = false;
        if (p.material >= 0 && p.material < static_cast<int>(model.materials.size())) {
            const tinygltf::Material& g = model.materials[static_cast<std::size_t>(p.material)];
            alphaCoverage =
                g.alphaMode == "BLEND" || (g.alphaMode == "MASK" && g.alphaCutoff > 0.0);
        }
        if (auto it = p.attributes.find("COLOR_0"); it != p.attributes.end())
            readVertexColors(it->second, vertexCount, where, m, alphaCoverage);
        // TANGENT: xyz a direction (transformed as one), w the handedness, which a mirroring
        // transform flips (the bitangent w cross(n, t) must follow the transform too).
        if (auto it = p.attributes.find("TANGENT"); it != p.attributes.end()) {
            const std::vector<double> values = accessors.readFloats(it->second, {"TANGENT", where});
            const double handedness = glm::determinant(linear) < 0.0 ? -1.0 : 1.0;
            m.tangents.reserve(vertexCount);
            for (std::size_t i = 0; i < vertexCount; ++i) {
                const Vec3 t = linear * Vec3(values[4 * i], values[4 * i + 1], values[4 * i + 2]);
                const double length = glm::length(t);
                m.tangents.push_back(Vec4(length > 0.0 ? t / length : Vec3(1.0, 0.0, 0.0),
                                          values[4 * i + 3] < 0.0 ? -handedness : handedness));
            }
        }
        std::vector<std::uint32_t> indices;
        if (p.indices >= 0) {
            indices = accessors.readIndices(p.indices, {"indices", where}, vertexCount);
        } else {
            for (std::size_t i = 0; i < vertexCount; ++i)
                indices.push_back(static_cast<std::uint32_t>(i));
        }
        if (indices.size() % 3 != 0)
            warn("mesh \"" + meshLabel + "\" primitive " + std::to_string(primIndex) + ": " +
                 std::to_string(indices.size()) + " indices, not a multiple of 3; the last " +
                 std::to_string(indices.size() % 3) + " ignored");
        // A mirroring transform (negative determinant) flips the winding; swap two corners
        // so triangles stay counter-clockwise seen from outside.
        const bool mirrored = glm::determinant(linear) < 0.0;
        for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
            glm::uvec3 tri(indices[t], indices[t + 1], indices[t + 2]);
            if (mirrored) std::swap(tri.y, tri.z);
            m.triangles.push_back(tri);
        }
        if (m.triangles.empty()) {
            warn("mesh \"" + meshLabel + "\" primitive " + std::to_string(primIndex) +
                 ": no triangles, skipped");
            return;
        }
        object.material = sceneMaterial(p.material);
        if (!m.alphas.empty())
            out.scene.materials[static_cast<std::size_t>(object.material)].opacityFromVertexAlpha =
                true;
        out.scene.objects.push_back(std::move(object));
    }

    // Normal maps need a tangent frame: a mesh without TANGENT gets tangents made from its uvs
    // (scene/mesh_tangents.h, MikkTSpace's rule without its seam splitting: docs/relief.md).
    void prepareNormalMaps() {
        for (Object& o : out.scene.objects) {
            const Material& material = out.scene.materials[static_cast<std::size_t>(o.material)];
            if (material.relief.method != ReliefMethod::NormalMap || o.shape != ShapeType::Mesh ||
                !o.mesh.tangents.empty())
                continue;
            if (o.mesh.uvs.empty()) {
                warn("object \"" + o.name + "\": material \"" + material.name +
                     "\" has a normal map but the mesh has no uvs: the map cannot be placed");
                continue;
            }
            o.mesh.tangents =
                generateTangents(o.mesh.positions, o.mesh.normals, o.mesh.uvs, o.mesh.triangles);
        }
    }

    // COLOR_0, VEC3 or VEC4, float or normalised unsigned byte/short: linear RGB multiplying
    // the base colour (glTF 2.0, "Meshes") into mesh.colors; a VEC4's alpha into mesh.alphas
    // when `alphaCoverage` (the material's alphaMode reads it) and some vertex is below 1.
    void readVertexColors(int accessor, std::size_t vertexCount, const std::string& where,
                          Mesh& mesh, bool alphaCoverage) const {
        const std::vector<double> values = accessors.readFloats(accessor, {"COLOR_0", where});
        const std::size_t components = values.size() / vertexCount;
        mesh.colors.reserve(vertexCount);
        for (std::size_t i = 0; i < vertexCount; ++i)
            mesh.colors.push_back(
                glm::clamp(Color(values[components * i], values[components * i + 1],
                                 values[components * i + 2]),
                           0.0, 1.0));
        if (components != 4 || !alphaCoverage) return;
        std::vector<double> alphas(vertexCount);
        bool translucent = false;
        for (std::size_t i = 0; i < vertexCount; ++i) {
            alphas[i] = std::clamp(values[4 * i + 3], 0.0, 1.0);
            translucent = translucent || alphas[i] < 1.0;
        }
        if (translucent) mesh.alphas = std::move(alphas);
    }

    // Every camera instance becomes an entry of Scene::cameras, in node-walk order; the
    // first is rendered unless --camera chooses another (docs/gltf.md, "Cameras").
    void addCamera(const tinygltf::Node& node, const Mat4& world) {
        const tinygltf::Camera& c = model.cameras[static_cast<std::size_t>(node.camera)];
        const std::string where = "cameras[" + std::to_string(node.camera) + "]";
        Camera cam;
        cam.name = !c.name.empty() ? c.name : node.name;
        const std::string label = cam.name.empty() ? where : cam.name;
        const Mat3 linear(world);
        cam.position = Vec3(world * Vec4(0.0, 0.0, 0.0, 1.0));
        const Vec3 forward = glm::normalize(linear * Vec3(0.0, 0.0, -1.0));
        cam.target = cam.position + forward;
        cam.up = glm::normalize(linear * Vec3(0.0, 1.0, 0.0));
        cam.height = kGltfImageHeight;
        // glTF 2.0 spec, "Cameras": yfov is the vertical field of view; xmag and ymag are
        // half the width and height of the orthographic view. The image takes the camera's
        // aspect ratio (aspectRatio, or xmag / ymag), so nothing is cropped or stretched.
        double aspect = 0.0;
        if (c.type == "perspective") {
            if (!(c.perspective.yfov > 0.0 && c.perspective.yfov < kPi))
                fail(where + ".perspective.yfov",
                     "expected radians in (0, pi), got " + num(c.perspective.yfov));
            cam.verticalFov = c.perspective.yfov;
            aspect = c.perspective.aspectRatio;
        } else if (c.type == "orthographic") {
            const double xmag = c.orthographic.xmag, ymag = c.orthographic.ymag;
            for (const auto& [key, value] : {std::pair{"xmag", xmag}, std::pair{"ymag", ymag}})
                if (!(std::isfinite(value) && value != 0.0))
                    fail(where + ".orthographic." + key,
                         "expected a non-zero magnification, got " + num(value));
            if (xmag < 0.0 || ymag < 0.0)
                warn("camera \"" + label + "\": negative xmag/ymag (" + num(xmag) + ", " +
                     num(ymag) + ") taken as their magnitudes, the image is not mirrored");
            cam.projection = Projection::Orthographic;
            cam.orthoHeight = 2.0 * std::abs(ymag);
            aspect = std::abs(xmag) / std::abs(ymag);
        } else {
            warn("camera \"" + label + "\": unknown type \"" + c.type + "\", skipped");
            return;
        }
        if (aspect > 0.0)
            cam.width =
                std::clamp(static_cast<int>(std::lround(kGltfImageHeight * aspect)), 1, 16384);
        else
            cam.width = kGltfImageHeight * 4 / 3;
        out.scene.cameras.push_back(cam);
    }

    void addLight(const tinygltf::Node& node, const Mat4& world) {
        const auto ext = node.extensions.find("KHR_lights_punctual");
        if (ext == node.extensions.end() || !ext->second.IsObject() || !ext->second.Has("light"))
            return;
        const tinygltf::Value& v = ext->second.Get("light");
        const int index = v.IsNumber() ? static_cast<int>(v.GetNumberAsDouble()) : -1;
        if (index < 0 || index >= static_cast<int>(model.lights.size()))
            fail("nodes", "KHR_lights_punctual light " + std::to_string(index) + " does not exist");
        const tinygltf::Light& g = model.lights[static_cast<std::size_t>(index)];
        Light l;
        l.name = g.name.empty() ? "lights[" + std::to_string(index) + "]" : g.name;
        const Color color = glm::max(factor3(g.color, Color(1.0)), 0.0);
        const Color power = color * std::max(g.intensity, 0.0);
        const Mat3 linear(world);
        const Vec3 position = Vec3(world * Vec4(0.0, 0.0, 0.0, 1.0));
        const Vec3 axis = linear * Vec3(0.0, 0.0, -1.0);
        const Vec3 direction =
            glm::length(axis) > 0.0 ? glm::normalize(axis) : Vec3(0.0, 0.0, -1.0);
        // KHR_lights_punctual: point and spot intensity in candela (lm/sr), directional in lux
        // (lm/m^2), kept as they are: 1 lm is one unit of snell's W, as the Khronos sample
        // viewer renders them (docs/gltf.md, "Units"); inverse-square falloff.
        double range = 0.0;
        if (g.range > 0.0) {
            if (g.type == "directional")
                warn("light \"" + l.name + "\": range " + num(g.range) +
                     " m ignored, a directional light has no range");
            else
                range = g.range;
        } else if (g.range < 0.0) {
            warn("light \"" + l.name + "\": range " + num(g.range) +
                 " m is not positive, using an unlimited range");
        }
        if (g.type == "point") {
            PointLight p;
            p.radiantIntensity = power;
            p.position = position;
            p.attenuation = Attenuation::InverseSquare;
            l.kind = p;
        } else if (g.type == "spot") {
            SpotLight spot;
            spot.radiantIntensity = power;
            spot.position = position;
            spot.attenuation = Attenuation::InverseSquare;
            spot.direction = direction;
            spot.falloff = SpotFalloff::Gltf;
            double outer = g.spot.outerConeAngle;
            double inner = g.spot.innerConeAngle;
            if (!(outer > 0.0 && outer <= kPi / 2)) {
                warn("light \"" + l.name + "\": outerConeAngle " + num(outer) +
                     " outside (0, pi/2], clamped");
                outer = std::clamp(outer, 1e-3, kPi / 2);
            }
            if (!(inner >= 0.0 && inner < outer)) {
                warn("light \"" + l.name + "\": innerConeAngle " + num(inner) +
                     " not in [0, outerConeAngle), using 0");
                inner = 0.0;
            }
            spot.cutoff = outer;
            spot.innerCone = inner;
            l.kind = spot;
        } else if (g.type == "directional") {
            DistantLight d;
            d.irradiance = power;
            d.direction = direction;
            l.kind = d;
        } else {
            warn("light \"" + l.name + "\": unknown type \"" + g.type + "\", skipped");
            return;
        }
        // "range" (point and spot only): the extension's recommended window (lights/light.h).
        if (auto* positional = std::get_if<PointLight>(&l.kind)) positional->range = range;
        if (auto* spot = std::get_if<SpotLight>(&l.kind)) spot->range = range;
        out.scene.lights.push_back(l);
    }

    void visit(int nodeIndex, const Mat4& parent, std::set<int>& onPath) {
        if (nodeIndex < 0 || nodeIndex >= static_cast<int>(model.nodes.size()))
            fail("nodes", "node " + std::to_string(nodeIndex) + " does not exist");
        if (!onPath.insert(nodeIndex).second)
            fail("nodes[" + std::to_string(nodeIndex) + "]", "the node hierarchy has a cycle");
        const std::string where = "nodes[" + std::to_string(nodeIndex) + "]";
        const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(nodeIndex)];
        const Mat4 world = parent * localTransform(node, where);
        if (node.mesh >= 0) {
            if (node.mesh >= static_cast<int>(model.meshes.size()))
                fail(where + ".mesh", "mesh " + std::to_string(node.mesh) + " does not exist");
            if (node.skin >= 0)
                warn("node \"" + node.name + "\": skin not supported, using the bind pose");
            const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
            for (int i = 0; i < static_cast<int>(mesh.primitives.size()); ++i)
                addPrimitive(mesh, node.mesh, i, world, node.name);
        }
        if (node.camera >= 0) {
            if (node.camera >= static_cast<int>(model.cameras.size()))
                fail(where + ".camera",
                     "camera " + std::to_string(node.camera) + " does not exist");
            addCamera(node, world);
        }
        addLight(node, world);
        for (int child : node.children) visit(child, world, onPath);
        onPath.erase(nodeIndex);
    }

    // A camera looking along -z at the bounds of everything, with the default fov (a file
    // without cameras).
    void frameScene() {
        Bounds b;
        for (const Object& o : out.scene.objects) b.grow(objectBounds(o));
        Camera& cam = out.scene.camera;
        cam.width = 640;
        cam.height = 480;
        if (b.empty()) {
            cam.position = Vec3(0.0, 0.0, 5.0);
            cam.target = Vec3(0.0);
            cam.up = Vec3(0.0, 1.0, 0.0);
            return;
        }
        const Vec3 center = 0.5 * (b.lo + b.hi);
        const double radius = std::max(0.5 * glm::length(b.hi - b.lo), 1e-6);
        const double aspect = static_cast<double>(cam.width) / cam.height;
        const double halfFov =
            0.5 *
            std::min(cam.verticalFov, 2.0 * std::atan(std::tan(0.5 * cam.verticalFov) * aspect));
        const double distance = 1.1 * radius / std::sin(halfFov);
        // Along -z, pitched down so a ground plane (common in glTF scenes) is not seen edge-on.
        const double pitch = radians(kDefaultCameraPitchDegrees);
        cam.position = center + distance * Vec3(0.0, std::sin(pitch), std::cos(pitch));
        cam.target = center;
        cam.up = Vec3(0.0, 1.0, 0.0);
    }

    void addDefaultLights() {
        const Camera& cam = out.scene.camera;
        const Vec3 forward = glm::normalize(cam.target - cam.position);
        const Vec3 right = glm::normalize(glm::cross(forward, cam.up));
        const Vec3 up = glm::cross(right, forward);
        DistantLight sun;
        // From above, a little left of and behind the camera.
        sun.direction = glm::normalize(forward - 0.8 * up + 0.4 * right);
        sun.irradiance = Color(kPi);  // E = pi W/m^2: a white Lambertian face-on reads kd
        out.scene.lights.push_back(Light{"default distant", sun});
        out.scene.lights.push_back(Light{"default ambient", AmbientLight{Color(1.0)}});
        warn(
            "no KHR_lights_punctual lights in the scene: added a distant light (irradiance pi "
            "W/m^2 from above the camera) and an ambient light (Ia = 1)");
    }

    void run(std::string_view bytes, bool binary, const GltfImportOptions& options) {
        const std::string_view json = binary ? gltf::glbJsonChunk(bytes, path) : bytes;
        checkJsonNesting(json, path);  // tinygltf reads extras recursively
        // URIs, data URIs and declared sizes are checked before tinygltf reads anything,
        // and tinygltf opens files only through the guard.
        gltf::ResourceGuard resources(path, json, options.allowExternalUris, bytes.size());
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(gltf::captureImage, &images);
        loader.SetFsCallbacks(resources.callbacks());
        std::string err, gltfWarn;
        const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
        // Sizes below 4 GiB (checked) fit tinygltf's unsigned int.
        const bool ok =
            binary ? loader.LoadBinaryFromMemory(&model, &err, &gltfWarn, data,
                                                 static_cast<unsigned int>(bytes.size()), "")
                   : loader.LoadASCIIFromString(&model, &err, &gltfWarn, json.data(),
                                                static_cast<unsigned int>(json.size()), "");
        resources.throwIfRefused();
        if (!ok) {
            const std::string what = clipped(trimmed(err.empty() ? gltfWarn : err));
            throw UserError(SourceLocation{path, "", 0, 0},
                            "invalid glTF: " + (what.empty() ? "tinygltf gave no reason" : what));
        }
        if (!gltfWarn.empty()) warn("tinygltf: " + clipped(trimmed(gltfWarn)));
        accessors.checkBufferViews();
        materials.emplace(model, path, images, out.scene.textures, out.warnings);
        static const std::set<std::string> supported = {"KHR_lights_punctual",
                                                        "KHR_materials_ior",
                                                        "KHR_materials_transmission",
                                                        "KHR_materials_volume",
                                                        "KHR_materials_emissive_strength",
                                                        "KHR_texture_transform"};
        for (const std::string& e : model.extensionsRequired)
            if (!supported.count(e)) {
                std::string names;
                for (const std::string& n : supported) names += (names.empty() ? "" : ", ") + n;
                fail("extensionsRequired",
                     "required extension " + e + " is not supported (supported: " + names + ")");
            }
        for (const std::string& e : model.extensionsUsed)
            if (!supported.count(e))
                warn("extension " + e + " is used by the file but not supported, ignored");
        if (model.scenes.empty()) fail("scenes", "the file has no scene to render");
        int sceneIndex = model.defaultScene;
        if (sceneIndex < 0) sceneIndex = 0;
        if (sceneIndex >= static_cast<int>(model.scenes.size()))
            fail("scene", "scene " + std::to_string(sceneIndex) + " does not exist");
        if (!model.animations.empty())
            warn(std::to_string(model.animations.size()) +
                 " animation(s) not supported, rendering the static pose");

        Scene& scene = out.scene;
        scene.source = path;
        scene.model = ReflectionModel::Physical;  // glTF is PBR: radiometric units
        std::set<int> onPath;
        for (int root : model.scenes[static_cast<std::size_t>(sceneIndex)].nodes)
            visit(root, options.worldFromFile, onPath);
        if (scene.materials.empty()) sceneMaterial(-1);  // a scene always has a material
        prepareNormalMaps();
        if (!scene.cameras.empty()) scene.camera = scene.cameras.front();
        if (!options.standalone) return;  // the enclosing scene has its own camera and lights
        if (scene.cameras.empty()) {
            frameScene();
            scene.camera.name = "default";
            scene.cameras = {scene.camera};
        }
        if (scene.lights.empty()) addDefaultLights();
        decodeTextures(scene);  // only those a used material references
    }
};

}  // namespace

bool isGltfPath(const std::string& path) {
    const std::string ext = lowercaseExtension(path);
    return ext == ".gltf" || ext == ".glb";
}

GltfImport importGltfScene(const std::string& path, const GltfImportOptions& options) {
    const std::string bytes = gltf::readGltfFile(path);
    return importGltfFromMemory(bytes, path, lowercaseExtension(path) == ".glb", options);
}

GltfImport importGltfFromMemory(std::string_view bytes, const std::string& name, bool binary,
                                const GltfImportOptions& options) {
    if (bytes.size() >= kMaxGltfBytes)
        throw UserError(SourceLocation{name, "", 0, 0},
                        "the glTF data is " + std::to_string(bytes.size()) +
                            " bytes, more than snell's limit of " + gltf::limitText());
    Importer importer(name);
    importer.run(bytes, binary, options);
    return std::move(importer.out);
}

Scene loadGltfScene(const std::string& path) {
    return importGltfScene(path).scene;
}

}  // namespace snell
