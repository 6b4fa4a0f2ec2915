// snell farm slurm [SCENE] -o OUT.exr --parts N [--split samples|tiles] [--spp S] ...
//     [--partition P] [--time T] [--dry-run] [--requeue]
// snell farm status DIR|OUT
// snell farm merge DIR|OUT      (what the merge job runs)
//
// One render spread over a Slurm cluster as a job array, one part per array task, and a
// merge job after it (docs/scale-out.md). The parts are `snell render --sample-range` or
// `--crop` runs written into OUT.farm/ on the shared filesystem; `snell merge` puts them
// together exactly. Slurm is driven through sbatch, squeue, sacct and scancel.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "scene_input.h"
#include "snell/core/error.h"
#include "snell/core/file_names.h"
#include "snell/core/limits.h"
#include "snell/core/text_file.h"
#include "snell/farm/farm_manifest.h"
#include "snell/farm/farm_status.h"
#include "snell/farm/sbatch_script.h"
#include "snell/farm/slurm_jobs.h"
#include "snell/integrators/progressive.h"
#include "snell/scene/memory_estimate.h"
#include "snell/scene/plan.h"

namespace snell::cli {

namespace {

namespace fs = std::filesystem;

struct FarmSlurmArgs {
    SceneInput scene;
    std::string output;
    int parts = 0;
    std::string split;  // empty: samples for Monte Carlo, tiles for Whitted and raster
    int spp = 0, width = 0, height = 0;
    std::uint64_t seed = 0;
    std::string mode;  // empty: as `snell render` decides (mc for rough or milk glass)
    std::string emitterSampling, textureFilter;
    SlurmSettings slurm;
    std::string snell;  // empty: this binary's absolute path
    bool dryRun = false, requeue = false;
    // Stopping rules of `snell render` that a split cannot honour: refused with the reason.
    double timeLimit = 0.0, targetError = 0.0;
    bool adaptive = false;
};

// Why a farm render takes none of the open-ended rules (docs/scale-out.md, "Time limits,
// error targets and adaptive sampling").
void refuseOpenEndedRules(const FarmSlurmArgs& args) {
    if (args.timeLimit > 0.0)
        throw UserError(
            "--time-limit cannot split: each part would stop at its own sample count and the "
            "ranges would not join; give --spp (from a short test's spp per second) and "
            "--time, Slurm's limit of each part");
    if (args.targetError > 0.0)
        throw UserError(
            "--target-error cannot split: the error is a property of the merged image; render "
            "a first --spp, read the merge's estimated error, and render further samples with "
            "`snell render --sample-range` (the merged image is itself mergeable)");
    if (args.adaptive)
        throw UserError(
            "--adaptive cannot split: each part would choose its pixels' sample counts from "
            "its own variance and reuse the same sample indices, so the parts would overlap "
            "(snell merge refuses adaptive renders for that reason)");
}

// The absolute path of the running snell binary: the nodes run the same file (a shared
// filesystem) unless --snell says otherwise.
std::string thisBinary() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw UserError("cannot find this program's path (/proc/self/exe): give --snell");
    return self.string();
}

std::string utcNow() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

// The manifest of the render the arguments describe (no job submitted yet). The scene is
// loaded here so a bad scene or option fails on the login node, not in N array tasks.
FarmManifest planFarm(const FarmSlurmArgs& args) {
    refuseOpenEndedRules(args);
    if (lowercaseExtension(args.output) != ".exr")
        throw UserError(SourceLocation{args.output, "", 0, 0},
                        "the farm's output must be .exr (snell merge writes the linear image "
                        "with its statistics; convert it afterwards)");
    Scene scene = loadSceneOrDefault(args.scene);
    if (args.width > 0) scene.camera.width = args.width;
    if (args.height > 0) scene.camera.height = args.height;
    if (args.spp > 0) scene.camera.samplesPerPixel = args.spp;
    applyTextureFilter(scene, args.textureFilter);
    std::string mode = args.mode;
    if (mode.empty()) mode = makePlan(scene).monteCarlo ? "mc" : "whitted";
    const bool monteCarlo = mode == "mc";
    if (!monteCarlo && !args.emitterSampling.empty())
        throw UserError("--emitter-sampling needs the Monte Carlo renderer (--mode mc)");
    const SplitKind kind = args.split.empty() ? (monteCarlo ? SplitKind::Samples : SplitKind::Tiles)
                                              : parseSplitKind(args.split);
    if (kind == SplitKind::Samples && !monteCarlo)
        throw UserError("--split samples needs the Monte Carlo renderer (--mode mc): the " + mode +
                        " renderer draws every sample of a pixel at once; split it by --split "
                        "tiles");
    const std::uint64_t spp = monteCarlo
                                  ? (args.spp > 0 ? static_cast<std::uint64_t>(args.spp)
                                                  : monteCarloSpp(scene.camera.samplesPerPixel))
                                  : static_cast<std::uint64_t>(scene.camera.samplesPerPixel);

    FarmManifest m;
    m.scene = args.scene.path.empty() ? std::string() : fs::absolute(args.scene.path).string();
    m.output = fs::absolute(args.output).lexically_normal().string();
    m.snell = args.snell.empty() ? shellQuote(thisBinary()) : args.snell;
    m.mode = mode;
    m.split = splitRender(kind, args.parts, scene.camera.width, scene.camera.height, spp);
    m.slurm = args.slurm;
    // Every setting that changes the pixels, spelt out, so no part decides one for itself.
    std::vector<std::string>& r = m.renderArguments;
    r = {"--mode",   mode,
         "--width",  std::to_string(scene.camera.width),
         "--height", std::to_string(scene.camera.height),
         "--seed",   std::to_string(args.seed)};
    if (kind == SplitKind::Tiles && (monteCarlo || args.spp > 0))
        r.insert(r.end(), {"--spp", std::to_string(spp)});
    if (!args.scene.camera.empty()) r.insert(r.end(), {"--camera", args.scene.camera});
    if (!args.scene.background.empty()) r.insert(r.end(), {"--background", args.scene.background});
    if (args.scene.allowExternalUris) r.push_back("--allow-external-uris");
    if (!args.emitterSampling.empty())
        r.insert(r.end(), {"--emitter-sampling", args.emitterSampling});
    if (!args.textureFilter.empty()) r.insert(r.end(), {"--texture-filter", args.textureFilter});
    return m;
}

// The merge job's peak memory, from the measurements of docs/scale-out.md: 150 bytes a pixel
// for the merged film, the one part `snell merge` holds while it merges it, and the write,
// whatever the number of parts.
std::uint64_t estimatedMergeBytes(const FarmSplit& split) {
    return static_cast<std::uint64_t>(split.width) * split.height * 150;
}

// The first difference between the render an earlier submission set up and this one, or
// empty when they are the same render (so its finished parts can be kept).
std::string renderDifference(const FarmManifest& before, const FarmManifest& now) {
    if (before.scene != now.scene) return "the scene (" + before.scene + ")";
    if (before.mode != now.mode) return "the renderer (" + before.mode + ")";
    if (before.renderArguments != now.renderArguments) {
        std::string text;
        for (const std::string& a : before.renderArguments) text += " " + a;
        return "the render options (" + text.substr(1) + ")";
    }
    if (before.split.kind != now.split.kind || before.split.spp != now.split.spp ||
        before.split.parts.size() != now.split.parts.size())
        return std::string("the split (") + std::to_string(before.split.parts.size()) +
               " parts by " + toString(before.split.kind) + ", " +
               std::to_string(before.split.spp) + " spp)";
    return {};
}

void printDryRun(const FarmManifest& manifest, const fs::path& farmDir,
                 const std::vector<int>& parts) {
    std::printf("# farm directory: %s (not written: --dry-run)\n", farmDir.string().c_str());
    std::printf("# merge: estimated peak memory %s\n",
                formatBytes(estimatedMergeBytes(manifest.split)).c_str());
    std::printf("# ---- %s\n%s", partsScriptPath(farmDir).string().c_str(),
                partsScript(manifest, farmDir).c_str());
    std::printf("# ---- %s\n%s", mergeScriptPath(farmDir).string().c_str(),
                mergeScript(manifest, farmDir).c_str());
    std::printf("# ---- submission\n");
    if (!parts.empty()) {
        std::string array = "sbatch --parsable";
        for (const std::string& o : arraySubmitOptions(parts)) array += " " + shellQuote(o);
        std::printf("%s %s\n", array.c_str(),
                    shellQuote(partsScriptPath(farmDir).string()).c_str());
    }
    std::string merge = "sbatch --parsable";
    if (!parts.empty())
        for (const std::string& o : mergeSubmitOptions("ARRAY_JOB_ID"))
            merge += " " + shellQuote(o);
    std::printf("%s %s\n", merge.c_str(), shellQuote(mergeScriptPath(farmDir).string()).c_str());
}

void writeScripts(const FarmManifest& manifest, const fs::path& farmDir) {
    for (const auto& sub : {farmDir, farmDir / "parts", farmDir / "logs"}) {
        std::error_code ec;
        fs::create_directories(sub, ec);
        if (ec)
            throw UserError(SourceLocation{sub.string(), "", 0, 0},
                            "cannot make the farm directory: " + ec.message());
    }
    writeTextFile(partsScriptPath(farmDir).string(), partsScript(manifest, farmDir));
    writeTextFile(mergeScriptPath(farmDir).string(), mergeScript(manifest, farmDir));
    writeManifest(farmDir, manifest);
}

int runFarmSlurm(const FarmSlurmArgs& args) {
    FarmManifest manifest = planFarm(args);
    const fs::path farmDir = farmDirectoryFor(manifest.output);
    checkWritableImagePath(manifest.output);
    std::vector<int> parts;
    for (const FarmPart& p : manifest.split.parts) parts.push_back(p.index);

    std::error_code ec;
    const bool earlier = fs::is_regular_file(manifestPath(farmDir), ec);
    std::string oldMergeJob;
    if (earlier) {
        const FarmManifest before = readManifest(farmDir);
        if (!args.requeue)
            throw UserError(SourceLocation{farmDir.string(), "", 0, 0},
                            "an earlier submission's farm directory: `snell farm status " +
                                farmDir.string() +
                                "` says what is done; add --requeue to submit only its missing "
                                "parts, or remove the directory to start over");
        const std::string difference = renderDifference(before, manifest);
        if (!difference.empty())
            throw UserError(SourceLocation{farmDir.string(), "", 0, 0},
                            "--requeue of a different render: the earlier submission has another " +
                                difference + "; remove the directory to start over");
        manifest.submissions = before.submissions;
        // Parts with a finished file stay; parts Slurm still runs or holds are not sent twice.
        const FarmStatus status = farmStatus(manifest, farmDir, queryJobs(farmJobIds(manifest)));
        parts.clear();
        for (const PartStatus& p : status.parts)
            if (p.state != PartState::Done && p.state != PartState::Running &&
                p.state != PartState::Queued)
                parts.push_back(p.index);
        for (const std::string& note : status.notes)
            std::fprintf(stderr, "snell: note: %s\n", note.c_str());
        const bool mergeQueued = status.mergeState.rfind("PENDING", 0) == 0 ||
                                 status.mergeState.rfind("RUNNING", 0) == 0;
        if (parts.empty() && (status.outputWritten || mergeQueued)) {
            std::printf("nothing to resubmit: %zu parts done or in the queue, merge %s\n",
                        manifest.split.parts.size(),
                        status.outputWritten ? "written" : ("job " + status.mergeJob).c_str());
            return 0;
        }
        if (mergeQueued) oldMergeJob = status.mergeJob;
    }
    if (args.dryRun) {
        printDryRun(manifest, farmDir, parts);
        return 0;
    }
    writeScripts(manifest, farmDir);
    FarmSubmission submission;
    submission.parts = parts;
    submission.submitted = utcNow();
    if (!oldMergeJob.empty()) {
        // It waits on an array with a failed task: it would never run.
        std::string why;
        if (!cancelJob(oldMergeJob, &why))
            std::fprintf(stderr, "snell: warning: cannot cancel the earlier merge job %s: %s\n",
                         oldMergeJob.c_str(), why.c_str());
    }
    if (!parts.empty()) {
        submission.arrayJob =
            submitBatchJob(partsScriptPath(farmDir).string(), arraySubmitOptions(parts));
        std::printf("parts: job %s, array %s (%zu of %zu parts)\n", submission.arrayJob.c_str(),
                    arrayTaskList(parts).c_str(), parts.size(), manifest.split.parts.size());
    }
    try {
        submission.mergeJob =
            submitBatchJob(mergeScriptPath(farmDir).string(),
                           submission.arrayJob.empty() ? std::vector<std::string>{}
                                                       : mergeSubmitOptions(submission.arrayJob));
    } catch (const UserError& e) {
        manifest.submissions.push_back(submission);
        writeManifest(farmDir, manifest);
        throw UserError(std::string(e.what()) + " (the parts were submitted: `snell farm merge " +
                        farmDir.string() + "` merges them when they are done)");
    }
    manifest.submissions.push_back(submission);
    writeManifest(farmDir, manifest);
    std::printf("merge: job %s%s -> %s (estimated peak memory %s)\n", submission.mergeJob.c_str(),
                submission.arrayJob.empty() ? "" : (" after job " + submission.arrayJob).c_str(),
                manifest.output.c_str(), formatBytes(estimatedMergeBytes(manifest.split)).c_str());
    std::printf("farm directory: %s (snell farm status %s)\n", farmDir.string().c_str(),
                shellQuote(farmDir.string()).c_str());
    return 0;
}

int runFarmStatus(const std::string& target, bool askQueue) {
    const fs::path farmDir = findFarmDirectory(target);
    const FarmManifest manifest = readManifest(farmDir);
    const QueueSnapshot queue = askQueue ? queryJobs(farmJobIds(manifest)) : QueueSnapshot{};
    std::fputs(formatFarmStatus(manifest, farmDir, farmStatus(manifest, farmDir, queue)).c_str(),
               stdout);
    return 0;
}

// Checks that every part is there, then becomes `snell merge` (which checks each part's
// range or window, scene and settings).
int runFarmMerge(const std::string& target) {
    const fs::path farmDir = findFarmDirectory(target);
    const FarmManifest manifest = readManifest(farmDir);
    const std::vector<int> missing = missingParts(manifest, farmDir);
    if (!missing.empty())
        throw UserError(SourceLocation{farmDir.string(), "", 0, 0},
                        "cannot merge " + manifest.output + ": " + std::to_string(missing.size()) +
                            " of " + std::to_string(manifest.split.parts.size()) +
                            " parts missing: " + describeParts(manifest, missing) +
                            " (`snell farm status` says why; the same `snell farm slurm` command "
                            "with --requeue resubmits them)");
    std::vector<std::string> argv = {thisBinary(), "merge", "-o", manifest.output};
    for (const FarmPart& p : manifest.split.parts) argv.push_back(partPath(farmDir, p.index));
    std::fprintf(stderr, "snell farm: merging %zu parts into %s\n", manifest.split.parts.size(),
                 manifest.output.c_str());
    std::fflush(stderr);
    std::vector<char*> raw;
    for (std::string& a : argv) raw.push_back(a.data());
    raw.push_back(nullptr);
    execv(raw[0], raw.data());
    throw UserError("cannot run " + argv[0] + " merge: " + std::strerror(errno));
}

}  // namespace

