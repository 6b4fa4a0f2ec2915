// The shading layer (materials/bsdf.h, shading/shading_point.h, shading/direct_light.h)
// and the camera against closed forms: albedos of the reflection models, the BSDF sample
// weights against eval / pdf for every type, the surface derivatives against the shape's
// parameterisation, the direct-light side rule, the pinhole's field of view.
#include <gtest/gtest.h>

#include "snell/camera/camera.h"
#include "snell/materials/bsdf.h"
#include "snell/sampling/rng.h"
#include "snell/sampling/warps.h"
#include "snell/shading/direct_light.h"
#include "snell/shading/pixel_footprint.h"

namespace snell {
namespace {

ShadingPoint flatPoint(const Vec3& n = Vec3(0.0, 0.0, 1.0)) {
    ShadingPoint point;
    point.ng = point.ns = n;
    return point;
}

// Directional albedo: integral of evalBsdf (f cos) over the hemisphere of wi, midpoint
// rule in (cos theta, phi).
Color albedo(const Bsdf& bsdf, const ShadingPoint& point, const Vec3& wo, int n) {
    Color sum(0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double u = (i + 0.5) / n, phi = 2.0 * kPi * (j + 0.5) / n;
            const double s = std::sqrt(1.0 - u * u);
            sum += evalBsdf(bsdf, point, wo, Vec3(s * std::cos(phi), s * std::sin(phi), u));
        }
    return sum * (2.0 * kPi / (static_cast<double>(n) * n));
}

TEST(ShadingLayer, PhysicalModelAlbedoAtNormalIncidenceIsKdPlusKs) {
    // Lambert kd/pi integrates to kd; the normalised Phong lobe (n + 2)/(2 pi) cos^n with
    // R = V = N integrates, with the cosine, to exactly 1 (Lafortune and Willems 1994).
    LocalTerms local;
    local.kd = Color(0.3, 0.5, 0.2);
    local.ks = 0.4;
    local.exponent = 20.0;
    const PhongBsdf bsdf{ReflectionModel::Physical, local, Color(0.0)};
    const Color a = albedo(bsdf, flatPoint(), Vec3(0.0, 0.0, 1.0), 1000);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], local.kd[c] + local.ks, 2e-4);
}

TEST(ShadingLayer, LectureModelIsItsBracketVerbatim) {
    // Lecture: Kd (L.N) + Ks (R.V)^n, no 1/pi, no normalisation.
    LocalTerms local;
    local.kd = Color(0.6);
    local.ks = 0.5;
    local.exponent = 10.0;
    const PhongBsdf bsdf{ReflectionModel::Lecture, local, Color(0.0)};
    const Vec3 wi = glm::normalize(Vec3(1.0, 0.0, 1.0)), wo = glm::normalize(Vec3(-1.0, 0.2, 1.0));
    const Vec3 r = reflect(wi, Vec3(0.0, 0.0, 1.0));
    const double expected = 0.6 * wi.z + 0.5 * std::pow(glm::dot(r, wo), 10.0);
    EXPECT_NEAR(evalBsdf(bsdf, flatPoint(), wo, wi).g, expected, 1e-15);
    EXPECT_EQ(ambientReflectance(bsdf), local.ka);
}

// For every BSDF with a non-delta lobe: a scattered sample's weight equals
// evalBsdf(wi) / pdf and pdfBsdf agrees with the sample's pdf.
TEST(ShadingLayer, SampleWeightsAreEvalOverPdfForEveryType) {
    const ShadingPoint point = flatPoint(glm::normalize(Vec3(0.1, -0.2, 1.0)));
    const std::vector<Bsdf> bsdfs = {
        RoughDielectricBsdf{{0.3, 1.5, 1.0}, Color(0.9, 0.8, 0.7)},
        RoughDielectricBsdf{{0.05, 1.33, 1.0}, Color(1.0)},
        DiffuseTransmissionBsdf{Color(0.6, 0.5, 0.4), Color(0.2, 0.3, 0.1)},
    };
    for (std::size_t b = 0; b < bsdfs.size(); ++b) {
        int scattered = 0;
        for (std::uint64_t k = 0; k < 2000; ++k) {
            SampleStream stream(7, b, k);
            const Vec3 wo = glm::normalize(Vec3(std::sin(0.3 * k), 0.4, std::cos(0.7 * k)));
            ShadingPoint p = point;
            p.front = glm::dot(wo, p.ng) >= 0.0;
            const BsdfScatter s = sampleBsdf(bsdfs[b], p, wo, stream);
            if (s.status != ScatterStatus::Scattered) continue;
            ++scattered;
            const Color f = evalBsdf(bsdfs[b], p, wo, s.wi);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.weight[c] * s.pdf, f[c], 1e-9 * (1.0 + f[c]));
            EXPECT_NEAR(pdfBsdf(bsdfs[b], p, wo, s.wi), s.pdf, 1e-9 * (1.0 + s.pdf));
        }
        EXPECT_GT(scattered, 1000) << "bsdf " << b;
    }
}

