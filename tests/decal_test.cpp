// Decals (object "priority") and material "opacity" in the Whitted tracer, the rasterizer and
// Monte Carlo: a coincident decal shows exactly its own colour over its whole area and the
// base outside it, whatever the object order and at 1e3 m from the origin; with equal
// priorities the same setup z-fights (so the tests can fail); opacity blends exactly; shadow
// rays leaving a decal do not find the wall under it. Expected values: the emitted colours
// the scene sets (emission-only materials show exactly their emission, docs/scene-format.md),
// their blend (1 - a) B + a D (the "over" rule, Porter and Duff 1984), and for the shadow test
// the decal rendered without the wall, where nothing can shadow it.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <sstream>

#include "snell/core/error.h"
#include "snell/integrators/path_tracer.h"
#include "snell/integrators/progressive.h"
#include "snell/raster/rasterizer.h"
#include "snell/scene/scene_textures.h"
#include "test_support.h"

namespace snell {
namespace {

const Color kBase(0.2, 0.4, 0.6);
const Color kDecal(0.9, 0.1, 0.05);

std::string vec(const Vec3& v) {
    std::ostringstream s;
    s.precision(17);
    s << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return s.str();
}

struct DecalSetup {
    int basePriority = 0, decalPriority = 1;
    bool decalFirst = false;
    Vec3 offset{0.0};        // the whole scene (camera too) translated by this
    std::string decalExtra;  // more keys of the decal material
    std::string lights;      // the "lights" array's contents
    bool lit = false;        // diffuse materials instead of emission-only ones
    bool withBase = true;
    double decalDepth = 0.0;  // z of the decal's plane (the wall's is 0)
};

// An 8 x 6 m wall (filling the view) in the plane z = 0 (a quad turned up, normal +z) and a 1.3 x
// 0.9 m decal quad in the same plane, seen head-on from 4 m at 64 x 48 pixels.
std::string decalScene(const DecalSetup& s) {
    auto material = [&](const Color& c) {
        return s.lit ? "{\"ka\": 0, \"kd\": " + vec(c) + "}"
                     : "{\"ka\": 0, \"kd\": 0, \"emission\": " + vec(c) + "}";
    };
    std::string decalMaterial = material(kDecal);
    if (!s.decalExtra.empty())
        decalMaterial =
            decalMaterial.substr(0, decalMaterial.size() - 1) + ", " + s.decalExtra + "}";
    const std::string base =
        R"({"type": "quad", "name": "wall", "size": [8, 6], "material": "base", "priority": )" +
        std::to_string(s.basePriority) + R"(, "transform": {"rotate": [90, 0, 0], "translate": )" +
        vec(s.offset) + "}}";
    const std::string decal =
        R"({"type": "quad", "name": "decal", "size": [1.3, 0.9], "material": "decal", "priority": )" +
        std::to_string(s.decalPriority) + R"(, "transform": {"rotate": [90, 0, 0], "translate": )" +
        vec(s.offset + Vec3(0.35, -0.2, s.decalDepth)) + "}}";
    std::string objects = !s.withBase    ? decal
                          : s.decalFirst ? decal + ", " + base
                                         : base + ", " + decal;
    return R"({"camera": {"position": )" + vec(s.offset + Vec3(0, 0, 4)) + R"(, "target": )" +
           vec(s.offset) + R"(, "fov": 45, "width": 64, "height": 48},
      "materials": {"base": )" +
           material(kBase) + R"(, "decal": )" + decalMaterial + R"(},
      "lights": [)" +
           s.lights + R"(], "objects": [)" + objects + "]}";
}

// Where the centre of pixel (x, y) sees the plane of `quad`, in its (s, t) edge coordinates.
Vec2 quadCoordinates(const Scene& scene, const Quad& quad, int x, int y) {
    const ProjectiveCamera camera(scene.camera);
    const Vec3 d = camera.ray(x + 0.5, y + 0.5).direction;
    const Vec3 n = glm::cross(quad.edgeU, quad.edgeV);
    const double t = glm::dot(n, quad.corner - camera.position) / glm::dot(n, d);
    const Vec3 local = camera.position + t * d - quad.corner;
    return {glm::dot(local, quad.edgeU) / glm::dot(quad.edgeU, quad.edgeU),
            glm::dot(local, quad.edgeV) / glm::dot(quad.edgeV, quad.edgeV)};
}

// Whether the pixel centre is inside the decal (1), outside it (0), or within 1e-6 of its
// edge, where either answer is right (-1).
int insideDecal(const Scene& scene, int x, int y) {
    const Quad& decal = scene.objects[scene.objects[0].name == "decal" ? 0 : 1].quad;
    const Vec2 st = quadCoordinates(scene, decal, x, y);
    const double margin = 1e-6;
    const double inner = std::min({st.x, 1.0 - st.x, st.y, 1.0 - st.y});
    if (inner > margin) return 1;
    if (inner < -margin) return 0;
    return -1;
}

Image rasterImage(const Scene& scene, Shading shading = Shading::Phong) {
    RasterOptions options;
    options.threads = 2;
    options.shading = shading;
    return renderRaster(scene, options).image;
}

struct Counts {
    int decalPixels = 0, decalShown = 0, baseWrong = 0, decalWrong = 0;
};

// Counts the pixels inside the decal that show `inside` exactly and those outside that do
// not show the base exactly.
Counts countColours(const Scene& scene, const Image& image, const Color& inside) {
    Counts c;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const int where = insideDecal(scene, x, y);
            const Color got = image.at(x, y);
            if (where == 1) {
                ++c.decalPixels;
                if (got == Color(glm::vec3(inside)))
                    ++c.decalShown;
                else
                    ++c.decalWrong;
            } else if (where == 0 && got != Color(glm::vec3(kBase))) {
                ++c.baseWrong;
            }
        }
    return c;
}

struct Case {
    bool decalFirst;
    Vec3 offset;
};

const Case kCases[] = {{false, Vec3(0.0)},
                       {true, Vec3(0.0)},
                       {false, Vec3(1000.0, -700.0, 600.0)},
                       {true, Vec3(1000.0, -700.0, 600.0)}};

TEST(Decal, CoplanarDecalShowsExactlyItsColourInBothRenderersAnyOrderFarFromTheOrigin) {
    for (const Case& c : kCases) {
        DecalSetup setup;
        setup.decalFirst = c.decalFirst;
        setup.offset = c.offset;
        const Scene scene = parseScene(decalScene(setup), "decal.json");
        for (int renderer = 0; renderer < 2; ++renderer) {
            const Image image =
                renderer == 0 ? test::renderWhittedScene(scene, 2) : rasterImage(scene);
            const Counts n = countColours(scene, image, kDecal);
            SCOPED_TRACE(std::string(renderer == 0 ? "whitted" : "raster") +
                         (c.decalFirst ? ", decal first" : ", wall first") + ", offset " +
                         vec(c.offset));
            EXPECT_GT(n.decalPixels, 200);  // about 1.3 x 0.9 m of 4.4 x 3.3 m seen
            EXPECT_EQ(n.decalWrong, 0);
            EXPECT_EQ(n.baseWrong, 0);
        }
    }
}

TEST(Decal, EveryRasterShadingModeKeepsThePriority) {
    for (const Case& c : kCases) {
        DecalSetup setup;
        setup.decalFirst = c.decalFirst;
        setup.offset = c.offset;
        const Scene scene = parseScene(decalScene(setup), "decal.json");
        for (Shading shading : {Shading::Flat, Shading::Gouraud}) {
            const Counts n = countColours(scene, rasterImage(scene, shading), kDecal);
            EXPECT_EQ(n.decalWrong, 0) << toString(shading);
            EXPECT_EQ(n.baseWrong, 0) << toString(shading);
        }
    }
}

TEST(Decal, PriorityBelowTheWallHidesTheDecal) {
    // The same scene with the priorities swapped: the wall wins everywhere.
    for (const Case& c : kCases) {
        DecalSetup setup;
        setup.basePriority = 2;
        setup.decalPriority = -1;
        setup.decalFirst = c.decalFirst;
        setup.offset = c.offset;
        const Scene scene = parseScene(decalScene(setup), "decal.json");
        for (const Image& image : {test::renderWhittedScene(scene, 2), rasterImage(scene)}) {
            const Counts n = countColours(scene, image, kBase);
            EXPECT_EQ(n.decalWrong, 0);
            EXPECT_EQ(n.baseWrong, 0);
        }
    }
}

TEST(Decal, WithEqualPrioritiesTheSameSetupZFights) {
    // Without priorities the coincident surfaces are decided by rounding and drawing order: in
    // at least one object order (at the origin or far from it) part of the decal is hidden.
    // This is what the priority tests above would see if the priority were ignored.
    for (int renderer = 0; renderer < 2; ++renderer) {
        int hidden = 0;
        for (const Case& c : kCases) {
            DecalSetup setup;
            setup.decalPriority = 0;
            setup.decalFirst = c.decalFirst;
            setup.offset = c.offset;
            const Scene scene = parseScene(decalScene(setup), "decal.json");
            const Image image =
                renderer == 0 ? test::renderWhittedScene(scene, 2) : rasterImage(scene);
            hidden += countColours(scene, image, kDecal).decalWrong;
        }
        EXPECT_GT(hidden, 0) << (renderer == 0 ? "whitted" : "raster");
    }
}

TEST(Decal, HalfOpaqueDecalIsTheExactMixInBothRenderers) {
    // (1 - 0.5) base + 0.5 decal, in double; the image stores float.
    const Color mix = 0.5 * kBase + 0.5 * kDecal;
    for (const Case& c : kCases) {
        DecalSetup setup;
        setup.decalFirst = c.decalFirst;
        setup.offset = c.offset;
        setup.decalExtra = "\"opacity\": 0.5";
        const Scene scene = parseScene(decalScene(setup), "decal.json");
        for (const Image& image : {test::renderWhittedScene(scene, 2), rasterImage(scene)}) {
            const Counts n = countColours(scene, image, mix);
            EXPECT_GT(n.decalPixels, 200);
            EXPECT_EQ(n.decalWrong, 0);
            EXPECT_EQ(n.baseWrong, 0);
        }
    }
}

TEST(Decal, ZeroOpacityDecalIsInvisible) {
    DecalSetup setup;
    setup.decalExtra = "\"opacity\": 0";
    const Scene scene = parseScene(decalScene(setup), "decal.json");
    for (const Image& image : {test::renderWhittedScene(scene, 2), rasterImage(scene)}) {
        const Counts n = countColours(scene, image, kBase);
        EXPECT_EQ(n.decalWrong, 0);
        EXPECT_EQ(n.baseWrong, 0);
    }
}

TEST(Decal, MonteCarloPassesHalfTheRaysThroughAHalfOpaqueDecal) {
    // Each sample sees the decal with probability 0.5: after N samples a pixel's mean is
    // base + (decal - base) k / N with k ~ Binomial(N, 0.5); over the decal's ~300 pixels of
    // 64 samples, the mean of all of them is within 4 standard errors of the mix.
    DecalSetup setup;
    setup.decalExtra = "\"opacity\": 0.5";
    Scene scene = parseScene(decalScene(setup), "decal.json");
    scene.camera.samplesPerPixel = 64;
    const Accel accel(scene);
    const PathTracer tracer(scene, accel);
    const ProjectiveCamera camera(scene.camera);
    double sum = 0.0;
    int pixels = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            if (insideDecal(scene, x, y) != 1) continue;
            for (int i = 0; i < 64; ++i) {
                SampleStream stream(7, static_cast<std::uint64_t>(y * 64 + x),
                                    static_cast<std::uint64_t>(i));
                PathContext context;
                const Color L = tracer.radiance(
                    camera.position, camera.ray(x + 0.5, y + 0.5).direction, stream, context);
                sum += L.r;
            }
            ++pixels;
        }
    const double samples = 64.0 * pixels;
    const double mean = sum / samples;
    const double expected = 0.5 * (kBase.r + kDecal.r);
    const double standardError = 0.5 * std::abs(kDecal.r - kBase.r) / std::sqrt(samples);
    EXPECT_NEAR(mean, expected, 4.0 * standardError);
}

