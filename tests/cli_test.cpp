// The snell program on real and broken input: exit status, the message, and that no
// output file is left behind on failure (DESIGN.md, "Errors").
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "test_support.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

class CliTest : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = test::makeTempDir(); }
    void TearDown() override { fs::remove_all(dir_); }

    std::string write(const std::string& name, const std::string& text) {
        const std::string path = dir_ + "/" + name;
        std::ofstream(path) << text;
        return path;
    }
    // Renders `scene` to out.png in the temp folder; expects failure naming `message`.
    void expectFailure(const std::string& args, const std::string& message) {
        const std::string out = dir_ + "/out.png";
        const test::CommandResult r = test::runSnell(args + " -o " + out);
        EXPECT_NE(r.exitCode, 0) << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(out));
        for (const auto& entry : fs::directory_iterator(dir_))  // no temporary left either
            EXPECT_EQ(entry.path().extension(), ".json") << entry.path();
    }

    std::string dir_;
};

const char* kTiny = R"({"camera": {"width": 8, "height": 6}, "objects": [{"type": "sphere"}],
                        "lights": [{"type": "point", "position": [0, 3, 3]}]})";

TEST_F(CliTest, RendersPngAndExr) {
    const std::string scene = write("tiny.json", kTiny);
    for (const char* name : {"out.png", "out.exr"}) {
        const std::string out = dir_ + "/" + name;
        const test::CommandResult r = test::runSnell("render " + scene + " -o " + out);
        EXPECT_EQ(r.exitCode, 0) << r.output;
        EXPECT_TRUE(fs::exists(out));
        EXPECT_NE(r.output.find("Mrays/s"), std::string::npos) << r.output;
        const Image image = readImage(out);
        EXPECT_EQ(image.width, 8);
        EXPECT_EQ(image.height, 6);
    }
}

TEST_F(CliTest, OneSamplePerPixelSaysItsErrorIsUnknown) {
    // One sample has no sample variance (image/film.h): the estimate is not a number, which the
    // summary says in words; with 2 samples per pixel it is a percentage again.
    const std::string scene = write("tiny.json", kTiny);
    const std::string out = dir_ + "/out.exr";
    const test::CommandResult one =
        test::runSnell("render " + scene + " --mode mc --spp 1 -o " + out);
    EXPECT_EQ(one.exitCode, 0) << one.output;
    EXPECT_NE(one.output.find("estimated relative RMSE unknown (needs 2 samples per pixel)"),
              std::string::npos)
        << one.output;
    EXPECT_EQ(one.output.find("nan"), std::string::npos) << one.output;
    const test::CommandResult two =
        test::runSnell("render " + scene + " --mode mc --spp 2 -o " + out);
    EXPECT_EQ(two.exitCode, 0) << two.output;
    const std::string summary = two.output.substr(two.output.find("summary:"));
    EXPECT_NE(summary.find("%\n"), std::string::npos) << two.output;
    EXPECT_EQ(summary.find("unknown"), std::string::npos) << two.output;
}

TEST_F(CliTest, MalformedJson) {
    expectFailure("render " + write("bad.json", "{\"camera\": {\n  \"fov\": 40,,\n}}"),
                  "bad.json:2:13: invalid JSON");
}

TEST_F(CliTest, UnknownKey) {
    expectFailure("render " + write("key.json", R"({"objcts": []})"),
                  "key.json:1:2: objcts: unknown key \"objcts\"");
}

TEST_F(CliTest, WrongType) {
    expectFailure("render " + write("type.json", R"({"camera": {"fov": "wide"}})"),
                  "camera.fov: expected a vertical field of view in degrees, got \"wide\"");
}

TEST_F(CliTest, OutOfRangeValue) {
    expectFailure(
        "render " + write("range.json", R"({"lights": [{"type": "spot", "cutoff": -5}]})"),
        "lights[0].cutoff: expected a number of degrees in (0, 90], got -5");
}

// The camera's sampler is one of two names; --sampler needs the Monte Carlo renderer.
TEST_F(CliTest, SamplerKeyAndOption) {
    expectFailure(
        "render " + write("sampler.json", R"({"camera": {"sampler": "halton"}})"),
        "sampler.json:1:24: camera.sampler: unknown value \"halton\" (known: independent, sobol)");
    expectFailure("render " + write("tiny.json", kTiny) + " --sampler independent",
                  "--sampler need the Monte Carlo renderer");
}

TEST_F(CliTest, MissingSceneFile) {
    expectFailure("render " + dir_ + "/missing.json", "missing.json: cannot open the scene file");
}

