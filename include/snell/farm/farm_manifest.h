#pragma once
// The farm directory of a split render and its manifest, farm.json: what was split how,
// the command every part runs, the Slurm settings and the jobs submitted so far. It sits
// beside the output on the shared filesystem (OUT.exr -> OUT.farm/) and is the state that
// `snell farm status`, `snell farm merge` and a resubmission (`--requeue`) read.
//
//   OUT.farm/farm.json                 this manifest
//   OUT.farm/parts.sbatch, merge.sbatch  the job scripts (sbatch_script.h)
//   OUT.farm/parts/part-007.exr        part 7, renamed into place when its render succeeded
//   OUT.farm/parts/.part-007.partial.exr  part 7 while (or if) its render did not finish
//   OUT.farm/logs/part-007.log, merge.log  Slurm's output of each task and of the merge
#include <filesystem>
#include <string>
#include <vector>

#include "snell/farm/part_split.h"

namespace snell {

struct SlurmSettings {
    std::string partition;           // sbatch --partition; empty: the cluster's default
    std::string time;                // sbatch --time of each part (e.g. "2:00:00"); empty: default
    std::string mergeTime;           // sbatch --time of the merge job; empty: default
    int cpusPerTask = 0;             // sbatch --cpus-per-task, also snell's --threads; 0: one CPU
    std::string memory;              // sbatch --mem of each part (e.g. "4G"); empty: default
    std::string mergeMemory;         // sbatch --mem of the merge job; empty: default
    std::vector<std::string> setup;  // shell lines run before snell (`module load ...`)
};

// One sbatch of the parts' array (and its merge job).
struct FarmSubmission {
    std::string arrayJob;    // Slurm job id of the array
    std::vector<int> parts;  // the array task ids submitted
    std::string mergeJob;    // job id of the dependent merge job
    std::string submitted;   // UTC, ISO 8601
};

struct FarmManifest {
    std::string scene;   // absolute path; empty: the built-in default scene
    std::string output;  // absolute path of the merged image (.exr)
    std::string snell;   // shell words that run snell on a node (a path, `apptainer exec ...`)
    std::string mode;    // the renderer every part runs: whitted, raster or mc
    std::vector<std::string> renderArguments;  // `snell render` arguments every part shares
    FarmSplit split;
    SlurmSettings slurm;
    std::vector<FarmSubmission> submissions;  // oldest first
};

// OUT.farm beside OUT (its extension replaced).
std::filesystem::path farmDirectoryFor(const std::filesystem::path& output);
// The farm directory named by `dirOrOutput`: itself when it holds farm.json, else the farm
// directory of that output image. UserError when neither holds a manifest.
std::filesystem::path findFarmDirectory(const std::filesystem::path& dirOrOutput);

std::filesystem::path manifestPath(const std::filesystem::path& farmDir);
std::filesystem::path partPath(const std::filesystem::path& farmDir, int index);
std::filesystem::path partialPartPath(const std::filesystem::path& farmDir, int index);
std::filesystem::path partLogPath(const std::filesystem::path& farmDir, int index);
std::filesystem::path mergeLogPath(const std::filesystem::path& farmDir);

std::string manifestToJson(const FarmManifest& manifest);
// UserError naming `file` and the key when `text` is not a manifest this version wrote.
FarmManifest manifestFromJson(const std::string& text, const std::string& file);

// Writes farm.json through a temporary file and a rename (a reader never sees half of it).
void writeManifest(const std::filesystem::path& farmDir, const FarmManifest& manifest);
FarmManifest readManifest(const std::filesystem::path& farmDir);

}  // namespace snell
