#include "snell/validate/refraction_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "snell/core/error.h"
#include "snell/validate/refraction_report.h"

namespace snell {
namespace {

constexpr double kU = 0x1p-53;

const RefractionReport& defaultReport() {
    static const RefractionReport report = runRefractionValidation({});
    return report;
}

std::string lastLine(const std::string& text) {
    std::string trimmed = text;
    while (!trimmed.empty() && trimmed.back() == '\n') trimmed.pop_back();
    return trimmed.substr(trimmed.rfind('\n') + 1);
}

const RegimeSummary* findRegime(const RefractionReport& report, const std::string& regime) {
    for (const RegimeSummary& s : report.regimes)
        if (s.regime == regime) return &s;
    return nullptr;
}

// The whole default sweep (2 outside indices x 5 IORs x 8 angles x 4 thicknesses x 5
// orientations x 2 positions) with the analytic tracer passes with the derived tolerances.
TEST(RefractionValidation, DefaultSweepWithAnalyticTracerPasses) {
    const RefractionReport& report = defaultReport();
    EXPECT_EQ(report.records.size(), 2u * 5 * 8 * 4 * 5 * 2);
    EXPECT_EQ(report.failed, 0);
    EXPECT_EQ(report.passed, static_cast<int>(report.records.size()));
    for (const RefractionRecord& r : report.records)
        if (r.status != RecordStatus::Pass) ADD_FAILURE() << describe(r);
}

// The accuracy the sweep measures, by regime (the numbers in docs/validation.md). Where nothing
// is ill-conditioned the double geometric path agrees with the closed form to a few ulps; near
// grazing too, because the offset is measured at the exit point, where the exit direction's
// kappa amplification does not enter. Small a1 - a2 (a1 -> 0, n -> 1) is bounded only in
// absolute terms: |error| <= u L2 (4 + 8 cos a1 / cos a2), observed <= 5u L2.
TEST(RefractionValidation, AccuracyByRegime) {
    const RefractionReport& report = defaultReport();
    const RegimeSummary* general = findRegime(report, "general");
    const RegimeSummary* grazing = findRegime(report, "near grazing");
    const RegimeSummary* nearOne = findRegime(report, "n near 1");
    ASSERT_TRUE(general && grazing && nearOne);
    EXPECT_LE(general->maxOffsetRelError, 1e-14);
    EXPECT_LE(grazing->maxOffsetRelError, 1e-14);
    EXPECT_LE(nearOne->maxOffsetRelError, 1e-11);  // 1/sin(a1 - a2) ~ 1.7e4 at 30 deg
    for (const RegimeSummary& s : report.regimes) {
        EXPECT_LE(s.maxOffsetAbsErrorOverL2, 8 * kU) << s.regime;
        EXPECT_EQ(s.failed, 0) << s.regime;
    }
    // Exit direction: below 1e-14 rad except near grazing, where kappa and n^2 tan(a1) grow.
    EXPECT_LE(general->maxExitAngle, 1e-13);
    EXPECT_LE(grazing->maxExitAngle, 1e-9);
}

// Each record says why its tolerance is what it is.
TEST(RefractionValidation, ToleranceReasonsNameTheirSource) {
    const RefractionReport& report = defaultReport();
    bool sawFloor = false, sawWidened = false, sawZero = false, sawTIR = false;
    for (const RefractionRecord& r : report.records) {
        const std::string& why = r.tolerances.offsetReason;
        if (r.expectEntryTIR) {
            sawTIR = true;
            EXPECT_TRUE(std::isnan(r.offsetMeasured));
            continue;
        }
        EXPECT_NE(why.find("double path"), std::string::npos) << why;
        if (r.regime == "general" && why.find("1e-12 relative") != std::string::npos)
            sawFloor = true;
        if (r.incidence == "1e-06 rad" && r.eta == 1.0001) {
            EXPECT_NE(why.find("in-plate direction"), std::string::npos) << why;
            sawWidened = true;
        }
        if (r.offsetClosedForm == 0.0) {
            EXPECT_NE(why.find("d = 0"), std::string::npos) << why;
            EXPECT_TRUE(std::isnan(r.offsetRelError));  // relative error undefined at d = 0
            sawZero = true;
        }
    }
    EXPECT_TRUE(sawFloor && sawWidened && sawZero && sawTIR);
}

// The critical-angle check of each case: glass 1.5 in air has theta_c = asin(1/1.5); TIR at
// theta_c + 1e-9, transmission at theta_c - 1e-9.
TEST(RefractionValidation, CriticalAngleCheckInEveryRecord) {
    for (const RefractionRecord& r : defaultReport().records) {
        if (r.ior == 1.5 && r.outsideIor == 1.0) {
            EXPECT_NEAR(r.checks.criticalAngle, std::asin(1.0 / 1.5), 4 * kU);
            EXPECT_TRUE(r.checks.criticalResolvable && r.checks.tirAboveCritical &&
                        r.checks.transmitsBelowCritical);
        }
        if (r.ior == r.outsideIor) {
            EXPECT_TRUE(std::isnan(r.checks.criticalAngle));
        }
    }
}

RefractionValidationOptions smallSweep() {
    RefractionValidationOptions options;
    options.iors = {1.0001, 1.5};
    options.outsideIors = {1.0};
    options.incidences = {IncidenceAngle::fromDegrees(30.0), IncidenceAngle::fromDegrees(89.9)};
    options.thicknesses = {1e-2, 1.0};
    return options;
}

// A tracer with a small real error must fail: an offset 1e-9 of the path too large, the outside
// index ignored (n = ior instead of ior / outsideIor), a missing exit direction, a failed trace.
TEST(RefractionValidation, DetectsBrokenTracers) {
    const PlateTracer analytic = analyticPlateTracer();
    RefractionValidationOptions options = smallSweep();
    options.tracers.push_back({"shifted",
                               [analytic](const Plate& plate, const Vec3& origin, const Vec3& dir) {
                                   TracedPlatePath path = analytic(plate, origin, dir);
                                   const Vec3 inward = -*frontNormalOf(plate, dir);
                                   *path.exitFromEntry +=
                                       1e-9 * plate.thickness *
                                       glm::normalize(glm::cross(dir, glm::cross(inward, dir)));
                                   path.exit = path.entry + *path.exitFromEntry;
                                   return path;
                               },
                               TolerancePolicy::doublePrecision()});
    options.tracers.push_back({"noOutside",
                               [analytic](Plate plate, const Vec3& origin, const Vec3& dir) {
                                   plate.outsideIor = 1.0;
                                   return analytic(plate, origin, dir);
                               },
                               TolerancePolicy::doublePrecision()});
    options.tracers.push_back({"noExitDir",
                               [analytic](const Plate& plate, const Vec3& origin, const Vec3& dir) {
                                   TracedPlatePath path = analytic(plate, origin, dir);
                                   path.exitDir = Vec3(0.0);
                                   return path;
                               },
                               TolerancePolicy::doublePrecision()});
    options.tracers.push_back({"throws",
                               [](const Plate&, const Vec3&, const Vec3&) -> TracedPlatePath {
                                   throw std::runtime_error("no scene");
                               },
                               TolerancePolicy::doublePrecision()});
    options.outsideIors = {1.0, 1.333};
    const RefractionReport report = runRefractionValidation(options);
    int shiftedFailed = 0, noOutsideFailed = 0, throwsFailed = 0, noOutsideInWater = 0;
    int noExitDirFailed = 0, noExitDirTransmitted = 0;
    for (const RefractionRecord& r : report.records) {
        const bool failed = r.status == RecordStatus::Fail;
        if (r.tracer == "shifted" && r.eta != 1.0) shiftedFailed += failed;
        if (r.tracer == "noOutside" && r.outsideIor != 1.0) {
            ++noOutsideInWater;
            noOutsideFailed += failed;
        }
        if (r.tracer == "noExitDir" && !r.expectEntryTIR) {
            ++noExitDirTransmitted;
            noExitDirFailed += failed;
        }
        if (r.tracer == "throws") {
            throwsFailed += failed;
            ASSERT_FALSE(r.failures.empty());
            EXPECT_NE(r.failures.front().find("no scene"), std::string::npos);
        }
    }
    EXPECT_GT(shiftedFailed, 0);
    EXPECT_EQ(noOutsideFailed, noOutsideInWater);
    EXPECT_EQ(noExitDirFailed, noExitDirTransmitted);
    EXPECT_EQ(throwsFailed, static_cast<int>(report.records.size() / 4));
    EXPECT_GT(report.failed, 0);
}

// A float32-like tracer (the analytic path with its points and direction rounded to float) is
// judged by the float32 policy: its exceedances are reported, not failed, and its reasons say so.
TEST(RefractionValidation, Float32PolicyReportsWithoutFailing) {
    const PlateTracer analytic = analyticPlateTracer();
    const auto toFloat = [](const Vec3& v) {
        return Vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
    };
    RefractionValidationOptions options = smallSweep();
    options.tracers.push_back(
        {"float32",
         [analytic, toFloat](const Plate& plate, const Vec3& origin, const Vec3& dir) {
             TracedPlatePath path = analytic(plate, origin, dir);
             path.entry = toFloat(path.entry);
             path.exit = toFloat(path.exit);
             path.exitDir = toFloat(path.exitDir);
             path.entryFromOrigin.reset();
             path.exitFromEntry.reset();
             return path;
         },
         TolerancePolicy::float32ReportOnly()});
    const RefractionReport report = runRefractionValidation(options);
    EXPECT_EQ(report.failed, 0);
    for (const RefractionRecord& r : report.records) {
        EXPECT_NE(r.status, RecordStatus::Fail) << describe(r);
        EXPECT_NE(r.tolerances.offsetReason.find("float32 path"), std::string::npos);
        EXPECT_NE(r.tolerances.offsetReason.find("reported"), std::string::npos);
    }
}

// The derived offset tolerance of a representative case, recomputed by hand from
// docs/validation.md: n = 1.5, a1 = 30 deg, t = 1, L0 = 1, origin near the world origin.
TEST(RefractionValidation, ToleranceFormulaMatchesDocumentation) {
    CaseConditioning k;
    k.eta = 1.5;
    k.cosA1 = std::cos(radians(30));
    k.sinA1 = 0.5;
    k.cosA2 = std::sqrt(1 - 0.25 / 2.25);
    k.thickness = 1.0;
    k.insideLength = 1.0 / k.cosA2;
    k.distanceToEntry = 1.0;
    k.positionMagnitude = 2.0;
    k.offset = 0.19;
    k.kappaExit = 1.5 * k.cosA2 / k.cosA1;
    const TolerancePolicy policy = TolerancePolicy::doublePrecision();
    const Tolerances relative = tolerancesFor(policy, k, false);
    const double bound = kU * (24 * 0.19 + 2 * 1.0 + k.insideLength * (4 + 8 * k.cosA1 / k.cosA2));
    EXPECT_DOUBLE_EQ(relative.offsetBound, bound);
    EXPECT_DOUBLE_EQ(relative.offset, std::max(1e-12 * 0.19, 4 * bound));
    const Tolerances absolute = tolerancesFor(policy, k, true);
    EXPECT_DOUBLE_EQ(absolute.offsetBound, bound + kU * 4 * 2.0 * (1 + 0.19));
    EXPECT_DOUBLE_EQ(relative.exitAngle, 4 * kU * (4 + 8 * k.kappaExit + 4 * 2.25 * 0.5 / k.cosA1));
}

// Writers: fixed-width table ending in the summary line, CSV with one row per record and a
// constant number of fields, JSON that parses back, Markdown with the regime table.
TEST(RefractionValidation, WritersProduceConsistentOutput) {
    const RefractionReport report = runRefractionValidation(smallSweep());
    std::ostringstream table, csv, json, markdown;
    writeTable(table, report);
    writeCsv(csv, report);
    writeJson(json, report);
    writeMarkdown(markdown, report);
    EXPECT_EQ(lastLine(table.str()), "refraction validation: " + std::to_string(report.passed) +
                                         " passed, " + std::to_string(report.failed) + " failed");

    std::istringstream rows(csv.str());
    std::string row;
    int lines = 0;
    size_t fields = 0;
    while (std::getline(rows, row)) {
        size_t count = 1;
        bool quoted = false;
        for (char ch : row) {
            if (ch == '"') quoted = !quoted;
            if (ch == ',' && !quoted) ++count;
        }
        if (lines++ == 0) fields = count;
        EXPECT_EQ(count, fields) << row;
    }
    EXPECT_EQ(lines, static_cast<int>(report.records.size()) + 1);

    const nlohmann::json parsed = nlohmann::json::parse(json.str());
    EXPECT_EQ(parsed["summary"]["passed"], report.passed);
    EXPECT_EQ(parsed["records"].size(), report.records.size());
    EXPECT_TRUE(parsed["records"][0]["offset"].contains("reason"));

    EXPECT_NE(markdown.str().find("### By regime"), std::string::npos);
    EXPECT_NE(markdown.str().find("snell validate refraction --markdown"), std::string::npos);
}

// Files are written to a temporary name and renamed; a failed write leaves nothing behind.
TEST(RefractionValidation, ReportFilesAreWrittenAtomically) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / "snell_refraction_validation_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const RefractionReport report = runRefractionValidation(smallSweep());
    const fs::path csv = dir / "report.csv";
    writeReportFile(csv.string(), ReportFormat::Csv, report);
    writeReportFile((dir / "report.json").string(), ReportFormat::Json, report);
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        ++files;
        EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
    }
    EXPECT_EQ(files, 2);
    EXPECT_GT(fs::file_size(csv), 0u);

