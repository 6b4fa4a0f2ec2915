#include "snell/farm/sbatch_script.h"

#include <algorithm>
#include <sstream>

namespace snell {

namespace fs = std::filesystem;

std::string shellQuote(const std::string& text) {
    const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               std::string_view("_./:,=+-@%").find(c) != std::string_view::npos;
    });
    if (plain) return text;
    std::string quoted = "'";
    for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

fs::path partsScriptPath(const fs::path& farmDir) {
    return farmDir / "parts.sbatch";
}
fs::path mergeScriptPath(const fs::path& farmDir) {
    return farmDir / "merge.sbatch";
}

namespace {

std::string jobName(const FarmManifest& manifest) {
    return "snell-" + fs::path(manifest.output).stem().string();
}

// The #SBATCH lines both scripts share.
void writeCommonDirectives(std::ostream& out, const FarmManifest& manifest, bool merge) {
    const SlurmSettings& s = manifest.slurm;
    if (!s.partition.empty()) out << "#SBATCH --partition=" << shellQuote(s.partition) << "\n";
    const std::string& time = merge ? s.mergeTime : s.time;
    if (!time.empty()) out << "#SBATCH --time=" << shellQuote(time) << "\n";
    // A requeued task appends to its log instead of replacing the first attempt's.
    out << "#SBATCH --open-mode=append\n";
}

void writeSetup(std::ostream& out, const FarmManifest& manifest) {
    out << "set -euo pipefail\n";
    for (const std::string& line : manifest.slurm.setup) out << line << "\n";
}

}  // namespace

// Appends a space and `word`, quoted (appending, not `" " + word`: GCC 12 warns falsely
// on that form, -Wrestrict).
static void appendWord(std::string& command, const std::string& word) {
    command += ' ';
    command += shellQuote(word);
}

std::string partRenderCommand(const FarmManifest& manifest, const fs::path& farmDir, int index) {
    const FarmPart& part = manifest.split.parts.at(static_cast<std::size_t>(index));
    std::string command = manifest.snell + " render";
    if (!manifest.scene.empty()) appendWord(command, manifest.scene);
    for (const std::string& a : manifest.renderArguments) appendWord(command, a);
    for (const std::string& a : partRenderArguments(manifest.split, part)) appendWord(command, a);
    appendWord(command, "--threads");
    appendWord(command, std::to_string(std::max(1, manifest.slurm.cpusPerTask)));
    appendWord(command, "--timings");
    appendWord(command, "-o");
    appendWord(command, partialPartPath(farmDir, index).string());
    return command;
}

std::string partsScript(const FarmManifest& manifest, const fs::path& farmDir) {
    const int count = static_cast<int>(manifest.split.parts.size());
    std::ostringstream out;
    out << "#!/bin/bash\n"
        << "# snell farm: the " << count << " parts of " << manifest.output << ",\n"
        << "# one Slurm array task each (SLURM_ARRAY_TASK_ID is the part), split by "
        << toString(manifest.split.kind) << ".\n"
        << "# Written by `snell farm slurm`; `snell farm status " << farmDir.string()
        << "` says what is done.\n"
        << "#SBATCH --job-name=" << shellQuote(jobName(manifest)) << "\n"
        << "#SBATCH --array=0-" << count - 1 << "\n"
        << "#SBATCH --output=" << shellQuote((farmDir / "logs" / "part-%3a.log").string())
        << "\n"
        // Preemption or a node failure puts the task back in the queue; it starts over.
        << "#SBATCH --requeue\n";
    if (manifest.slurm.cpusPerTask > 0)
        out << "#SBATCH --cpus-per-task=" << manifest.slurm.cpusPerTask << "\n";
    if (!manifest.slurm.memory.empty())
        out << "#SBATCH --mem=" << shellQuote(manifest.slurm.memory) << "\n";
    writeCommonDirectives(out, manifest, false);
    writeSetup(out, manifest);
    out << "task=\"${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array}\"\n"
        << "case \"$task\" in\n";
    for (int i = 0; i < count; ++i) {
        out << "    " << i << ")\n"
            << "        # " << describePart(manifest.split, manifest.split.parts[i]) << "\n"
            << "        final=" << shellQuote(partPath(farmDir, i).string()) << "\n"
            << "        partial=" << shellQuote(partialPartPath(farmDir, i).string()) << "\n"
            << "        render() { " << partRenderCommand(manifest, farmDir, i) << "; }\n"
            << "        ;;\n";
    }
    out << "    *)\n"
        << "        echo \"snell farm: there is no part $task (0 to " << count - 1 << ")\" >&2\n"
        << "        exit 2\n"
        << "        ;;\n"
        << "esac\n"
        << "echo \"snell farm: part $task on $(hostname), job ${SLURM_JOB_ID:-?}, "
           "$(date -u +%Y-%m-%dT%H:%M:%SZ)\"\n"
        << "rm -f \"$partial\"\n"
        << "# Rendered under a temporary name and renamed only when the render succeeded: an\n"
        << "# interrupted render (time limit, preemption) writes the image so far, which must\n"
        << "# never pass for a finished part.\n"
        << "render\n"
        << "mv -f \"$partial\" \"$final\"\n"
        << "echo \"snell farm: part $task done: $final\"\n";
    return out.str();
}

std::string mergeScript(const FarmManifest& manifest, const fs::path& farmDir) {
    std::ostringstream out;
    out << "#!/bin/bash\n"
        << "# snell farm: merges the " << manifest.split.parts.size() << " parts into "
        << manifest.output << ",\n"
        << "# submitted with --dependency=afterok:<the parts' array job>. `snell farm merge`\n"
        << "# refuses an incomplete set and names the missing parts.\n"
        << "#SBATCH --job-name=" << shellQuote(jobName(manifest) + "-merge") << "\n"
        << "#SBATCH --output=" << shellQuote(mergeLogPath(farmDir).string()) << "\n";
    if (!manifest.slurm.mergeMemory.empty())
        out << "#SBATCH --mem=" << shellQuote(manifest.slurm.mergeMemory) << "\n";
    writeCommonDirectives(out, manifest, true);
    writeSetup(out, manifest);
    out << manifest.snell << " farm merge " << shellQuote(farmDir.string()) << "\n";
    return out.str();
}

std::string arrayTaskList(const std::vector<int>& parts) {
    std::vector<int> sorted = parts;
    std::sort(sorted.begin(), sorted.end());
    std::string list;
    for (std::size_t i = 0; i < sorted.size();) {
        std::size_t j = i;
        while (j + 1 < sorted.size() && sorted[j + 1] == sorted[j] + 1) ++j;
        if (!list.empty()) list += ',';
        list += std::to_string(sorted[i]);
        if (j > i) {
            list += '-';
            list += std::to_string(sorted[j]);
        }
        i = j + 1;
    }
    return list;
}

std::vector<std::string> arraySubmitOptions(const std::vector<int>& parts) {
    return {"--array=" + arrayTaskList(parts)};
}

std::vector<std::string> mergeSubmitOptions(const std::string& arrayJob) {
    return {"--dependency=afterok:" + arrayJob, "--kill-on-invalid-dep=yes"};
}

}  // namespace snell
