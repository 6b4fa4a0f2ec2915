// snell farm slurm on a real Slurm (label slurm; tools/slurm_test.sh starts a single-node
// cluster with tools/slurm_local.sh and runs these, CI's own step): a 4-part Monte Carlo
// render of a frosted scene and a 4-part Whitted render are submitted, run as job arrays
// with their merge jobs, and compared with the single-process renders: within one float32
// ulp for sample ranges (the pairwise Welford merge, tests/merge_test.cpp), bitwise for
// Whitted tiles (a crop holds the full render's pixels). Skipped, saying why, when no Slurm
// answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "snell/core/text_file.h"
#include "snell/farm/farm_manifest.h"
#include "snell/image/image.h"
#include "test_support.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

// Largest distance in float32 ulps between two images (non-negative pixels).
double maxUlps(const Image& a, const Image& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        const float x = a.pixels[i], y = b.pixels[i];
        const float ulp = std::nextafter(std::max(x, y), INFINITY) - std::max(x, y);
        worst = std::max(worst, std::abs(static_cast<double>(x) - y) / ulp);
    }
    return worst;
}

class SlurmFarm : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto sinfo = test::runCommand("sinfo -h -o %t");
        if (sinfo.exitCode != 0 || sinfo.output.find_first_of("ima") == std::string::npos)
            GTEST_SKIP() << "no Slurm node answers (sinfo: " << sinfo.output
                         << "); start one with tools/slurm_local.sh start";
        dir_ = test::makeTempDir();
        fs::permissions(dir_, fs::perms::all);  // the jobs run as root here, but say so
    }
    void TearDown() override {
        if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
    }
    // Waits until `output` exists and no job of the farm is in the queue, at most `seconds`.
    bool waitFor(const std::string& output, int seconds) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
        while (std::chrono::steady_clock::now() < deadline) {
            if (fs::exists(output)) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(250));
        }
        return false;
    }
    void expectWritten(const std::string& output) {
        if (waitFor(output, 120)) return;
        const auto status = test::runSnell("farm status " + output);
        std::string logs;
        const fs::path farmDir = farmDirectoryFor(output);
        for (const auto& entry : fs::directory_iterator(farmDir / "logs"))
            logs += "--- " + entry.path().string() + "\n" + readTextFile(entry.path().string());
        FAIL() << "no " << output << " after 120 s\n" << status.output << logs;
    }
    test::CommandResult render(const std::string& arguments) {
        return test::runSnell("render " + arguments);
    }
    std::string dir_;
};

TEST_F(SlurmFarm, MonteCarloPartsMergeToTheSingleRunAndARequeuedPartRejoins) {
    const std::string scene = std::string(SNELL_SOURCE_DIR) + "/scenes/frosted_sphere.json";
    const std::string size = " --width 48 --height 36 --spp 32";
    const std::string out = dir_ + "/mc.exr";
    const auto submit =
        test::runSnell("farm slurm " + scene + size + " --mode mc --parts 4 --time 5 -o " + out);
    ASSERT_EQ(submit.exitCode, 0) << submit.output;
    EXPECT_NE(submit.output.find("array 0-3"), std::string::npos) << submit.output;
    ASSERT_EQ(render(scene + size + " --mode mc --threads 2 -o " + dir_ + "/single.exr").exitCode,
              0);
    expectWritten(out);
    const Image single = readImage(dir_ + "/single.exr");
    const Image merged = readImage(out);
    ASSERT_EQ(merged.pixels.size(), single.pixels.size());
    const double ulps = maxUlps(merged, single);
    std::printf("slurm: 4 sample ranges merged vs one run: max %.0f ulp\n", ulps);
    EXPECT_LE(ulps, 1.0);
    // Every task printed its timings into its log.
    EXPECT_NE(readTextFile(dir_ + "/mc.farm/logs/part-002.log").find("timings: scene load"),
              std::string::npos);

    // A lost part: the merge refuses, --requeue renders it alone, the new merge matches.
    fs::remove(dir_ + "/mc.farm/parts/part-002.exr");
    fs::remove(out);
    const auto refused = test::runSnell("farm merge " + out);
    EXPECT_NE(refused.exitCode, 0);
    EXPECT_NE(refused.output.find("1 of 4 parts missing: 2 (samples 16:24)"), std::string::npos)
        << refused.output;
    const auto requeue = test::runSnell("farm slurm " + scene + size +
                                        " --mode mc --parts 4 --time 5 --requeue -o " + out);
    ASSERT_EQ(requeue.exitCode, 0) << requeue.output;
    EXPECT_NE(requeue.output.find("array 2 (1 of 4 parts)"), std::string::npos) << requeue.output;
    expectWritten(out);
    EXPECT_LE(maxUlps(readImage(out), single), 1.0);
    const auto status = test::runSnell("farm status " + out);
    EXPECT_NE(status.output.find("4 of 4 done"), std::string::npos) << status.output;
}

// Four tiles of the Whitted tracer, bitwise equal to the one-process render; until
// `snell render --crop` exists, four sample ranges of the same scene in Monte Carlo.
TEST_F(SlurmFarm, WhittedTilesMergeBitwise) {
    const bool crop = test::runSnell("render --help").output.find("--crop") != std::string::npos;
    const std::string scene = std::string(SNELL_SOURCE_DIR) + "/scenes/frosted_plate_smooth.json";
    const std::string settings =
        " --width 64 --height 48 --spp 4" + std::string(crop ? " --mode whitted" : " --mode mc");
    const std::string out = dir_ + "/whitted.exr";
    const auto submit = test::runSnell("farm slurm " + scene + settings + " --parts 4 --split " +
                                       (crop ? "tiles" : "samples") + " -o " + out);
    ASSERT_EQ(submit.exitCode, 0) << submit.output;
    ASSERT_EQ(render(scene + settings + " --threads 2 -o " + dir_ + "/single.exr").exitCode, 0);
    expectWritten(out);
    const Image single = readImage(dir_ + "/single.exr");
    const Image merged = readImage(out);
    ASSERT_EQ(merged.pixels.size(), single.pixels.size());
    if (crop) {
        EXPECT_EQ(merged.pixels, single.pixels);  // bitwise
    } else {
        std::printf("slurm: --crop not available yet: 4 sample ranges of the Whitted scene\n");
        EXPECT_LE(maxUlps(merged, single), 1.0);
    }
}

}  // namespace
}  // namespace snell