TEST(ShadingLayer, EvalMaterialFollowsTheScope) {
    RoughGlassMaterial rough;
    rough.roughness = 0.5;
    const Material m = makeMaterial(rough);
    const ShadingPoint p = flatPoint();
    EXPECT_TRUE(std::holds_alternative<RoughDielectricBsdf>(
        evalMaterial(m, p, {ReflectionModel::Physical, 1.0, BsdfScope::Full})));
    // Whitted draws rough glass as smooth glass of the same index and tint.
    const Bsdf whitted = evalMaterial(m, p, {ReflectionModel::Lecture, 1.0, BsdfScope::Specular});
    ASSERT_TRUE(std::holds_alternative<SmoothDielectricBsdf>(whitted));
    EXPECT_EQ(std::get<SmoothDielectricBsdf>(whitted).ior, 1.5);
    // The rasterizer draws the local terms (zero for glass).
    const Bsdf raster = evalMaterial(m, p, {ReflectionModel::Lecture, 1.0, BsdfScope::Local});
    ASSERT_TRUE(std::holds_alternative<PhongBsdf>(raster));
    EXPECT_EQ(std::get<PhongBsdf>(raster).local.kd, Color(0.0));
    // Index-matched rough glass is no interface: smooth (it then refracts straight on).
    EXPECT_TRUE(std::holds_alternative<SmoothDielectricBsdf>(
        evalMaterial(m, p, {ReflectionModel::Physical, 1.5, BsdfScope::Full})));
}

TEST(ShadingLayer, SideRuleOnFlatAndSmoothSurfaces) {
    // A light slightly below the face plane but above the shading normal: a smooth mesh
    // point is lit by it (terminator rule), a flat face is not.
    PointLight light;
    light.position = Vec3(5.0, 0.0, -0.1);
    light.attenuation = Attenuation::None;
    const Light l{"", light};
    const PhongBsdf bsdf{ReflectionModel::Lecture, LocalTerms{}, Color(0.0)};
    ShadingPoint point = flatPoint();
    point.ns = glm::normalize(Vec3(0.3, 0.0, 1.0));
    const Vec3 wo(0.0, 0.0, 1.0);
    point.smooth = true;
    const auto smooth = unshadowedLight(l, point, bsdf, wo);
    ASSERT_TRUE(smooth);
    EXPECT_EQ(smooth->side, ShadowSide::Viewer);
    EXPECT_NEAR(smooth->value.r, 0.7 * glm::dot(smooth->sample.wi, point.ns), 1e-15);
    point.smooth = false;
    EXPECT_FALSE(unshadowedLight(l, point, bsdf, wo));
    // A diffuse transmitter is lit from the far side, through itself.
    const DiffuseTransmissionBsdf milk{Color(0.5), Color(0.0)};
    const auto through = unshadowedLight(l, flatPoint(), milk, wo);
    ASSERT_TRUE(through);
    EXPECT_EQ(through->side, ShadowSide::Far);
    EXPECT_NEAR(through->value.r, 0.5 / kPi * std::abs(through->sample.wi.z), 1e-15);
}

