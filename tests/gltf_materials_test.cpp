// glTF materials, textures and vertex colours (docs/gltf.md, "Materials"), on the real shared
// assets (MANIFEST.md there) and on small files written here. Expected values come from the
// files themselves (their texels, vertex colours, factors) and from the camera's projection.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "gltf_test_files.h"
#include "snell/camera/camera.h"
#include "snell/core/error.h"
#include "snell/integrators/path_tracer.h"
#include "snell/integrators/whitted.h"
#include "snell/raster/rasterizer.h"
#include "snell/scene/gltf_loader.h"
#include "snell/scene/mesh_tangents.h"
#include "test_support.h"

namespace snell {
namespace {

using nlohmann::json;

const std::string kAssets = std::string(SNELL_SHARED_DIR) + "/assets/gltf/";

class GltfMaterials : public ::testing::Test {
  protected:
    void SetUp() override {
        if (!std::filesystem::is_directory(kAssets))
            GTEST_SKIP() << "no shared glTF assets at " << kAssets;
    }
};

bool anyWarningContains(const GltfImport& imported, const std::string& a,
                        const std::string& b = "") {
    return std::any_of(imported.warnings.begin(), imported.warnings.end(), [&](const auto& w) {
        return w.find(a) != std::string::npos && w.find(b) != std::string::npos;
    });
}

// The pixel (continuous film coordinates) a world point projects to: the perspective ray()
// inverted.
Vec2 project(const ProjectiveCamera& camera, const Vec3& p) {
    const Vec3 d = p - camera.position;
    const double z = glm::dot(d, camera.forward);
    const double cx = glm::dot(d, camera.right) / z, cy = glm::dot(d, camera.up) / z;
    return {(cx + camera.halfHeight * camera.aspect) / camera.filmToCameraX,
            (camera.halfHeight - cy) / camera.filmToCameraY};
}

// A 96 x 54 Whitted render of the scene's transmitting objects in front of a grey
// background (0.5), and the pixel at each one's projected centre that the frame holds.
struct CentrePixel {
    const Object* object;
    Color color;
};
std::vector<CentrePixel> transmittingCentresOnGrey(Scene& scene) {
    scene.background = Color(0.5);
    scene.camera.width = 96;
    scene.camera.height = 54;
    const Image image = test::renderWhittedScene(scene, 1);
    const ProjectiveCamera camera(scene.camera);
    std::vector<CentrePixel> out;
    for (const Object& o : scene.objects) {
        const auto* pbr = scene.materials[static_cast<std::size_t>(o.material)].as<PbrMaterial>();
        if (!pbr || !pbr->transmits()) continue;
        const Bounds b = objectBounds(o);
        const Vec2 px = project(camera, 0.5 * (b.lo + b.hi));
        const int x = static_cast<int>(px.x), y = static_cast<int>(px.y);
        if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
        out.push_back({&o, image.at(x, y)});
    }
    return out;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    const double n = static_cast<double>(a.size());
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
}

// A point of one face of a mesh: world position, uv, vertex colour.
struct FacePoint {
    Vec3 p;
    Vec2 uv;
    Vec2 uv1;  // the mesh's second uv set (Mesh::extraUvs), when it has one
    Color color;
    Vec2 pixel;
};

// Points spread over the triangles whose normal faces the camera most (one face of a box),
// inside the face by a margin so that pixels do not straddle its edges.
std::vector<FacePoint> pointsOnFrontFace(const Scene& scene, int perTriangle) {
    const Mesh& mesh = scene.objects.at(0).mesh;
    const ProjectiveCamera camera(scene.camera);
    double best = -1.0;
    std::vector<std::size_t> front;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        const Vec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y], c = mesh.positions[tri.z];
        const Vec3 n = glm::normalize(glm::cross(b - a, c - a));
        const double facing = glm::dot(n, glm::normalize(camera.position - (a + b + c) / 3.0));
        if (facing > best + 1e-9) {
            best = facing;
            front.assign(1, t);
        } else if (std::abs(facing - best) <= 1e-9) {
            front.push_back(t);
        }
    }
    std::vector<FacePoint> points;
    for (std::size_t t : front) {
        const glm::uvec3 tri = mesh.triangles[t];
        for (int i = 0; i < perTriangle; ++i) {
            SampleStream stream(9, t, static_cast<std::uint64_t>(i));
            double b1 = stream.next(), b2 = stream.next();
            if (b1 + b2 > 1.0) b1 = 1.0 - b1, b2 = 1.0 - b2;
            const double b0 = 1.0 - b1 - b2;
            if (std::min({b0, b1, b2}) < 0.06) continue;  // keep off the edges
            FacePoint fp;
            fp.p = b0 * mesh.positions[tri.x] + b1 * mesh.positions[tri.y] +
                   b2 * mesh.positions[tri.z];
            if (!mesh.uvs.empty())
                fp.uv = b0 * mesh.uvs[tri.x] + b1 * mesh.uvs[tri.y] + b2 * mesh.uvs[tri.z];
            if (!mesh.extraUvs.empty()) {
                const std::vector<Vec2>& set = mesh.extraUvs[0];
                fp.uv1 = b0 * set[tri.x] + b1 * set[tri.y] + b2 * set[tri.z];
            }
            fp.color = meshVertexColor(mesh, static_cast<int>(t), {b1, b2});
            fp.pixel = project(camera, fp.p);
            points.push_back(fp);
        }
    }
    return points;
}

