#include "snell/farm/slurm_jobs.h"

#include <sstream>

#include "snell/core/error.h"
#include "snell/farm/run_program.h"

namespace snell {

namespace {

std::string firstLine(const std::string& text) {
    const std::string line = text.substr(0, text.find('\n'));
    return line.empty() ? std::string("(no message)") : line;
}

std::string trimmed(const std::string& text) {
    const auto begin = text.find_first_not_of(" \t\r\n");
    if (begin == std::string::npos) return {};
    const auto end = text.find_last_not_of(" \t\r\n");
    return text.substr(begin, end - begin + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, '|')) fields.push_back(trimmed(field));
    return fields;
}

bool isDigits(const std::string& text) {
    if (text.empty()) return false;
    for (char c : text)
        if (c < '0' || c > '9') return false;
    return true;
}

// Appends one entry per task of "123", "123_4" or "123_[1-3,7%2]" with `state` and `reason`;
// ids it cannot read are skipped (squeue's own jobs of other formats, heterogeneous jobs).
void addJobEntries(const std::string& id, const std::string& state, const std::string& reason,
                   std::vector<JobState>& out) {
    const auto underscore = id.find('_');
    if (underscore == std::string::npos) {
        if (isDigits(id)) out.push_back({id, -1, state, reason});
        return;
    }
    const std::string job = id.substr(0, underscore);
    std::string tasks = id.substr(underscore + 1);
    if (!isDigits(job)) return;
    if (isDigits(tasks)) {
        out.push_back({job, std::stoi(tasks), state, reason});
        return;
    }
    if (tasks.size() < 2 || tasks.front() != '[' || tasks.back() != ']') return;
    tasks = tasks.substr(1, tasks.size() - 2);
    tasks = tasks.substr(0, tasks.find('%'));  // "%2": the array's concurrency limit
    std::istringstream in(tasks);
    std::string piece;
    while (std::getline(in, piece, ',')) {
        const auto dash = piece.find('-');
        const std::string first = piece.substr(0, dash);
        const std::string last = dash == std::string::npos ? first : piece.substr(dash + 1);
        if (!isDigits(first) || !isDigits(last)) continue;
        for (int t = std::stoi(first); t <= std::stoi(last); ++t)
            out.push_back({job, t, state, reason});
    }
}

// Lines "JOBID|STATE|THIRD" of squeue or sacct: the state's first word (sacct may append
// "by UID"; squeue's states are one word), the third field as the reason or exit code.
std::vector<JobState> parseJobLines(const std::string& text) {
    std::vector<JobState> jobs;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        const std::vector<std::string> f = splitFields(line);
        if (f.size() < 2) continue;
        addJobEntries(f[0], f[1].substr(0, f[1].find(' ')), f.size() > 2 ? f[2] : std::string(),
                      jobs);
    }
    return jobs;
}

}  // namespace

std::string parseSubmittedJobId(const std::string& sbatchOutput) {
    const std::string line = trimmed(firstLine(sbatchOutput));
    const std::string id = line.substr(0, line.find(';'));
    if (!isDigits(id))
        throw UserError("sbatch printed no job id (\"" + line + "\"): was it run with --parsable?");
    return id;
}

std::string submitBatchJob(const std::string& script, const std::vector<std::string>& options) {
    std::vector<std::string> argv = {"sbatch", "--parsable"};
    argv.insert(argv.end(), options.begin(), options.end());
    argv.push_back(script);
    const ProgramResult result = runProgram(argv);
    if (!result.started)
        throw UserError("cannot run sbatch (" + result.error +
                        "): is this a Slurm login node? (--dry-run prints the scripts instead)");
    if (result.exitCode != 0)
        throw UserError(SourceLocation{script, "", 0, 0},
                        "sbatch refused the job: " + trimmed(result.err + result.out));
    return parseSubmittedJobId(result.out);
}

bool cancelJob(const std::string& jobId, std::string* why) {
    const ProgramResult result = runProgram({"scancel", jobId});
    if (result.started && result.exitCode == 0) return true;
    if (why) *why = result.started ? trimmed(result.err) : result.error;
    return false;
}

std::vector<JobState> parseSqueueLines(const std::string& text) {
    return parseJobLines(text);
}

std::vector<JobState> parseSacctLines(const std::string& text) {
    return parseJobLines(text);
}

QueueSnapshot queryJobs(const std::vector<std::string>& jobIds) {
    QueueSnapshot snapshot;
    if (jobIds.empty()) return snapshot;
    std::string list;
    for (const std::string& id : jobIds) list += (list.empty() ? "" : ",") + id;
    // All of the user's jobs, filtered here: squeue -j fails as a whole once one of the ids
    // has left its memory (MinJobAge).
    const ProgramResult squeue = runProgram({"squeue", "-h", "-r", "--me", "-o", "%i|%T|%r"});
    if (!squeue.started)
        snapshot.notes.push_back("squeue not found: the queue state is unknown");
    else if (squeue.exitCode != 0)
        snapshot.notes.push_back("squeue failed: " + firstLine(squeue.err));
    else {
        snapshot.queueKnown = true;
        for (const JobState& j : parseSqueueLines(squeue.out))
            for (const std::string& id : jobIds)
                if (j.job == id) snapshot.queued.push_back(j);
    }
    const ProgramResult sacct =
        runProgram({"sacct", "-n", "-P", "-X", "-j", list, "-o", "JobID,State,ExitCode"});
    if (!sacct.started)
        snapshot.notes.push_back("sacct not found: the states of finished tasks are unknown");
    else if (sacct.exitCode != 0)
        snapshot.notes.push_back("sacct: " + firstLine(sacct.err + sacct.out) +
                                 " (the states of finished tasks are unknown)");
    else
        snapshot.finished = parseSacctLines(sacct.out);
    return snapshot;
}

std::optional<JobState> findJob(const std::vector<JobState>& jobs, const std::string& job,
                                int task) {
    for (const JobState& j : jobs)
        if (j.job == job && j.task == task) return j;
    return std::nullopt;
}

}  // namespace snell
