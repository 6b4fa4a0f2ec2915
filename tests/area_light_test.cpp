// Area lights (lights/area_light.h): irradiance on the axis of a square and of a sphere
// against closed forms, the samplers' densities by chi-square, MIS against each technique
// alone and against the per-vertex choice of integrators/emitter_strategy.h, and the Whitted
// tracer's penumbra against the visible part of the light.
#include <gtest/gtest.h>

#include <cmath>

#include "chi_square.h"
#include "snell/core/error.h"
#include "snell/integrators/emitter_strategy.h"
#include "snell/integrators/progressive.h"
#include "snell/integrators/whitted.h"
#include "snell/lights/area_light.h"
#include "snell/raster/rasterizer.h"
#include "test_support.h"

namespace snell {
namespace {

// Irradiance at the origin, on a surface with normal n, from a uniform Lambertian polygon of
// radiance L (vertices relative to the point, all above the surface): Lambert's formula
// E = L/2 sum_i Theta_i (n . unit(v_i x v_i+1)), Theta_i the angle the edge i subtends
// (Lambert 1760; Arvo 1994, "The irradiance Jacobian for partially occluded polyhedral
// sources", eq. 3). The sign follows the winding; the magnitude is E.
double polygonIrradiance(const std::vector<Vec3>& vertices, const Vec3& n, double L) {
    double sum = 0.0;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const Vec3 a = glm::normalize(vertices[i]);
        const Vec3 b = glm::normalize(vertices[(i + 1) % vertices.size()]);
        sum += std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0)) *
               glm::dot(glm::normalize(glm::cross(a, b)), n);
    }
    return 0.5 * L * std::abs(sum);
}

struct Estimate {
    double mean = 0.0;
    double standardError = 0.0;
    std::uint64_t shadowRays = 0;  // renderImageMean's
};

// E at `ref` (normal n) by the area-light sampler alone: mean of L cos(theta) / pdf over
// `count` independent samples, with its standard error. `accept` may drop samples (e.g. the
// faces of a box the point cannot see).
template <typename Accept>
Estimate irradianceBySampling(const AreaLightSampler& sampler, const Vec3& ref, const Vec3& n,
                              int count, Accept&& accept) {
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < count; ++i) {
        SampleStream stream(7, 0, static_cast<std::uint64_t>(i));
        const double u0 = stream.next(), u1 = stream.next();
        const auto e = sampler.sample(ref, {u0, u1});
        double value = 0.0;
        if (e && accept(*e)) value = std::max(0.0, glm::dot(e->wi, n)) / e->pdf;
        sum += value;
        sum2 += value * value;
    }
    const double mean = sum / count;
    return {mean, std::sqrt(std::max(0.0, sum2 / count - mean * mean) / (count - 1))};
}

Scene emitterScene(const std::string& objects) {
    return parseScene(R"({"materials": {"lamp": {"emission": 1.0, "kd": 0, "ka": 0}},
                          "objects": [)" +
                          objects + R"(]})",
                      "area.json");
}

AreaLight lightOn(int object) {
    AreaLight l;
    l.object = object;
    return l;
}

// Each statistical check below passes when the estimate is within 4 standard errors of the
// closed form: a correct sampler fails one with probability 6e-5 (normal tails); the seeds
// are fixed, so the outcome is the same on every run.
constexpr double kStandardErrors = 4.0;

TEST(AreaLight, SquareIrradianceOnItsAxisIsLambertsPolygonFormula) {
    // A 2 x 2 square 1 m above the point, facing it: E = 4 L s atan(s), s = a / sqrt(a^2 + h^2)
    // with a = h = 1 (the polygon formula for a square centred on the axis) = 1.7408.
    const double expected = 4.0 * std::sqrt(0.5) * std::atan(std::sqrt(0.5));
    const std::vector<Vec3> square = {{-1, 1, -1}, {1, 1, -1}, {1, 1, 1}, {-1, 1, 1}};
    EXPECT_NEAR(polygonIrradiance(square, Vec3(0, 1, 0), 1.0), expected, 1e-12);
    for (
        const char* object :
        {R"({"type": "quad", "transform": {"translate": [0, 1, 0]}, "size": [2, 2], "material": "lamp"})",
         R"({"type": "mesh", "material": "lamp", "positions": [[-1, 1, -1], [1, 1, -1], [1, 1, 1],
              [-1, 1, -1], [1, 1, 1], [-1, 1, 1]]})"}) {
        const Scene scene = emitterScene(object);
        const AreaLightSampler sampler(scene, lightOn(0));
        EXPECT_NEAR(sampler.area(), 4.0, 1e-12);
        const Estimate e = irradianceBySampling(sampler, Vec3(0.0), Vec3(0, 1, 0), 40000,
                                                [](const EmitterPoint&) { return true; });
        EXPECT_NEAR(e.mean, expected, kStandardErrors * e.standardError) << object;
        EXPECT_LT(e.standardError, 0.01 * expected);
    }
}