// BoxTextured: the luminance of rendered pixels on the front face follows the texture at
// the uv the geometry puts there. Orientation is what is tested: the same points read with
// the texture flipped upside down (v -> 1 - v) or mirrored (u -> 1 - u) must agree worse.
TEST_F(GltfMaterials, BoxTexturedShowsItsTextureUprightAndNotMirrored) {
    const GltfImport imported = importGltfScene(kAssets + "BoxTextured/BoxTextured.gltf");
    Scene scene = imported.scene;
    EXPECT_FALSE(anyWarningContains(imported, "baseColorTexture"));
    const Material& m = scene.materials.at(static_cast<std::size_t>(scene.objects[0].material));
    ASSERT_EQ(m.type(), MaterialType::Pbr);
    const int t = m.texture(ColorSlot::BaseColor);
    ASSERT_GE(t, 0);
    const TextureSpec& texture = scene.textures[static_cast<std::size_t>(t)];
    ASSERT_TRUE(texture.texels);
    EXPECT_EQ(texture.filter, TextureFilter::Trilinear);  // minFilter LINEAR_MIPMAP_LINEAR
    EXPECT_EQ(texture.wrap, TextureWrap::Repeat);
    scene.camera.width = 240;
    scene.camera.height = 180;
    const Image image = test::renderWhittedScene(scene, 1);
    const std::vector<FacePoint> points = pointsOnFrontFace(scene, 150);
    ASSERT_GT(points.size(), 80u);
    std::vector<double> rendered, upright, flipped, mirrored;
    for (const FacePoint& p : points) {
        const int x = static_cast<int>(p.pixel.x), y = static_cast<int>(p.pixel.y);
        ASSERT_TRUE(x >= 0 && y >= 0 && x < image.width && y < image.height);
        rendered.push_back(luminance(image.at(x, y)));
        upright.push_back(luminance(lookupTexture(texture, p.uv, {})));
        flipped.push_back(luminance(lookupTexture(texture, {p.uv.x, 1.0 - p.uv.y}, {})));
        mirrored.push_back(luminance(lookupTexture(texture, {1.0 - p.uv.x, p.uv.y}, {})));
    }
    const double cUpright = correlation(rendered, upright);
    const double cFlipped = correlation(rendered, flipped);
    const double cMirrored = correlation(rendered, mirrored);
    std::printf("[BoxTextured] correlation upright %.3f, flipped %.3f, mirrored %.3f\n", cUpright,
                cFlipped, cMirrored);
    // One face under one distant light: the shading is nearly one factor times the texel
    // (the rough metal's lobe varies by a few percent over the face), so the correlation is
    // near 1; the logo is not symmetric, so a flipped or mirrored read falls far below.
    EXPECT_GT(cUpright, 0.9);
    EXPECT_LT(cFlipped, cUpright - 0.3);
    EXPECT_LT(cMirrored, cUpright - 0.3);
}

// TextureSettingsTest: five samplers mixing REPEAT, CLAMP_TO_EDGE and MIRRORED_REPEAT per
// axis. Every textured material gets its sampler's wrapS along u and wrapT along v, read from
// the file, without a warning; its nine textures over three images hold three decodes.
TEST_F(GltfMaterials, TextureSettingsTestWrapsEachAxisByItsSampler) {
    const std::string path = kAssets + "TextureSettingsTest/glTF/TextureSettingsTest.gltf";
    const GltfImport imported = importGltfScene(path);
    EXPECT_FALSE(anyWarningContains(imported, "wrap"));
    json file;
    std::ifstream(path) >> file;
    const auto wrapOf = [](int mode) {
        return mode == 33071 ? TextureWrap::Clamp
                             : (mode == 33648 ? TextureWrap::Mirror : TextureWrap::Repeat);
    };
    int checked = 0, perAxis = 0;
    for (const json& g : file["materials"]) {
        if (!g["pbrMetallicRoughness"].contains("baseColorTexture")) continue;
        const json& texture =
            file["textures"][g["pbrMetallicRoughness"]["baseColorTexture"]["index"].get<int>()];
        const json& sampler = file["samplers"][texture["sampler"].get<int>()];
        const TextureWrapUv expected(wrapOf(sampler.value("wrapS", 10497)),
                                     wrapOf(sampler.value("wrapT", 10497)));
        const auto m = std::find_if(imported.scene.materials.begin(),
                                    imported.scene.materials.end(),
                                    [&](const Material& x) { return x.name == g["name"]; });
        ASSERT_NE(m, imported.scene.materials.end()) << g["name"];
        const int t = m->texture(ColorSlot::BaseColor);
        ASSERT_GE(t, 0) << g["name"];
        const TextureSpec& spec = imported.scene.textures[static_cast<std::size_t>(t)];
        EXPECT_EQ(spec.wrap, expected) << g["name"] << ": " << toString(spec.wrap);
        ASSERT_TRUE(spec.texels);
        EXPECT_EQ(spec.texels->wrap(), expected);
        ++checked;
        perAxis += expected.u != expected.v;
    }
    EXPECT_EQ(checked, 9);
    // Samplers RepeatSClampT, RepeatTClampS, RepeatSMirrorT and RepeatTMirrorS, on six materials.
    EXPECT_EQ(perAxis, 6);
    std::set<const TexelPyramid*> images;
    for (const TextureSpec& spec : imported.scene.textures)
        if (spec.texels) images.insert(spec.texels->texels().get());
    EXPECT_EQ(images.size(), file["images"].size());
}

// TextureSettingsTest rendered: each of its six wrap-mode quads shows a green tick when the
// sampler's wrapS and wrapT are both honoured and a red cross or square when not (the asset's
// own pass criterion, its README). Points spread over each quad, projected to pixels: some
// green, none red.
TEST_F(GltfMaterials, TextureSettingsTestShowsTheWrapModesPassing) {
    const GltfImport imported =
        importGltfScene(kAssets + "TextureSettingsTest/glTF/TextureSettingsTest.gltf");
    Scene scene = imported.scene;
    scene.camera.width = 640;
    scene.camera.height = 480;
    const Image image = test::renderWhittedScene(scene, 1);
    const ProjectiveCamera camera(scene.camera);
    int quads = 0;
    for (const Object& object : scene.objects) {
        if (object.name.rfind("TextureMirror", 0) != 0 &&
            object.name.rfind("TextureRepeat", 0) != 0 && object.name.rfind("TextureClamp", 0) != 0)
            continue;
        ++quads;
        const Mesh& mesh = object.mesh;
        int green = 0, red = 0;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3 tri = mesh.triangles[t];
            for (int i = 0; i < 200; ++i) {
                SampleStream stream(17, t, static_cast<std::uint64_t>(i));
                double b1 = stream.next(), b2 = stream.next();
                if (b1 + b2 > 1.0) b1 = 1.0 - b1, b2 = 1.0 - b2;
                const Vec3 p = (1.0 - b1 - b2) * mesh.positions[tri.x] +
                               b1 * mesh.positions[tri.y] + b2 * mesh.positions[tri.z];
                const Vec2 pixel = project(camera, p);
                const int x = static_cast<int>(pixel.x), y = static_cast<int>(pixel.y);
                ASSERT_TRUE(x >= 0 && y >= 0 && x < image.width && y < image.height);
                const Color c = image.at(x, y);
                green += c.g > 0.1 && c.g > 3.0 * c.r;
                red += c.r > 0.1 && c.r > 3.0 * c.g;
            }
        }
        EXPECT_GT(green, 20) << object.name;
        EXPECT_EQ(red, 0) << object.name;
    }
    EXPECT_EQ(quads, 6);
}

