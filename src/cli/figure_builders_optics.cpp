// Figures 8, 9, 11 and 13 of the lecture: ideal refraction through a thick plate, diffuse
// refraction, texture filters near and far, Monte Carlo error against run time.
#include <cmath>

#include "figure_builders.h"
#include "panel_renders.h"
#include "snell/accel/accel.h"
#include "snell/core/error.h"
#include "snell/integrators/progressive.h"
#include "snell/raster/plot.h"
#include "snell/validate/embree_plate_tracer.h"
#include "snell/validate/refraction_validation.h"

namespace snell::cli {

namespace {

Object& objectNamed(Scene& scene, const std::string& name) {
    for (Object& object : scene.objects)
        if (object.name == name) return object;
    throw UserError(scene.source + ": the figure needs an object named \"" + name + "\"");
}

// The plate's rotation by `theta` (radians) about +y: its normal turns from +z toward +x.
Mat3 rotationAboutY(double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return Mat3(Vec3(c, 0.0, -s), Vec3(0.0, 1.0, 0.0), Vec3(s, 0.0, c));
}

struct McPanel {
    Image image;
    double seconds = 0.0, spp = 0.0;
    FilmError error;
    std::vector<PassReport> passes;
};

McPanel renderMonteCarlo(const Scene& scene, const FigureSettings& settings, int fullSpp) {
    const Accel accel(scene);
    ProgressiveOptions options;
    options.threads = settings.threads;
    options.maxSpp = static_cast<std::uint64_t>(settings.samples(fullSpp));
    options.sampler = scene.camera.sampler;
    McPanel out;
    const ProgressiveResult result = renderProgressive(
        scene, accel, options, [&](const PassReport& pass) { out.passes.push_back(pass); });
    out.image = result.film.image();
    out.seconds = result.seconds;
    out.spp = static_cast<double>(result.film.totalSamples()) /
              static_cast<double>(result.film.pixelCount());
    out.error = result.film.estimateError();
    return out;
}

}  // namespace

FigureResult buildPlateRefraction(const FigureSettings& settings) {
    const Scene base = settings.loadScene("plate.json", 0.75);
    struct Case {
        double thetaDegrees, ior, outsideIor;
    };
    // The last case is a plate of the rarer medium: beyond the critical angle its entry face
    // reflects totally (a parallel plate of the denser medium never does: sin a3 = sin a1).
    const std::vector<Case> cases = {
        {30, 1.5, 1.0}, {60, 1.5, 1.0}, {60, 2.42, 1.0}, {60, 1.0, 1.5}};
    FigureResult result;
    std::vector<Panel> panels;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        Scene scene = base;
        scene.outsideIor = c.outsideIor;
        Object& plate = objectNamed(scene, "plate");
        SNELL_CHECK(plate.shape == ShapeType::Box);
        GlassMaterial* glass = std::get_if<GlassMaterial>(&scene.materials[plate.material].kind);
        SNELL_CHECK(glass);
        glass->ior = c.ior;
        plate.box.axes = rotationAboutY(radians(c.thetaDegrees));
        const Image image = traced(scene, settings.threads);

        // The offset of this plate at this angle, measured on the renderer's refraction path
        // (Embree hits refined against the exact planes) and judged against the closed form
        // with the validation's own tolerance (snell validate refraction, docs/validation.md).
        RefractionValidationOptions validation;
        validation.iors = {c.ior};
        validation.outsideIors = {c.outsideIor};
        validation.incidences = {IncidenceAngle::fromDegrees(c.thetaDegrees)};
        validation.thicknesses = {2.0 * plate.box.halfExtents.z};
        validation.orientations = {{"figure", plate.box.axes[2], 0.0, true}};
        validation.centers = {plate.box.center};
        validation.tracers = {{"embree refined", embreePlateTracer({PlateTraceMode::Refined}),
                               TolerancePolicy::doublePrecision()}};
        const RefractionReport report = runRefractionValidation(validation);
        SNELL_CHECK(!report.records.empty());
        const RefractionRecord& record = report.records[0];
        const double eta = c.ior / c.outsideIor;
        std::vector<std::string> notes = {format("THETA %.0f DEG, N %.4g", c.thetaDegrees, eta)};
        const std::string key = format("case%zu", i + 1);
        if (record.expectEntryTIR) {
            const double critical = degrees(std::asin(eta));
            notes.push_back(format("CRITICAL ANGLE %.1f DEG", critical));
            notes.push_back("TOTAL INTERNAL REFLECTION");
            notes.push_back(record.status == RecordStatus::Pass ? "TRACER AGREES: TIR"
                                                                : "TRACER DISAGREES");
            result.numbers.push_back({key + "_critical_degrees", critical});
        } else {
            notes.push_back(format("CLOSED FORM D %.5f M", record.offsetClosedForm));
            notes.push_back(format("MEASURED D %.5f M", record.offsetMeasured));
            notes.push_back(
                format("|ERR| %.0e <= %.0e", record.offsetAbsError, record.tolerances.offset));
            result.numbers.push_back({key + "_offset_closed_form_m", record.offsetClosedForm});
            result.numbers.push_back({key + "_offset_measured_m", record.offsetMeasured});
            result.numbers.push_back({key + "_offset_tolerance_m", record.tolerances.offset});
        }
        result.numbers.push_back({key + "_theta_degrees", c.thetaDegrees});
        result.numbers.push_back({key + "_eta", eta});
        result.numbers.push_back({key + "_thickness_m", 2.0 * plate.box.halfExtents.z});
        result.numbers.push_back({key + "_entry_tir", record.expectEntryTIR ? 1.0 : 0.0});
        result.numbers.push_back(
            {key + "_passes", record.status == RecordStatus::Pass ? 1.0 : 0.0});
        panels.push_back(
            {record.expectEntryTIR ? "total internal refl." : "thick plate", image, notes});
    }
    result.rows.push_back(std::move(panels));
    return result;
}

