// Crops (`snell render --crop X0:X1,Y0:Y1`) and their merge: a crop's pixels are bitwise
// the same pixels of the full render in every renderer, and `snell merge` assembles crops and
// sample ranges into the single render, refusing gaps, overlaps and foreign parts.
//
// The expected values are the full render itself: every pixel of a crop is compared, as float
// bits, with the pixel at the same place in the full image (and, for Monte Carlo, each pixel's
// Welford statistics and sample count), so a crop that shifted the camera, the pixel footprints
// or the random keys by one pixel, or cut the tiles or shadow maps differently, fails.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "snell/accel/accel.h"
#include "snell/core/error.h"
#include "snell/image/crop.h"
#include "snell/image/film.h"
#include "snell/integrators/progressive.h"
#include "snell/integrators/render.h"
#include "snell/integrators/render_parts.h"
#include "snell/raster/rasterizer.h"
#include "snell/scene/plan.h"
#include "snell/scene/scene_loader.h"
#include "test_support.h"

namespace snell {
namespace {

std::string scenePath(const std::string& name) {
    return std::string(SNELL_SOURCE_DIR) + "/scenes/" + name;
}

// Pixels of `crop` that differ in any bit from the same pixels of `full`.
int differingPixels(const Image& full, const PixelRect& crop, const Image& part) {
    EXPECT_EQ(part.width, crop.width());
    EXPECT_EQ(part.height, crop.height());
    int differing = 0;
    for (int y = crop.y0; y < crop.y1; ++y)
        for (int x = crop.x0; x < crop.x1; ++x) {
            const std::size_t a = 3 * (static_cast<std::size_t>(y) * full.width + x);
            const std::size_t b =
                3 * (static_cast<std::size_t>(y - crop.y0) * part.width + (x - crop.x0));
            if (std::memcmp(&full.pixels[a], &part.pixels[b], 3 * sizeof(float)) != 0) ++differing;
        }
    return differing;
}

bool sameBits(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// Crops that start and end inside 16x16 tiles, a one-pixel column and a corner.
const PixelRect kCrops[] = {{7, 29, 5, 23}, {0, 1, 0, 36}, {31, 48, 20, 36}};

TEST(Crop, ParsesHalfOpenRangesAndRefusesMalformedOnes) {
    const PixelRect crop = parseCrop("7:29,5:23");
    EXPECT_EQ(crop, (PixelRect{7, 29, 5, 23}));
    EXPECT_EQ(crop.width(), 22);  // columns 7..28: X1 is one past the last, as in --sample-range
    EXPECT_EQ(crop.height(), 18);
    EXPECT_EQ(toString(crop), "7:29,5:23");
    for (const char* bad :
         {"", "7:29", "7:29,5", "7:29;5:23", "a:b,c:d", "-1:4,0:4", "0:4,0:4x", " 0:4,0:4",
          "0:4,,0:4", "1e2:3,0:4", "0:4,0:4,0:4", "0:9999999999,0:4"}) {
        try {
            parseCrop(bad);
            ADD_FAILURE() << "accepted \"" << bad << "\"";
        } catch (const UserError& e) {
            EXPECT_NE(std::string(e.what()).find("X0:X1,Y0:Y1"), std::string::npos) << e.what();
        }
    }
    for (const char* empty : {"5:5,0:4", "6:5,0:4", "0:4,3:3"}) {
        try {
            parseCrop(empty);
            ADD_FAILURE() << "accepted \"" << empty << "\"";
        } catch (const UserError& e) {
            EXPECT_NE(std::string(e.what()).find("is empty"), std::string::npos) << e.what();
        }
    }
    EXPECT_NO_THROW(checkCropInside({0, 48, 0, 36}, 48, 36));
    try {
        checkCropInside({40, 49, 0, 36}, 48, 36);
        ADD_FAILURE() << "a crop past the right edge was accepted";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("outside the 48x36 image"), std::string::npos)
            << e.what();
    }
}

TEST(Crop, WhittedCropsAreTheFullRendersPixelsBitwise) {
    // Textures read through pixel footprints, an environment, a mirror and glass; 4 jittered
    // samples a pixel, whose keys are the pixel's index in the full image.
    Scene scene = loadScene(scenePath("checker_floor.json"));
    scene.camera.width = 48;
    scene.camera.height = 36;
    scene.camera.samplesPerPixel = 4;
    const Plan plan = makePlan(scene);
    ASSERT_TRUE(plan.footprints);
    const Accel accel(scene);
    RenderOptions options;
    options.seed = 5;
    const RenderResult full = renderWhitted(scene, accel, plan, options);
    for (const PixelRect& crop : kCrops) {
        options.crop = crop;
        const RenderResult part = renderWhitted(scene, accel, plan, options);
        EXPECT_EQ(differingPixels(full.image, crop, part.image), 0) << crop;
        EXPECT_TRUE(part.complete());
    }
    // 7:29,5:23 meets 2 x 2 of the full image's 16x16 tiles.
    options.crop = kCrops[0];
    EXPECT_EQ(renderWhitted(scene, accel, plan, options).tileCount, 4);
}

TEST(Crop, RasterCropsAreTheFullRendersPixelsBitwise) {
    // The default scene: point, spot and distant lights, each with its shadow map (a cube map
    // for the point light), in all three shading modes.
    Scene scene = defaultScene();
    scene.camera.width = 48;
    scene.camera.height = 36;
    for (const Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        RasterOptions options;
        options.shading = shading;
        options.shadowMaps.size = 256;
        const RasterResult full = renderRaster(scene, options);
        ASSERT_GT(full.stats.shadowViews, 0);
        for (const PixelRect& crop : kCrops) {
            options.crop = crop;
            const RasterResult part = renderRaster(scene, options);
            EXPECT_EQ(differingPixels(full.image, crop, part.image), 0)
                << toString(shading) << " " << crop;
            EXPECT_EQ(part.stats.shadowViews, full.stats.shadowViews);
        }
    }
}

TEST(Crop, MonteCarloCropsHoldTheFullRendersSamplesBitwise) {
    Scene scene = loadScene(scenePath("frosted_sphere.json"));
    scene.camera.width = 48;
    scene.camera.height = 36;
    const Accel accel(scene);
    ProgressiveOptions options;
    options.seed = 9;
    options.sampleBegin = 5;  // with --sample-range 5:13 too
    options.maxSpp = 8;
    const ProgressiveResult full = renderProgressive(scene, accel, options);
    for (const PixelRect& crop : kCrops) {
        options.crop = crop;
        const ProgressiveResult part = renderProgressive(scene, accel, options);
        ASSERT_EQ(part.film.width(), crop.width());
        ASSERT_EQ(part.film.height(), crop.height());
        EXPECT_EQ(part.sampleBegin, 5u);
        EXPECT_EQ(part.sampleEnd, 13u);
        int differing = 0;
        for (int y = crop.y0; y < crop.y1; ++y)
            for (int x = crop.x0; x < crop.x1; ++x) {
                const PixelStats& a = full.film.pixel(static_cast<std::size_t>(y) * 48 + x);
                const PixelStats& b = part.film.pixel(
                    static_cast<std::size_t>(y - crop.y0) * crop.width() + (x - crop.x0));
                if (a.n != b.n || std::memcmp(&a.mean, &b.mean, sizeof a.mean) != 0 ||
                    std::memcmp(&a.m2, &b.m2, sizeof a.m2) != 0)
                    ++differing;
            }
        EXPECT_EQ(differing, 0) << crop;
    }
}

TEST(Crop, ExrFilesCarryTheCropAsDataWindowInTheDisplayWindow) {
    const std::string dir = test::makeTempDir();
    Image image(3, 2);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = 0.25f * i;
    ImageMetadata metadata;
    metadata.attributes = {{"snell:integrator", "whitted"}};
    metadata.crop = CropWindow{{5, 8, 1, 3}, 10, 4};
    writeImage(dir + "/crop.exr", image, metadata);
    // OpenEXR's own view of the file (data window max is inclusive).
    const ImageMetadata header = readExrMetadata(dir + "/crop.exr");
    ASSERT_TRUE(header.crop.has_value());
    EXPECT_EQ(header.crop->rect, (PixelRect{5, 8, 1, 3}));
    EXPECT_EQ(header.crop->fullWidth, 10);
    EXPECT_EQ(header.crop->fullHeight, 4);
    ImageMetadata read;
    const Image back = readImage(dir + "/crop.exr", &read);
    EXPECT_TRUE(sameBits(back, image));
    ASSERT_TRUE(read.crop.has_value());
    EXPECT_EQ(read.crop->rect, (PixelRect{5, 8, 1, 3}));
    // A whole image has no crop.
    writeImage(dir + "/whole.exr", image);
    EXPECT_FALSE(readExrMetadata(dir + "/whole.exr").crop.has_value());
    std::filesystem::remove_all(dir);
}

// checkPartCoverage on layouts of a 64x48 image; the expected rectangles are the ones drawn.
TEST(PartCoverage, TilesAndRangesThatCoverOnceAreAcceptedAndOthersNamed) {
    const auto expectError = [](const std::vector<RenderPart>& parts, bool sampled,
                                const std::string& expected) {
        try {
            checkPartCoverage(parts, 64, 48, sampled);
            ADD_FAILURE() << "accepted, expected: " << expected;
        } catch (const UserError& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        }
    };
    const std::vector<RenderPart> tiles = {{"a", {0, 32, 0, 24}, {0, 1}},
                                           {"b", {32, 64, 0, 24}, {0, 1}},
                                           {"c", {0, 32, 24, 48}, {0, 1}},
                                           {"d", {32, 64, 24, 48}, {0, 1}}};
    const SampleRange once = checkPartCoverage(tiles, 64, 48, false);
    EXPECT_EQ(once.begin, 0u);
    EXPECT_EQ(once.end, 1u);
    // Tile d missing: exactly its rectangle.
    expectError({tiles[0], tiles[1], tiles[2]}, false, "missing pixels 32:64,24:48");
    // b and c gone: the first gap in row-major order, grown to its largest rectangle.
    expectError({tiles[0], tiles[3]}, false, "missing pixels 32:64,0:24");
    // A strip that reaches into its neighbour.
    expectError({tiles[0], {"wide", {16, 64, 0, 24}, {0, 1}}, tiles[2], tiles[3]}, false,
                "overlapping parts: a (pixels 0:32,0:24) and wide (pixels 16:64,0:24) both hold "
                "pixels 16:32,0:24");
    // Two tiles x two sample ranges, and a tile in one range next to two halves.
    std::vector<RenderPart> sampled = {{"l0", {0, 32, 0, 48}, {0, 16}},
                                       {"l1", {0, 32, 0, 48}, {16, 40}},
                                       {"r0", {32, 64, 0, 48}, {0, 16}},
                                       {"r1", {32, 64, 0, 48}, {16, 40}}};
    const SampleRange all = checkPartCoverage(sampled, 64, 48, true);
    EXPECT_EQ(all.begin, 0u);
    EXPECT_EQ(all.end, 40u);
    EXPECT_NO_THROW(
        checkPartCoverage({sampled[0], sampled[1], {"r", {32, 64, 0, 48}, {0, 40}}}, 64, 48, true));
    expectError({sampled[0], sampled[1], sampled[2]}, true,
                "missing samples 16:40 of pixels 32:64,0:48: r0 ends at 16");
    expectError({sampled[0], sampled[1], sampled[3]}, true,
                "missing samples 0:16 of pixels 32:64,0:48: r1 starts at 16");
    expectError({sampled[0], sampled[1], sampled[2], {"r1", {32, 64, 0, 48}, {20, 40}}}, true,
                "missing samples 16:20 of pixels 32:64,0:48: r0 ends at 16 but r1 starts at 20");
    expectError({sampled[0], sampled[1], sampled[2], sampled[3], {"x", {40, 48, 8, 16}, {30, 50}}},
                true,
                "overlapping sample ranges: r1 has 16:40 and x has 30:50 of pixels 40:48,8:16");
    // A part outside the image.
    expectError({{"big", {0, 65, 0, 48}, {0, 1}}}, false, "not inside the 64x48 image");
}

class CropCli : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = test::makeTempDir(); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    // Renders `scene` at 40x30 into dir_/out.
    test::CommandResult render(const std::string& scene, const std::string& extra,
                               const std::string& out) {
        return test::runSnell("render " + scenePath(scene) +
                              " --width 40 --height 30 --threads 2 " + extra + " -o " + path(out));
    }
    test::CommandResult merge(const std::vector<std::string>& parts, const std::string& out) {
        std::string line = "merge";
        for (const std::string& part : parts) line.append(" ").append(path(part));
        return test::runSnell(line + " -o " + path(out));
    }
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string dir_;
};

// Four tiles (not tile-aligned) of a Whitted render of glass (refraction, total internal
// reflection) with 4 jittered samples a pixel, and two
// of a raster render with shadow maps, merge into files whose pixels are bitwise the full
// renders'.
TEST_F(CropCli, WhittedAndRasterTilesMergeBitwiseIntoTheFullRender) {
    const std::string whitted = "--spp 4 --seed 3";
    ASSERT_EQ(render("glass_bench.json", whitted, "full.exr").exitCode, 0);
    const char* tiles[] = {"0:17,0:13", "17:40,0:13", "0:17,13:30", "17:40,13:30"};
    std::vector<std::string> parts;
    for (int i = 0; i < 4; ++i) {
        const std::string name = "tile" + std::to_string(i) + ".exr";
        const auto r = render("glass_bench.json", whitted + " --crop " + tiles[i], name);
        ASSERT_EQ(r.exitCode, 0) << r.output;
        parts.push_back(name);
    }
    EXPECT_NE(render("glass_bench.json", whitted + " --crop 0:17,0:13", "tile0.png")
                  .output.find("17x13 crop 0:17,0:13 of 40x30"),
              std::string::npos);
    EXPECT_EQ(readImage(path("tile0.png")).width, 17);  // a PNG holds just the crop
    const auto merged = merge({parts[3], parts[1], parts[0], parts[2]}, "merged.exr");
    ASSERT_EQ(merged.exitCode, 0) << merged.output;
    EXPECT_TRUE(sameBits(readImage(path("merged.exr")), readImage(path("full.exr"))));
    EXPECT_FALSE(readExrMetadata(path("merged.exr")).crop.has_value());

    ASSERT_EQ(test::runSnell("render --mode raster --width 40 --height 30 --shadow-map-size 256 "
                             "-o " +
                             path("raster.exr"))
                  .exitCode,
              0);
    for (const auto& [crop, name] :
         {std::pair{"0:40,0:11", "top.exr"}, {"0:40,11:30", "bottom.exr"}})
        ASSERT_EQ(test::runSnell(std::string("render --mode raster --width 40 --height 30 "
                                             "--shadow-map-size 256 --crop ") +
                                 crop + " -o " + path(name))
                      .exitCode,
                  0);
    ASSERT_EQ(merge({"bottom.exr", "top.exr"}, "raster_merged.exr").exitCode, 0);
    EXPECT_TRUE(sameBits(readImage(path("raster_merged.exr")), readImage(path("raster.exr"))));
}

// Two tiles x two sample ranges of a frosted sphere merge into the 24-spp render within one
// float32 ulp, as two sample ranges of the whole image do (tests/merge_test.cpp).
TEST_F(CropCli, TwoTilesTimesTwoSampleRangesMergeIntoTheFullMonteCarloRender) {
    ASSERT_EQ(render("frosted_sphere.json", "--spp 24", "full.exr").exitCode, 0);
    for (const auto& [crop, tile] : {std::pair{"0:40,0:14", "top"}, {"0:40,14:30", "bottom"}})
        for (const auto& [range, samples] : {std::pair{"0:9", "a"}, {"9:24", "b"}})
            ASSERT_EQ(render("frosted_sphere.json",
                             std::string("--crop ") + crop + " --sample-range " + range,
                             std::string(tile) + "_" + samples + ".exr")
                          .exitCode,
                      0);
    const auto merged =
        merge({"bottom_b.exr", "top_a.exr", "top_b.exr", "bottom_a.exr"}, "merged.exr");
    ASSERT_EQ(merged.exitCode, 0) << merged.output;
    EXPECT_NE(merged.output.find("samples 0:24"), std::string::npos) << merged.output;
    const Image full = readImage(path("full.exr"));
    const Image parts = readImage(path("merged.exr"));
    ASSERT_EQ(parts.pixels.size(), full.pixels.size());
    int worst = 0;
    for (std::size_t i = 0; i < full.pixels.size(); ++i) {
        std::int32_t a, b;
        std::memcpy(&a, &full.pixels[i], 4);
        std::memcpy(&b, &parts.pixels[i], 4);
        worst = std::max(worst, std::abs(a - b));
    }
    std::printf("2 tiles x 2 sample ranges vs one run: max %d ulp\n", worst);
    EXPECT_LE(worst, 1);
    EXPECT_EQ(readFilm(path("merged.exr")).minSamples(), 24u);
}

TEST_F(CropCli, GapsOverlapsAndForeignPartsAreRefusedByNameAndRectangle) {
    for (const auto& [crop, name] : {std::pair{"0:20,0:30", "left.exr"},
                                     {"20:40,0:30", "right.exr"},
                                     {"10:40,0:30", "wide.exr"}})
        ASSERT_EQ(render("glass_bench.json", std::string("--crop ") + crop, name).exitCode, 0);
    ASSERT_EQ(test::runSnell("render --width 40 --height 30 --crop 20:40,0:30 -o " +
                             path("other.exr"))  // the default scene
                  .exitCode,
              0);
    const auto gap = merge({"left.exr"}, "out.exr");
    EXPECT_NE(gap.exitCode, 0);
    EXPECT_NE(gap.output.find("missing pixels 20:40,0:30"), std::string::npos) << gap.output;
    const auto overlap = merge({"left.exr", "wide.exr"}, "out.exr");
    EXPECT_NE(overlap.exitCode, 0);
    EXPECT_NE(
        overlap.output.find("overlapping parts: " + path("left.exr") + " (pixels 0:20,0:30) and " +
                            path("wide.exr") + " (pixels 10:40,0:30) both hold pixels 10:20,0:30"),
        std::string::npos)
        << overlap.output;
    const auto foreign = merge({"left.exr", "other.exr"}, "out.exr");
    EXPECT_NE(foreign.exitCode, 0);
    EXPECT_NE(foreign.output.find(path("other.exr") + ": rendered from a different scene"),
              std::string::npos)
        << foreign.output;
    EXPECT_FALSE(std::filesystem::exists(path("out.exr")));  // nothing written on refusal
    EXPECT_EQ(merge({"left.exr", "right.exr"}, "out.exr").exitCode, 0);

    // Bad --crop values fail before rendering, with nothing written.
    for (const char* bad : {"0:41,0:30", "5:5,0:30", "0:10", "x"}) {
        const auto r = render("glass_bench.json", std::string("--crop ") + bad, "bad.exr");
        EXPECT_NE(r.exitCode, 0) << bad;
        EXPECT_NE(r.output.find("--crop"), std::string::npos) << r.output;
    }
    EXPECT_FALSE(std::filesystem::exists(path("bad.exr")));
    const auto adaptive =
        render("frosted_sphere.json", "--crop 0:10,0:10 --adaptive --spp 4", "bad.exr");
    EXPECT_NE(adaptive.exitCode, 0);
    EXPECT_NE(adaptive.output.find("--adaptive cannot be combined with --crop"), std::string::npos)
        << adaptive.output;
}

}  // namespace
}  // namespace snell