// BoxVertexColors (no material: the spec's default, metallic 1, roughness 1, base colour 1):
// on its front face the rendered colour is one lighting factor times the interpolated
// vertex colour, channel by channel (a white light, F ~ f0 = the colour near normal view).
TEST_F(GltfMaterials, BoxVertexColorsShowsTheFilesColours) {
    const GltfImport imported = importGltfScene(kAssets + "BoxVertexColors/BoxVertexColors.gltf");
    Scene scene = imported.scene;
    const Mesh& mesh = scene.objects.at(0).mesh;
    ASSERT_EQ(mesh.colors.size(), mesh.positions.size());
    EXPECT_FALSE(anyWarningContains(imported, "COLOR_0"));
    const Material& m = scene.materials.at(static_cast<std::size_t>(scene.objects[0].material));
    const auto* pbr = m.as<PbrMaterial>();
    ASSERT_TRUE(pbr);
    EXPECT_EQ(pbr->metallic, 1.0);  // glTF 2.0, "Default Material"
    EXPECT_EQ(pbr->roughness, 1.0);
    EXPECT_EQ(pbr->baseColor, Color(1.0));
    scene.camera.width = 160;
    scene.camera.height = 120;
    const Image image = test::renderWhittedScene(scene, 1);
    const std::vector<FacePoint> points = pointsOnFrontFace(scene, 60);
    ASSERT_GT(points.size(), 40u);
    double re = 0.0, ee = 0.0;
    std::vector<Color> rendered;
    for (const FacePoint& p : points) {
        const Color r = image.at(static_cast<int>(p.pixel.x), static_cast<int>(p.pixel.y));
        rendered.push_back(r);
        re += glm::dot(r, p.color);
        ee += glm::dot(p.color, p.color);
    }
    const double k = re / ee;  // least-squares lighting factor
    ASSERT_GT(k, 0.01);
    double worst = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i)
        worst = std::max(worst, glm::length(rendered[i] - k * points[i].color) /
                                    glm::length(k * points[i].color));
    std::printf("[BoxVertexColors] factor %.4f, worst relative deviation %.4f\n", k, worst);
    EXPECT_LT(worst, 0.08);
    // The colours vary over the face (else the test would not tell them from grey).
    double spread = 0.0;
    for (const FacePoint& p : points)
        spread = std::max(spread, glm::length(p.color - points[0].color));
    EXPECT_GT(spread, 0.3);
}

// Duck: its visible colour is its texture's yellow. Expected: the chromaticity (r/g, b/g) of
// the texture's mean texel. The rendered mean is that colour times a grey lighting factor,
// plus the dielectric's white 4 % specular and a 10 % ambient: at most ~0.1 more b/g; the
// visible half of the uv map (beak, eyes) shifts r/g by up to ~0.1 too.
// MultiUVTest: baseColorTexture on TEXCOORD_0, emissiveTexture on TEXCOORD_1. The mesh keeps
// both sets (the file's (s, 1 - t)), each texture its own, without a warning; with the lights
// off a face shows its emission, which follows the emissive texture at the TEXCOORD_1 uv
// (and not at TEXCOORD_0's, where one set per mesh would have placed it).
TEST_F(GltfMaterials, MultiUvTestPlacesEachTextureByItsOwnSet) {
    const std::string path = kAssets + "MultiUVTest/glTF/MultiUVTest.gltf";
    const GltfImport imported = importGltfScene(path);
    EXPECT_FALSE(anyWarningContains(imported, "uv set"));
    EXPECT_FALSE(anyWarningContains(imported, "TEXCOORD"));
    Scene scene = imported.scene;
    const Mesh& mesh = scene.objects.at(0).mesh;
    ASSERT_EQ(mesh.uvs.size(), 24u);
    ASSERT_EQ(mesh.extraUvs.size(), 1u);
    ASSERT_EQ(mesh.extraUvs[0].size(), 24u);
    for (const Vec2& uv : mesh.extraUvs[0]) {  // the accessor's min 0, max 0.25, as (s, 1 - t)
        EXPECT_TRUE(uv.x >= 0.0 && uv.x <= 0.25) << uv.x;
        EXPECT_TRUE(uv.y >= 0.75 && uv.y <= 1.0) << uv.y;
    }
    const Material& m = scene.materials.at(static_cast<std::size_t>(scene.objects[0].material));
    const TextureSpec& base =
        scene.textures.at(static_cast<std::size_t>(m.texture(ColorSlot::BaseColor)));
    const TextureSpec& emissive =
        scene.textures.at(static_cast<std::size_t>(m.texture(ColorSlot::Emission)));
    EXPECT_EQ(base.uvSet, 0);
    EXPECT_EQ(emissive.uvSet, 1);
    scene.lights.clear();
    // Large enough that the face's quarter of the 1024-texel emissive image is barely
    // minified: the trilinear read then stays close to the texel at the point.
    scene.camera.width = 640;
    scene.camera.height = 360;
    const Image image = test::renderWhittedScene(scene, 1);
    const std::vector<FacePoint> points = pointsOnFrontFace(scene, 150);
    ASSERT_GT(points.size(), 80u);
    std::vector<double> rendered, ownSet, firstSet;
    for (const FacePoint& p : points) {
        const int x = static_cast<int>(p.pixel.x), y = static_cast<int>(p.pixel.y);
        ASSERT_TRUE(x >= 0 && y >= 0 && x < image.width && y < image.height);
        rendered.push_back(luminance(image.at(x, y)));
        ownSet.push_back(luminance(lookupTexture(emissive, p.uv1, {})));
        firstSet.push_back(luminance(lookupTexture(emissive, p.uv, {})));
    }
    const double cOwn = correlation(rendered, ownSet), cFirst = correlation(rendered, firstSet);
    std::printf("[MultiUVTest] emission against TEXCOORD_1 %.3f, against TEXCOORD_0 %.3f\n", cOwn,
                cFirst);
    EXPECT_GT(cOwn, 0.9);
    EXPECT_LT(cFirst, cOwn - 0.3);
}