FigureResult buildDiffuseRefraction(const FigureSettings& settings) {
    const Scene base = settings.loadScene("diffuse_refraction.json", 0.75);
    struct Variant {
        std::string label, note, key;
        MaterialKind kind;
    };
    auto rough = [](double roughness) {
        RoughGlassMaterial m;
        m.ior = 1.5;
        m.roughness = roughness;
        return m;
    };
    GlassMaterial smooth;
    smooth.ior = 1.5;
    const std::vector<Variant> variants = {
        {"smooth glass", "IOR 1.5", "smooth", smooth},
        {"frosted", "ROUGHNESS 0.1", "frosted_0.1", rough(0.1)},
        {"frosted", "ROUGHNESS 0.3", "frosted_0.3", rough(0.3)},
        {"frosted", "ROUGHNESS 0.6", "frosted_0.6", rough(0.6)},
        {"milk glass", "DIFFUSE, T = 0.8", "milk", DiffuseTransmissionMaterial{}}};
    FigureResult result;
    std::vector<Panel> panels;
    std::vector<Image> images;
    for (const Variant& v : variants) {
        Scene scene = base;
        scene.materials[objectNamed(scene, "plate").material].kind = v.kind;
        const McPanel mc = renderMonteCarlo(scene, settings, 256);
        panels.push_back({v.label,
                          mc.image,
                          {v.note, format("%.2f S, %.0f SPP", mc.seconds, mc.spp),
                           format("EST. ERROR %.2f%%", 100.0 * mc.error.relativeRmse)}});
        images.push_back(mc.image);
        result.numbers.push_back({v.key + "_seconds", mc.seconds});
        result.numbers.push_back({v.key + "_estimated_relative_rmse", mc.error.relativeRmse});
    }
    for (std::size_t i = 1; i < images.size(); ++i)
        result.numbers.push_back({variants[i].key + "_mean_difference_from_smooth",
                                  meanLuminanceDifference(images[0], images[i])});
    result.rows.push_back(std::move(panels));
    return result;
}