// The surface derivatives against the shape's own parameterisation: dp/du and dp/dv by
// central differences of the closed-form position (sphere), and the uv a hit reports.
TEST(ShadingLayer, SphereSurfaceFrameMatchesItsParameterisation) {
    Object sphere;
    sphere.sphere = {Vec3(1.0, -2.0, 3.0), 0.7};
    // p(u, v) = c + r (sin t cos f, cos t, -sin t sin f), f = 2 pi u, t = pi (1 - v).
    auto position = [&](double u, double v) {
        const double f = 2.0 * kPi * u, t = kPi * (1.0 - v);
        return sphere.sphere.center + sphere.sphere.radius * Vec3(std::sin(t) * std::cos(f),
                                                                  std::cos(t),
                                                                  -std::sin(t) * std::sin(f));
    };
    for (const Vec2 uv : {Vec2(0.1, 0.3), Vec2(0.6, 0.8), Vec2(0.9, 0.5)}) {
        SurfaceHit hit;
        hit.p = position(uv.x, uv.y);
        hit.ng = (hit.p - sphere.sphere.center) / sphere.sphere.radius;
        ShadingPoint point;
        computeSurfaceFrame(sphere, hit, point);
        EXPECT_NEAR(point.uv.x, uv.x, 1e-12);
        EXPECT_NEAR(point.uv.y, uv.y, 1e-12);
        const double h = 1e-6;
        const Vec3 du = (position(uv.x + h, uv.y) - position(uv.x - h, uv.y)) / (2.0 * h);
        const Vec3 dv = (position(uv.x, uv.y + h) - position(uv.x, uv.y - h)) / (2.0 * h);
        EXPECT_LT(glm::length(point.dpdu - du), 1e-7) << point.dpdu << " vs " << du;
        EXPECT_LT(glm::length(point.dpdv - dv), 1e-7) << point.dpdv << " vs " << dv;
        EXPECT_LT(glm::length(point.dndu - du / sphere.sphere.radius), 1e-7);
    }
}

TEST(ShadingLayer, MeshSurfaceFrameReproducesItsUvMap) {
    // A triangle whose uvs are an affine map of its positions: p - p0 = dpdu du + dpdv dv.
    Object mesh;
    mesh.shape = ShapeType::Mesh;
    mesh.mesh.positions = {Vec3(0.0), Vec3(2.0, 0.0, 0.5), Vec3(0.3, 1.5, 0.0)};
    mesh.mesh.uvs = {Vec2(0.1, 0.2), Vec2(0.9, 0.3), Vec2(0.2, 0.7)};
    mesh.mesh.triangles = {{0u, 1u, 2u}};
    SurfaceHit hit;
    hit.barycentric = {0.25, 0.5};
    hit.ng = glm::normalize(glm::cross(mesh.mesh.positions[1], mesh.mesh.positions[2]));
    ShadingPoint point;
    computeSurfaceFrame(mesh, hit, point);
    EXPECT_NEAR(point.uv.x, 0.25 * 0.1 + 0.25 * 0.9 + 0.5 * 0.2, 1e-15);
    for (int k = 1; k < 3; ++k) {
        const Vec2 duv = mesh.mesh.uvs[static_cast<std::size_t>(k)] - mesh.mesh.uvs[0];
        const Vec3 edge = mesh.mesh.positions[static_cast<std::size_t>(k)] - mesh.mesh.positions[0];
        EXPECT_LT(glm::length(point.dpdu * duv.x + point.dpdv * duv.y - edge), 1e-14);
    }
}

TEST(ShadingLayer, SecondUvSetGivesItsOwnUvAndFootprint) {
    // A triangle with two unrelated uv sets (set 1 rotated, scaled and mirrored against set
    // 0), and a pixel footprint from four tangent-plane points around the hit: set 1's uv and
    // its footprint corners must be set 1 interpolated at those points (each uv set is affine
    // on the triangle's plane, so the mapping is exact). A texture of set 0 reads set 0.
    Object mesh;
    mesh.shape = ShapeType::Mesh;
    mesh.mesh.positions = {Vec3(0.0), Vec3(2.0, 0.0, 0.5), Vec3(0.3, 1.5, 0.0)};
    mesh.mesh.uvs = {Vec2(0.1, 0.2), Vec2(0.9, 0.3), Vec2(0.2, 0.7)};
    mesh.mesh.extraUvs = {{Vec2(3.0, -1.0), Vec2(1.0, 2.0), Vec2(-4.0, 0.5)}};
    mesh.mesh.triangles = {{0u, 1u, 2u}};
    const std::array<Vec3, 3> p = {mesh.mesh.positions[0], mesh.mesh.positions[1],
                                    mesh.mesh.positions[2]};
    const auto set1At = [&](const Vec3& x) {
        const Vec2 b = triangleBarycentric(p, x);
        const auto& uv = mesh.mesh.extraUvs[0];
        return (1.0 - b.x - b.y) * uv[0] + b.x * uv[1] + b.y * uv[2];
    };
    SurfaceHit hit;
    hit.barycentric = {0.25, 0.5};
    hit.p = 0.25 * p[0] + 0.25 * p[1] + 0.5 * p[2];
    hit.ng = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
    ShadingPoint point;
    point.p = hit.p;
    computeSurfaceFrame(mesh, hit, point);
    ASSERT_EQ(point.uvSets, 2);
    CornerHits corners;
    const Vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    corners.points = {hit.p - 0.01 * e1, hit.p + 0.02 * e2, hit.p + 0.015 * e1 + 0.01 * e2,
                      hit.p - 0.005 * e2};
    corners.valid = true;
    point.footprint = uvFootprint(corners, point);
    ASSERT_TRUE(point.footprint.valid);

    const TextureUv set1 = textureLookupPoint(point, 1);
    EXPECT_LT(glm::length(set1.uv - set1At(hit.p)), 1e-14);
    EXPECT_LT(glm::length(set1.uv - Vec2(0.25 * 3.0 + 0.25 * 1.0 - 0.5 * 4.0,
                                         -0.25 + 0.5 + 0.25)), 1e-14);
    ASSERT_TRUE(set1.footprint.valid);
    for (std::size_t k = 0; k < 4; ++k)
        EXPECT_LT(glm::length(set1.footprint.corners[k] - set1At(corners.points[k])), 1e-13) << k;
    const TextureUv set0 = textureLookupPoint(point, 0);
    EXPECT_EQ(set0.uv, point.uv);
    EXPECT_EQ(set0.footprint.corners, point.footprint.corners);
    // A mesh without the set: set 0.
    mesh.mesh.extraUvs.clear();
    ShadingPoint plain;
    computeSurfaceFrame(mesh, hit, plain);
    EXPECT_EQ(textureLookupPoint(plain, 1).uv, plain.uv);
}