TEST_F(GltfMaterials, DuckIsYellow) {
    Scene scene = importGltfScene(kAssets + "Duck/Duck.gltf").scene;
    const Material& m = scene.materials.at(static_cast<std::size_t>(scene.objects[0].material));
    const TextureSpec& texture =
        scene.textures.at(static_cast<std::size_t>(m.texture(ColorSlot::BaseColor)));
    const int w = texture.texels->width(), h = texture.texels->height();
    Color mean(0.0);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            mean +=
                texture.texels->lookup({(i + 0.5) / w, (j + 0.5) / h}, {}, TextureFilter::Point);
    mean /= static_cast<double>(w) * h;
    scene.camera.width = 120;
    scene.camera.height = 80;
    const Image image = test::renderWhittedScene(scene, 1);
    Color visible(0.0);
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (image.at(x, y) != scene.background) visible += image.at(x, y), ++count;
    ASSERT_GT(count, 300);
    visible /= count;
    std::printf("[Duck] texture mean (%.3f %.3f %.3f), rendered mean (%.3f %.3f %.3f)\n", mean.r,
                mean.g, mean.b, visible.r, visible.g, visible.b);
    EXPECT_NEAR(visible.r / visible.g, mean.r / mean.g, 0.15);
    EXPECT_LT(visible.b / visible.g, mean.b / mean.g + 0.15);
    EXPECT_LT(visible.b, 0.5 * visible.g);  // yellow, not white
}

// 16_volume: KHR_materials_volume's attenuation onto Beer-Lambert absorption,
// sigma_a = -ln(attenuationColor) / attenuationDistance per channel.
TEST_F(GltfMaterials, VolumeGivesBeerLambertAbsorption) {
    const std::string path = kAssets + "16_volume/16_volume.gltf";
    const GltfImport imported = importGltfScene(path);
    std::ifstream in(path);
    const json file = json::parse(in);
    int checked = 0;
    for (const json& g : file["materials"]) {
        if (!g.contains("extensions") || !g["extensions"].contains("KHR_materials_volume"))
            continue;
        const json& v = g["extensions"]["KHR_materials_volume"];
        const auto it =
            std::find_if(imported.scene.materials.begin(), imported.scene.materials.end(),
                         [&](const Material& m) { return m.name == g["name"]; });
        if (it == imported.scene.materials.end()) continue;  // not used by a node
        const PbrMaterial* pbr = it->as<PbrMaterial>();
        ASSERT_TRUE(pbr && pbr->transmits()) << it->name;
        if (v.value("thicknessFactor", 0.0) > 0.0) {
            ASSERT_TRUE(it->boundsMedium()) << it->name;
            const double d = v["attenuationDistance"].get<double>();
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(it->mediumAbsorption()[c],
                            -std::log(v["attenuationColor"][c].get<double>()) / d, 1e-12)
                    << it->name;
            EXPECT_FALSE(pbr->thinWalled) << it->name;
        } else {
            // thicknessFactor 0 is thin-walled (KHR_materials_volume): a sheet, no volume.
            EXPECT_TRUE(pbr->thinWalled) << it->name;
            EXPECT_FALSE(it->boundsMedium()) << it->name;
        }
        ++checked;
    }
    EXPECT_GE(checked, 10);
    EXPECT_FALSE(anyWarningContains(imported, "extension KHR_materials_volume is used"));
}

// The attenuation rows (R5) of 16_volume on a slab of known thickness L in front of an
// emitter of radiance 1, seen along the normal. Light crossing the slab k times back and
// forth keeps T^2 R^(2k) exp(-(2k + 1) L sigma) (R = ((n - 1)/(n + 1))^2 at normal
// incidence, T = 1 - R), so the radiance is T^2 e^(-L sigma) / (1 - R^2 e^(-2 L sigma)) and
// the ratio of two materials is exp(-L (sigma_1 - sigma_2)) times the ratio of those
// denominators (a 1e-4 correction). Whitted sums the series until a branch's throughput
// (absorption included) falls below limits.minContribution = 1e-4, so each term it drops is
// below 1e-4 of the total: within 2e-4 (a renderer without absorption is off by 10-60 %);
// Monte Carlo (4000 paths) within 3 %: a path either reflects at the front (R, worth 0) or
// carries ~T^2 e^(-L sigma), a relative standard error of about 0.5 % per material.
TEST_F(GltfMaterials, AttenuationRowsFollowBeerLambertThroughASlab) {
    const GltfImport imported = importGltfScene(kAssets + "16_volume/16_volume.gltf");
    auto material = [&](const std::string& name) {
        for (const Material& m : imported.scene.materials)
            if (m.name == name) return m;
        ADD_FAILURE() << "no material " << name;
        return Material{};
    };
    constexpr double L = 0.4;  // slab thickness, metres
    auto transmitted = [&](const Material& glass, bool monteCarlo) {
        Scene scene = parseScene(R"({
            "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "width": 8, "height": 8,
                       "fov": 10},
            "materials": {"light": {"kd": 0, "ka": 0, "emission": 1}},
            "objects": [
                {"type": "box", "size": [4, 4, 0.4], "material": "default"},
                {"type": "quad", "size": [10, 10], "material": "light",
                 "transform": {"rotate": [90, 0, 0], "translate": [0, 0, -2]}}]})",
                                 "slab.json");
        for (Material& m : scene.materials)
            if (m.name == "default") m = glass;
        const Accel accel(scene);
        const Vec3 origin(0, 0, 3), dir(0, 0, -1);
        if (!monteCarlo) {
            const Plan plan = makePlan(scene);
            const WhittedIntegrator whitted(scene, accel, plan, {});
            TraceContext context;
            return whitted.radiance(origin, dir, context, PixelCorners{});
        }
        const PathTracer tracer(scene, accel, {});
        Color sum(0.0);
        constexpr int n = 4000;
        for (int i = 0; i < n; ++i) {
            SampleStream stream(1, 0, static_cast<std::uint64_t>(i));
            PathContext context;
            sum += tracer.radiance(origin, dir, stream, context, PixelCorners{});
        }
        return sum / static_cast<double>(n);
    };
    const Material reference = material("R5_Attenuation_1.0");
    for (const char* name : {"R5_Attenuation_1.5", "R5_Attenuation_2.0", "R5_Attenuation_0.50"}) {
        const Material other = material(name);
        const double n = other.mediumIor();
        ASSERT_EQ(n, reference.mediumIor());
        const double R = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
        auto series = [&](const Color& sigma) {
            return glm::exp(-L * sigma) / (Color(1.0) - R * R * glm::exp(-2.0 * L * sigma));
        };
        const Color expected =
            series(other.mediumAbsorption()) / series(reference.mediumAbsorption());
        for (bool mc : {false, true}) {
            const Color ratio = transmitted(other, mc) / transmitted(reference, mc);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(ratio[c], expected[c], (mc ? 0.03 : 2e-4) * expected[c])
                    << name << (mc ? " mc" : " whitted") << " channel " << c;
        }
    }
}