Command addFarmCommand(CLI::App& app) {
    CLI::App* farm = app.add_subcommand(
        "farm", "Spread one render over a Slurm cluster: job array, merge job, status");
    farm->require_subcommand(1);

    auto args = std::make_shared<FarmSlurmArgs>();
    CLI::App* slurm = farm->add_subcommand(
        "slurm",
        "Submit a render as a Slurm job array (one part per task) and a merge job after it");
    addSceneArgument(slurm, args->scene);
    slurm->add_option("-o,--output", args->output, "Merged image (.exr); parts go to OUT.farm/")
        ->required();
    slurm->add_option("--parts", args->parts, "Number of parts (array tasks)")
        ->required()
        ->check(CLI::Range(1, 100000));
    slurm
        ->add_option("--split", args->split,
                     "samples (Monte Carlo: sample ranges of the whole image; the default for "
                     "mc) or tiles (pixel windows, any renderer; the default otherwise)")
        ->check(CLI::IsMember({"samples", "tiles"}));
    slurm->add_option("--spp", args->spp, "Samples per pixel of the whole render")
        ->check(CLI::Range(1, limits::kMaxSpp));
    addSizeOptions(slurm, args->width, args->height, "Image", false);
    slurm->add_option("--seed", args->seed, "Seed of the pixel jitter")->capture_default_str();
    slurm
        ->add_option("--mode", args->mode,
                     "Renderer: whitted, raster or mc (default: as snell render chooses)")
        ->check(CLI::IsMember({"whitted", "raster", "mc"}));
    slurm->add_option("--emitter-sampling", args->emitterSampling,
                      "mc: mis, mis-all, light or bsdf")
        ->check(CLI::IsMember({"mis", "mis-all", "light", "bsdf"}));
    addTextureFilterOption(slurm, args->textureFilter);
    slurm->add_option("--time-limit", args->timeLimit, "Refused, with the reason (use --spp)");
    slurm->add_option("--target-error", args->targetError, "Refused, with the reason");
    slurm->add_flag("--adaptive", args->adaptive, "Refused, with the reason");
    slurm->add_option("--partition", args->slurm.partition, "Slurm partition of every job");
    slurm->add_option("--time", args->slurm.time,
                      "Slurm time limit of each part (sbatch --time, e.g. 2:00:00)");
    slurm->add_option("--merge-time", args->slurm.mergeTime, "Slurm time limit of the merge job");
    slurm
        ->add_option("--cpus-per-task", args->slurm.cpusPerTask,
                     "CPUs of each part (sbatch --cpus-per-task; snell's --threads); default 1")
        ->check(CLI::Range(1, 4096));
    slurm->add_option("--mem", args->slurm.memory, "Memory of each part (sbatch --mem, e.g. 8G)");
    slurm->add_option("--merge-mem", args->slurm.mergeMemory,
                      "Memory of the merge job (sbatch --mem; the submission prints an estimate)");
    slurm->add_option("--setup", args->slurm.setup,
                      "A shell line each job runs first, e.g. \"module load snell\" (repeatable)");
    slurm->add_option("--snell", args->snell,
                      "How a node runs snell, e.g. \"apptainer exec snell.sif snell\" (default: "
                      "this binary's path, on the shared filesystem)");
    slurm->add_flag("--dry-run", args->dryRun,
                    "Print the job scripts and the sbatch commands; submit and write nothing");
    slurm->add_flag("--requeue", args->requeue,
                    "Resubmit only the missing parts of an earlier submission of this render "
                    "(and a new merge job)");

    auto statusTarget = std::make_shared<std::string>();
    auto noQueue = std::make_shared<bool>(false);
    CLI::App* status =
        farm->add_subcommand("status", "Which parts are done, running, queued, failed or missing");
    status->add_option("farm", *statusTarget, "The farm directory, or the output image")
        ->required();
    status->add_flag("--no-queue", *noQueue, "Only the files: do not ask squeue and sacct");

    auto mergeTarget = std::make_shared<std::string>();
    CLI::App* merge = farm->add_subcommand(
        "merge", "Merge a farm's parts into its output; refuses an incomplete set (the merge job)");
    merge->add_option("farm", *mergeTarget, "The farm directory, or the output image")->required();

    return [=] {
        if (slurm->parsed()) return runFarmSlurm(*args);
        if (status->parsed()) return runFarmStatus(*statusTarget, !*noQueue);
        return runFarmMerge(*mergeTarget);
    };
}

}  // namespace snell::cli
