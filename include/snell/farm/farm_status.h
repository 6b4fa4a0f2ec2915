#pragma once
// Which parts of a farm render are done, running, queued, failed or missing: from the files
// in the farm directory (a part is done when its final file exists, since only a
// successful render is renamed to it) and, where Slurm answers, from squeue and sacct.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "snell/farm/farm_manifest.h"
#include "snell/farm/slurm_jobs.h"

namespace snell {

enum class PartState {
    Done,     // its final file exists
    Running,  // no file yet; its array task runs
    Queued,   // no file yet; its array task waits (the reason says for what)
    Failed,   // no file; its last task ended without one (sacct's state says how)
    Missing,  // no file, and the scheduler knows of no task for it (or was not asked)
};
const char* toString(PartState state);

struct PartStatus {
    int index = 0;
    PartState state = PartState::Missing;
    std::string job;           // "123_4": the array task that renders it last; empty if never sent
    std::string detail;        // the scheduler's state and reason, the partial file, the log's end
    std::uintmax_t bytes = 0;  // size of the final file when done
};

struct FarmStatus {
    std::vector<PartStatus> parts;
    std::string mergeJob;    // of the last submission; empty when none
    std::string mergeState;  // what the scheduler says of it; empty when unknown
    bool outputWritten = false;
    std::vector<std::string> notes;  // what could not be asked (queryJobs)
};

// The parts without a final file, in index order (no scheduler needed).
std::vector<int> missingParts(const FarmManifest& manifest, const std::filesystem::path& farmDir);

// The status of every part; `queue` may be empty (no Slurm), then unfinished parts are
// Missing with what the files say.
FarmStatus farmStatus(const FarmManifest& manifest, const std::filesystem::path& farmDir,
                      const QueueSnapshot& queue);

// The job ids the manifest knows (array and merge jobs of every submission), for queryJobs.
std::vector<std::string> farmJobIds(const FarmManifest& manifest);

// The report `snell farm status` prints: one line per part, then the totals, the missing
// parts by number, the merge job and the output.
std::string formatFarmStatus(const FarmManifest& manifest, const std::filesystem::path& farmDir,
                             const FarmStatus& status);

// "1 (samples 16:32), 3 (samples 48:64)": parts by number and what each renders.
std::string describeParts(const FarmManifest& manifest, const std::vector<int>& indices);

}  // namespace snell