TEST_F(CliTest, UnwritableOutputPath) {
    const std::string scene = write("tiny.json", kTiny);
    const test::CommandResult r =
        test::runSnell("render " + scene + " -o " + dir_ + "/no/such/folder/out.png");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
    const test::CommandResult format =
        test::runSnell("render " + scene + " -o " + dir_ + "/out.bmp");
    EXPECT_NE(format.exitCode, 0);
    EXPECT_NE(format.output.find("unknown image format"), std::string::npos) << format.output;
    EXPECT_FALSE(fs::exists(dir_ + "/out.bmp"));
}

TEST_F(CliTest, InfoPrintsThePlan) {
    const test::CommandResult r = test::runSnell("info " + write("tiny.json", kTiny));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("[run]  shadow rays"), std::string::npos) << r.output;
    EXPECT_NE(
        r.output.find("[skip] mirror reflection: no material in use has kr > 0 or is smooth pbr"),
        std::string::npos)
        << r.output;
}

// The whole default refraction sweep through the command: three tracers, every enforced
// record within its derived tolerance (docs/validation.md), CSV and JSON written.
TEST_F(CliTest, ValidateRefractionDefaultSweepPasses) {
    const test::CommandResult r =
        test::runSnell("validate refraction --csv " + dir_ + "/v.csv --json " + dir_ + "/v.json");
    EXPECT_EQ(r.exitCode, 0) << r.output.substr(r.output.size() > 2000 ? r.output.size() - 2000
                                                                       : 0);
    EXPECT_NE(r.output.find("refraction validation: 9600 passed, 0 failed"), std::string::npos);
    EXPECT_GT(fs::file_size(dir_ + "/v.csv"), 100000u);
    EXPECT_GT(fs::file_size(dir_ + "/v.json"), 100000u);
}

TEST_F(CliTest, ValidateRefractionRejectsBadOptions) {
    const test::CommandResult r = test::runSnell("validate refraction --ior -2");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.output.find("ior"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace snell

namespace snell {
namespace {

// Honest output (docs/reliability.md): options without effect in the chosen mode are errors
// or say what they apply to; every render ends in one `summary:` line on stdout.
class HonestOutputCli : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = test::makeTempDir(); }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        const std::string path = dir_ + "/" + name;
        std::ofstream(path) << text;
        return path;
    }
    std::string dir_;
};

const char* kLit = R"({"camera": {"width": 16, "height": 12}, "objects": [{"type": "sphere"}],
                       "lights": [{"type": "point", "position": [0, 3, 3]}]})";

TEST_F(HonestOutputCli, RasterOptionsOutsideTheRasterizerAreErrors) {
    const std::string scene = write("lit.json", kLit);
    const std::string out = dir_ + "/out.png";
    const auto shading = test::runSnell("render " + scene + " --shading flat -o " + out);
    EXPECT_EQ(shading.exitCode, 1);
    EXPECT_NE(shading.output.find("--shading applies only to the rasterizer (--mode raster)"),
              std::string::npos)
        << shading.output;
    const auto two =
        test::runSnell("render " + scene + " --mode mc --normals area --no-shadows -o " + out);
    EXPECT_EQ(two.exitCode, 1);
    EXPECT_NE(two.output.find("--normals, --no-shadows apply only to the rasterizer"),
              std::string::npos)
        << two.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    // compare-shading draws every shading: --shading is an error there; the others are
    // said to apply to the raster panels only.
    const auto compare = test::runSnell("compare-shading " + scene + " --shading flat -o " + out);
    EXPECT_EQ(compare.exitCode, 1);
    EXPECT_NE(compare.output.find("--shading has no effect in compare-shading"), std::string::npos)
        << compare.output;
    const auto panels =
        test::runSnell("compare-shading " + scene + " --no-shadows --normals area -o " + out);
    EXPECT_EQ(panels.exitCode, 0) << panels.output;
    EXPECT_NE(panels.output.find("--normals, --no-shadows apply to the raster panels (flat, "
                                 "gouraud, phong) only"),
              std::string::npos)
        << panels.output;
}

TEST_F(HonestOutputCli, EveryModeEndsInASummaryOnStdout) {
    const std::string scene = write("lit.json", kLit);
    for (const char* mode : {"whitted", "raster", "mc"}) {
        // stdout only: stderr goes to /dev/null.
        const std::string command = std::string(SNELL_BINARY) + " render " + scene + " --mode " +
                                    mode + " --spp 4 -o " + dir_ + "/out.png 2>/dev/null";
        const test::CommandResult r = test::runCommand(command, /*withStderr=*/false);
        const std::string& output = r.output;
        EXPECT_EQ(r.exitCode, 0) << mode;
        EXPECT_EQ(output.rfind("summary: ", 0), 0u) << mode << ": " << output;
        EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << mode << ": " << output;
    }
}