TEST(AreaLight, BoxFacePickedByAreaGivesTheFacesIrradiance) {
    // A flat box (2 x 0.2 x 2) whose bottom face is the square above: counting only the
    // samples on faces that face the point, the estimate is the bottom face's irradiance,
    // which needs each face chosen in proportion to its area.
    const Scene scene = emitterScene(
        R"({"type": "box", "center": [0, 1.1, 0], "size": [2, 0.2, 2], "material": "lamp"})");
    const AreaLightSampler sampler(scene, lightOn(0));
    EXPECT_NEAR(sampler.area(), 2 * 4.0 + 4 * 0.4, 1e-12);
    const Estimate e =
        irradianceBySampling(sampler, Vec3(0.0), Vec3(0, 1, 0), 60000,
                             [](const EmitterPoint& p) { return p.ng.y < -0.5; });  // bottom
    const double expected = 4.0 * std::sqrt(0.5) * std::atan(std::sqrt(0.5));
    EXPECT_NEAR(e.mean, expected, kStandardErrors * e.standardError);
}

TEST(AreaLight, SphereIrradianceIsPiLSinSquaredThetaMax) {
    // A sphere of radiance L seen from distance d, on a surface facing its centre, acts as a
    // disc filling the cone of half-angle theta_max, sin(theta_max) = r / d: E = pi L
    // sin^2(theta_max) (PBR 4th ed., section 4.5.1, the disc's irradiance). d = 50 is a cone
    // of 1.1 degrees, where 1 - cos(theta_max) would cancel if written so.
    for (const double d : {1.25, 3.0, 50.0}) {
        const Scene scene =
            emitterScene(R"({"type": "sphere", "center": [0, )" + std::to_string(d) +
                         R"(, 0], "radius": 1, "material": "lamp"})");
        const AreaLightSampler sampler(scene, lightOn(0));
        const Estimate e = irradianceBySampling(sampler, Vec3(0.0), Vec3(0, 1, 0), 20000,
                                                [](const EmitterPoint&) { return true; });
        const double expected = kPi / (d * d);
        EXPECT_NEAR(e.mean, expected, kStandardErrors * e.standardError + 1e-12 * expected)
            << "d = " << d;
        EXPECT_LT(e.standardError, 0.01 * expected);
    }
}

TEST(AreaLight, SampledPointsLieOnTheEmitterAndPdfAgrees) {
    const Scene scene = emitterScene(
        R"({"type": "sphere", "center": [0, 2, 0], "radius": 1, "material": "lamp"},
           {"type": "sphere", "center": [0, 0, 0], "radius": 3, "material": "lamp"})");
    for (int object : {0, 1}) {  // the origin is outside sphere 0 and inside sphere 1
        const AreaLightSampler sampler(scene, lightOn(object));
        const Sphere& s = scene.objects[static_cast<std::size_t>(object)].sphere;
        for (int i = 0; i < 1000; ++i) {
            SampleStream stream(3, 0, static_cast<std::uint64_t>(i));
            const double u0 = stream.next(), u1 = stream.next();
            const auto e = sampler.sample(Vec3(0.0), {u0, u1});
            ASSERT_TRUE(e);
            EXPECT_NEAR(glm::length(e->p - s.center), s.radius, 1e-12);
            EXPECT_NEAR(glm::length(e->p - e->distance * e->wi), 0.0, 1e-12);
            EXPECT_NEAR(sampler.pdf(Vec3(0.0), e->p, e->ng), e->pdf, 1e-9 * e->pdf);
            if (object == 0) {  // from outside, only the visible cap: facing the point
                EXPECT_LT(glm::dot(e->ng, e->wi), 1e-12);
            }
        }
    }
}