TEST(Decal, MonteCarloSeesTheHigherPriority) {
    for (const Case& c : kCases) {
        DecalSetup setup;
        setup.decalFirst = c.decalFirst;
        setup.offset = c.offset;
        const Scene scene = parseScene(decalScene(setup), "decal.json");
        const Accel accel(scene);
        const PathTracer tracer(scene, accel);
        const ProjectiveCamera camera(scene.camera);
        int wrong = 0;
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 64; ++x) {
                const int where = insideDecal(scene, x, y);
                if (where < 0) continue;
                SampleStream stream(1, static_cast<std::uint64_t>(y * 64 + x), 0);
                PathContext context;
                const Color L = tracer.radiance(
                    camera.position, camera.ray(x + 0.5, y + 0.5).direction, stream, context);
                wrong += L != (where == 1 ? kDecal : kBase);
            }
        EXPECT_EQ(wrong, 0);
    }
}

TEST(Decal, ShadowRaysFromADecalDoNotFindTheWallUnderIt) {
    // A point light 8 degrees above the wall's plane (grazing, where a shadow ray from a decal
    // lying a rounding behind the wall would start under it): the lit decal must equal the
    // decal rendered alone, which nothing can shadow.
    // The decal lies in the wall's plane, or 1e-5 m behind it: within the coincidence
    // tolerance (16 eps_f (|p - c| + L) = 1.9e-5 m here, L = 8 m the wall's edge) so the
    // priority still shows it, but beyond the spawn offset (8 eps_f (|p - c| + 1.3 m), about
    // 3e-6 m), so a shadow ray started from the decal alone would start inside the wall.
    for (const Case& c : kCases) {
        for (const double depth : {0.0, -1e-5}) {
            for (const std::string extra : {"", "\"opacity\": 0.5"}) {
                DecalSetup setup;
                setup.decalDepth = depth;
                setup.lit = true;
                setup.decalFirst = c.decalFirst;
                setup.offset = c.offset;
                setup.decalExtra = extra;
                const Vec3 light = c.offset + Vec3(-6.0, 0.5, 6.0 * std::tan(radians(8.0)));
                setup.lights = R"({"type": "point", "position": )" + vec(light) +
                               R"(, "intensity": 20, "attenuation": "none"})";
                const Scene scene = parseScene(decalScene(setup), "decal.json");
                setup.withBase = false;
                const Scene alone = parseScene(decalScene(setup), "alone.json");
                setup.withBase = true;
                setup.decalExtra = "";
                setup.lit = true;
                for (int renderer = 0; renderer < 2; ++renderer) {
                    const Image image =
                        renderer == 0 ? test::renderWhittedScene(scene, 2) : rasterImage(scene);
                    const Image reference =
                        renderer == 0 ? test::renderWhittedScene(alone, 2) : rasterImage(alone);
                    int compared = 0, darker = 0;
                    for (int y = 0; y < 48; ++y)
                        for (int x = 0; x < 64; ++x) {
                            if (insideDecal(scene, x, y) != 1) continue;
                            ++compared;
                            const Color ref = reference.at(x, y);
                            ASSERT_GT(ref.r, 0.01);  // the decal is lit
                            // Opaque: exactly the decal alone; half opaque: half of it plus half
                            // the lit wall, never less than the decal's half.
                            if (extra.empty())
                                darker += image.at(x, y) != ref;
                            else
                                darker += image.at(x, y).r < 0.5 * ref.r - 1e-6;
                        }
                    EXPECT_GT(compared, 200);
                    EXPECT_EQ(darker, 0) << (renderer == 0 ? "whitted" : "raster") << " " << extra
                                         << " offset " << vec(c.offset) << " depth " << depth;
                }
            }
        }
    }
}

