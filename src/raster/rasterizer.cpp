#include "snell/raster/rasterizer.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <limits>
#include <memory>

#include "pipeline.h"
#include "snell/camera/camera.h"
#include "snell/core/error.h"
#include "snell/lights/light_eval.h"
#include "snell/materials/reflection_model.h"

namespace snell {

using raster_detail::Cull;
using raster_detail::drawTriangles;
using raster_detail::PipelineScratch;
using raster_detail::PipelineStats;
using raster_detail::TransformedVertices;
using raster_detail::Viewport;

const char* toString(Shading s) {
    switch (s) {
        case Shading::Flat:
            return "flat";
        case Shading::Gouraud:
            return "gouraud";
        case Shading::Phong:
            return "phong";
    }
    return "?";
}

const char* toString(Interpolation i) {
    return i == Interpolation::Screen ? "screen" : "perspective";
}

std::vector<std::string> rasterLimitations(const Scene& scene) {
    std::vector<std::string> notes;
    std::vector<bool> used(scene.materials.size(), false);
    for (const Object& o : scene.objects) used[static_cast<std::size_t>(o.material)] = true;
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        if (!used[i]) continue;
        const Material& m = scene.materials[i];
        if (m.type == MaterialType::Dielectric) {
            notes.push_back(
                "material \"" + m.name +
                "\" is glass: refraction and Fresnel reflection need rays, so the rasterizer draws "
                "it "
                "as an opaque surface with its own Ka, Kd, Ks" +
                (m.shadowTransmission ? ", and it casts no shadow (shadow_transmission)" : ""));
        } else if (maxComponent(m.kr) > 0.0) {
            notes.push_back("material \"" + m.name +
                            "\" is a mirror (kr > 0): mirror recursion needs rays, so the "
                            "rasterizer draws only its "
                            "local Ka, Kd, Ks terms");
        }
    }
    if (scene.camera.samplesPerPixel > 1)
        notes.push_back("spp = " + std::to_string(scene.camera.samplesPerPixel) +
                        ": the rasterizer samples each pixel centre once (no antialiasing)");
    return notes;
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What one light contributes at p with shading normal n toward wo: I_l [Kd (L.N) + Ks (R.V)^n]
// (or the physical model), through the shared light and reflection code.
Color lightTerm(const Scene& scene, const Light& light, const Material& material, const Vec3& p,
                const Vec3& n, const Vec3& wo) {
    const auto sample = illuminate(light, p);
    if (!sample) return Color(0.0);
    return reflectDirect(scene.model, material, n, wo, sample->wi, sample->incident);
}

// Attribute layouts (doubles per vertex):
//   flat:    p (3)                                  face colours come per triangle
//   gouraud: p (3), ambient + emission (3), light l (3 each)
//   phong:   p (3), shading normal (3)
int attributeCount(Shading shading, int lights) {
    switch (shading) {
        case Shading::Flat:
            return 3;
        case Shading::Gouraud:
            return 6 + 3 * lights;
        case Shading::Phong:
            return 6;
    }
    return 3;
}

struct MeshSetup {
    TransformedVertices vertices;
    std::vector<double> front, back;   // attributes per vertex; back empty when shared or unused
    std::vector<Color> faceColors;     // flat: per (triangle, side), 1 + lights colours
    std::vector<std::uint8_t> smooth;  // phong: vertex normals differ from the face normal
    Cull cull = Cull::None;
    std::vector<std::vector<std::uint32_t>> bins;  // triangles per band of rows, in order
};

}  // namespace

RasterResult renderRaster(const Scene& scene, const RasterOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<RasterMesh> meshes = tessellateScene(scene, options.tessellation);
    const double tessellateSeconds = secondsSince(start);
    RasterResult result = renderRaster(scene, meshes, options);
    result.stats.tessellateSeconds = tessellateSeconds;
    return result;
}