// The direction density of a sampler, for the chi-square harness: pdf() at the nearest
// point where the ray from `ref` along w meets the emitter (given by `hit`), else 0.
template <typename Hit>
stat::ChiSquareResult directionChiSquare(const AreaLightSampler& sampler, const Vec3& ref,
                                         Hit&& hit, std::uint64_t seed) {
    stat::ChiSquareOptions options;
    options.cosThetaBins = 40;
    options.phiBins = 40;
    options.sampleCount = 100000;
    options.seed = seed;
    options.significance = stat::sidakSignificance(0.01, 3);
    return stat::chiSquareTest(
        [&](SampleStream& stream) -> std::optional<Vec3> {
            const double u0 = stream.next(), u1 = stream.next();
            const auto e = sampler.sample(ref, {u0, u1});
            if (!e) return std::nullopt;
            return e->wi;
        },
        [&](const Vec3& w) {
            const auto p = hit(w);
            return p ? sampler.pdf(ref, p->first, p->second) : 0.0;
        },
        options);
}

TEST(AreaLight, SphereConeDensityPassesChiSquareAndIntegratesToOne) {
    // Directions toward a sphere from outside: the pdf integrates to 1 over the cone of
    // solid angle 2 pi (1 - cos theta_max), and the sampled directions follow it.
    const Scene scene = emitterScene(
        R"({"type": "sphere", "center": [0, 0, 1.5], "radius": 1, "material": "lamp"})");
    const Sphere& s = scene.objects[0].sphere;
    const AreaLightSampler sampler(scene, lightOn(0));
    const auto r = directionChiSquare(
        sampler, Vec3(0.0),
        [&](const Vec3& w) -> std::optional<std::pair<Vec3, Vec3>> {
            const double b = glm::dot(w, s.center);
            const double disc = b * b - glm::dot(s.center, s.center) + s.radius * s.radius;
            if (disc < 0.0 || b - std::sqrt(disc) <= 0.0) return std::nullopt;  // ahead only
            const Vec3 p = (b - std::sqrt(disc)) * w;
            return std::make_pair(p, glm::normalize(p - s.center));
        },
        11);
    EXPECT_TRUE(r.passed) << r;
    EXPECT_NEAR(r.pdfIntegral, 1.0, 2e-3);
    EXPECT_EQ(r.lostSamples, 0u);
}

TEST(AreaLight, QuadAndMeshDensitiesPassChiSquare) {
    // Uniform by area, converted to solid angle: a tilted quad, and a mesh of two triangles of
    // areas 1 : 3 (the triangle is chosen in proportion to its area).
    const Scene scene = emitterScene(
        R"({"type": "quad", "transform": {"translate": [0, 0.6, 0.3], "rotate": [30, 20, 0]}, "size": [1.5, 1], "material": "lamp"},
           {"type": "mesh", "material": "lamp", "positions": [[-1, 0.5, -1], [0, 0.5, -1], [0, 0.5, 1],
               [0, 0.5, -1], [3, 0.5, -1], [0, 0.5, 1]]})");
    for (int object : {0, 1}) {
        const AreaLightSampler sampler(scene, lightOn(object));
        const Mesh flat =
            object == 0 ? tessellateQuad(scene.objects[0].quad) : scene.objects[1].mesh;
        const auto r = directionChiSquare(
            sampler, Vec3(0.0),
            [&](const Vec3& w) -> std::optional<std::pair<Vec3, Vec3>> {
                for (const glm::uvec3& t : flat.triangles) {  // Moeller-Trumbore
                    const Vec3 &a = flat.positions[t.x], &b = flat.positions[t.y],
                               &c = flat.positions[t.z];
                    const Vec3 e1 = b - a, e2 = c - a, q = glm::cross(w, e2);
                    const double det = glm::dot(e1, q);
                    if (std::abs(det) < 1e-15) continue;
                    const double u = glm::dot(-a, q) / det;
                    const Vec3 r2 = glm::cross(-a, e1);
                    const double v = glm::dot(w, r2) / det, tt = glm::dot(e2, r2) / det;
                    if (u >= 0 && v >= 0 && u + v <= 1 && tt > 0)
                        return std::make_pair(tt * w, glm::normalize(glm::cross(e1, e2)));
                }
                return std::nullopt;
            },
            20 + static_cast<std::uint64_t>(object));
        EXPECT_TRUE(r.passed) << "object " << object << ": " << r;
        EXPECT_NEAR(r.pdfIntegral, 1.0, 2e-3) << "object " << object;
    }
}