TEST(ShadingLayer, QuadAndBoxFramesAreTheirEdges) {
    Object quad;
    quad.shape = ShapeType::Quad;
    quad.quad = {Vec3(-1.0, 0.0, 1.0), Vec3(2.0, 0.0, 0.0), Vec3(0.0, 0.0, -3.0)};
    SurfaceHit hit;
    hit.p = quad.quad.corner + 0.25 * quad.quad.edgeU + 0.75 * quad.quad.edgeV;
    ShadingPoint point;
    computeSurfaceFrame(quad, hit, point);
    EXPECT_NEAR(point.uv.x, 0.25, 1e-15);
    EXPECT_NEAR(point.uv.y, 0.75, 1e-15);
    EXPECT_EQ(point.dpdu, quad.quad.edgeU);
    EXPECT_EQ(point.dpdv, quad.quad.edgeV);

    Object box;
    box.shape = ShapeType::Box;
    box.box.halfExtents = Vec3(1.0, 2.0, 3.0);
    hit.primitive = 2;  // face 1: +x; u along y, v along z
    hit.p = Vec3(1.0, 1.0, -1.5);
    computeSurfaceFrame(box, hit, point);
    EXPECT_NEAR(point.uv.x, 0.75, 1e-15);
    EXPECT_NEAR(point.uv.y, 0.25, 1e-15);
    EXPECT_EQ(point.dpdu, Vec3(0.0, 4.0, 0.0));
    EXPECT_EQ(point.dpdv, Vec3(0.0, 0.0, 6.0));
}

TEST(Camera, FieldOfViewAndPixelCentres) {
    Camera c;
    c.position = Vec3(1.0, 2.0, 3.0);
    c.target = Vec3(1.0, 2.0, -7.0);
    c.verticalFov = radians(50.0);
    c.width = 200;
    c.height = 100;
    const ProjectiveCamera camera(c);
    // The image centre looks along the view direction; the top and right edges are at the
    // half field of view: tan = tan(fov/2) vertically and aspect * tan(fov/2) horizontally.
    EXPECT_LT(glm::length(camera.ray(100.0, 50.0).direction - Vec3(0.0, 0.0, -1.0)), 1e-15);
    const Vec3 top = camera.ray(100.0, 0.0).direction;
    EXPECT_NEAR(top.y / -top.z, std::tan(radians(25.0)), 1e-14);
    const Vec3 right = camera.ray(200.0, 50.0).direction;
    EXPECT_NEAR(right.x / -right.z, 2.0 * std::tan(radians(25.0)), 1e-14);
    // The projection the rasterizer uses maps each ray back to its film point.
    const Mat4 clipFromWorld = camera.clipFromView(0.1, 100.0) * camera.viewFromWorld();
    const Vec4 clip =
        clipFromWorld * Vec4(c.position + 5.0 * camera.ray(37.5, 81.25).direction, 1.0);
    EXPECT_NEAR((clip.x / clip.w + 1.0) * 0.5 * c.width, 37.5, 1e-10);
    EXPECT_NEAR((1.0 - clip.y / clip.w) * 0.5 * c.height, 81.25, 1e-10);
}

}  // namespace
}  // namespace snell