// 17_ior: the transmissive spheres are transmitting pbr, and they are not black: in front of
// a grey background (the file has none; the default is black) each shows it, through the glass
// lobe's share 0.5 tinted by 0.8 per crossing, with Fresnel losses: between 0.02 and the
// background's 0.5.
TEST_F(GltfMaterials, IorRowIsGlassAndVisible) {
    Scene scene = importGltfScene(kAssets + "17_ior/17_ior.gltf").scene;
    const std::vector<CentrePixel> seen = transmittingCentresOnGrey(scene);
    for (const CentrePixel& p : seen) {
        EXPECT_GT(maxComponent(p.color), 0.02) << p.object->name;
        EXPECT_LT(maxComponent(p.color), 0.5) << p.object->name;
    }
    EXPECT_GE(seen.size(), 1u);
}

// 17_ior's three transmitting cubes (2 m side, centres (6, 0, 0), (9, 0, 0), (12, 0, 0), ior 2,
// 1.45 and 1.5, transmission 0.5, base colour 0.8, roughness 0.4) have no KHR_materials_volume,
// so they are thin-walled: each face a sheet of that index. The rows differ as the spec says,
// by their index:
// - seen head-on against an emitter of radiance 1 behind, light crosses two parallel sheets.
//   The glass lobe (w = 0.5 of each, drawn smooth by Whitted) reflects w R' with R' = 2R/(1 + R),
//   R = ((n - 1)/(n + 1))^2 (Fresnel at normal incidence), and passes t = w (1 - R') x 0.8; the
//   rough pbr part reflects no other surface in Whitted. With the inter-reflections between the
//   two sheets the radiance is t^2 / (1 - (w R')^2): 0.1399, 0.1365 and 0.1034 for 1.45, 1.5
//   and 2 (the old glass approximation, reflecting R' in full, gave 0.1404, 0.1371, 0.1067);
// - seen at 45 degrees nothing bends: the edge of an emitting strip behind a cube is where
//   the straight line puts it;
// - made solid (thinWalled off, as if the file had a volume), each cube refracts by Snell's
//   law: a ray entering the front face z = 1 at x_e refracts to theta_t = asin(sin(45 deg) /
//   n), leaves the back face z = -1 at x_e + 2 tan(theta_t), and meets the strip's plane
//   z = -2 at x_e + 2 tan(theta_t) + 1; the strip's edge x0 = centre + 1.4 then appears at a
//   column that follows from n alone (1.45 and 1.5 are 7 pixels apart, 2 further).
TEST_F(GltfMaterials, IorRowsFollowFresnelAndSnell) {
    Scene scene = importGltfScene(kAssets + "17_ior/17_ior.gltf").scene;
    scene.lights.clear();
    scene.background = Color(0.0);
    Material emitter = makeMaterial(OpaqueMaterial{});
    emitter.name = "emitter";
    emitter.local.ka = emitter.local.kd = Color(0.0);
    emitter.emission = Color(1.0);
    scene.materials.push_back(emitter);
    struct Cube {
        double centre, ior;
    };
    const Cube cubes[] = {{6.0, 2.0}, {9.0, 1.45}, {12.0, 1.5}};
    auto glassOf = [&](const Cube& c) -> Material& {
        for (const Object& o : scene.objects)
            if (o.shape == ShapeType::Mesh &&
                std::abs(objectBounds(o).lo.x - (c.centre - 1.0)) < 1e-6)
                return scene.materials.at(static_cast<std::size_t>(o.material));
        throw std::runtime_error("no cube at " + std::to_string(c.centre));
    };
    for (const Cube& c : cubes) {
        const PbrMaterial* pbr = glassOf(c).as<PbrMaterial>();
        ASSERT_TRUE(pbr && pbr->transmits()) << c.centre;
        ASSERT_DOUBLE_EQ(pbr->ior, c.ior);
        EXPECT_TRUE(pbr->thinWalled) << c.ior;
    }
    auto addEmitter = [&](const Vec3& corner, const Vec3& u, const Vec3& v) {
        Object o;
        o.name = "emitter";
        o.shape = ShapeType::Quad;
        o.material = static_cast<int>(scene.materials.size()) - 1;
        o.quad = {corner, u, v};
        scene.objects.push_back(o);
    };
    // An orthographic camera looking along `view` at the cube's front face centre, 200 pixels
    // a metre, 300 x 2 pixels.
    auto look = [&](const Cube& c, const Vec3& view) {
        const Vec3 faceCentre(c.centre, 0.0, 1.0);
        scene.camera.projection = Projection::Orthographic;
        scene.camera.position = faceCentre - 10.0 * view;
        scene.camera.target = faceCentre;
        scene.camera.up = Vec3(0.0, 1.0, 0.0);
        scene.camera.width = 300;
        scene.camera.height = 2;
        scene.camera.orthoHeight = 2.0 / 200.0;
    };

    // Head-on, against an emitter filling the view at z = -2 behind the cube.
    const std::size_t cubesOnly = scene.objects.size();
    for (const Cube& c : cubes) {
        scene.objects.resize(cubesOnly);
        addEmitter(Vec3(c.centre - 2.0, -2.0, -2.0), Vec3(4.0, 0.0, 0.0), Vec3(0.0, 4.0, 0.0));
        look(c, Vec3(0.0, 0.0, -1.0));
        const Image image = test::renderWhittedScene(scene, 1);
        const double R = std::pow((c.ior - 1.0) / (c.ior + 1.0), 2.0);
        const double w = 0.5, sheetR = 2.0 * R / (1.0 + R), t = w * (1.0 - sheetR) * 0.8;
        const double expected = t * t / (1.0 - w * sheetR * w * sheetR);
        // The middle of the face (columns 110 to 190 of 300 see x within 0.2 m of the centre).
        for (int x = 110; x < 190; ++x)
            EXPECT_NEAR(image.at(x, 1).r, expected, 2e-4) << "ior " << c.ior << " column " << x;
    }

    // At 45 degrees, an emitting strip x in [x0, x0 + 1] at z = -2, x0 = centre + 1.4.
    const double theta = radians(45.0);
    const Vec3 view(std::sin(theta), 0.0, -std::cos(theta));
    for (const bool solid : {false, true}) {
        for (const Cube& c : cubes) glassOf(c).as<PbrMaterial>()->thinWalled = !solid;
        for (const Cube& c : cubes) {
            scene.objects.resize(cubesOnly);
            addEmitter(Vec3(c.centre + 1.4, -2.0, -2.0), Vec3(1.0, 0.0, 0.0), Vec3(0.0, 4.0, 0.0));
            look(c, view);
            const Image image = test::renderWhittedScene(scene, 1);
            const ProjectiveCamera camera(scene.camera);
            // Where the ray of film column `column` enters the front face; affine in it.
            auto entry = [&](double column) {
                const CameraRay r = camera.ray(column, 1.0);
                return r.origin.x + (1.0 - r.origin.z) / r.direction.z * r.direction.x;
            };
            auto columnOf = [&](double xe) {
                return (xe - entry(0.0)) / (entry(1.0) - entry(0.0));
            };
            auto thetaT = [&](double n) { return std::asin(std::sin(theta) / n); };
            // The strip's near edge x0 seen through solid glass of index n, as an entry point;
            // the straight line (thin sheets) reaches the plane at x_e + 3, so there the
            // strip's far edge x0 + 1 is seen, at x_e = centre - 0.6.
            auto solidEdge = [&](double n) {
                return c.centre + 1.4 - 2.0 * std::tan(thetaT(n)) - 1.0;
            };
            // Rays that cross the front face and then the back face (solid) or the side face
            // (thin) only, away from the cube's edges.
            const double lo = c.centre - 0.95,
                         hi = solid ? c.centre + 0.95 - 2.0 * std::tan(thetaT(c.ior))
                                    : c.centre - 0.2;
            int edge = -1;  // solid: the first lit column; thin: the first dark one after lit
            bool lit = false;
            for (int x = 0; x < image.width && edge < 0; ++x) {
                const double xe = entry(x + 0.5);
                if (xe < lo || xe > hi) continue;
                const bool on = image.at(x, 1).r > 0.05;
                if (solid ? on : (lit && !on)) edge = x;
                lit = lit || on;
            }
            ASSERT_GE(edge, 0) << "ior " << c.ior << (solid ? " solid" : " thin");
            // The first pixel centre past the predicted edge column.
            const double predicted =
                std::ceil(columnOf(solid ? solidEdge(c.ior) : c.centre - 0.6) - 0.5);
            EXPECT_NEAR(edge, predicted, 1.0) << "ior " << c.ior << (solid ? " solid" : " thin");
            if (!solid) continue;
            for (const Cube& other : cubes) {
                if (other.ior == c.ior) continue;
                EXPECT_GT(std::abs(edge - (columnOf(solidEdge(other.ior)) - 0.5)), 4.0)
                    << "ior " << c.ior << " looks like " << other.ior;
            }
        }
    }
}