// A frosted or milky pane between the camera and an emissive square: what the camera sees
// is light through the pane, found by light samples, BSDF samples or both.
std::string paneScene(const std::string& pane) {
    return R"({"camera": {"position": [0, 0, 3], "target": [0, 0, 0], "fov": 30, "width": 8, "height": 8},
               "materials": {"lamp": {"emission": [4, 2, 1], "kd": 0, "ka": 0},
                             "pane": )" +
           pane + R"(},
               "objects": [
                 {"type": "quad", "transform": {"rotate": [90, 0, 0]}, "size": [3, 3], "material": "pane"},
                 {"type": "quad", "transform": {"translate": [0.3, 0.2, -0.8], "rotate": [80, 0, 0]}, "size": [0.5, 0.5], "material": "lamp"}]})";
}

// The mean of a progressive render's image (2 threads, `spp` samples), with a bound of its
// standard error, and the shadow rays it traced. est. RMSE^2 is the mean variance of a
// pixel's mean over pixels and channels. Pixels are independent; a pixel's 3 channels come
// from the same paths, and their sum's variance is at most 3 times the sum of theirs
// (Cauchy-Schwarz), so the image mean's standard error is at most rmse sqrt(3 / n).
Estimate renderImageMean(const Scene& scene, const Accel& accel, EmitterSampling emitters,
                         std::uint64_t seed, std::uint64_t spp) {
    ProgressiveOptions options;
    options.threads = 2;
    options.seed = seed;
    options.maxSpp = spp;
    options.maxPassSpp = 1 << 20;
    options.path.emitters = emitters;
    const ProgressiveResult r = renderProgressive(scene, accel, options);
    const Image image = r.film.image();
    double sum = 0.0;
    for (float v : image.pixels) sum += v;
    const double n = static_cast<double>(image.pixels.size());
    return {sum / n, r.passes.back().estimate.rmse * std::sqrt(3.0 / n),
            r.counts.byKind[static_cast<int>(RayKind::Shadow)]};
}

TEST(AreaLight, MisEqualsLightOnlyAndBsdfOnlyWithinNoise) {
    // Each technique alone is an unbiased estimator of the same image; MIS combines them with
    // weights that sum to 1 (Veach 1997, eq. 9.3). The image means must agree within
    // kStandardErrors combined standard errors (the film's estimate of each mean's error).
    for (const char* pane :
         {R"({"type": "diffuse_transmission", "transmittance": 0.7, "reflectance": 0.2})",
          R"({"type": "rough_glass", "ior": 1.5, "roughness": 0.4})"}) {
        const Scene scene = parseScene(paneScene(pane), "pane.json");
        const Accel accel(scene);
        auto render = [&](EmitterSampling emitters) {
            return renderImageMean(scene, accel, emitters, 5, 1024);
        };
        const Estimate mis = render(EmitterSampling::Mis);
        const Estimate light = render(EmitterSampling::LightsOnly);
        const Estimate bsdf = render(EmitterSampling::BsdfOnly);
        EXPECT_GT(mis.mean, 0.05) << pane;
        auto agree = [&](const Estimate& a, const Estimate& b) {
            return std::abs(a.mean - b.mean) /
                   std::sqrt(a.standardError * a.standardError + b.standardError * b.standardError);
        };
        EXPECT_LT(agree(mis, light), kStandardErrors)
            << pane << ": " << mis.mean << " vs " << light.mean;
        EXPECT_LT(agree(mis, bsdf), kStandardErrors)
            << pane << ": " << mis.mean << " vs " << bsdf.mean;
        std::printf(
            "[mis] %s: mean %.5f / %.5f / %.5f, standard error %.3g / %.3g / %.3g "
            "(mis / light / bsdf)\n",
            pane, mis.mean, light.mean, bsdf.mean, mis.standardError, light.standardError,
            bsdf.standardError);
        // MIS is about as good as the better technique here (Veach 1997, theorem 9.2 bounds how
        // much worse it can be): within 10% of the smaller standard error.
        EXPECT_LT(mis.standardError, 1.1 * std::min(light.standardError, bsdf.standardError))
            << pane;
    }
}

