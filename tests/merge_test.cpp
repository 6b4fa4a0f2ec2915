// snell merge: partial renders of disjoint sample ranges combine into the single run
// within one float32 ulp per channel; overlaps, gaps and other scenes are rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <vector>

#include "snell/image/film.h"
#include "snell/integrators/progressive.h"
#include "test_support.h"

namespace snell {
namespace {

// Distance in float32 ulps (same-sign finite values; both images are non-negative).
std::int64_t ulpDistance(float a, float b) {
    std::int32_t ia, ib;
    std::memcpy(&ia, &a, 4);
    std::memcpy(&ib, &b, 4);
    return std::abs(static_cast<std::int64_t>(ia) - static_cast<std::int64_t>(ib));
}

std::int64_t maxUlps(const Image& a, const Image& b) {
    EXPECT_EQ(a.pixels.size(), b.pixels.size());
    std::int64_t worst = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i)
        worst = std::max(worst, ulpDistance(a.pixels[i], b.pixels[i]));
    return worst;
}

// With either sampler: a Sobol sample depends on its index alone, not on the range's size.
TEST(Merge, FilmsOfTwoRangesEqualTheSingleRunWithinOneUlp) {
    Scene scene = loadScene(std::string(SNELL_SOURCE_DIR) + "/scenes/frosted_sphere.json");
    scene.camera.width = 40;
    scene.camera.height = 30;
    const Accel accel(scene);
    for (SamplerType sampler : {SamplerType::Sobol, SamplerType::Independent}) {
        ProgressiveOptions options;
        options.sampler = sampler;
        options.seed = 3;
        options.maxSpp = 64;
        const Film single = renderProgressive(scene, accel, options).film;
        options.maxSpp = 23;
        Film merged = renderProgressive(scene, accel, options).film;
        options.sampleBegin = 23;
        options.maxSpp = 41;
        merged.merge(renderProgressive(scene, accel, options).film);
        EXPECT_EQ(merged.totalSamples(), single.totalSamples());
        const std::int64_t ulps = maxUlps(merged.image(), single.image());
        std::printf("%s: merge of 0:23 + 23:64 vs 0:64: max %lld ulp\n", toString(sampler),
                    static_cast<long long>(ulps));
        EXPECT_LE(ulps, 1) << toString(sampler);
    }
}

class MergeCli : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = test::makeTempDir(); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    test::CommandResult render(const std::string& extra, const std::string& out,
                               const std::string& scene = "frosted_plate.json") {
        return test::runSnell("render " + std::string(SNELL_SOURCE_DIR) + "/scenes/" + scene +
                              " --width 32 --height 24 --threads 2 " + extra + " -o " + dir_ + "/" +
                              out);
    }
    std::string dir_;
};

TEST_F(MergeCli, ThreePartsEqualOneRunAndOrderDoesNotMatter) {
    ASSERT_EQ(render("--spp 48", "single.exr").exitCode, 0);
    ASSERT_EQ(render("--sample-range 0:10", "a.exr").exitCode, 0);
    ASSERT_EQ(render("--sample-range 10:33", "b.exr").exitCode, 0);
    ASSERT_EQ(render("--sample-range 33:48", "c.exr").exitCode, 0);
    const auto merge = test::runSnell("merge " + dir_ + "/c.exr " + dir_ + "/a.exr " + dir_ +
                                      "/b.exr -o " + dir_ + "/merged.exr");
    ASSERT_EQ(merge.exitCode, 0) << merge.output;
    EXPECT_NE(merge.output.find("samples 0:48"), std::string::npos) << merge.output;
    const Image single = readImage(dir_ + "/single.exr");
    const Image merged = readImage(dir_ + "/merged.exr");
    const std::int64_t ulps = maxUlps(merged, single);
    std::printf("CLI merge of 3 parts vs single run: max %lld ulp\n", static_cast<long long>(ulps));
    EXPECT_LE(ulps, 1);
    // The merged file is itself a partial render of 0:48.
    ImageMetadata metadata;
    const Film film = readFilm(dir_ + "/merged.exr", &metadata);
    EXPECT_EQ(film.minSamples(), 48u);
}