// A 2 x 1 PNG: the left texel clear (alpha 0), the right one opaque, both white.
std::string writeAlphaTexture(const std::string& folder) {
    const std::string path = folder + "/alpha.png";
    const std::vector<unsigned char> texels = {255, 255, 255, 0, 255, 255, 255, 255};
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(2, 1, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    EXPECT_TRUE(out && out->open(path, spec));
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, texels.data()));
    out->close();
    return path;
}

TEST(Decal, OpacityTextureAlphaCutsTheDecalOut) {
    // The decal's u runs along its width: the left half (alpha 0) shows the wall, the right
    // half (alpha 1) the decal (point filter: one texel per half).
    const std::string folder = test::makeTempDir();
    const std::string texture = writeAlphaTexture(folder);
    DecalSetup setup;
    setup.decalExtra = R"("opacity": {"texture": "image", "file": ")" + texture +
                       R"(", "filter": "point", "wrap": "clamp"})";
    Scene scene = parseScene(decalScene(setup), folder + "/decal.json");
    decodeTextures(scene);
    const Quad& decal = scene.objects[1].quad;
    for (const Image& image : {test::renderWhittedScene(scene, 2), rasterImage(scene)}) {
        int wrong = 0, right = 0;
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 64; ++x) {
                if (insideDecal(scene, x, y) != 1) continue;
                const double s = quadCoordinates(scene, decal, x, y).x;
                if (std::abs(s - 0.5) < 1e-6) continue;
                const Color expected = s > 0.5 ? kDecal : kBase;
                wrong += image.at(x, y) != Color(glm::vec3(expected));
                right += s > 0.5;
            }
        EXPECT_GT(right, 100);
        EXPECT_EQ(wrong, 0);
    }
}

