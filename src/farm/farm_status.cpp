#include "snell/farm/farm_status.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace snell {

namespace fs = std::filesystem;

const char* toString(PartState state) {
    switch (state) {
        case PartState::Done:
            return "done";
        case PartState::Running:
            return "running";
        case PartState::Queued:
            return "queued";
        case PartState::Failed:
            return "failed";
        case PartState::Missing:
            return "missing";
    }
    return "?";
}

namespace {

bool isFile(const fs::path& path) {
    std::error_code ec;
    return fs::is_regular_file(path, ec);
}

// The last non-empty line of a task's log: usually why it failed.
std::string lastLogLine(const fs::path& log) {
    std::ifstream in(log);
    std::string line, last;
    while (std::getline(in, line))
        if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
    return last;
}

// The last submission that sent part `index`, or null.
const FarmSubmission* lastSubmissionOf(const FarmManifest& manifest, int index) {
    for (auto s = manifest.submissions.rbegin(); s != manifest.submissions.rend(); ++s)
        for (int p : s->parts)
            if (p == index) return &*s;
    return nullptr;
}

}  // namespace

std::vector<int> missingParts(const FarmManifest& manifest, const fs::path& farmDir) {
    std::vector<int> missing;
    for (const FarmPart& part : manifest.split.parts)
        if (!isFile(partPath(farmDir, part.index))) missing.push_back(part.index);
    return missing;
}

std::vector<std::string> farmJobIds(const FarmManifest& manifest) {
    std::vector<std::string> ids;
    for (const FarmSubmission& s : manifest.submissions) {
        if (!s.arrayJob.empty()) ids.push_back(s.arrayJob);
        if (!s.mergeJob.empty()) ids.push_back(s.mergeJob);
    }
    return ids;
}

FarmStatus farmStatus(const FarmManifest& manifest, const fs::path& farmDir,
                      const QueueSnapshot& queue) {
    FarmStatus status;
    status.notes = queue.notes;
    for (const FarmPart& part : manifest.split.parts) {
        PartStatus p;
        p.index = part.index;
        const fs::path file = partPath(farmDir, part.index);
        const FarmSubmission* submission = lastSubmissionOf(manifest, part.index);
        if (submission) p.job = submission->arrayJob + "_" + std::to_string(part.index);
        std::vector<std::string> details;
        if (isFile(file)) {
            p.state = PartState::Done;
            std::error_code ec;
            p.bytes = fs::file_size(file, ec);
        } else if (submission) {
            if (auto q = findJob(queue.queued, submission->arrayJob, part.index)) {
                p.state = q->state == "RUNNING" || q->state == "COMPLETING" ? PartState::Running
                                                                            : PartState::Queued;
                details.push_back(q->state + (q->reason.empty() || q->reason == "None"
                                                  ? std::string()
                                                  : " (" + q->reason + ")"));
            } else if (auto f = findJob(queue.finished, submission->arrayJob, part.index)) {
                // sacct remembers it; with no file, it ended without a part whatever it says.
                const bool live =
                    f->state == "RUNNING" || f->state == "PENDING" || f->state == "REQUEUED";
                p.state = live ? PartState::Queued : PartState::Failed;
                details.push_back(f->state + (f->reason.empty() ? "" : ", exit " + f->reason));
            }
        }
        if (p.state != PartState::Done) {
            if (isFile(partialPartPath(farmDir, part.index)))
                details.push_back("a partial file (an unfinished render) is there");
            if (p.state != PartState::Running && p.state != PartState::Queued) {
                const std::string last = lastLogLine(partLogPath(farmDir, part.index));
                if (!last.empty()) details.push_back("log: " + last);
            }
        }
        for (const std::string& d : details) p.detail += (p.detail.empty() ? "" : "; ") + d;
        status.parts.push_back(p);
    }
    if (!manifest.submissions.empty()) {
        status.mergeJob = manifest.submissions.back().mergeJob;
        if (auto q = findJob(queue.queued, status.mergeJob, -1))
            status.mergeState =
                q->state +
                (q->reason.empty() || q->reason == "None" ? std::string() : " (" + q->reason + ")");
        else if (auto f = findJob(queue.finished, status.mergeJob, -1))
            status.mergeState = f->state;
    }
    status.outputWritten = isFile(manifest.output);
    return status;
}

std::string describeParts(const FarmManifest& manifest, const std::vector<int>& indices) {
    std::string text;
    for (int i : indices)
        text += (text.empty() ? "" : ", ") + std::to_string(i) + " (" +
                describePart(manifest.split, manifest.split.parts.at(static_cast<std::size_t>(i))) +
                ")";
    return text;
}

std::string formatFarmStatus(const FarmManifest& manifest, const fs::path& farmDir,
                             const FarmStatus& status) {
    std::ostringstream out;
    out << "farm " << farmDir.string() << ": " << manifest.split.parts.size() << " parts by "
        << toString(manifest.split.kind) << " of " << manifest.split.width << "x"
        << manifest.split.height << ", " << manifest.split.spp << " spp, " << manifest.mode << "\n";
    int counts[5] = {0, 0, 0, 0, 0};
    std::vector<int> notDone;
    for (const PartStatus& p : status.parts) {
        ++counts[static_cast<int>(p.state)];
        if (p.state != PartState::Done) notDone.push_back(p.index);
        char line[64];
        std::snprintf(line, sizeof(line), "part %3d  %-8s", p.index, toString(p.state));
        out << line << "  "
            << describePart(manifest.split,
                            manifest.split.parts.at(static_cast<std::size_t>(p.index)));
        if (!p.job.empty()) out << "  job " << p.job;
        if (p.state == PartState::Done) out << "  " << p.bytes << " bytes";
        if (!p.detail.empty()) out << "  " << p.detail;
        out << "\n";
    }
    out << counts[0] << " of " << status.parts.size() << " done";
    for (int s = 1; s < 5; ++s)
        if (counts[s] > 0) out << ", " << counts[s] << " " << toString(static_cast<PartState>(s));
    out << "\n";
    if (!notDone.empty()) out << "not done: " << describeParts(manifest, notDone) << "\n";
    if (!status.mergeJob.empty())
        out << "merge: job " << status.mergeJob
            << (status.mergeState.empty() ? "" : " " + status.mergeState) << "\n";
    out << "output: " << manifest.output << (status.outputWritten ? " (written)" : " (not yet)")
        << "\n";
    for (const std::string& note : status.notes) out << "note: " << note << "\n";
    return out.str();
}

}  // namespace snell