FigureResult buildTextureFilters(const FigureSettings& settings) {
    FigureResult result;
    const char* notes[] = {"NEAREST TEXEL", "4 TEXELS", "PIXEL AREA", "2 MIP LEVELS",
                           "ELLIPSE ON MIPS"};
    for (const char* file : {"texture_near.json", "texture_far.json"}) {
        Scene scene = settings.loadScene(file);
        const bool near = std::string(file) == "texture_near.json";
        RasterOptions raster;
        raster.threads = settings.threads;
        InsetSquare inset = defaultInset(scene.camera.width, scene.camera.height);
        // Far: the square just below the horizon, where point sampling skips the most texels.
        if (!near) inset.y = scene.camera.height * 9 / 20;
        FilterComparison comparison = compareFilters(scene, Renderer::Whitted, raster, inset);
        for (std::size_t i = 0; i < comparison.panels.size(); ++i) {
            comparison.panels[i].notes = {near ? "NEAR: MAGNIFIED" : "FAR: MINIFIED", notes[i]};
        }
        const std::string row = near ? "near" : "far";
        result.numbers.push_back(
            {row + "_point_vs_footprint",
             meanLuminanceDifference(comparison.images[0], comparison.images[2])});
        result.numbers.push_back(
            {row + "_bilinear_vs_footprint",
             meanLuminanceDifference(comparison.images[1], comparison.images[2])});
        result.rows.push_back(std::move(comparison.panels));
    }
    return result;
}

FigureResult buildErrorAgainstTime(const FigureSettings& settings) {
    const Scene scene = settings.loadScene("diffuse_refraction.json", 0.75);
    const McPanel mc = renderMonteCarlo(scene, settings, 1024);
    Plot plot;
    plot.x = {"ELAPSED TIME (S)", true, std::nullopt, std::nullopt};
    plot.y = {"ESTIMATED RMSE OF THE IMAGE", true, std::nullopt, std::nullopt};
    PlotSeries measured{"estimated rmse", {}, {}, 0, 0, false, true};
    std::vector<double> spp;
    for (const PassReport& pass : mc.passes) {
        if (!(pass.seconds > 0.0) || !(pass.estimate.rmse > 0.0) ||
            !std::isfinite(pass.estimate.rmse))
            continue;  // the first pass has no variance estimate yet
        measured.x.push_back(pass.seconds);
        measured.y.push_back(pass.estimate.rmse);
        spp.push_back(pass.spp);
    }
    if (measured.x.size() < 2)
        throw UserError("error-vs-time: fewer than two passes with an error estimate");
    // The unbiased estimator's rate, error ~ 1/sqrt(t), through the last point
    // (tools/plot_error.py draws the same line).
    const double t1 = measured.x.back(), e1 = measured.y.back(), t0 = measured.x.front();
    PlotSeries slope{"slope -1/2", {t0, t1}, {e1 * std::sqrt(t1 / t0), e1}, 1, 3, false, false};
    plot.series = {measured, slope};
    plot.legendBottomLeft = true;
    const double timeSlope = logLogSlope(measured.x, measured.y);
    const double sppSlope = logLogSlope(spp, measured.y);
    FigureResult result;
    result.numbers.push_back({"fitted_slope_time", timeSlope});
    result.numbers.push_back({"fitted_slope_spp", sppSlope});
    result.numbers.push_back({"passes", static_cast<double>(measured.x.size())});
    result.numbers.push_back({"final_rmse", e1});
    const int w = scene.camera.width, h = scene.camera.height;
    result.rows.push_back(
        {{"frosted glass",
          mc.image,
          {format("%.0f SPP, %.2f S", mc.spp, mc.seconds), format("RMSE %.2e", e1)}},
         {"error against time",
          drawPlot(plot, 2 * w, h),
          {format("FITTED SLOPE %.2f (VS SPP %.2f)", timeSlope, sppSlope),
           "-1/2: AN UNBIASED ESTIMATOR"}}});
    return result;
}

}  // namespace snell::cli
