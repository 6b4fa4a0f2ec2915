// snell farm: the split covers the image and the sample range exactly once, the job scripts
// and sbatch options say what Slurm must do, the status and the merge job name the missing
// parts. Runs without Slurm: the CLI tests put stand-ins for sbatch, squeue and sacct first
// on PATH and run the generated job script with bash themselves. The real Slurm run is
// tests/slurm_farm_test.cpp (label slurm, tools/slurm_test.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "snell/core/error.h"
#include "snell/core/text_file.h"
#include "snell/farm/farm_manifest.h"
#include "snell/farm/farm_status.h"
#include "snell/farm/part_split.h"
#include "snell/farm/sbatch_script.h"
#include "snell/farm/slurm_jobs.h"
#include "snell/image/image.h"
#include "snell/scene/memory_estimate.h"
#include "test_support.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

// Every sample index 0..spp-1 lies in exactly one part's range.
TEST(FarmSplit, SampleRangesCoverEverySampleOnce) {
    for (const auto& [parts, spp] : {std::pair{4, 64}, {3, 10}, {7, 7}, {1, 5}, {256, 1000}}) {
        const FarmSplit split = splitRender(SplitKind::Samples, parts, 8, 6, spp);
        ASSERT_EQ(split.parts.size(), static_cast<std::size_t>(parts));
        std::vector<int> hits(static_cast<std::size_t>(spp), 0);
        for (const FarmPart& p : split.parts) {
            EXPECT_LT(p.samples.begin, p.samples.end);
            // Near-equal: floor(i * spp / parts) boundaries differ by floor or ceil of the mean.
            EXPECT_LE(p.samples.end - p.samples.begin,
                      static_cast<std::uint64_t>((spp + parts - 1) / parts));
            for (std::uint64_t s = p.samples.begin; s < p.samples.end; ++s) ++hits[s];
            EXPECT_EQ(p.window.pixelCount(), 48);  // the whole image
        }
        for (int h : hits) EXPECT_EQ(h, 1);
    }
    const FarmSplit three = splitRender(SplitKind::Samples, 3, 8, 6, 10);
    EXPECT_EQ(toString(three.parts[0].samples), "0:3");
    EXPECT_EQ(toString(three.parts[1].samples), "3:6");
    EXPECT_EQ(toString(three.parts[2].samples), "6:10");
    EXPECT_THROW(splitRender(SplitKind::Samples, 65, 8, 6, 64), UserError);
}

// Every pixel lies in exactly one tile; the grid is the factor pair nearest square tiles.
TEST(FarmSplit, TilesCoverEveryPixelOnce) {
    struct Case {
        int parts, width, height, columns, rows;
    };
    // 4 of 64x48: 2x2 (32x24 tiles, aspect 4:3) beats 4x1 (16x48) and 1x4 (64x12);
    // 6 of 1920x1080: 3x2 (640x540); 256 of 3840x2160: 16x16 (240x135); 7: a prime, strips.
    for (const Case& c :
         {Case{4, 64, 48, 2, 2}, Case{6, 1920, 1080, 3, 2}, Case{256, 3840, 2160, 16, 16},
          Case{7, 70, 30, 7, 1}, Case{5, 10, 300, 1, 5}}) {
        const TileGrid grid = tileGridFor(c.parts, c.width, c.height);
        EXPECT_EQ(grid.columns, c.columns) << c.parts;
        EXPECT_EQ(grid.rows, c.rows) << c.parts;
        if (static_cast<long>(c.width) * c.height > 1000000) continue;  // the grid is enough
        const FarmSplit split = splitRender(SplitKind::Tiles, c.parts, c.width, c.height, 16);
        std::vector<int> hits(static_cast<std::size_t>(c.width) * c.height, 0);
        for (const FarmPart& p : split.parts) {
            EXPECT_EQ(toString(p.samples), "0:16");  // every tile renders every sample
            for (int y = p.window.y0; y < p.window.y1; ++y)
                for (int x = p.window.x0; x < p.window.x1; ++x)
                    ++hits[static_cast<std::size_t>(y) * c.width + x];
        }
        for (int h : hits) ASSERT_EQ(h, 1);
    }
    const FarmSplit four = splitRender(SplitKind::Tiles, 4, 65, 48, 1);
    EXPECT_EQ(toCropArgument(four.parts[0].window), "0:32,0:24");
    EXPECT_EQ(toCropArgument(four.parts[3].window), "32:65,24:48");
    EXPECT_EQ(partRenderArguments(four, four.parts[1]),
              (std::vector<std::string>{"--crop", "32:65,0:24"}));
    // 3 tiles of a 2x1 image: the best grid is 3x1, one column too many.
    EXPECT_THROW(splitRender(SplitKind::Tiles, 3, 2, 1, 1), UserError);
}

