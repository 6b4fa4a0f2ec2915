// Shadows of a cut-out (opacity texture with opacity_cutoff, glTF's MASK) in the rasterizer's
// shadow maps and in the Whitted tracer: a 1 m quad with a 4 x 4 checker of alphas 0 and 1,
// 1 m above a floor, under a spot light 2 m above it. Expected values: a floor point is lit
// exactly when the segment to the light crosses the quad's plane outside the quad or in a
// cut-out texel (geometry: the crossing is L + (P - L) (y_L - 1) / y_L), and with no ambient
// a shadowed floor pixel is exactly black. Where the crossing lies within 2 cm of a texel or
// quad edge either answer is right (the shadow map's texels and bias are a few millimetres).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "snell/raster/rasterizer.h"
#include "snell/scene/scene_textures.h"
#include "test_support.h"

namespace snell {
namespace {

constexpr int kTexels = 4;            // the checker's texels per side
constexpr double kLightHeight = 3.0;  // the spot light at (0, 3, 0); the quad at y = 1
constexpr double kQuadHeight = 1.0;

// Alpha of texel (column i, row j): 1 where i + j is odd. Row 0 is the top of the image, at
// v = 1 (the image lookup's convention, textures/mipmap.cpp).
bool texelOpaque(int i, int j) { return (i + j) % 2 == 1; }

std::string writeChecker(const std::string& folder) {
    const std::string path = folder + "/checker_alpha.png";
    std::vector<unsigned char> texels(kTexels * kTexels * 4, 255);
    for (int j = 0; j < kTexels; ++j)
        for (int i = 0; i < kTexels; ++i)
            texels[static_cast<std::size_t>(4 * (j * kTexels + i) + 3)] =
                texelOpaque(i, j) ? 255 : 0;
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(kTexels, kTexels, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    EXPECT_TRUE(out && out->open(path, spec));
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, texels.data()));
    out->close();
    return path;
}

std::string cutOutScene(const std::string& opacity) {
    return R"({"camera": {"position": [0.3, 4.5, 3.5], "target": [0, 0, 0], "fov": 50,
                          "width": 160, "height": 120},
      "reflection_model": "lecture",
      "materials": {"floor": {"ka": 0, "kd": 0.8, "ks": 0},
                    "leaf": {"ka": 0, "kd": [0.2, 0.6, 0.2], "ks": 0, )" +
           opacity + R"(}},
      "objects": [{"type": "quad", "size": [5, 5], "material": "floor"},
                  {"type": "quad", "name": "leaf", "size": [1, 1], "material": "leaf",
                   "transform": {"translate": [0, 1, 0]}}],
      "lights": [{"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "cutoff": 45,
                  "exponent": 0, "intensity": [4, 4, 4]}]})";
}

// What the light from the spot crosses on its way to the floor point pixel (x, y) sees.
enum class Crossing {
    Skip,     // the pixel sees the quad's square, or the crossing is within 2 cm of an edge
    Outside,  // the segment to the light passes beside the quad
    Cut,      // through a cut-out texel
    Opaque,   // through an opaque texel
};

