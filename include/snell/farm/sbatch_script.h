#pragma once
// The two batch scripts of a farm render: the parts' job array (one part per array task,
// SLURM_ARRAY_TASK_ID picking it) and the merge job that runs after them
// (`--dependency=afterok:ARRAY`). Both are plain bash with #SBATCH lines, written into the
// farm directory so a user can read, rerun or adapt them (docs/scale-out.md).
#include <filesystem>
#include <string>
#include <vector>

#include "snell/farm/farm_manifest.h"

namespace snell {

// `text` as one shell word: unchanged when it has only characters no shell treats
// specially, else in single quotes.
std::string shellQuote(const std::string& text);

// The `snell render` command of part `index` (the full command line, quoted) writing to
// its partial file.
std::string partRenderCommand(const FarmManifest& manifest, const std::filesystem::path& farmDir,
                              int index);

// The job array's script: #SBATCH lines (array 0..N-1, one log per task, requeue on
// preemption, the manifest's Slurm settings), then a case over SLURM_ARRAY_TASK_ID that
// renders that part to its partial name and renames it into place when the render succeeded.
std::string partsScript(const FarmManifest& manifest, const std::filesystem::path& farmDir);
// The merge job's script: `snell farm merge FARM_DIR`, which refuses an incomplete set.
std::string mergeScript(const FarmManifest& manifest, const std::filesystem::path& farmDir);

// The script file names inside the farm directory.
std::filesystem::path partsScriptPath(const std::filesystem::path& farmDir);
std::filesystem::path mergeScriptPath(const std::filesystem::path& farmDir);

// sbatch options of a submission: the array of `parts` (all of them or the ones resubmitted,
// as Slurm's "0-3" or "1,3" list), and of the merge job after array job `arrayJob` (a failed
// part cancels the merge instead of leaving it pending for ever).
std::vector<std::string> arraySubmitOptions(const std::vector<int>& parts);
std::vector<std::string> mergeSubmitOptions(const std::string& arrayJob);
// "0-3", "1,3", "0-2,5": the array task list.
std::string arrayTaskList(const std::vector<int>& parts);

}  // namespace snell
