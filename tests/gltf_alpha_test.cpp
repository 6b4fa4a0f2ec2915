// glTF alphaMode OPAQUE, MASK and BLEND (glTF 2.0, "Alpha Coverage") onto snell's opacity and
// opacity cutoff (docs/gltf.md, docs/scene-format.md "opacity"), in the Whitted tracer, the
// rasterizer and Monte Carlo. Expected values come from the specification's rule: the
// coverage a = baseColorFactor.a x baseColorTexture.a x COLOR_0.a; BLEND shows
// a E + (1 - a) B over the background B ("over", Porter and Duff 1984), MASK shows E where
// a >= alphaCutoff and B elsewhere, OPAQUE shows E everywhere. The surfaces emit E and reflect
// nothing (no lights, black base colour), so E is exactly what a covered point shows.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gltf_test_files.h"
#include "snell/camera/camera.h"
#include "snell/integrators/path_tracer.h"
#include "snell/materials/bsdf.h"
#include "snell/raster/rasterizer.h"
#include "snell/scene/gltf_loader.h"
#include "test_support.h"

namespace snell {
namespace {

using nlohmann::json;

const Color kBackground(0.25);

// The file's triangle (0,0,0), (1,0,0), (0,1,0) with COLOR_0 (white, float VEC4) of alphas
// `alphas`, an emissive black material of `alphaMode` and baseColorFactor alpha `factorAlpha`.
json alphaTriangle(const std::string& alphaMode, double factorAlpha, const Vec3& alphas,
                   double cutoff = -1.0) {
    json file = test::triangle();
    std::string bytes = test::triangleBytes();  // 44 bytes
    for (int i = 0; i < 3; ++i)
        for (float v : {1.f, 1.f, 1.f, static_cast<float>(alphas[i])}) test::append(bytes, v);
    file["buffers"][0] = test::dataBuffer(bytes);
    file["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 44}, {"byteLength", 48}});
    file["accessors"].push_back(
        {{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC4"}});
    file["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = 2;
    file["meshes"][0]["primitives"][0]["material"] = 0;
    json material = {{"alphaMode", alphaMode},
                     {"emissiveFactor", {1.0, 1.0, 1.0}},
                     {"pbrMetallicRoughness", {{"baseColorFactor", {0.0, 0.0, 0.0, factorAlpha}}}}};
    if (cutoff >= 0.0) material["alphaCutoff"] = cutoff;
    file["materials"] = {material};
    return file;
}

// The file imported, without lights, seen head-on by an orthographic camera framing the unit
// square [0, 1]^2 on 32 x 32 pixels.
Scene importAndFrame(const json& file, const std::string& name) {
    const std::string dir = test::makeTempDir();
    std::ofstream(dir + "/" + name) << file.dump();
    Scene scene = importGltfScene(dir + "/" + name).scene;
    std::filesystem::remove_all(dir);
    scene.lights.clear();
    scene.background = kBackground;
    scene.camera.projection = Projection::Orthographic;
    scene.camera.position = Vec3(0.5, 0.5, 2.0);
    scene.camera.target = Vec3(0.5, 0.5, 0.0);
    scene.camera.up = Vec3(0.0, 1.0, 0.0);
    scene.camera.orthoHeight = 1.0;
    scene.camera.width = scene.camera.height = 32;
    return scene;
}

// Barycentrics (b0, b1, b2) of the triangle at the centre of pixel (x, y): the world point is
// ((x + 0.5) / 32, 1 - (y + 0.5) / 32), and b1 = x, b2 = y for this triangle.
Vec3 pixelBarycentrics(int x, int y) {
    const double wx = (x + 0.5) / 32.0, wy = 1.0 - (y + 0.5) / 32.0;
    return {1.0 - wx - wy, wx, wy};
}

Image rasterImage(const Scene& scene) {
    RasterOptions options;
    options.threads = 1;
    return renderRaster(scene, options).image;
}

TEST(GltfAlpha, ModesBecomeOpacityCutoffAndVertexAlpha) {
    const Vec3 alphas(1.0, 0.0, 0.5);
    {
        const Scene s = importAndFrame(alphaTriangle("BLEND", 0.5, alphas), "blend.gltf");
        const Material& m = s.materials.at(0);
        EXPECT_EQ(m.opacity, 0.5);
        EXPECT_EQ(m.opacityCutoff, 0.0);
        EXPECT_TRUE(m.opacityFromVertexAlpha);
        EXPECT_TRUE(m.partlyTransparent());
        EXPECT_EQ(s.objects.at(0).mesh.alphas, (std::vector<double>{1.0, 0.0, 0.5}));
    }
    {
        // alphaCutoff's default is 0.5 (glTF 2.0, "material.alphaCutoff").
        const Scene s = importAndFrame(alphaTriangle("MASK", 1.0, alphas), "mask.gltf");
        EXPECT_EQ(s.materials.at(0).opacityCutoff, 0.5);
        EXPECT_TRUE(s.materials.at(0).partlyTransparent());
    }
    for (const json& file :
         {alphaTriangle("OPAQUE", 0.5, alphas), alphaTriangle("MASK", 0.5, alphas, 0.0)}) {
        // OPAQUE ignores alpha; a cutoff of 0 keeps every point (alpha >= 0 always).
        const Scene s = importAndFrame(file, "opaque.gltf");
        EXPECT_FALSE(s.materials.at(0).partlyTransparent());
        EXPECT_TRUE(s.objects.at(0).mesh.alphas.empty());
    }
}

// BLEND: a = 0.5 x the interpolated vertex alpha, composited exactly by Whitted and the
// rasterizer.
TEST(GltfAlpha, BlendCompositesFactorTimesVertexAlphaOverTheBackground) {
    const Vec3 alphas(1.0, 0.0, 0.5);
    const Scene scene = importAndFrame(alphaTriangle("BLEND", 0.5, alphas), "blend.gltf");
    const Image images[2] = {test::renderWhittedScene(scene, 1), rasterImage(scene)};
    for (int r = 0; r < 2; ++r) {
        int inside = 0;
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                const Vec3 b = pixelBarycentrics(x, y);
                if (b.x < 0.02) continue;  // outside or on the hypotenuse
                ++inside;
                const double a = 0.5 * glm::dot(b, alphas);
                const double expected = a * 1.0 + (1.0 - a) * kBackground.r;
                EXPECT_NEAR(images[r].at(x, y).r, expected, r == 0 ? 1e-6 : 1e-4)
                    << (r == 0 ? "whitted" : "raster") << " at " << x << ", " << y;
            }
        EXPECT_GT(inside, 400);
    }
}

// MASK: the same coverage thresholded at alphaCutoff 0.3, in all three renderers (Monte Carlo
// too: with a cutoff each surface point is passed or not, never by chance: a cut-out pixel
// shows exactly the background).
TEST(GltfAlpha, MaskCutsOutBelowTheCutoffInEveryRenderer) {
    const Vec3 alphas(1.0, 0.0, 0.5);
    const double cutoff = 0.3;
    const Scene scene = importAndFrame(alphaTriangle("MASK", 1.0, alphas, cutoff), "mask.gltf");
    const Image traced = test::traceOneSamplePerPixel(scene, 3);
    const Image images[3] = {test::renderWhittedScene(scene, 1), rasterImage(scene), traced};
    for (int r = 0; r < 3; ++r) {
        int shown = 0, cut = 0;
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                const Vec3 b = pixelBarycentrics(x, y);
                if (b.x < 0.02) continue;
                const double a = glm::dot(b, alphas);
                if (std::abs(a - cutoff) < 0.02) continue;  // the edge may fall either way
                const bool covered = a >= cutoff;
                (covered ? shown : cut) += 1;
                // Monte Carlo also samples the black surface's Schlick reflection, which
                // grows to a few 1e-5 of the background near grazing angles.
                EXPECT_NEAR(images[r].at(x, y).r, covered ? 1.0 : kBackground.r,
                            r == 2 && covered ? 1e-3 : 1e-7)
                    << "renderer " << r << " at " << x << ", " << y << ", alpha " << a;
            }
        EXPECT_GT(shown, 100);
        EXPECT_GT(cut, 50);
    }
}

// --- AlphaBlendModeTest (shared assets, MANIFEST-sample-assets.md) ---------------------------

const std::string kAssets = std::string(SNELL_SHARED_DIR) + "/assets/gltf/";

// The alpha channel of AlphaBlendLabels.png, read here with OpenImageIO (row 0 at the top, as
// glTF's t = 0).
struct AlphaImage {
    int width = 0, height = 0;
    std::vector<unsigned char> rgba;
    double alpha(double s, double t) const {
        const int i = std::clamp(static_cast<int>(std::floor(s * width)), 0, width - 1);
        const int j = std::clamp(static_cast<int>(std::floor(t * height)), 0, height - 1);
        return rgba[4 * (static_cast<std::size_t>(j) * width + i) + 3] / 255.0;
    }
};

AlphaImage readAlpha(const std::string& path) {
    AlphaImage image;
    auto in = OIIO::ImageInput::open(path);
    if (!in) return image;
    image.width = in->spec().width;
    image.height = in->spec().height;
    if (in->spec().nchannels != 4) return {};
    image.rgba.resize(static_cast<std::size_t>(image.width) * image.height * 4);
    in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, image.rgba.data());
    return image;
}

// The five test quads of AlphaBlendModeTest (OPAQUE at x = -3, BLEND at -1.5, MASK 0.25 at 0,
// MASK 0.5 at 1.5, MASK 0.75 at 3) share one mesh shape: x in [-0.55, 0.55] about the node's
// translation, y in [0.1, 1.97], z = 0, facing +z; their TEXCOORD_0 (from the file) runs
// s = 0.125 .. 0.675 left to right and t = 0.05 .. 0.985 top to bottom, over the label image
// whose alpha the test reads itself. The test imports a copy of the file's JSON (in a temporary
// folder, reading the asset's buffer and image where they are) whose scene holds only the five
// quads and whose sampler is NEAREST (snell's point filter: whole texels, no mip pyramid to
// build); the quads emit 1, so each pixel must show exactly the rule's value.
TEST(GltfAlpha, AlphaBlendModeTestShowsEachModesCoverage) {
    const std::string dir = kAssets + "AlphaBlendModeTest/glTF/";
    if (!std::filesystem::exists(dir + "AlphaBlendModeTest.gltf"))
        GTEST_SKIP() << "no AlphaBlendModeTest in " << kAssets;
    const AlphaImage labels = readAlpha(dir + "AlphaBlendLabels.png");
    ASSERT_EQ(labels.width, 1024);
    json file = json::parse(std::ifstream(dir + "AlphaBlendModeTest.gltf"));
    struct Quad {
        const char* name;
        double x;
        double cutoff;  // -1: BLEND, 0: OPAQUE
    };
    const Quad quads[] = {{"TestOpaque", -3.0, 0.0},
                          {"TestBlend", -1.5, -1.0},
                          {"TestCutoff25", 0.0, 0.25},
                          {"TestCutoffDefault", 1.5, 0.5},
                          {"TestCutoff75", 3.0, 0.75}};
    json nodes = json::array();
    for (std::size_t i = 0; i < file["nodes"].size(); ++i)
        for (const Quad& q : quads)
            if (file["nodes"][i].value("name", "") == q.name) nodes.push_back(i);
    file["scenes"][0]["nodes"] = nodes;
    file["samplers"] = {{{"magFilter", 9728}, {"minFilter", 9728}}};
    for (json& b : file["buffers"]) b["uri"] = dir + b["uri"].get<std::string>();
    for (json& i : file["images"]) i["uri"] = dir + i["uri"].get<std::string>();
    const std::string copy = test::makeTempDir();
    std::ofstream(copy + "/quads.gltf") << file.dump();
    GltfImportOptions options;
    options.allowExternalUris = true;
    Scene scene = importGltfScene(copy + "/quads.gltf", options).scene;
    std::filesystem::remove_all(copy);
    ASSERT_EQ(scene.objects.size(), 5u);
    for (Object& o : scene.objects) {
        Material& m = scene.materials.at(static_cast<std::size_t>(o.material));
        auto* pbr = m.as<PbrMaterial>();
        ASSERT_TRUE(pbr);
        pbr->baseColor = Color(0.0);
        m.textures[static_cast<std::size_t>(ColorSlot::BaseColor)] = -1;  // alpha still read
        m.emission = Color(1.0);
        m.relief = {};
    }
    for (const TextureSpec& t : scene.textures) ASSERT_EQ(t.filter, TextureFilter::Point);
    scene.lights.clear();
    scene.background = kBackground;
    scene.camera.projection = Projection::Orthographic;
    scene.camera.position = Vec3(0.0, 1.035, 5.0);
    scene.camera.target = Vec3(0.0, 1.035, 0.0);
    scene.camera.up = Vec3(0.0, 1.0, 0.0);
    scene.camera.orthoHeight = 2.0;  // 48 pixels a metre
    scene.camera.height = 96;
    scene.camera.width = 360;  // 7.5 m
    const Image images[2] = {test::renderWhittedScene(scene, 1), rasterImage(scene)};
    for (int r = 0; r < 2; ++r) {
        for (const Quad& q : quads) {
            int checked = 0, clear = 0, covered = 0;
            for (int y = 0; y < 96; ++y)
                for (int x = 0; x < 360; ++x) {
                    const double wx = (x + 0.5) / 48.0 - 3.75, wy = 1.035 + 1.0 - (y + 0.5) / 48.0;
                    const double fx = (wx - q.x + 0.55) / 1.1, fy = (1.97 - wy) / 1.87;
                    if (std::min({fx, 1.0 - fx, fy, 1.0 - fy}) < 0.01) continue;
                    const double s = 0.125 + 0.55 * fx, t = 0.05 + 0.935 * fy;
                    // Away from texel edges, where float rounding may pick the neighbour.
                    const double es = s * labels.width - std::floor(s * labels.width);
                    const double et = t * labels.height - std::floor(t * labels.height);
                    if (std::min({es, 1.0 - es, et, 1.0 - et}) < 0.02) continue;
                    const double a = labels.alpha(s, t);
                    double expected = 1.0;
                    if (q.cutoff < 0.0) expected = a + (1.0 - a) * kBackground.r;
                    if (q.cutoff > 0.0) expected = a >= q.cutoff ? 1.0 : kBackground.r;
                    ++checked;
                    clear += expected == kBackground.r;
                    covered += expected == 1.0;
                    EXPECT_NEAR(images[r].at(x, y).r, expected, 1e-6)
                        << (r == 0 ? "whitted " : "raster ") << q.name << " at s " << s << ", t "
                        << t << ", alpha " << a;
                }
            EXPECT_GT(checked, 1000) << q.name;
            // The label image is clear in places and opaque in others: each mask cuts some
            // pixels out and keeps others; the opaque quad keeps all.
            if (q.cutoff > 0.0) {
                EXPECT_GT(clear, 50) << q.name;
                EXPECT_GT(covered, 50) << q.name;
            }
            if (q.cutoff == 0.0) {
                EXPECT_EQ(covered, checked) << q.name;
            }
        }
    }
}

}  // namespace
}  // namespace snell