// A 4 x 1 PNG, white, of alphas 0.2, 0.4, 0.6, 0.8 left to right.
std::string writeAlphaRamp(const std::string& folder) {
    const std::string path = folder + "/ramp.png";
    std::vector<unsigned char> texels(16, 255);
    const unsigned char alphas[4] = {51, 102, 153, 204};
    for (int i = 0; i < 4; ++i) texels[4 * i + 3] = alphas[i];
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(4, 1, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    EXPECT_TRUE(out && out->open(path, spec));
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, texels.data()));
    out->close();
    return path;
}

TEST(Decal, OpacityCutoffMakesCoverageAllOrNothingInEveryRenderer) {
    // opacity_cutoff 0.5 (glTF's MASK): the ramp's texels 0.2 and 0.4 (s < 0.5) are cut out
    // and show the wall exactly, 0.6 and 0.8 (s > 0.5) show the decal exactly, as if opaque;
    // Monte Carlo too, whose sample of a cut-out is never random.
    const std::string folder = test::makeTempDir();
    DecalSetup setup;
    setup.decalExtra = R"("opacity_cutoff": 0.5, "opacity": {"texture": "image", "file": ")" +
                       writeAlphaRamp(folder) + R"(", "filter": "point", "wrap": "clamp"})";
    Scene scene = parseScene(decalScene(setup), folder + "/decal.json");
    decodeTextures(scene);
    EXPECT_EQ(scene.materials[1].opacityCutoff, 0.5);
    const Image traced = test::traceOneSamplePerPixel(scene, 5);
    const Quad& decal = scene.objects[1].quad;
    for (const Image& image : {test::renderWhittedScene(scene, 2), rasterImage(scene), traced}) {
        int wrong = 0, kept = 0, cut = 0;
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 64; ++x) {
                if (insideDecal(scene, x, y) != 1) continue;
                const double s = quadCoordinates(scene, decal, x, y).x;
                if (std::abs(s - 0.5) < 1e-6) continue;
                wrong += image.at(x, y) != Color(glm::vec3(s > 0.5 ? kDecal : kBase));
                (s > 0.5 ? kept : cut) += 1;
            }
        EXPECT_GT(kept, 100);
        EXPECT_GT(cut, 100);
        EXPECT_EQ(wrong, 0);
    }
    // A constant opacity against the cutoff: 0.6 >= 0.5 is opaque, 0.4 is absent.
    for (const double opacity : {0.6, 0.4}) {
        setup.decalExtra = "\"opacity_cutoff\": 0.5, \"opacity\": " + std::to_string(opacity);
        const Scene constant = parseScene(decalScene(setup), "decal.json");
        EXPECT_EQ(constant.materials[1].partlyTransparent(), opacity < 0.5);
        const Counts n = countColours(constant, test::renderWhittedScene(constant, 2),
                                      opacity > 0.5 ? kDecal : kBase);
        EXPECT_EQ(n.decalWrong, 0) << opacity;
        EXPECT_EQ(n.baseWrong, 0) << opacity;
    }
}