TEST(FarmScripts, ArrayListsAndSubmitOptions) {
    EXPECT_EQ(arrayTaskList({0, 1, 2, 3}), "0-3");
    EXPECT_EQ(arrayTaskList({3, 1}), "1,3");
    EXPECT_EQ(arrayTaskList({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
    EXPECT_EQ(mergeSubmitOptions("4711"),
              (std::vector<std::string>{"--dependency=afterok:4711", "--kill-on-invalid-dep=yes"}));
    EXPECT_EQ(shellQuote("/a/b-c.exr"), "/a/b-c.exr");
    EXPECT_EQ(shellQuote("it's here"), "'it'\\''s here'");
    EXPECT_EQ(parseSubmittedJobId("4711;cluster\n"), "4711");
    EXPECT_EQ(parseSubmittedJobId("4712\n"), "4712");
    EXPECT_THROW(parseSubmittedJobId("Submitted batch job 4711\n"), UserError);
}

TEST(FarmScripts, SqueueAndSacctLinesGiveOneEntryPerTask) {
    const auto queued = parseSqueueLines(
        "123_[2-3,6%2]|PENDING|JobArrayTaskLimit\n123_1|RUNNING|None\n124|PENDING|Dependency\n"
        "garbage\n");
    ASSERT_EQ(queued.size(), 5u);
    EXPECT_EQ(queued[0].task, 2);
    EXPECT_EQ(queued[1].task, 3);
    EXPECT_EQ(queued[2].task, 6);
    EXPECT_EQ(queued[2].reason, "JobArrayTaskLimit");
    EXPECT_EQ(findJob(queued, "123", 1)->state, "RUNNING");
    EXPECT_EQ(findJob(queued, "124", -1)->reason, "Dependency");
    EXPECT_FALSE(findJob(queued, "123", 0));
    const auto finished = parseSacctLines("123_0|COMPLETED|0:0\n123_1|CANCELLED by 0|0:15\n");
    ASSERT_EQ(finished.size(), 2u);
    EXPECT_EQ(finished[1].state, "CANCELLED");
    EXPECT_EQ(finished[1].reason, "0:15");
}

FarmManifest exampleManifest() {
    FarmManifest m;
    m.scene = "/shared/scenes/glass.json";
    m.output = "/shared/out/glass.exr";
    m.snell = "/opt/snell/bin/snell";
    m.mode = "mc";
    m.renderArguments = {"--mode", "mc", "--width", "64", "--height", "48"};
    m.split = splitRender(SplitKind::Samples, 4, 64, 48, 64);
    m.slurm.partition = "short";
    m.slurm.time = "0:30:00";
    m.slurm.cpusPerTask = 8;
    m.slurm.mergeMemory = "16G";
    m.slurm.setup = {"module load snell"};
    m.submissions = {{"4711", {0, 1, 2, 3}, "4712", "2026-12-15T16:00:00Z"}};
    return m;
}

TEST(FarmScripts, PartsScriptRendersEachRangeOnceAndRenamesOnSuccess) {
    const FarmManifest m = exampleManifest();
    const fs::path dir = "/shared/out/glass.farm";
    EXPECT_EQ(farmDirectoryFor(m.output), dir);
    const std::string script = partsScript(m, dir);
    EXPECT_NE(script.find("#SBATCH --array=0-3\n"), std::string::npos) << script;
    EXPECT_NE(script.find("#SBATCH --partition=short\n"), std::string::npos);
    EXPECT_NE(script.find("#SBATCH --time=0:30:00\n"), std::string::npos);
    EXPECT_NE(script.find("#SBATCH --cpus-per-task=8\n"), std::string::npos);
    EXPECT_NE(script.find("#SBATCH --requeue\n"), std::string::npos);
    EXPECT_NE(script.find("module load snell\n"), std::string::npos);
    EXPECT_NE(script.find("SLURM_ARRAY_TASK_ID"), std::string::npos);
    // Each of the four ranges appears once, in its own case, with its own partial file.
    for (const char* range : {"0:16", "16:32", "32:48", "48:64"}) {
        const std::string needle = std::string("--sample-range ") + range + " ";
        EXPECT_NE(script.find(needle), std::string::npos) << range;
        EXPECT_EQ(script.find(needle), script.rfind(needle)) << range;
    }
    EXPECT_NE(script.find("/opt/snell/bin/snell render /shared/scenes/glass.json --mode mc "
                          "--width 64 --height 48 --sample-range 32:48 --threads 8 --timings -o "
                          "/shared/out/glass.farm/parts/.part-002.partial.exr"),
              std::string::npos)
        << script;
    EXPECT_NE(script.find("mv -f \"$partial\" \"$final\""), std::string::npos);
    const std::string merge = mergeScript(m, dir);
    EXPECT_NE(merge.find("#SBATCH --mem=16G\n"), std::string::npos) << merge;
    EXPECT_NE(merge.find("/opt/snell/bin/snell farm merge /shared/out/glass.farm\n"),
              std::string::npos)
        << merge;
}

TEST(FarmManifest, RoundTripsThroughJsonAndNamesBadKeys) {
    const FarmManifest m = exampleManifest();
    const FarmManifest back = manifestFromJson(manifestToJson(m), "farm.json");
    EXPECT_EQ(manifestToJson(back), manifestToJson(m));
    EXPECT_EQ(back.split.parts[3].samples.end, 64u);
    EXPECT_EQ(back.submissions[0].mergeJob, "4712");
    std::string text = manifestToJson(m);
    text.replace(text.find("\"spp\": 64"), 9, "\"spp\": \"x\"");
    try {
        manifestFromJson(text, "farm.json");
        FAIL() << "a string spp was accepted";
    } catch (const UserError& e) {
        EXPECT_EQ(e.where().jsonPath, "split.spp");
    }
}

// The CLI against stand-ins for Slurm's tools: sbatch records its arguments and prints job
// ids 1001, 1002, ...; squeue knows no job; sacct says accounting is disabled (as on a
// cluster without slurmdbd).
class FarmCli : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::makeTempDir();
        fs::create_directories(dir_ + "/bin");
        tool("sbatch", "echo \"$*\" >> " + dir_ +
                           "/sbatch.calls\n"
                           "n=$(wc -l < " +
                           dir_ + "/sbatch.calls)\necho $((1000 + n))\n");
        tool("squeue", "exit 0\n");
        tool("sacct", "echo 'Slurm accounting storage is disabled' >&2\nexit 1\n");
        tool("scancel", "echo \"$*\" >> " + dir_ + "/scancel.calls\n");
    }
    void TearDown() override { fs::remove_all(dir_); }
    void tool(const std::string& name, const std::string& body) {
        const std::string path = dir_ + "/bin/" + name;
        writeTextFile(path, "#!/bin/sh\n" + body);
        fs::permissions(path, fs::perms::owner_all);
    }
    test::CommandResult farm(const std::string& arguments) {
        return test::runCommand("PATH=" + dir_ + "/bin:$PATH " + SNELL_BINARY + " farm " +
                                arguments);
    }
    std::string slurmCommand(const std::string& extra = "") {
        return "slurm " + std::string(SNELL_SOURCE_DIR) +
               "/scenes/frosted_plate.json --width 24 --height 16 --spp 8 --parts 4 -o " + dir_ +
               "/out.exr " + extra;
    }
    // Runs the generated job script as Slurm would run array task `task`.
    int runTask(int task) {
        return test::runCommand("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " + dir_ +
                                "/out.farm/parts.sbatch")
            .exitCode;
    }
    std::string dir_;
};

TEST_F(FarmCli, DryRunPrintsBothScriptsAndWritesNothing) {
    const auto run = farm(slurmCommand("--dry-run --partition short --time 10:00"));
    ASSERT_EQ(run.exitCode, 0) << run.output;
    for (const char* needle :
         {"#SBATCH --array=0-3", "--sample-range 0:2 ", "--sample-range 6:8 ", "farm merge",
          "#SBATCH --partition=short", "#SBATCH --time=10:00", "--dependency=afterok:ARRAY_JOB_ID",
          "--mode mc --width 24 --height 16 --seed 0"})
        EXPECT_NE(run.output.find(needle), std::string::npos) << needle << "\n" << run.output;
    EXPECT_FALSE(fs::exists(dir_ + "/out.farm"));
    EXPECT_FALSE(fs::exists(dir_ + "/sbatch.calls"));
    // 24 x 16 pixels x 150 bytes = 57 600 bytes: the merged film and one part at a time (the
    // merge model of docs/scale-out.md, fitted to the 4K measurement).
    EXPECT_NE(run.output.find("# merge: estimated peak memory " + formatBytes(57600)),
              std::string::npos)
        << run.output;
    // Tiles for the Whitted tracer: four --crop windows of the 2x2 grid.
    const auto tiles = farm("slurm " + std::string(SNELL_SOURCE_DIR) +
                            "/scenes/frosted_plate_smooth.json --width 24 --height 16 --parts 4 "
                            "--split tiles --dry-run -o " +
                            dir_ + "/w.exr");
    ASSERT_EQ(tiles.exitCode, 0) << tiles.output;
    for (const char* crop :
         {"--crop 0:12,0:8 ", "--crop 12:24,0:8 ", "--crop 0:12,8:16 ", "--crop 12:24,8:16 "})
        EXPECT_NE(tiles.output.find(crop), std::string::npos) << crop << "\n" << tiles.output;
    EXPECT_NE(tiles.output.find("--mode whitted"), std::string::npos);
    // A sample split of the Whitted tracer is refused, as is a PNG output.
    const auto samples = farm("slurm " + std::string(SNELL_SOURCE_DIR) +
                              "/scenes/frosted_plate_smooth.json --parts 4 --split samples "
                              "--dry-run -o " +
                              dir_ + "/w.exr");
    EXPECT_NE(samples.exitCode, 0);
    EXPECT_NE(samples.output.find("--split tiles"), std::string::npos) << samples.output;
    // The open-ended rules of snell render are refused with their reason.
    for (const char* rule : {"--time-limit 60", "--target-error 0.01", "--adaptive"}) {
        const auto refused = farm(slurmCommand(std::string("--dry-run ") + rule));
        EXPECT_NE(refused.exitCode, 0) << rule;
        EXPECT_NE(refused.output.find("cannot split"), std::string::npos) << refused.output;
    }
    const auto png = farm("slurm --parts 2 --dry-run -o " + dir_ + "/out.png");
    EXPECT_NE(png.exitCode, 0);
    EXPECT_NE(png.output.find(".exr"), std::string::npos) << png.output;
}

// Submits (to the stand-in sbatch), runs two of the four array tasks by hand, then: status
// and the merge name the two missing parts, --requeue submits only them, and once they
// have run the merge equals the single-process render within one float32 ulp.
TEST_F(FarmCli, MissingPartsAreNamedRequeuedAloneAndTheMergeMatchesOneRun) {
    const auto submit = farm(slurmCommand());
    ASSERT_EQ(submit.exitCode, 0) << submit.output;
    EXPECT_NE(submit.output.find("parts: job 1001, array 0-3"), std::string::npos) << submit.output;
    EXPECT_NE(submit.output.find("merge: job 1002 after job 1001"), std::string::npos);
    const std::string calls = readTextFile(dir_ + "/sbatch.calls");
    EXPECT_NE(calls.find("--parsable --array=0-3 " + dir_ + "/out.farm/parts.sbatch"),
              std::string::npos)
        << calls;
    EXPECT_NE(calls.find("--parsable --dependency=afterok:1001 --kill-on-invalid-dep=yes " + dir_ +
                         "/out.farm/merge.sbatch"),
              std::string::npos)
        << calls;
    // A second submission of the same render is refused without --requeue.
    const auto again = farm(slurmCommand());
    EXPECT_NE(again.exitCode, 0);
    EXPECT_NE(again.output.find("--requeue"), std::string::npos) << again.output;

    ASSERT_EQ(runTask(0), 0);
    ASSERT_EQ(runTask(2), 0);
    EXPECT_NE(runTask(9), 0);  // no such part
    EXPECT_TRUE(fs::exists(dir_ + "/out.farm/parts/part-002.exr"));
    EXPECT_FALSE(fs::exists(dir_ + "/out.farm/parts/.part-002.partial.exr"));  // renamed

    const auto status = farm("status " + dir_ + "/out.exr");
    ASSERT_EQ(status.exitCode, 0) << status.output;
    EXPECT_NE(status.output.find("2 of 4 done, 2 missing"), std::string::npos) << status.output;
    EXPECT_NE(status.output.find("not done: 1 (samples 2:4), 3 (samples 6:8)"), std::string::npos)
        << status.output;
    EXPECT_NE(status.output.find("accounting storage is disabled"), std::string::npos);

    const auto early = farm("merge " + dir_ + "/out.farm");
    EXPECT_NE(early.exitCode, 0);
    EXPECT_NE(early.output.find("2 of 4 parts missing: 1 (samples 2:4), 3 (samples 6:8)"),
              std::string::npos)
        << early.output;
    EXPECT_FALSE(fs::exists(dir_ + "/out.exr"));

    // A different render into the same farm is refused; the same one resubmits parts 1 and 3.
    const auto other = farm(slurmCommand("--requeue --seed 4"));
    EXPECT_NE(other.exitCode, 0);
    EXPECT_NE(other.output.find("different render"), std::string::npos) << other.output;
    const auto requeue = farm(slurmCommand("--requeue --time 5:00"));
    ASSERT_EQ(requeue.exitCode, 0) << requeue.output;
    EXPECT_NE(requeue.output.find("parts: job 1003, array 1,3 (2 of 4 parts)"), std::string::npos)
        << requeue.output;
    EXPECT_NE(readTextFile(dir_ + "/sbatch.calls").find("--dependency=afterok:1003"),
              std::string::npos);
    EXPECT_NE(readTextFile(dir_ + "/out.farm/parts.sbatch").find("#SBATCH --time=5:00"),
              std::string::npos);

    ASSERT_EQ(runTask(1), 0);
    ASSERT_EQ(runTask(3), 0);
    const auto merge = farm("merge " + dir_ + "/out.exr");
    ASSERT_EQ(merge.exitCode, 0) << merge.output;
    EXPECT_NE(merge.output.find("samples 0:8"), std::string::npos) << merge.output;
    ASSERT_EQ(test::runSnell("render " + std::string(SNELL_SOURCE_DIR) +
                             "/scenes/frosted_plate.json --mode mc --width 24 --height 16 --spp 8 "
                             "-o " +
                             dir_ + "/single.exr")
                  .exitCode,
              0);
    const Image merged = readImage(dir_ + "/out.exr");
    const Image single = readImage(dir_ + "/single.exr");
    ASSERT_EQ(merged.pixels.size(), single.pixels.size());
    // Within one float32 ulp (the pairwise Welford merge, tests/merge_test.cpp).
    for (std::size_t i = 0; i < merged.pixels.size(); ++i)
        ASSERT_LE(std::abs(merged.pixels[i] - single.pixels[i]),
                  std::nextafter(std::abs(single.pixels[i]), INFINITY) - std::abs(single.pixels[i]))
            << i;
    const auto done = farm("status " + dir_ + "/out.farm --no-queue");
    EXPECT_NE(done.output.find("4 of 4 done\n"), std::string::npos) << done.output;
    EXPECT_NE(done.output.find("(written)"), std::string::npos) << done.output;
}

}  // namespace
}  // namespace snell