    const fs::path missing = dir / "no_such_dir" / "report.md";
    EXPECT_THROW(writeReportFile(missing.string(), ReportFormat::Markdown, report), UserError);
    EXPECT_FALSE(fs::exists(missing.parent_path()));
    fs::remove_all(dir);
}

TEST(RefractionValidation, RejectsInvalidOptions) {
    RefractionValidationOptions options;
    options.iors = {1.5, -2.0};
    try {
        validateOptions(options);
        FAIL() << "expected UserError";
    } catch (const UserError& e) {
        EXPECT_EQ(e.where().jsonPath, "iors[1]");
    }
    options = {};
    options.incidences.push_back(IncidenceAngle::fromDegrees(90.0));
    EXPECT_THROW(validateOptions(options), UserError);
    options = {};
    options.thicknesses.clear();
    EXPECT_THROW(validateOptions(options), UserError);
}

// The CLI regenerates docs/validation.md's Results section between the markers.
TEST(RefractionValidation, ReplacesResultsSection) {
    const std::string doc = std::string("# Title\n\n## Results\n") + kResultsBegin + "\nold\n" +
                            kResultsEnd + "\ntail\n";
    const std::string updated = replaceResultsSection(doc, "new table\n");
    EXPECT_EQ(updated, std::string("# Title\n\n## Results\n") + kResultsBegin + "\nnew table\n" +
                           kResultsEnd + "\ntail\n");
    EXPECT_THROW(replaceResultsSection("# no markers\n", "x"), UserError);

    // docs/validation.md itself has the markers, so `snell validate refraction --markdown` can
    // regenerate it.
    std::ifstream file(std::string(SNELL_SOURCE_DIR) + "/docs/validation.md");
    ASSERT_TRUE(file.good());
    std::stringstream content;
    content << file.rdbuf();
    EXPECT_NO_THROW(replaceResultsSection(content.str(), "x"));
}

}  // namespace
}  // namespace snell