TEST_F(MergeCli, OverlappingMissingAndForeignRangesAreRejected) {
    ASSERT_EQ(render("--sample-range 0:16", "a.exr").exitCode, 0);
    ASSERT_EQ(render("--sample-range 8:24", "overlap.exr").exitCode, 0);
    ASSERT_EQ(render("--sample-range 20:30", "gap.exr").exitCode, 0);
    ASSERT_EQ(render("--sample-range 16:24 --seed 2", "seed.exr").exitCode, 0);
    ASSERT_EQ(render("--sample-range 16:24", "sphere.exr", "frosted_sphere.json").exitCode, 0);
    ASSERT_EQ(render("--sample-range 16:24 --sampler independent", "white.exr").exitCode, 0);
    const std::string out = dir_ + "/out.exr";
    auto overlap = test::runSnell("merge " + dir_ + "/a.exr " + dir_ + "/overlap.exr -o " + out);
    EXPECT_NE(overlap.exitCode, 0);
    EXPECT_NE(overlap.output.find("overlapping sample ranges"), std::string::npos)
        << overlap.output;
    auto gap = test::runSnell("merge " + dir_ + "/a.exr " + dir_ + "/gap.exr -o " + out);
    EXPECT_NE(gap.exitCode, 0);
    EXPECT_NE(gap.output.find("missing samples 16:20"), std::string::npos) << gap.output;
    auto seed = test::runSnell("merge " + dir_ + "/a.exr " + dir_ + "/seed.exr -o " + out);
    EXPECT_NE(seed.exitCode, 0);
    EXPECT_NE(seed.output.find("different scene or settings"), std::string::npos) << seed.output;
    auto scene = test::runSnell("merge " + dir_ + "/a.exr " + dir_ + "/sphere.exr -o " + out);
    EXPECT_NE(scene.exitCode, 0);
    EXPECT_NE(scene.output.find("different scene or settings"), std::string::npos) << scene.output;
    auto sampler = test::runSnell("merge " + dir_ + "/a.exr " + dir_ + "/white.exr -o " + out);
    EXPECT_NE(sampler.exitCode, 0);
    EXPECT_NE(sampler.output.find("sampler independent vs sobol"), std::string::npos)
        << sampler.output;
    // The same file twice overlaps itself.
    auto twice = test::runSnell("merge " + dir_ + "/a.exr " + dir_ + "/a.exr -o " + out);
    EXPECT_NE(twice.exitCode, 0);
    EXPECT_FALSE(std::filesystem::exists(out));  // nothing written on failure

    // Options that cannot make a mergeable part.
    auto png = render("--sample-range 0:4", "part.png");
    EXPECT_NE(png.exitCode, 0);
    EXPECT_NE(png.output.find(".exr"), std::string::npos) << png.output;
    auto adaptive = render("--sample-range 0:4 --adaptive", "x.exr");
    EXPECT_NE(adaptive.exitCode, 0);
    auto bad = render("--sample-range 5:5", "y.exr");
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.output.find("A:B"), std::string::npos) << bad.output;
}

// A part damaged after it was written is refused with a message that names it, and nothing
// is written: cut to half its size (an interrupted copy), bytes overwritten in its pixel data
// (a bad disk or transfer), and a part of another image size.
TEST_F(MergeCli, TruncatedCorruptAndMismatchedPartsAreRefusedByName) {
    ASSERT_EQ(render("--sample-range 0:8", "a.exr").exitCode, 0);
    ASSERT_EQ(render("--sample-range 8:16", "b.exr").exitCode, 0);
    const std::string b = dir_ + "/b.exr";
    const auto size = std::filesystem::file_size(b);
    std::vector<char> bytes(size);
    std::FILE* in = std::fopen(b.c_str(), "rb");
    ASSERT_EQ(std::fread(bytes.data(), 1, size, in), size);
    std::fclose(in);
    auto save = [&](const std::string& name, std::size_t count, std::size_t damageAt) {
        std::vector<char> copy(bytes.begin(), bytes.begin() + static_cast<long>(count));
        for (std::size_t i = damageAt; i < std::min(count, damageAt + 64); ++i) copy[i] ^= 0x5a;
        std::FILE* out = std::fopen((dir_ + "/" + name).c_str(), "wb");
        std::fwrite(copy.data(), 1, copy.size(), out);
        std::fclose(out);
    };
    save("truncated.exr", size / 2, size);    // the second half of the chunks missing
    save("corrupt.exr", size, size * 3 / 5);  // 64 bytes inside the zip-compressed chunks
    ASSERT_EQ(test::runSnell("render " + std::string(SNELL_SOURCE_DIR) +
                             "/scenes/frosted_plate.json --width 16 --height 12 --threads 2 "
                             "--sample-range 8:16 -o " +
                             dir_ + "/small.exr")
                  .exitCode,
              0);
    const std::string out = dir_ + "/out.exr";
    for (const char* part : {"truncated.exr", "corrupt.exr", "small.exr"}) {
        const std::string path = dir_ + "/" + part;
        const auto merge = test::runSnell("merge " + dir_ + "/a.exr " + path + " -o " + out);
        EXPECT_EQ(merge.exitCode, 1) << part << ": " << merge.output;
        EXPECT_NE(merge.output.find("snell: error: " + path + ": "), std::string::npos)
            << part << ": " << merge.output;
        EXPECT_FALSE(std::filesystem::exists(out)) << part;
    }
    // The undamaged part merges.
    const auto good = test::runSnell("merge " + dir_ + "/a.exr " + b + " -o " + out);
    EXPECT_EQ(good.exitCode, 0) << good.output;
}

}  // namespace
}  // namespace snell