// A frosted pane (roughness 0.5, alpha 0.25: lobe bound pi/4 sr) in front of a large backdrop
// 0.5 m behind it, which fills more than 4 times that from the pane (so the pane leaves it to
// the BSDF sample), and optionally a small bright lamp between them, which fills less (so it
// keeps its light samples). Through the pane the camera sees both.
std::string backdropScene(bool lamp) {
    return std::string(R"({
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "fov": 30, "width": 12, "height": 12},
  "materials": {
    "backdrop": {"emission": [0.9, 0.7, 0.5], "kd": 0, "ka": 0},
    "lamp": {"emission": [20, 10, 5], "kd": 0, "ka": 0},
    "pane": {"type": "rough_glass", "ior": 1.5, "roughness": 0.5}},
  "objects": [
    {"type": "quad", "transform": {"rotate": [90, 0, 0]}, "size": [3, 3], "material": "pane"},
    {"type": "quad", "transform": {"translate": [0, 0, -0.5], "rotate": [90, 0, 0]}, "size": [6, 6], "material": "backdrop"})") +
           (lamp ? R"(,
    {"type": "quad", "transform": {"translate": [0.3, 0.2, -0.3], "rotate": [80, 0, 0]}, "size": [0.2, 0.2], "material": "lamp"})"
                 : "") +
           "]}";
}

TEST(AreaLight, ANarrowLobeLeavesTheBackdropToTheBsdfSampleNotTheLamp) {
    const Scene scene = parseScene(backdropScene(true), "backdrop.json");
    const std::vector<AreaLightSampler> lights = areaLightSamplers(scene, true);
    ASSERT_EQ(lights.size(), 2u);  // backdrop, lamp (object order)
    const double lobe = lobeSolidAngle(RoughDielectricBsdf{{0.25, 1.5, 1.0}, Color(1.0)});
    for (const Vec3& p : {Vec3(0.0), Vec3(0.5, -0.4, 0.0), Vec3(-1.2, 1.2, 0.0)}) {
        EXPECT_TRUE(bsdfSampleSuffices(lobe, EmitterExtent(lights[0]), p));
        EXPECT_FALSE(bsdfSampleSuffices(lobe, EmitterExtent(lights[1]), p));
    }
}

TEST(AreaLight, LeavingALargeEmitterToTheBsdfSampleKeepsTheMeanOfMisEverywhere) {
    // MIS at every vertex, BSDF sampling alone and the per-vertex choice are unbiased
    // estimators of the same image: their means agree within 4 combined standard errors (a
    // correct renderer fails with probability 6e-5; the seeds are fixed). Without the lamp,
    // the choice leaves the backdrop to the BSDF sample at every vertex. A choice that left
    // out the light samples but kept the BSDF sample's MIS weight would lose the backdrop's
    // light-sampled share (measured without the lamp: 0.5 % of the mean, 9 standard errors).
    for (bool lamp : {false, true}) {
        const Scene scene = parseScene(backdropScene(lamp), "backdrop.json");
        const Accel accel(scene);
        const Estimate chosen = renderImageMean(scene, accel, EmitterSampling::Mis, 11, 2048);
        const Estimate everywhere =
            renderImageMean(scene, accel, EmitterSampling::MisEveryVertex, 12, 2048);
        const Estimate bsdf = renderImageMean(scene, accel, EmitterSampling::BsdfOnly, 13, 2048);
        auto zScore = [](const Estimate& a, const Estimate& b) {
            return std::abs(a.mean - b.mean) / std::sqrt(a.standardError * a.standardError +
                                                         b.standardError * b.standardError);
        };
        std::printf(
            "[choice] lamp %d: mean %.6f / %.6f / %.6f, standard error %.3g / %.3g / %.3g, "
            "shadow rays %llu / %llu / %llu (choice / mis everywhere / bsdf)\n",
            lamp ? 1 : 0, chosen.mean, everywhere.mean, bsdf.mean, chosen.standardError,
            everywhere.standardError, bsdf.standardError,
            static_cast<unsigned long long>(chosen.shadowRays),
            static_cast<unsigned long long>(everywhere.shadowRays),
            static_cast<unsigned long long>(bsdf.shadowRays));
        EXPECT_GT(chosen.mean, 0.1);
        EXPECT_LT(zScore(chosen, everywhere), 4.0) << lamp << ": " << chosen.mean << " vs "
                                                   << everywhere.mean;
        EXPECT_LT(zScore(chosen, bsdf), 4.0) << lamp << ": " << chosen.mean << " vs " << bsdf.mean;
        // The choice fired (fewer shadow rays than MIS everywhere; none without the lamp) and
        // the lamp kept its light samples (BSDF sampling alone traces none: no point light).
        EXPECT_EQ(bsdf.shadowRays, 0u);
        EXPECT_LT(chosen.shadowRays, everywhere.shadowRays);
        if (lamp) {
            EXPECT_GT(chosen.shadowRays, 0u);
        } else {
            EXPECT_EQ(chosen.shadowRays, 0u);
        }
    }
}