// TransmissionTest and TransmissionRoughnessTest (Khronos sample assets): every material with
// KHR_materials_transmission imports as pbr carrying the file's transmissionFactor, its
// transmissionTexture in the Transmission slot, its metallic and roughness (factors and
// metallicRoughnessTexture), thin-walled without KHR_materials_volume (or with thickness 0)
// and solid with one; none of the old glass approximation's warnings is left. Whitted then
// shows, through each transmitting object (the others removed), the grey background (0.5)
// seen through its glass lobe: not black, and not brighter than what is behind (nothing is
// lit); through TransmissionRoughnessTest's index-1 panel exactly 0.5 c^2.
TEST_F(GltfMaterials, TransmissionSamplesMapOntoTheSpecificationsMixture) {
    int checked = 0, ior1 = 0;
    for (const char* file : {"TransmissionTest/glTF/TransmissionTest.gltf",
                             "TransmissionRoughnessTest/glTF/TransmissionRoughnessTest.gltf"}) {
        const std::string path = kAssets + file;
        const GltfImport imported = importGltfScene(path);
        std::ifstream in(path);
        const json doc = json::parse(in);
        std::map<std::string, int> named;  // TransmissionTest names three materials alike
        for (const json& g : doc["materials"]) ++named[g.value("name", "")];
        for (const json& g : doc["materials"]) {
            if (!g.contains("extensions") ||
                !g["extensions"].contains("KHR_materials_transmission") ||
                named[g.value("name", "")] != 1)
                continue;
            const json& ext = g["extensions"]["KHR_materials_transmission"];
            const json& mr = g["pbrMetallicRoughness"];
            for (const Material& m : imported.scene.materials) {
                if (m.name != g["name"]) continue;
                const PbrMaterial* p = m.as<PbrMaterial>();
                ASSERT_TRUE(p) << m.name;
                EXPECT_DOUBLE_EQ(p->transmission, ext.value("transmissionFactor", 0.0)) << m.name;
                EXPECT_EQ(m.texture(ColorSlot::Transmission) >= 0,
                          ext.contains("transmissionTexture"))
                    << m.name;
                EXPECT_DOUBLE_EQ(p->metallic, mr.value("metallicFactor", 1.0)) << m.name;
                EXPECT_NEAR(p->roughness, mr.value("roughnessFactor", 1.0), 1e-7) << m.name;
                EXPECT_EQ(m.texture(ColorSlot::Metallic) >= 0,
                          mr.contains("metallicRoughnessTexture"))
                    << m.name;
                const bool volume = g["extensions"].contains("KHR_materials_volume") &&
                                    g["extensions"]["KHR_materials_volume"].value(
                                        "thicknessFactor", 0.0) > 0.0;
                EXPECT_EQ(p->thinWalled, !volume) << m.name;
                EXPECT_EQ(m.boundsMedium(), volume) << m.name;
                EXPECT_FALSE(anyWarningContains(imported, m.name)) << m.name;
                ++checked;
            }
        }
        // Only the transmitting objects, in front of the grey background, unlit.
        Scene scene = imported.scene;
        std::erase_if(scene.objects, [&](const Object& o) {
            const auto* p = scene.materials[static_cast<std::size_t>(o.material)].as<PbrMaterial>();
            return !p || !p->transmits();
        });
        scene.lights.clear();
        const std::vector<CentrePixel> seen = transmittingCentresOnGrey(scene);
        for (const CentrePixel& p : seen) {
            const std::string& name = p.object->name;
            EXPECT_TRUE(isFinite(p.color)) << name;
            std::printf("[transmission] %s %s: %.4f %.4f %.4f\n", file, name.c_str(), p.color.r,
                        p.color.g, p.color.b);
            EXPECT_GT(maxComponent(p.color), 0.02) << file << " " << name;
            EXPECT_LE(maxComponent(p.color), 0.5 + 1e-9) << file << " " << name;
            if (name == "IOR_1.0") {
                // A solid of the outside's index is no interface: at the panel's centre
                // (metallic 0 in its texture, so w = 1) both faces pass the base colour
                // c = (0.5, 0.7, 0.9), unbent and unreflected: 0.5 c^2.
                const Color c(0.5, 0.7, 0.9);
                for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.color[k], 0.5 * c[k] * c[k], 1e-6) << k;
                ++ior1;
            }
        }
        EXPECT_GE(seen.size(), 1u) << file;
    }
    EXPECT_GE(checked, 14);
    EXPECT_EQ(ior1, 1);
}

