#pragma once
// Slurm through its command-line tools (sbatch, squeue, sacct, scancel), never libslurm:
// the tools are on every cluster's login node and their output formats are documented and
// stable (`--parsable`, `-o` formats), where the library's ABI changes with each release.
#include <optional>
#include <string>
#include <vector>

namespace snell {

// Submits `script` with `options` placed before it (they override its #SBATCH lines) and
// returns the job id `sbatch --parsable` printed. UserError with sbatch's message when it
// is missing or refuses.
std::string submitBatchJob(const std::string& script, const std::vector<std::string>& options);
// The job id of `sbatch --parsable` output: "123" or "123;cluster" -> "123". UserError when
// there is none.
std::string parseSubmittedJobId(const std::string& sbatchOutput);

// Cancels a job (scancel); false with `why` filled when scancel is missing or fails.
bool cancelJob(const std::string& jobId, std::string* why);

// One job or array task as squeue or sacct report it.
struct JobState {
    std::string job;     // the job id (of the array, for an array task)
    int task = -1;       // the array task id; -1 for a job that is not an array task
    std::string state;   // PENDING, RUNNING, COMPLETED, FAILED, TIMEOUT, PREEMPTED, ...
    std::string reason;  // squeue's reason (Dependency, Resources, ...) or sacct's exit code
};

// Lines "JOBID|STATE|REASON" of `squeue -h -r -o %i|%T|%r`; JOBID is "123", "123_4" or, for
// array tasks not yet split off, "123_[4-6,9%2]" (one entry per task).
std::vector<JobState> parseSqueueLines(const std::string& text);
// Lines "JOBID|STATE|EXITCODE" of `sacct -n -P -X -o JobID,State,ExitCode`; the state may
// carry a suffix ("CANCELLED by 0"), of which the first word is kept.
std::vector<JobState> parseSacctLines(const std::string& text);

// What the scheduler says about some jobs right now. A tool that is missing or fails
// (sacct without accounting storage) leaves its list empty and says why in `notes`.
struct QueueSnapshot {
    bool queueKnown = false;         // squeue answered
    std::vector<JobState> queued;    // squeue: pending and running jobs
    std::vector<JobState> finished;  // sacct: every state it remembers
    std::vector<std::string> notes;
};
QueueSnapshot queryJobs(const std::vector<std::string>& jobIds);

// The entry for array task `task` of job `job` (or job `job` itself with task -1).
std::optional<JobState> findJob(const std::vector<JobState>& jobs, const std::string& job,
                                int task);

}  // namespace snell