TEST(AreaLight, WhittedPenumbraFollowsTheVisiblePartOfTheLight) {
    // A 1 x 1 emitter (L = 1) at height 2 over a Lambertian floor (kd = 0.5, physical), and an
    // opaque black half-plane x < 0 at height 1. From floor point (x0, 0, 0) the occluder's
    // edge cuts the light at x = -x0 (similar triangles), so the visible part is the
    // rectangle x in [max(-0.5, -x0), 0.5]: E by Lambert's polygon formula, and the floor's
    // radiance is kd / pi E.
    const Scene scene = parseScene(
        R"({"reflection_model": "physical",
            "materials": {"lamp": {"emission": 1, "kd": 0, "ka": 0},
                          "floor": {"kd": 0.5, "ks": 0, "ka": 0},
                          "black": {"kd": 0, "ks": 0, "ka": 0}},
            "objects": [
              {"name": "lamp", "type": "quad", "transform": {"translate": [0, 2, 0]}, "size": [1, 1], "material": "lamp"},
              {"type": "quad", "size": [20, 20], "material": "floor"},
              {"type": "quad", "transform": {"translate": [-2.5, 1, 0]}, "size": [5, 5], "material": "black"}],
            "lights": [{"type": "area", "object": "lamp", "samples": 256}]})",
        "penumbra.json");
    const Plan plan = makePlan(scene);
    const Accel accel(scene);
    const WhittedIntegrator tracer(scene, accel, plan);
    for (const double x0 : {0.75, 0.25, 0.0, -0.2, -0.75}) {
        const Vec3 floorPoint(x0, 0.0, 0.0);
        const Vec3 eye(x0 + 0.3, 0.5, 0.4);  // below the occluder, looking down at the point
        TraceContext context;
        const Color L = tracer.radiance(eye, glm::normalize(floorPoint - eye), context);
        const double lo = std::max(-0.5, -x0);
        double expected = 0.0;
        if (lo < 0.5) {
            const std::vector<Vec3> visible = {
                Vec3(lo, 2, -0.5) - floorPoint, Vec3(0.5, 2, -0.5) - floorPoint,
                Vec3(0.5, 2, 0.5) - floorPoint, Vec3(lo, 2, 0.5) - floorPoint};
            expected = 0.5 / kPi * polygonIrradiance(visible, Vec3(0, 1, 0), 1.0);
        }
        // 256 stratified samples over the light, with the shadow edge along one strata axis:
        // the estimate is within 1% of the light's full contribution.
        const double full =
            0.5 / kPi *
            polygonIrradiance({Vec3(-0.5, 2, -0.5) - floorPoint, Vec3(0.5, 2, -0.5) - floorPoint,
                               Vec3(0.5, 2, 0.5) - floorPoint, Vec3(-0.5, 2, 0.5) - floorPoint},
                              Vec3(0, 1, 0), 1.0);
        EXPECT_NEAR(L.r, expected, 0.01 * full) << "x0 = " << x0;
        if (x0 <= -0.5) {
            EXPECT_EQ(L.r, 0.0);
        }
    }
}