TEST_F(HonestOutputCli, InfoReportsTheSamplesAndTheMemoryEachRendererUses) {
    const auto r = test::runSnell("info " + write("lit.json", kLit));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    // Scene spp 1 (the default): the Monte Carlo renderer takes monteCarloSpp(1) = 64.
    EXPECT_NE(r.output.find("  whitted: 1 (the scene's spp)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("  mc:      64 (the scene's spp 1 raised to the Monte Carlo minimum"),
              std::string::npos)
        << r.output;
    // 16 x 12 pixels x 12 B of float image.
    EXPECT_NE(r.output.find("image: 192 pixels x 12 B"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("available now"), std::string::npos) << r.output;
}

TEST_F(HonestOutputCli, ARenderLargerThanTheMemoryLimitIsRefusedBeforeAllocating) {
    const std::string scene = write("lit.json", kLit);
    const std::string out = dir_ + "/big.exr";
    // 16384^2 x 120 B = 32.2 GB for a Monte Carlo film with statistics (limits_test.cpp).
    const auto r = test::runSnell(
        "render " + scene + " --width 16384 --height 16384 --mode mc --memory-limit 8G -o " + out);
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("needs an estimated 32.21 GB of memory, more than the 8.00 GB of "
                            "--memory-limit"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    const auto bad = test::runSnell("render " + scene + " --memory-limit lots -o " + out);
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.output.find("expected a size such as 8G"), std::string::npos) << bad.output;
}

TEST_F(HonestOutputCli, DarkScenesAndRadianAnglesWarn) {
    const auto dark =
        test::runSnell("render " + write("dark.json", R"({"camera": {"width": 8, "height": 6},
            "objects": [{"type": "sphere"}]})") +
                       " -o " + dir_ + "/dark.png");
    EXPECT_EQ(dark.exitCode, 0) << dark.output;
    EXPECT_NE(dark.output.find("warning: " + dir_ +
                               "/dark.json: no light, no emissive material "
                               "and a black background: the image will be black"),
              std::string::npos)
        << dark.output;
    const auto spot = test::runSnell("info " + write("spot.json", R"({"lights": [
        {"type": "spot", "cutoff": 0.5}], "objects": [{"type": "sphere"}]})"));
    EXPECT_NE(spot.output.find("lights[0].cutoff is 0.5 degrees"), std::string::npos)
        << spot.output;
}

// A milk-glass material with no local terms: the rasterizer says it draws it black.
TEST_F(HonestOutputCli, RasterSaysWhenItDrawsAMaterialBlack) {
    const auto r =
        test::runSnell("render " + write("milk.json", R"({"camera": {"width": 8, "height": 6},
            "materials": {"milk": {"type": "diffuse_transmission", "ka": 0, "kd": 0, "ks": 0}},
            "objects": [{"type": "sphere", "material": "milk"}],
            "lights": [{"type": "point", "position": [0, 3, 3]}]})") +
                       " --mode raster -o " + dir_ + "/milk.png");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("material \"milk\" is diffuse transmission (milk glass)"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("which are zero: it is drawn black"), std::string::npos) << r.output;
}

// The default output is a summary with R and T; --verbose adds every record. At normal
// incidence from air onto n = 1.5, R = ((1.5 - 1) / (1.5 + 1))^2 = 0.04 and T = 0.96
// (Born & Wolf 1.5.2).
TEST_F(HonestOutputCli, ValidateRefractionSummarisesWithRAndT) {
    const std::string args =
        "validate refraction --ior 1.5 --outside-ior 1 --angle 0 --tracer analytic";
    const auto summary = test::runSnell(args);
    EXPECT_EQ(summary.exitCode, 0) << summary.output;
    EXPECT_NE(summary.output.find(" 0.0400000  0.9600000"), std::string::npos) << summary.output;
    EXPECT_EQ(summary.output.find("d_meas[m]"), std::string::npos) << summary.output;
    const auto verbose = test::runSnell(args + " --verbose");
    EXPECT_NE(verbose.output.find("d_meas[m]"), std::string::npos) << verbose.output;
    EXPECT_NE(verbose.output.find(" 0.040000  0.960000"), std::string::npos) << verbose.output;
}

}  // namespace
}  // namespace snell
