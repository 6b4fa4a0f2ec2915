#include "snell/farm/farm_manifest.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "snell/core/error.h"
#include "snell/core/text_file.h"

namespace snell {

namespace fs = std::filesystem;

namespace {

constexpr int kManifestVersion = 1;

std::string partStem(int index) {
    char name[32];
    std::snprintf(name, sizeof(name), "part-%03d", index);
    return name;
}

}  // namespace

fs::path farmDirectoryFor(const fs::path& output) {
    fs::path dir = output;
    dir.replace_extension(".farm");
    return dir;
}

fs::path findFarmDirectory(const fs::path& dirOrOutput) {
    std::error_code ec;
    if (fs::is_regular_file(manifestPath(dirOrOutput), ec)) return dirOrOutput;
    const fs::path dir = farmDirectoryFor(dirOrOutput);
    if (fs::is_regular_file(manifestPath(dir), ec)) return dir;
    throw UserError(SourceLocation{dirOrOutput.string(), "", 0, 0},
                    "not a farm directory, nor an output with one beside it (no " +
                        manifestPath(dir).string() + ")");
}

fs::path manifestPath(const fs::path& farmDir) {
    return farmDir / "farm.json";
}
fs::path partPath(const fs::path& farmDir, int index) {
    return farmDir / "parts" / (partStem(index) + ".exr");
}
fs::path partialPartPath(const fs::path& farmDir, int index) {
    return farmDir / "parts" / ("." + partStem(index) + ".partial.exr");
}
fs::path partLogPath(const fs::path& farmDir, int index) {
    return farmDir / "logs" / (partStem(index) + ".log");
}
fs::path mergeLogPath(const fs::path& farmDir) {
    return farmDir / "logs" / "merge.log";
}

std::string manifestToJson(const FarmManifest& m) {
    nlohmann::ordered_json parts = nlohmann::ordered_json::array();
    for (const FarmPart& p : m.split.parts)
        parts.push_back({{"index", p.index},
                         {"samples", {p.samples.begin, p.samples.end}},
                         {"window", {p.window.x0, p.window.x1, p.window.y0, p.window.y1}}});
    nlohmann::ordered_json submissions = nlohmann::ordered_json::array();
    for (const FarmSubmission& s : m.submissions)
        submissions.push_back({{"array_job", s.arrayJob},
                               {"parts", s.parts},
                               {"merge_job", s.mergeJob},
                               {"submitted", s.submitted}});
    const nlohmann::ordered_json json = {{"snell_farm", kManifestVersion},
                                         {"scene", m.scene},
                                         {"output", m.output},
                                         {"snell", m.snell},
                                         {"mode", m.mode},
                                         {"render_arguments", m.renderArguments},
                                         {"split",
                                          {{"kind", toString(m.split.kind)},
                                           {"width", m.split.width},
                                           {"height", m.split.height},
                                           {"spp", m.split.spp},
                                           {"parts", parts}}},
                                         {"slurm",
                                          {{"partition", m.slurm.partition},
                                           {"time", m.slurm.time},
                                           {"merge_time", m.slurm.mergeTime},
                                           {"cpus_per_task", m.slurm.cpusPerTask},
                                           {"memory", m.slurm.memory},
                                           {"merge_memory", m.slurm.mergeMemory},
                                           {"setup", m.slurm.setup}}},
                                         {"submissions", submissions}};
    return json.dump(2) + "\n";
}

FarmManifest manifestFromJson(const std::string& text, const std::string& file) {
    const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
    if (json.is_discarded() || !json.is_object())
        throw UserError(SourceLocation{file, "", 0, 0}, "not a snell farm manifest (not JSON)");
    std::string key;  // the key being read, for the message
    try {
        key = "snell_farm";
        if (json.at(key).get<int>() != kManifestVersion)
            throw UserError(SourceLocation{file, key, 0, 0},
                            "a farm manifest of another snell version (" + json.at(key).dump() +
                                ", this one reads " + std::to_string(kManifestVersion) + ")");
        FarmManifest m;
        key = "scene";
        m.scene = json.at(key).get<std::string>();
        key = "output";
        m.output = json.at(key).get<std::string>();
        key = "snell";
        m.snell = json.at(key).get<std::string>();
        key = "mode";
        m.mode = json.at(key).get<std::string>();
        key = "render_arguments";
        m.renderArguments = json.at(key).get<std::vector<std::string>>();
        const nlohmann::json& split = json.at("split");
        key = "split.kind";
        m.split.kind = parseSplitKind(split.at("kind").get<std::string>());
        key = "split.width";
        m.split.width = split.at("width").get<int>();
        key = "split.height";
        m.split.height = split.at("height").get<int>();
        key = "split.spp";
        m.split.spp = split.at("spp").get<std::uint64_t>();
        key = "split.parts";
        for (const nlohmann::json& p : split.at("parts")) {
            FarmPart part;
            part.index = p.at("index").get<int>();
            const auto samples = p.at("samples").get<std::vector<std::uint64_t>>();
            const auto window = p.at("window").get<std::vector<int>>();
            if (samples.size() != 2 || window.size() != 4)
                throw UserError(SourceLocation{file, key, 0, 0},
                                "a part's samples or window has the wrong length");
            part.samples = {samples[0], samples[1]};
            part.window = {window[0], window[1], window[2], window[3]};
            m.split.parts.push_back(part);
        }
        const nlohmann::json& slurm = json.at("slurm");
        key = "slurm";
        m.slurm.partition = slurm.at("partition").get<std::string>();
        m.slurm.time = slurm.at("time").get<std::string>();
        m.slurm.mergeTime = slurm.at("merge_time").get<std::string>();
        m.slurm.cpusPerTask = slurm.at("cpus_per_task").get<int>();
        m.slurm.memory = slurm.at("memory").get<std::string>();
        m.slurm.mergeMemory = slurm.at("merge_memory").get<std::string>();
        m.slurm.setup = slurm.at("setup").get<std::vector<std::string>>();
        key = "submissions";
        for (const nlohmann::json& s : json.at(key))
            m.submissions.push_back(
                {s.at("array_job").get<std::string>(), s.at("parts").get<std::vector<int>>(),
                 s.at("merge_job").get<std::string>(), s.at("submitted").get<std::string>()});
        return m;
    } catch (const nlohmann::json::exception& e) {
        throw UserError(SourceLocation{file, key, 0, 0},
                        std::string("not a snell farm manifest: ") + e.what());
    }
}

void writeManifest(const fs::path& farmDir, const FarmManifest& manifest) {
    writeTextFile(manifestPath(farmDir).string(), manifestToJson(manifest));
}

FarmManifest readManifest(const fs::path& farmDir) {
    const std::string file = manifestPath(farmDir).string();
    return manifestFromJson(readTextFile(file), file);
}

}  // namespace snell