Crossing crossingAt(const Scene& scene, int x, int y) {
    const ProjectiveCamera camera(scene.camera);
    const CameraRay ray = camera.ray(x + 0.5, y + 0.5);
    const Quad& quad = scene.objects[1].quad;
    auto quadCoordinates = [&](const Vec3& p) {
        const Vec3 local = p - quad.corner;
        return Vec2(glm::dot(local, quad.edgeU) / glm::dot(quad.edgeU, quad.edgeU),
                    glm::dot(local, quad.edgeV) / glm::dot(quad.edgeV, quad.edgeV));
    };
    constexpr double kMargin = 0.02;  // metres in the 1 m quad
    auto inside = [](const Vec2& st, double margin) {
        return std::min({st.x, 1.0 - st.x, st.y, 1.0 - st.y}) > margin;
    };
    const Vec3 seen =
        ray.origin + ray.direction * ((kQuadHeight - ray.origin.y) / ray.direction.y);
    if (inside(quadCoordinates(seen), -kMargin)) return Crossing::Skip;
    const Vec3 floor = ray.origin + ray.direction * (-ray.origin.y / ray.direction.y);
    // On the floor and inside the spot's 45-degree cone (radius 3 m on the floor).
    if (std::max(std::abs(floor.x), std::abs(floor.z)) > 2.4 || std::hypot(floor.x, floor.z) > 2.8)
        return Crossing::Skip;
    const Vec3 light(0.0, kLightHeight, 0.0);
    const Vec2 st = quadCoordinates(light + (floor - light) *
                                                ((kLightHeight - kQuadHeight) / kLightHeight));
    if (!inside(st, -kMargin)) return Crossing::Outside;
    if (!inside(st, kMargin)) return Crossing::Skip;
    const double u = st.x * kTexels, row = (1.0 - st.y) * kTexels;
    if (std::abs(u - std::round(u)) < kMargin * kTexels ||
        std::abs(row - std::round(row)) < kMargin * kTexels)
        return Crossing::Skip;
    return texelOpaque(static_cast<int>(u), static_cast<int>(row)) ? Crossing::Opaque
                                                                   : Crossing::Cut;
}

struct Tally {
    int lit = 0, shadowed = 0, wrong = 0;
};

// Compares every usable floor pixel with `shadowedBy(crossing)`: black exactly when shadowed.
template <typename ShadowedBy>
Tally compare(const Scene& scene, const Image& image, ShadowedBy&& shadowedBy) {
    Tally t;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Crossing c = crossingAt(scene, x, y);
            if (c == Crossing::Skip) continue;
            const bool shadowed = shadowedBy(c);
            (shadowed ? t.shadowed : t.lit) += 1;
            t.wrong += (image.at(x, y) == Color(0.0)) != shadowed;
        }
    return t;
}

Image rasterImage(const Scene& scene) {
    RasterOptions options;
    options.threads = 2;
    return renderRaster(scene, options).image;
}

TEST(RasterCutOutShadow, TheFloorShowsTheCheckerCutOutInRasterAndWhitted) {
    const std::string folder = test::makeTempDir();
    Scene scene = parseScene(cutOutScene(R"("opacity_cutoff": 0.5, "opacity": {"texture": "image",
                                            "file": ")" + writeChecker(folder) +
                                         R"(", "filter": "point", "wrap": "clamp"})"),
                             folder + "/cutout.json");
    decodeTextures(scene);
    for (const auto& [name, image] : {std::pair{"whitted", test::renderWhittedScene(scene, 2)},
                                      std::pair{"raster", rasterImage(scene)}}) {
        int cut = 0;
        const Tally t = compare(scene, image, [&](Crossing c) {
            cut += c == Crossing::Cut;
            return c == Crossing::Opaque;
        });
        // The shadow is 1.5 m on a side, 16 squares of 0.375 m, partly hidden by the quad
        // itself: 265 pixels behind opaque texels and 251 behind cut-out ones are compared.
        EXPECT_GT(t.shadowed, 200) << name;
        EXPECT_GT(cut, 200) << name;
        EXPECT_GT(t.lit, 3000) << name;
        EXPECT_EQ(t.wrong, 0) << name;
    }
}

TEST(RasterCutOutShadow, PartlyTransparentSurfacesCastShadowMapShadowsFromOpacityOneHalf) {
    // Without a cutoff the shadow maps threshold the coverage at 0.5 (docs/raster.md): a
    // constant opacity of 0.7 shadows the whole square, 0.3 none of it.
    for (const double opacity : {0.7, 0.3}) {
        const Scene scene =
            parseScene(cutOutScene("\"opacity\": " + std::to_string(opacity)), "cutout.json");
        const Tally t = compare(scene, rasterImage(scene), [&](Crossing c) {
            return c != Crossing::Outside && opacity >= 0.5;
        });
        EXPECT_GT(t.lit, 3000) << opacity;
        EXPECT_EQ(t.wrong, 0) << opacity;
    }
}

}  // namespace
}  // namespace snell