// --- Small files: embedded and external images, samplers, transforms, errors ---------------

std::string pngBytes(const std::string& dir, int w, int h, const std::vector<unsigned char>& rgb) {
    const std::string path = dir + "/t.png";
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    out->open(path, spec);
    out->write_image(OIIO::TypeDesc::UINT8, rgb.data());
    out->close();
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The one-triangle file with uvs and a base colour texture whose image is `image` (a glTF
// images[] entry).
json texturedTriangle(const json& image, std::string& bytes) {
    json file = test::triangle();
    bytes = test::triangleBytes();
    const std::size_t uvOffset = bytes.size();
    for (float v : {0.f, 1.f, 1.f, 1.f, 0.f, 0.f}) test::append(bytes, v);
    file["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", uvOffset}, {"byteLength", 24}});
    file["accessors"].push_back(
        {{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}});
    file["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2;
    file["meshes"][0]["primitives"][0]["material"] = 0;
    file["materials"] = {{{"pbrMetallicRoughness",
                           {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}}}}};
    file["textures"] = {{{"source", 0}, {"sampler", 0}}};
    file["samplers"] = {{{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}};
    file["images"] = {image};
    return file;
}

TEST(GltfTextures, DataUriGlbBufferViewAndExternalImagesAreRead) {
    const std::string dir = test::makeTempDir();
    // A 2 x 1 image: red left, blue right (sRGB 255 decodes to 1).
    const std::string png = pngBytes(dir, 2, 1, {255, 0, 0, 0, 0, 255});
    std::string bytes;
    auto check = [&](const Scene& scene) {
        const Material& m = scene.materials.at(0);
        const TextureSpec& t =
            scene.textures.at(static_cast<std::size_t>(m.texture(ColorSlot::BaseColor)));
        ASSERT_TRUE(t.texels);
        EXPECT_EQ(t.texels->width(), 2);
        EXPECT_EQ(t.filter, TextureFilter::Point);  // magFilter NEAREST
        EXPECT_EQ(t.wrap, TextureWrap::Clamp);      // CLAMP_TO_EDGE
        EXPECT_EQ(lookupTexture(t, {0.25, 0.5}, {}), Color(1, 0, 0));
        EXPECT_EQ(lookupTexture(t, {0.75, 0.5}, {}), Color(0, 0, 1));
        // glTF's t = 0 at the top of the image is snell's v = 1.
        EXPECT_EQ(scene.objects[0].mesh.uvs[0], Vec2(0.0, 0.0));  // the file's (0, 1)
    };
    // data URI
    json file = texturedTriangle({{"uri", "data:image/png;base64," + test::base64(png)}}, bytes);
    file["buffers"][0] = test::dataBuffer(bytes);
    std::ofstream(dir + "/data.gltf") << file.dump();
    check(importGltfScene(dir + "/data.gltf").scene);
    // GLB buffer view
    file = texturedTriangle({{"bufferView", 3}, {"mimeType", "image/png"}}, bytes);
    std::string bin = bytes;
    while (bin.size() % 4) bin += '\0';
    file["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", png.size()}});
    bin += png;
    file["buffers"][0] = {{"byteLength", bin.size()}};
    std::ofstream(dir + "/view.glb", std::ios::binary) << test::glb(file, bin);
    check(importGltfScene(dir + "/view.glb").scene);
    // external file beside the glTF
    std::ofstream(dir + "/logo.png", std::ios::binary) << png;
    file = texturedTriangle({{"uri", "logo.png"}}, bytes);
    file["buffers"][0] = test::dataBuffer(bytes);
    std::ofstream(dir + "/external.gltf") << file.dump();
    check(importGltfScene(dir + "/external.gltf").scene);
    // ... but not one outside its folder (gltf_resources.h)
    file["images"][0]["uri"] = "../logo.png";
    std::filesystem::create_directory(dir + "/sub");
    std::ofstream(dir + "/sub/escape.gltf") << file.dump();
    EXPECT_THROW(importGltfScene(dir + "/sub/escape.gltf"), UserError);
}

// KHR_texture_transform: uv_t = T R S uv in glTF's space maps to snell's textureUv of the
// flipped coordinate; a point of glTF uv (s, t) must read the texel the spec's formula gives.
TEST(GltfTextures, TextureTransformFollowsTheSpecification) {
    const std::string dir = test::makeTempDir();
    const std::string png = pngBytes(dir, 2, 1, {255, 0, 0, 0, 0, 255});
    std::string bytes;
    json file = texturedTriangle({{"uri", "data:image/png;base64," + test::base64(png)}}, bytes);
    file["buffers"][0] = test::dataBuffer(bytes);
    const double offset[2] = {0.1, 0.3}, scale[2] = {2.0, 0.5}, rotation = 0.4;
    file["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
        {"KHR_texture_transform",
         {{"offset", {offset[0], offset[1]}},
          {"scale", {scale[0], scale[1]}},
          {"rotation", rotation}}}};
    file["extensionsUsed"] = {"KHR_texture_transform"};
    std::ofstream(dir + "/transform.gltf") << file.dump();
    const GltfImport imported = importGltfScene(dir + "/transform.gltf");
    EXPECT_FALSE(anyWarningContains(imported, "KHR_texture_transform"));
    const TextureSpec& t = imported.scene.textures.at(0);
    for (const Vec2 st : {Vec2(0.2, 0.7), Vec2(0.9, 0.1), Vec2(0.5, 0.5)}) {
        // The extension's GLSL: matrix = translation * rotation * scale with rotation =
        // mat3(cos, -sin, 0, sin, cos, 0, 0, 0, 1), column-major: u' = cos u + sin v,
        // v' = -sin u + cos v (as the Khronos sample viewer's shader writes it).
        const double su = scale[0] * st.x, sv = scale[1] * st.y;
        const double c = std::cos(rotation), s = std::sin(rotation);
        const Vec2 transformed(c * su + s * sv + offset[0], -s * su + c * sv + offset[1]);
        // snell's texture space is (u, 1 - v) of glTF's.
        const Vec2 expected(transformed.x, 1.0 - transformed.y);
        const Vec2 got = t.textureUv(Vec2(st.x, 1.0 - st.y));
        EXPECT_NEAR(got.x, expected.x, 1e-12);
        EXPECT_NEAR(got.y, expected.y, 1e-12);
    }
}

