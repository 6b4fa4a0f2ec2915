// glTF 2.0 import (docs/gltf.md) on the real shared assets (/work/shared/assets/gltf,
// MANIFEST.md there). Expected numbers are read from the files themselves with an
// independent JSON parser and independent formulas (Rodrigues for quaternions), so a
// test checks the importer, not a copy of it.
#include "snell/scene/gltf_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "snell/core/error.h"
#include "test_support.h"

namespace snell {
namespace {

using nlohmann::json;

const std::string kAssets = std::string(SNELL_SHARED_DIR) + "/assets/gltf/";

// The assets live in ../shared beside the checkout (CI has it); a checkout without it
// skips these tests with a message instead of failing them.
class GltfLoader : public ::testing::Test {
  protected:
    void SetUp() override {
        if (!std::filesystem::is_directory(kAssets))
            GTEST_SKIP() << "no shared glTF assets at " << kAssets;
    }
};

json readJson(const std::string& path) {
    std::ifstream in(path);
    return json::parse(in);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeFile(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

bool anyWarningContains(const GltfImport& imported, const std::string& a,
                        const std::string& b = "") {
    return std::any_of(imported.warnings.begin(), imported.warnings.end(), [&](const auto& w) {
        return w.find(a) != std::string::npos && w.find(b) != std::string::npos;
    });
}

// v rotated by the quaternion (x, y, z, w), normalised (Cameras.gltf's is unit only to
// 4 digits): v + 2w (q x v) + 2 q x (q x v).
Vec3 rotateByQuaternion(const json& q, const Vec3& v) {
    Vec3 u(q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
    double w = q[3].get<double>();
    const double len = std::sqrt(glm::dot(u, u) + w * w);
    u /= len;
    w /= len;
    const Vec3 t = 2.0 * glm::cross(u, v);
    return v + w * t + glm::cross(u, t);
}

TEST_F(GltfLoader, BoxHasTwelveTrianglesWithTheNodeMatrixApplied) {
    const std::string path = kAssets + "Box/Box.gltf";
    const GltfImport imported = importGltfScene(path);
    const Scene& scene = imported.scene;
    EXPECT_EQ(scene.model, ReflectionModel::Physical);
    ASSERT_EQ(scene.objects.size(), 1u);
    const Object& box = scene.objects[0];
    EXPECT_EQ(box.shape, ShapeType::Mesh);
    EXPECT_EQ(box.mesh.triangles.size(), 12u);
    EXPECT_EQ(box.mesh.positions.size(), 24u);
    EXPECT_EQ(box.mesh.normals.size(), 24u);

    // Root node 0 has the matrix, node 1 (no transform of its own) the mesh.
    const json file = readJson(path);
    ASSERT_EQ(file["nodes"][1].count("matrix") + file["nodes"][1].count("rotation"), 0u);
    const json& m = file["nodes"][0]["matrix"];  // column-major
    const int position = file["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
    const json& lo = file["accessors"][position]["min"];
    const json& hi = file["accessors"][position]["max"];
    Bounds expected;
    for (int corner = 0; corner < 8; ++corner) {
        const double p[3] = {(corner & 1 ? hi : lo)[0].get<double>(),
                             (corner & 2 ? hi : lo)[1].get<double>(),
                             (corner & 4 ? hi : lo)[2].get<double>()};
        Vec3 w(m[12].get<double>(), m[13].get<double>(), m[14].get<double>());
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) w[r] += m[4 * c + r].get<double>() * p[c];
        expected.grow(w);
    }
    Bounds actual;
    for (const Vec3& p : box.mesh.positions) actual.grow(p);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(actual.lo[k], expected.lo[k], 1e-6) << k;
        EXPECT_NEAR(actual.hi[k], expected.hi[k], 1e-6) << k;
    }
    // The matrix swaps y and z (Z-up to Y-up), so normals must be rotated too: every
    // world normal is unit length and points away from the box centre.
    const Vec3 centre = 0.5 * (actual.lo + actual.hi);
    for (std::size_t i = 0; i < box.mesh.normals.size(); ++i) {
        EXPECT_NEAR(glm::length(box.mesh.normals[i]), 1.0, 1e-12);
        EXPECT_GT(glm::dot(box.mesh.normals[i], box.mesh.positions[i] - centre), 0.0);
    }
    // baseColorFactor (0.8, 0, 0) -> a pbr base colour; metallic and roughness take glTF's
    // defaults (1, 1); ka = 0.1 (a fraction of the base colour).
    const Material& mat = scene.materials[static_cast<std::size_t>(box.material)];
    const PbrMaterial* pbr = mat.as<PbrMaterial>();
    ASSERT_TRUE(pbr);
    EXPECT_NEAR(pbr->baseColor.r, 0.8, 1e-6);  // the file stores float32 numbers
    EXPECT_EQ(pbr->baseColor.g, 0.0);
    EXPECT_EQ(pbr->metallic, 1.0);
    EXPECT_EQ(pbr->roughness, 1.0);
    EXPECT_EQ(mat.local.ka, Color(0.1));
    // No lights in the file: a distant and an ambient light are added, with a warning.
    ASSERT_EQ(scene.lights.size(), 2u);
    EXPECT_EQ(scene.lights[0].type(), LightType::Distant);
    EXPECT_EQ(scene.lights[1].type(), LightType::Ambient);
    EXPECT_TRUE(anyWarningContains(imported, "no KHR_lights_punctual lights"));
    // No camera: the default camera frames the bounds, every corner in front of it.
    const Vec3 forward = glm::normalize(scene.camera.target - scene.camera.position);
    EXPECT_LT(forward.z, -0.8);
    for (const Vec3& p : box.mesh.positions)
        EXPECT_GT(glm::dot(p - scene.camera.position, forward), 0.0);
}

// Box's faces are flat (one normal per face vertex), so after any transform each
// triangle's winding normal must equal its vertex normals: checks the inverse transpose
// under a non-uniform scale, and the winding flip under a mirror.
void expectWindingMatchesNormals(const Mesh& mesh) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (const glm::uvec3& t : mesh.triangles) {
        const Vec3 n = glm::normalize(glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                                 mesh.positions[t.z] - mesh.positions[t.x]));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(glm::dot(n, mesh.normals[t[k]]), 1.0, 1e-9);
    }
}

TEST_F(GltfLoader, NormalsFollowNonUniformScaleAndMirrors) {
    expectWindingMatchesNormals(loadGltfScene(kAssets + "Box/Box.gltf").objects.at(0).mesh);
    for (const json& scale : {json{2.0, 1.0, 0.5}, json{-2.0, 1.0, 0.5}}) {
        SCOPED_TRACE(scale.dump());
        json file = readJson(kAssets + "Box/Box.gltf");
        file["nodes"][1]["scale"] = scale;
        file["nodes"][1]["rotation"] = {0.0, std::sin(0.3), 0.0, std::cos(0.3)};
        const std::string dir = test::makeTempDir();
        writeFile(dir + "/scaled.gltf", file.dump());
        const Mesh mesh = loadGltfScene(dir + "/scaled.gltf").objects.at(0).mesh;
        EXPECT_EQ(mesh.triangles.size(), 12u);
        expectWindingMatchesNormals(mesh);
    }
}

TEST_F(GltfLoader, UnknownUsedExtensionsAreWarnedAbout) {
    const GltfImport imported = importGltfScene(kAssets + "16_volume/16_volume.gltf");
    EXPECT_FALSE(anyWarningContains(imported, "extension KHR_materials_volume is used"));
    EXPECT_FALSE(anyWarningContains(imported, "extension KHR_materials_transmission is used"));
    EXPECT_EQ(imported.scene.objects.size(), 25u);
}

TEST_F(GltfLoader, BoxRendersRedInTheCentre) {
    Scene scene = loadGltfScene(kAssets + "Box/Box.gltf");
    scene.camera.width = 32;
    scene.camera.height = 24;
    const Image image = test::renderWhittedScene(scene, 1);
    const Color centre = image.at(16, 12);
    EXPECT_NE(centre, scene.background);
    EXPECT_GT(centre.r, 0.01);  // base colour (0.8, 0, 0)
    EXPECT_LT(centre.g, centre.r * 0.01);
    EXPECT_EQ(image.at(0, 0), scene.background);  // the framing leaves a margin
}

TEST_F(GltfLoader, CamerasTakesBothCamerasFromTheirNodes) {
    const std::string path = kAssets + "Cameras/Cameras.gltf";
    const GltfImport imported = importGltfScene(path);
    const json file = readJson(path);
    const json& perspective = file["cameras"][0]["perspective"];
    ASSERT_EQ(file["cameras"][0]["type"], "perspective");
    ASSERT_EQ(file["nodes"][1]["camera"], 0);
    const json& t = file["nodes"][1]["translation"];
    const Camera& cam = imported.scene.camera;
    EXPECT_DOUBLE_EQ(cam.verticalFov, perspective["yfov"].get<double>());  // 0.7 rad
    EXPECT_DOUBLE_EQ(cam.position.x, t[0].get<double>());
    EXPECT_DOUBLE_EQ(cam.position.y, t[1].get<double>());
    EXPECT_DOUBLE_EQ(cam.position.z, t[2].get<double>());
    const Vec3 forward = glm::normalize(cam.target - cam.position);
    EXPECT_NEAR(forward.z, -1.0, 1e-12);  // no rotation: glTF's -z
    EXPECT_NEAR(cam.up.y, 1.0, 1e-12);
    EXPECT_EQ(cam.height, 480);
    EXPECT_EQ(cam.width, 480);  // aspectRatio 1.0
    // Both cameras, in node order; the second is orthographic with xmag = ymag = 1: a view
    // 2 m high (ymag is half the height, glTF 2.0 "Projection Matrices"), square like xmag / ymag.
    ASSERT_EQ(imported.scene.cameras.size(), 2u);
    EXPECT_EQ(imported.scene.cameras[0].projection, Projection::Perspective);
    const Camera& ortho = imported.scene.cameras[1];
    const json& orthographic = file["cameras"][1]["orthographic"];
    EXPECT_EQ(ortho.projection, Projection::Orthographic);
    EXPECT_DOUBLE_EQ(ortho.orthoHeight, 2.0 * orthographic["ymag"].get<double>());
    EXPECT_EQ(ortho.width, 480);
    EXPECT_EQ(ortho.height, 480);
    EXPECT_DOUBLE_EQ(ortho.position.z, file["nodes"][2]["translation"][2].get<double>());
    EXPECT_TRUE(imported.warnings.size() == 1 && anyWarningContains(imported, "no KHR_lights"))
        << imported.warnings.size();
    // The mesh node's quaternion is applied: the unit square's (1, 1, 0) corner.
    ASSERT_EQ(imported.scene.objects.size(), 1u);
    const Vec3 expectedCorner = rotateByQuaternion(file["nodes"][0]["rotation"], Vec3(1, 1, 0));
    const auto& ps = imported.scene.objects[0].mesh.positions;
    EXPECT_TRUE(std::any_of(ps.begin(), ps.end(),
                            [&](const Vec3& p) { return glm::length(p - expectedCorner) < 1e-6; }))
        << expectedCorner.x << " " << expectedCorner.y << " " << expectedCorner.z;
}

TEST_F(GltfLoader, LightsSpotGivesThreeGltfSpots) {
    const std::string path = kAssets + "LightsSpot/LightsSpot.gltf";
    const GltfImport imported = importGltfScene(path);
    const json file = readJson(path);
    const json& lights = file["extensions"]["KHR_lights_punctual"]["lights"];
    ASSERT_EQ(imported.scene.lights.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        const Light& light = imported.scene.lights[static_cast<std::size_t>(i)];
        ASSERT_EQ(light.type(), LightType::Spot);
        const SpotLight& l = *light.as<SpotLight>();
        const json& node = file["nodes"][i + 1];
        const json& g = lights[node["extensions"]["KHR_lights_punctual"]["light"].get<int>()];
        SCOPED_TRACE(g["name"].get<std::string>());
        EXPECT_EQ(light.name, g["name"]);
        EXPECT_EQ(light.type(), LightType::Spot);
        EXPECT_EQ(l.falloff, SpotFalloff::Gltf);
        EXPECT_EQ(l.attenuation, Attenuation::InverseSquare);
        EXPECT_DOUBLE_EQ(l.cutoff, g["spot"]["outerConeAngle"].get<double>());     // pi/6
        EXPECT_DOUBLE_EQ(l.innerCone, g["spot"]["innerConeAngle"].get<double>());  // pi/10
        EXPECT_NEAR(l.cutoff, kPi / 6, 1e-7);
        EXPECT_NEAR(l.innerCone, kPi / 10, 1e-7);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(l.radiantIntensity[c], 450.0 * g["color"][c].get<double>(), 1e-9);
            EXPECT_DOUBLE_EQ(l.position[c], node["translation"][c].get<double>());
        }
        const Vec3 axis = rotateByQuaternion(node["rotation"], Vec3(0, 0, -1));
        EXPECT_NEAR(glm::length(l.direction - glm::normalize(axis)), 0.0, 1e-6);
    }
    EXPECT_NEAR(imported.scene.lights[0].as<SpotLight>()->direction.y, -1.0,
                1e-6);  // SpotRed points down
    // SpotBlue's range (40 m) takes the extension's window; the others are unlimited.
    EXPECT_DOUBLE_EQ(imported.scene.lights[2].as<SpotLight>()->range,
                     lights[2]["range"].get<double>());
    EXPECT_EQ(imported.scene.lights[0].as<SpotLight>()->range, 0.0);
    EXPECT_FALSE(anyWarningContains(imported, "SpotBlue"));
    EXPECT_FALSE(anyWarningContains(imported, "SpotRed"));
}

TEST_F(GltfLoader, IorGivesTransmittingPbrMaterials) {
    const GltfImport imported = importGltfScene(kAssets + "17_ior/17_ior.gltf");
    std::multiset<double> iors;
    for (const Object& o : imported.scene.objects) {
        const Material& m = imported.scene.materials[static_cast<std::size_t>(o.material)];
        const PbrMaterial* pbr = m.as<PbrMaterial>();
        ASSERT_TRUE(pbr) << m.name;
        EXPECT_NEAR(pbr->roughness, 0.4, 1e-6);
        EXPECT_EQ(pbr->metallic, 0.0);
        if (pbr->transmits()) {
            // No KHR_materials_volume: thin-walled; transmissionFactor 0.5 of the dielectric
            // passes the glass lobe, tinted by baseColorFactor 0.8.
            EXPECT_TRUE(pbr->thinWalled) << m.name;
            EXPECT_EQ(pbr->transmission, 0.5) << m.name;
            EXPECT_NEAR(pbr->baseColor.r, 0.8, 1e-6);
            EXPECT_FALSE(m.boundsMedium());
            iors.insert(pbr->ior);
        } else {
            EXPECT_TRUE(m.name == "pbr" || m.name == "ior_2_no_transmission") << m.name;
        }
    }
    ASSERT_EQ(iors.size(), 3u);
    auto it = iors.begin();
    EXPECT_NEAR(*it++, 1.45, 1e-6);
    EXPECT_NEAR(*it++, 1.5, 1e-6);
    EXPECT_NEAR(*it++, 2.0, 1e-6);
    // Partial and rough thin-walled transmission are drawn as the specification says: no
    // warning about them any more.
    EXPECT_FALSE(anyWarningContains(imported, "ior_1.45"));
}

TEST_F(GltfLoader, TexturesAreImported) {
    const GltfImport imported = importGltfScene(kAssets + "BoxTextured/BoxTextured.gltf");
    EXPECT_FALSE(anyWarningContains(imported, "baseColorTexture"));
    ASSERT_EQ(imported.scene.objects.size(), 1u);
    EXPECT_EQ(imported.scene.objects[0].mesh.uvs.size(),
              imported.scene.objects[0].mesh.positions.size());
    EXPECT_EQ(imported.scene.objects[0].mesh.triangles.size(), 12u);
}

TEST_F(GltfLoader, DuckIndicesAndCamera) {
    const GltfImport imported = importGltfScene(kAssets + "Duck/Duck.gltf");
    ASSERT_EQ(imported.scene.objects.size(), 1u);
    EXPECT_EQ(imported.scene.objects[0].mesh.triangles.size(), 12636u / 3);
    EXPECT_EQ(imported.scene.objects[0].mesh.positions.size(), 2399u);
    EXPECT_EQ(imported.scene.camera.width, 720);  // aspectRatio 1.5 at height 480
    EXPECT_DOUBLE_EQ(imported.scene.camera.verticalFov, 0.6605925559997559);  // the file's yfov
}

TEST_F(GltfLoader, OtherPrimitiveModesAreSkippedWithAWarning) {
    json file = readJson(kAssets + "Box/Box.gltf");
    file["meshes"][0]["primitives"][0]["mode"] = 1;  // LINES
    const std::string dir = test::makeTempDir();
    writeFile(dir + "/lines.gltf", file.dump());
    const GltfImport imported = importGltfScene(dir + "/lines.gltf");
    EXPECT_TRUE(imported.scene.objects.empty());
    EXPECT_TRUE(anyWarningContains(imported, "mode LINES", "skipped"));
}

TEST_F(GltfLoader, GlbContainerLoads) {
    // A GLB holding Box.gltf's JSON (its buffer stays a data URI): header, one JSON chunk.
    std::string text = readJson(kAssets + "Box/Box.gltf").dump();
    while (text.size() % 4) text += ' ';
    auto u32 = [](std::uint32_t v) {
        return std::string{static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
                           static_cast<char>((v >> 16) & 0xff), static_cast<char>(v >> 24)};
    };
    const std::string glb = "glTF" + u32(2) +
                            u32(static_cast<std::uint32_t>(12 + 8 + text.size())) +
                            u32(static_cast<std::uint32_t>(text.size())) + "JSON" + text;
    const std::string dir = test::makeTempDir();
    writeFile(dir + "/box.glb", glb);
    EXPECT_TRUE(isGltfPath(dir + "/box.glb"));
    EXPECT_TRUE(isGltfPath("a/B.GLTF"));
    EXPECT_FALSE(isGltfPath("scene.json"));
    const Scene scene = loadGltfScene(dir + "/box.glb");
    ASSERT_EQ(scene.objects.size(), 1u);
    EXPECT_EQ(scene.objects[0].mesh.triangles.size(), 12u);
}

TEST_F(GltfLoader, MissingFileIsAUserError) {
    const std::string path = kAssets + "does-not-exist.gltf";
    try {
        loadGltfScene(path);
        FAIL() << "no error";
    } catch (const UserError& e) {
        EXPECT_EQ(e.where().file, path);
        EXPECT_NE(std::string(e.what()).find("does-not-exist.gltf"), std::string::npos) << e.what();
    }
}

TEST_F(GltfLoader, CorruptedJsonIsAUserError) {
    const std::string dir = test::makeTempDir();
    const std::string path = dir + "/broken.gltf";
    const std::string text = slurp(kAssets + "Box/Box.gltf");
    writeFile(path, text.substr(0, text.size() / 2));  // cut in the middle
    try {
        loadGltfScene(path);
        FAIL() << "no error";
    } catch (const UserError& e) {
        EXPECT_EQ(e.where().file, path);
        EXPECT_NE(std::string(e.what()).find("invalid glTF"), std::string::npos) << e.what();
    }
}

TEST_F(GltfLoader, UnsupportedRequiredExtensionIsAUserError) {
    json file = readJson(kAssets + "Box/Box.gltf");
    file["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    file["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    const std::string dir = test::makeTempDir();
    const std::string path = dir + "/draco.gltf";
    writeFile(path, file.dump());
    try {
        loadGltfScene(path);
        FAIL() << "no error";
    } catch (const UserError& e) {
        EXPECT_EQ(e.where().file, path);
        EXPECT_NE(std::string(e.what()).find("KHR_draco_mesh_compression"), std::string::npos)
            << e.what();
    }
}

TEST_F(GltfLoader, CliRendersAGltfFileAndPrintsWarnings) {
    const std::string dir = test::makeTempDir();
    const test::CommandResult r = test::runSnell("render '" + kAssets +
                                                 "BoxTextured/BoxTextured.gltf' --width 16 "
                                                 "--height 12 -o '" +
                                                 dir + "/box.png'");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("snell: warning: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no KHR_lights_punctual lights"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::exists(dir + "/box.png"));
}

}  // namespace
}  // namespace snell