TEST(AreaLight, RasterPointStandInOfASphereGivesItsExactIrradiance) {
    // A sphere of radiance L and radius r, wholly above a floor point at distance d from its
    // centre, gives E = pi L r^2 cos(theta) / d^2 (PBR 4th ed., section 4.5.1): exactly the
    // irradiance of the rasterizer's stand-in, a point light of I = L A / 4 = pi r^2 L at the
    // centre. The Whitted tracer samples the sphere's cone and agrees within its noise.
    const Scene scene = parseScene(
        R"({"camera": {"position": [0, 1, 3], "target": [0, 0, 0], "fov": 40, "width": 32, "height": 32},
            "reflection_model": "physical",
            "materials": {"lamp": {"emission": 2, "kd": 0, "ka": 0, "light": true},
                          "floor": {"kd": 0.5, "ks": 0, "ka": 0}},
            "objects": [{"type": "sphere", "center": [0.3, 2, 0.2], "radius": 0.25, "material": "lamp"},
                        {"type": "quad", "size": [20, 20], "material": "floor"}]})",
        "lamp.json");
    RasterOptions options;
    options.threads = 1;
    const Image raster = renderRaster(scene, options).image;
    const Image whitted = test::renderWhittedScene(scene, 1);
    for (const auto& [x, y] : {std::pair{16, 16}, std::pair{8, 24}, std::pair{24, 12}}) {
        const Vec3 p = test::pointOnPlaneY(scene, x, y, 0.0);
        const Vec3 toCenter = Vec3(0.3, 2, 0.2) - p;
        const double d = glm::length(toCenter);
        const double expected = 0.5 / kPi * (kPi * 2.0 * 0.25 * 0.25 * (toCenter.y / d) / (d * d));
        EXPECT_NEAR(raster.at(x, y).r, expected, 1e-3 * expected) << x << ", " << y;
        EXPECT_NEAR(whitted.at(x, y).r, expected, 0.01 * expected) << x << ", " << y;
    }
}

TEST(AreaLight, SceneErrorsNameTheProblem) {
    auto error = [](const std::string& lights, const std::string& lampMaterial) {
        try {
            parseScene(R"({"materials": {"lamp": )" + lampMaterial + R"(},
                           "objects": [{"name": "lamp", "type": "quad", "material": "lamp"}],
                           "lights": [)" +
                           lights + "]}",
                       "e.json");
        } catch (const UserError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string emits = R"({"emission": 1})";
    EXPECT_NE(
        error(R"({"type": "area", "object": "lmap"})", emits).find("no object is named \"lmap\""),
        std::string::npos);
    EXPECT_NE(error(R"({"type": "area", "object": "lamp"})", R"({"kd": 1})").find("does not emit"),
              std::string::npos);
    EXPECT_NE(error(R"({"type": "area", "object": "lamp", "samples": 0})", emits).find("samples"),
              std::string::npos);
    EXPECT_NE(error(R"({"type": "area", "object": "lamp", "sample": 4})", emits).find("sample"),
              std::string::npos);
    EXPECT_NE(error(R"({"type": "area"})", emits).find("needs an \"object\""), std::string::npos);
    EXPECT_NE(error("", R"({"light": true})").find("needs an \"emission\""), std::string::npos);
    EXPECT_EQ(error(R"({"type": "area", "object": "lamp", "samples": 4})", emits), "no error");
}

TEST(AreaLight, WhichEmittersEachRendererSamples) {
    // Monte Carlo samples every emitter; Whitted and raster only those the scene names.
    const Scene scene = parseScene(
        R"({"materials": {"a": {"emission": 1}, "b": {"emission": 1, "light": true}, "c": {"kd": 1}},
            "objects": [{"name": "x", "type": "quad", "material": "a"},
                        {"name": "y", "type": "quad", "material": "b"},
                        {"name": "z", "type": "quad", "material": "c"},
                        {"name": "w", "type": "sphere", "material": "a"}],
            "lights": [{"type": "area", "object": "w", "samples": 9}]})",
        "which.json");
    const std::vector<AreaLight> named = areaLightsFor(scene, false);
    ASSERT_EQ(named.size(), 2u);
    EXPECT_EQ(named[0].object, 1);
    EXPECT_EQ(named[1].object, 3);
    EXPECT_EQ(named[1].samples, 9);
    const std::vector<AreaLight> every = areaLightsFor(scene, true);
    ASSERT_EQ(every.size(), 3u);
    EXPECT_EQ(every[0].object, 0);
}

}  // namespace
}  // namespace snell