// TEXCOORD_n for any n: a texture with texCoord 2 places itself by TEXCOORD_2 (the mesh's one
// uv set is read from it, flipped to snell's v = 1 - t); a primitive without that set warns.
TEST(GltfTextures, AnyTexcoordSetIsRead) {
    const std::string dir = test::makeTempDir();
    const std::string png = pngBytes(dir, 2, 1, {255, 0, 0, 0, 0, 255});
    std::string bytes;
    json file = texturedTriangle({{"uri", "data:image/png;base64," + test::base64(png)}}, bytes);
    file["buffers"][0] = test::dataBuffer(bytes);
    json& attributes = file["meshes"][0]["primitives"][0]["attributes"];
    attributes["TEXCOORD_2"] = attributes["TEXCOORD_0"];
    attributes.erase("TEXCOORD_0");
    file["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 2;
    std::ofstream(dir + "/set2.gltf") << file.dump();
    const GltfImport imported = importGltfScene(dir + "/set2.gltf");
    EXPECT_FALSE(anyWarningContains(imported, "TEXCOORD"));
    // The file's TEXCOORD_2 is (0, 1), (1, 1), (0, 0): v = 1 - t.
    const Mesh& mesh = imported.scene.objects.at(0).mesh;
    ASSERT_EQ(mesh.uvs.size(), 3u);
    EXPECT_EQ(mesh.uvs[0], Vec2(0.0, 0.0));
    EXPECT_EQ(mesh.uvs[1], Vec2(1.0, 0.0));
    EXPECT_EQ(mesh.uvs[2], Vec2(0.0, 1.0));
    file["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 3;
    std::ofstream(dir + "/set3.gltf") << file.dump();
    const GltfImport missing = importGltfScene(dir + "/set3.gltf");
    EXPECT_TRUE(anyWarningContains(missing, "TEXCOORD_3", "does not have"));
    EXPECT_TRUE(missing.scene.objects.at(0).mesh.uvs.empty());
    std::filesystem::remove_all(dir);
}

// A corrupt embedded image is an error naming the file and the texture slot.
TEST(GltfTextures, CorruptImageIsAnError) {
    const std::string dir = test::makeTempDir();
    std::string bytes;
    json file = texturedTriangle(
        {{"uri", "data:image/png;base64," + test::base64(std::string("\x89PNG\r\n\x1a\nxx", 10))}},
        bytes);
    file["buffers"][0] = test::dataBuffer(bytes);
    std::ofstream(dir + "/bad.gltf") << file.dump();
    try {
        importGltfScene(dir + "/bad.gltf");
        FAIL() << "expected a UserError";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("baseColorTexture"), std::string::npos) << e.what();
    }
}

// doubleSided false: the rasterizer culls the back face, the ray tracer still shades it
// (docs/gltf.md). A camera behind the file's triangle (which faces +z) looks at its back.
TEST(GltfMaterialFlags, SingleSidedBackFacesAreCulledByTheRasterizerOnly) {
    const std::string dir = test::makeTempDir();
    for (bool doubleSided : {false, true}) {
        json file = test::triangle();
        file["materials"] = {{{"doubleSided", doubleSided}}};
        file["meshes"][0]["primitives"][0]["material"] = 0;
        file["cameras"] = {
            {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
        file["nodes"].push_back({{"camera", 0},
                                 {"translation", {0.3, 0.3, -3.0}},
                                 {"rotation", {0.0, 1.0, 0.0, 0.0}}});  // turned to look along +z
        file["scenes"][0]["nodes"] = {0, 1};
        const std::string path = dir + "/side" + std::to_string(doubleSided) + ".gltf";
        std::ofstream(path) << file.dump();
        Scene scene = importGltfScene(path).scene;
        EXPECT_EQ(scene.materials.at(0).doubleSided, doubleSided);
        scene.camera.width = scene.camera.height = 32;
        const int centre = 16;
        RasterOptions options;
        const Image raster = renderRaster(scene, options).image;
        const Image traced = test::renderWhittedScene(scene, 1);
        EXPECT_NE(traced.at(centre, centre), scene.background);
        if (doubleSided)
            EXPECT_NE(raster.at(centre, centre), scene.background);
        else
            EXPECT_EQ(raster.at(centre, centre), scene.background);
    }
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// normalTexture becomes a tangent-space normal map (shading/relief.h). NormalTangentTest has
// no TANGENT, so snell makes tangents from the uvs; NormalTangentMirrorTest supplies
// MikkTSpace tangents (its README), against which the generated ones are checked: the same
// handedness, and directions close wherever the uv mapping is smooth.
TEST(GltfNormalMaps, NormalTextureIsANormalMapAndGeneratedTangentsMatchTheFilesOnes) {
    const std::string assets = SNELL_SHARED_DIR "/assets/gltf/";
    if (!std::filesystem::exists(assets + "NormalTangentMirrorTest"))
        GTEST_SKIP() << "../shared/assets/gltf is absent";
    for (const char* file : {"NormalTangentTest/glTF/NormalTangentTest.gltf",
                             "NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf"}) {
        const GltfImport imported = importGltfScene(assets + file);
        int mapped = 0;
        for (const Object& o : imported.scene.objects) {
            const Material& m = imported.scene.materials[static_cast<std::size_t>(o.material)];
            if (m.relief.method != ReliefMethod::NormalMap) continue;
            ++mapped;
            EXPECT_GE(m.relief.texture, 0);
            ASSERT_EQ(o.mesh.tangents.size(), o.mesh.positions.size()) << file;
            for (const Vec4& t : o.mesh.tangents) {
                EXPECT_NEAR(glm::length(Vec3(t)), 1.0, 1e-9);
                EXPECT_EQ(std::abs(t.w), 1.0);
            }
            if (std::string(file).find("Mirror") == std::string::npos) continue;
            const std::vector<Vec4> generated =
                generateTangents(o.mesh.positions, o.mesh.normals, o.mesh.uvs, o.mesh.triangles);
            std::size_t close = 0, sameHand = 0;
            for (std::size_t v = 0; v < generated.size(); ++v) {
                close += glm::dot(Vec3(generated[v]), Vec3(o.mesh.tangents[v])) >
                         std::cos(radians(25.0));
                sameHand += generated[v].w == o.mesh.tangents[v].w;
            }
            const double n = static_cast<double>(generated.size());
            std::printf("%s: generated vs file tangents: %.1f%% within 25 deg, %.1f%% same hand\n",
                        o.name.c_str(), 100.0 * close / n, 100.0 * sameHand / n);
            EXPECT_GT(close / n, 0.95);
            EXPECT_GT(sameHand / n, 0.99);
        }
        EXPECT_GT(mapped, 0) << file << ": no normal-mapped object";
    }
}

}  // namespace
}  // namespace snell