TEST(Decal, SceneKeysAreChecked) {
    auto load = [](const std::string& objectKey, const std::string& materialKey) {
        return parseScene(R"({"materials": {"m": {"kd": 0.5)" + materialKey +
                              R"(}}, "objects": [{"type": "sphere", "material": "m")" + objectKey +
                              "}]}",
                          "keys.json");
    };
    EXPECT_EQ(load(", \"priority\": 3", "").objects[0].priority, 3);
    EXPECT_EQ(load("", ", \"opacity\": 0.25").materials[0].opacity, 0.25);
    EXPECT_THROW(load(", \"priority\": 1.5", ""), UserError);
    EXPECT_THROW(load(", \"priority\": \"high\"", ""), UserError);
    EXPECT_THROW(load("", ", \"opacity\": 1.5"), UserError);
    EXPECT_THROW(load("", ", \"opacity\": -0.1"), UserError);
    EXPECT_EQ(load("", R"(, "opacity": 0.3, "opacity_cutoff": 0.25)").materials[0].opacityCutoff,
              0.25);
    EXPECT_THROW(load("", R"(, "opacity_cutoff": 0.5)"), UserError);  // nothing to threshold
    EXPECT_THROW(load("", R"(, "opacity": 0.3, "opacity_cutoff": 1.5)"), UserError);
    EXPECT_THROW(load("", R"(, "opacity": 0.3, "opacity_cutoff": "half")"), UserError);
    EXPECT_THROW(load("", R"(, "opacity": {"texture": "checker", "colors": [0, 1]})"), UserError);
}

TEST(Decal, PlanAndInfoSayWhatRuns) {
    DecalSetup setup;
    setup.decalExtra = "\"opacity\": 0.5";
    const Scene scene = parseScene(decalScene(setup), "decal.json");
    const Plan plan = makePlan(scene);
    EXPECT_TRUE(plan.priorities);
    EXPECT_TRUE(plan.opacity);
    std::ostringstream info;
    printPlan(info, scene, plan);
    EXPECT_NE(info.str().find("priority 1"), std::string::npos) << info.str();
    EXPECT_NE(info.str().find("opacity 0.5"), std::string::npos) << info.str();
    EXPECT_NE(info.str().find("[run]  decals"), std::string::npos) << info.str();
    EXPECT_FALSE(rendererLimitations(scene, Renderer::Raster).empty());
    const Plan plain = makePlan(parseScene(R"({"objects": [{"type": "sphere"}]})", "plain.json"));
    EXPECT_FALSE(plain.priorities || plain.opacity);
}

}  // namespace
}  // namespace snell