RasterResult renderRaster(const Scene& scene, const std::vector<RasterMesh>& meshes,
                          const RasterOptions& options) {
    const int width = scene.camera.width, height = scene.camera.height;
    const PinholeCamera camera(scene.camera);
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    RasterResult result;
    RasterStats& stats = result.stats;

    std::vector<const Light*> lights;
    for (const Light& l : scene.lights)
        if (l.type != LightType::Ambient) lights.push_back(&l);
    const int lightCount = static_cast<int>(lights.size());
    const Color ambient = ambientIntensity(scene.lights);

    // Shadow maps: one per direct light, over every mesh that blocks light.
    auto stageStart = std::chrono::steady_clock::now();
    std::vector<std::unique_ptr<ShadowMap>> shadowMaps(lights.size());
    if (options.shadows && !meshes.empty()) {
        std::vector<bool> casts(meshes.size());
        for (std::size_t m = 0; m < meshes.size(); ++m) {
            const Material& material =
                scene.materials[static_cast<std::size_t>(meshes[m].material)];
            casts[m] = !(material.type == MaterialType::Dielectric && material.shadowTransmission);
        }
        arena.execute([&] {
            tbb::parallel_for(std::size_t{0}, lights.size(), [&](std::size_t l) {
                shadowMaps[l] =
                    std::make_unique<ShadowMap>(*lights[l], meshes, casts, options.shadowMaps);
            });
        });
        for (const auto& map : shadowMaps)
            stats.shadowViews += static_cast<int>(map->views().size());
    }
    stats.shadowSeconds = secondsSince(stageStart);
    stageStart = std::chrono::steady_clock::now();

    // Camera projection; near and far from the bounds unless given.
    const BoundingSphere bounds = boundingSphere(meshes);
    const double distance = glm::length(bounds.center - camera.position);
    double zFar = options.zFar > 0.0 ? options.zFar : (distance + bounds.radius) * 1.01 + 1e-6;
    double zNear = options.zNear > 0.0 ? options.zNear
                                       : std::max(zFar * 1e-5, (distance - bounds.radius) * 0.99);
    if (!(zNear < zFar))
        throw UserError("raster: the near plane (" + std::to_string(zNear) +
                        " m) must be closer than the far plane (" + std::to_string(zFar) + " m)");
    const Mat4 clipFromWorld = camera.clipFromView(zNear, zFar) * camera.viewFromWorld();
    const Viewport screen{width, height};
    const bool perspective = options.interpolation == Interpolation::Perspective;
    const Shading shading = options.shading;
    const int k = attributeCount(shading, lightCount);
    const std::size_t stride = static_cast<std::size_t>(k);
    const Vec3 eye = camera.position;

    // Bands of rows drawn in parallel; each triangle is binned into the bands it spans.
    const int bandCount = std::max(1, std::min(height / 8, 8 * arena.max_concurrency()));
    const int bandHeight = (height + bandCount - 1) / bandCount;

    // Vertex stage: clip positions, and the attributes each shading mode interpolates.
    std::vector<MeshSetup> setups(meshes.size());
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        const RasterMesh& mesh = meshes[m];
        const Material& material = scene.materials[static_cast<std::size_t>(mesh.material)];
        MeshSetup& setup = setups[m];
        setup.vertices.transform(clipFromWorld, mesh.positions, screen);
        // One-sided: a closed surface seen from outside (the camera not in its bounds).
        bool cameraOutside = true;
        if (mesh.closed) {
            Vec3 lo(std::numeric_limits<double>::infinity()),
                hi(-std::numeric_limits<double>::infinity());
            for (const Vec3& p : mesh.positions) {
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
            cameraOutside = glm::any(glm::lessThan(eye, lo)) || glm::any(glm::greaterThan(eye, hi));
        }
        const bool oneSided = options.backFaceCulling && mesh.closed && cameraOutside;
        setup.cull = oneSided ? Cull::BackFaces : Cull::None;
        const Color base = material.emission + reflectAmbient(material, ambient);
        const std::size_t n = mesh.positions.size();
        setup.front.resize(n * stride);
        if (shading == Shading::Gouraud && !oneSided) setup.back.resize(n * stride);
        arena.execute([&] {
            tbb::parallel_for(
                tbb::blocked_range<std::size_t>(0, n, 4096),
                [&](const tbb::blocked_range<std::size_t>& r) {
                    for (std::size_t v = r.begin(); v != r.end(); ++v) {
                        const Vec3& p = mesh.positions[v];
                        double* a = setup.front.data() + v * stride;
                        a[0] = p.x, a[1] = p.y, a[2] = p.z;
                        if (shading == Shading::Phong) {
                            const Vec3& nv = mesh.normals[v];
                            a[3] = nv.x, a[4] = nv.y, a[5] = nv.z;
                        } else if (shading == Shading::Gouraud) {
                            // Light the vertex: the lecture's I at the vertex normal, each channel.
                            const Vec3 wo = glm::normalize(eye - p);
                            for (int side = 0; side < (setup.back.empty() ? 1 : 2); ++side) {
                                double* out = (side == 0 ? setup.front.data() : setup.back.data()) +
                                              v * stride;
                                const Vec3 nv = side == 0 ? mesh.normals[v] : -mesh.normals[v];
                                out[0] = p.x, out[1] = p.y, out[2] = p.z;
                                out[3] = base.r, out[4] = base.g, out[5] = base.b;
                                for (int l = 0; l < lightCount; ++l) {
                                    const Color c =
                                        lightTerm(scene, *lights[static_cast<std::size_t>(l)],
                                                  material, p, nv, wo);
                                    out[6 + 3 * l] = c.r, out[7 + 3 * l] = c.g,
                                                out[8 + 3 * l] = c.b;
                                }
                            }
                        }
                    }
                });
        });
        if (shading == Shading::Flat) {
            // One colour per face and side, from the face normal at the centroid.
            const std::size_t perFace = static_cast<std::size_t>(1 + lightCount);
            const int sides = oneSided ? 1 : 2;
            setup.faceColors.resize(mesh.triangles.size() * 2 * perFace);
            arena.execute([&] {
                tbb::parallel_for(std::size_t{0}, mesh.triangles.size(), [&](std::size_t t) {
                    const glm::uvec3 tri = mesh.triangles[t];
                    const Vec3 centroid =
                        (mesh.positions[tri.x] + mesh.positions[tri.y] + mesh.positions[tri.z]) /
                        3.0;
                    const Vec3 wo = glm::normalize(eye - centroid);
                    for (int side = 0; side < sides; ++side) {
                        const Vec3 nf = side == 0 ? mesh.faceNormals[t] : -mesh.faceNormals[t];
                        Color* out = setup.faceColors.data() +
                                     (2 * t + static_cast<std::size_t>(side)) * perFace;
                        out[0] = base;
                        for (int l = 0; l < lightCount; ++l)
                            out[1 + l] = lightTerm(scene, *lights[static_cast<std::size_t>(l)],
                                                   material, centroid, nf, wo);
                    }
                });
            });
        }
        if (shading == Shading::Phong) {
            setup.smooth.resize(mesh.triangles.size());
            for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
                const glm::uvec3 tri = mesh.triangles[t];
                const Vec3& nf = mesh.faceNormals[t];
                setup.smooth[t] = mesh.normals[tri.x] != nf || mesh.normals[tri.y] != nf ||
                                  mesh.normals[tri.z] != nf;
            }
        }
        // Binning, in triangle order. Triangles entirely outside the frustum and back
        // faces of one-sided meshes are dropped here, once, rather than in every band;
        // the counts are made here too, so they do not depend on the number of bands.
        setup.bins.assign(static_cast<std::size_t>(bandCount), {});
        const auto& codes = setup.vertices.outcodes;
        const auto& sv = setup.vertices.screen;
        stats.triangles += static_cast<long long>(mesh.triangles.size());
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3 tri = mesh.triangles[t];
            const std::uint32_t c0 = codes[tri.x], c1 = codes[tri.y], c2 = codes[tri.z];
            int firstBand = 0, lastBand = bandCount - 1;
            if (c0 & c1 & c2) {
                ++stats.outside;
                continue;
            }
            if ((c0 | c1 | c2) == 0) {
                if (setup.cull == Cull::BackFaces &&
                    !(raster_detail::signedArea(sv[tri.x], sv[tri.y], sv[tri.z]) < 0.0)) {
                    ++stats.culled;
                    continue;
                }
                const double yMin = std::min({sv[tri.x].y, sv[tri.y].y, sv[tri.z].y});
                const double yMax = std::max({sv[tri.x].y, sv[tri.y].y, sv[tri.z].y});
                const int rowBegin = std::max(0, static_cast<int>(std::ceil(yMin - 0.5)));
                const int rowEnd = std::min(height, static_cast<int>(std::ceil(yMax - 0.5)));
                if (rowBegin >= rowEnd) continue;  // between two rows of pixel centres
                firstBand = rowBegin / bandHeight;
                lastBand = (rowEnd - 1) / bandHeight;
            }
            for (int b = firstBand; b <= lastBand; ++b)
                setup.bins[static_cast<std::size_t>(b)].push_back(static_cast<std::uint32_t>(t));
        }
    }

    // Fill and shade, band by band.
    result.image = Image(width, height);
    const std::size_t pixelCount = static_cast<std::size_t>(width) * height;
    std::vector<double> depth(pixelCount, std::numeric_limits<double>::infinity());
    if (options.recordCoverage) {
        result.fragmentCount.assign(pixelCount, 0);
        result.objectIds.assign(pixelCount, -1);
        result.triangleIds.assign(pixelCount, -1);
    }
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) result.image.set(x, y, scene.background);
    std::vector<PipelineStats> bandStats(static_cast<std::size_t>(bandCount));

    auto drawBand = [&](int band) {
        Viewport viewport = screen;
        viewport.firstRow = band * bandHeight;
        viewport.endRow = std::min(height, viewport.firstRow + bandHeight);
        if (viewport.firstRow >= viewport.endRow) return;
        PipelineScratch scratch(k);
        PipelineStats& bandStat = bandStats[static_cast<std::size_t>(band)];
        for (std::size_t m = 0; m < meshes.size(); ++m) {
            const RasterMesh& mesh = meshes[m];
            const MeshSetup& setup = setups[m];
            const Material& material = scene.materials[static_cast<std::size_t>(mesh.material)];
            const Color base = material.emission + reflectAmbient(material, ambient);
            const std::vector<std::uint32_t>& bin = setup.bins[static_cast<std::size_t>(band)];
            const std::size_t perFace = static_cast<std::size_t>(1 + lightCount);
            auto fragment = [&](int x, int y, double z, const double* a, int triangle, bool front) {
                const std::size_t pixel = static_cast<std::size_t>(y) * width + x;
                if (options.recordCoverage) ++result.fragmentCount[pixel];
                if (!(z < depth[pixel]))
                    return;  // z-buffer: nearest wins, ties keep the first drawn
                depth[pixel] = z;
                if (options.recordCoverage) {
                    result.objectIds[pixel] = mesh.object;
                    result.triangleIds[pixel] = triangle;
                }
                const Vec3 p(a[0], a[1], a[2]);
                const Vec3 ng = mesh.faceNormals[static_cast<std::size_t>(triangle)];
                const Vec3 sideNormal = front ? ng : -ng;  // geometric normal on the viewer's side
                auto visibility = [&](int l) {
                    const ShadowMap* map = shadowMaps[static_cast<std::size_t>(l)].get();
                    return map ? map->visibility(p, sideNormal) : 1.0;
                };
                Color L(0.0);
                if (shading == Shading::Flat) {
                    const Color* face =
                        setup.faceColors.data() +
                        (2 * static_cast<std::size_t>(triangle) + (front ? 0 : 1)) * perFace;
                    L = face[0];
                    for (int l = 0; l < lightCount; ++l)
                        if (maxComponent(face[1 + l]) > 0.0) L += visibility(l) * face[1 + l];
                } else if (shading == Shading::Gouraud) {
                    L = Color(a[3], a[4], a[5]);
                    for (int l = 0; l < lightCount; ++l) {
                        const Color c(a[6 + 3 * l], a[7 + 3 * l], a[8 + 3 * l]);
                        if (maxComponent(c) > 0.0) L += visibility(l) * c;
                    }
                } else {
                    // Phong: the model at the interpolated normal, with the ray tracer's side
                    // rules.
                    Vec3 ns(a[3], a[4], a[5]);
                    const double length = glm::length(ns);
                    ns = length > 0.0 ? ns / length : ng;
                    if (glm::dot(ns, ng) < 0.0) ns = -ns;
                    const Vec3 n = front ? ns : -ns;
                    const Vec3 wo = glm::normalize(eye - p);
                    const bool smoothFace = setup.smooth[static_cast<std::size_t>(triangle)] != 0;
                    L = base;
                    for (int l = 0; l < lightCount; ++l) {
                        const auto sample = illuminate(*lights[static_cast<std::size_t>(l)], p);
                        // As the ray tracer: on a smooth triangle the shading normal alone
                        // says whether the light is above the surface; on a flat one the face too.
                        if (!sample || glm::dot(sample->wi, n) <= 0.0) continue;
                        if (!smoothFace && glm::dot(sample->wi, sideNormal) <= 0.0) continue;
                        const double v = visibility(l);
                        if (v > 0.0)
                            L += v * reflectDirect(scene.model, material, n, wo, sample->wi,
                                                   sample->incident);
                    }
                }
                result.image.set(x, y, L);
            };
            drawTriangles(
                setup.vertices, mesh.triangles, bin.size(), [&](std::size_t i) { return bin[i]; },
                setup.front.data(), setup.back.empty() ? nullptr : setup.back.data(), k,
                perspective, setup.cull, viewport, scratch, bandStat, fragment);
        }
    };
    arena.execute([&] { tbb::parallel_for(0, bandCount, [&](int band) { drawBand(band); }); });
    PipelineStats total;
    for (const PipelineStats& s : bandStats) total.add(s);
    stats.culled += total.culled;  // clipped back faces, counted in the first band
    stats.clipped = total.clipped;
    stats.fragments = total.fragments;
    stats.drawSeconds = secondsSince(stageStart);
    return result;
}

}  // namespace snell
