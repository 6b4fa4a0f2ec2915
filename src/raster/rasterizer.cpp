#include "snell/raster/rasterizer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <limits>
#include <memory>

#include "decal_depth.h"
#include "pipeline.h"
#include "snell/camera/camera.h"
#include "snell/core/error.h"
#include "snell/scene/mesh_tangents.h"
#include "snell/scene/plan.h"
#include "snell/shading/direct_light.h"
#include "snell/shading/environment.h"

namespace snell {

using raster_detail::compositeCoverage;
using raster_detail::CoverageFragment;
using raster_detail::Cull;
using raster_detail::DepthBands;
using raster_detail::DepthSample;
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

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU seconds used so far by every thread of the process.
double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The rasterizer's stand-in for each area light (docs/raster.md): a point light at the
// emitter's centroid with the emitter's power, I = Phi / (4 pi) with Phi = pi L A per emitting
// side: L A / 4 for a closed sphere or box, L A / 2 for a quad or mesh, which emit from both
// faces. L is the emission constant (a texture on it is not read).
std::vector<Light> areaLightsAsPoints(const Scene& scene) {
    std::vector<Light> points;
    for (const AreaLightSampler& area : areaLightSamplers(scene, /*everyEmitter=*/false)) {
        const Object& object = scene.objects[static_cast<std::size_t>(area.light().object)];
        const bool closed = object.shape == ShapeType::Sphere || object.shape == ShapeType::Box;
        PointLight p;
        p.position = area.centroid();
        p.radiantIntensity = scene.materials[static_cast<std::size_t>(object.material)].emission *
                             (area.area() * (closed ? 0.25 : 0.5));
        Light l;
        l.name = area.light().name;
        l.kind = p;
        points.push_back(l);
    }
    return points;
}

// Everything the stages share: the scene's lights and the shading rules of the layer.
struct FrameSetup {
    const Scene& scene;
    const ProjectiveCamera& camera;
    std::vector<Light> areaPoints;     // the area lights as point lights (areaLightsAsPoints)
    std::vector<const Light*> lights;  // the direct lights in scene order, then areaPoints
    std::vector<int> lightObject;      // per light: the emitter object it stands for, or -1
    Color ambient;
    ShadingContext shading;
    bool textured;    // a material in use reads uv
    bool footprints;  // a texture filter reads the pixel footprint

    FrameSetup(const Scene& s, const ProjectiveCamera& c)
        : scene(s),
          camera(c),
          areaPoints(areaLightsAsPoints(s)),
          lights(directLights(s.lights)),
          ambient(ambientIntensity(s.lights)),
          shading{s.model, s.outsideIor, BsdfScope::Local, &s.textures},
          textured(materialsReadSurfaceFrames(s)),
          footprints(texturesNeedFootprints(s)) {
        lightObject.assign(lights.size(), -1);
        const std::vector<AreaLight> areas = areaLightsFor(s, /*everyEmitter=*/false);
        for (std::size_t i = 0; i < areaPoints.size(); ++i) {
            lights.push_back(&areaPoints[i]);
            lightObject.push_back(areas[i].object);
        }
    }
    FrameSetup(const FrameSetup&) = delete;  // `lights` points into areaPoints
    int lightCount() const { return static_cast<int>(lights.size()); }
    const Material& material(const RasterMesh& mesh) const {
        return scene.materials[static_cast<std::size_t>(mesh.material)];
    }
};

// A point of a face with a known normal and uv (a vertex, a face centroid), seen from the
// eye. Textures are read there without a footprint (Gouraud and flat shading light vertices
// and faces, not pixels), and a relief is applied there when the caller gives dpdu, dpdv.
ShadingPoint pointWithNormal(const Vec3& p, const Vec3& n, const Vec2& uv = Vec2(0.0),
                             const Color& vertexColor = Color(1.0)) {
    ShadingPoint point;
    point.p = point.pSmooth = p;
    point.ng = point.ns = n;
    point.uv = uv;
    point.dpdu = point.dpdv = point.dndu = point.dndv = Vec3(0.0);
    point.vertexColor = vertexColor;
    point.hasSurfaceFrame = true;
    return point;
}

// The uv of a raster vertex: the mesh's own, or none (a mesh without uvs reads the
// barycentrics, which a vertex cannot say; its corner's are used).
Vec2 vertexUv(const RasterMesh& mesh, std::size_t v) {
    return mesh.uvs.empty() ? Vec2(0.0) : mesh.uvs[v];
}

// The further uv sets (RasterMesh::extraUvs) at a point weighing the vertices of `tri` by
// `w` (a vertex, a face centroid: no footprint to map).
void setExtraUvs(const RasterMesh& mesh, const glm::uvec3& tri, const Vec3& w,
                 ShadingPoint& point) {
    point.uvSets = 1 + std::min(static_cast<int>(mesh.extraUvs.size()), kMaxUvSets - 1);
    for (int k = 0; k + 1 < point.uvSets; ++k) {
        const std::vector<Vec2>& set = mesh.extraUvs[static_cast<std::size_t>(k)];
        point.extraUvs[static_cast<std::size_t>(k)].uv =
            w.x * set[tri.x] + w.y * set[tri.y] + w.z * set[tri.z];
    }
}

// The world point at the centre of pixel (x, y) with NDC depth zNdc (Viewport::map inverted).
Vec3 pointAtPixel(const Mat4& worldFromClip, const Viewport& screen, int x, int y, double zNdc) {
    const double ndcX = 2.0 * (x + 0.5) / screen.width - 1.0;
    const double ndcY = 1.0 - 2.0 * (y + 0.5) / screen.height;
    const Vec4 world = worldFromClip * Vec4(ndcX, ndcY, zNdc, 1.0);
    return Vec3(world) / world.w;
}

Color vertexColor(const RasterMesh& mesh, std::size_t v) {
    return mesh.colors.empty() ? Color(1.0) : mesh.colors[v];
}

// Emission plus Ka Ia: what a surface shows with every direct light shadowed.
Color unlitColor(const FrameSetup& frame, const Material& material, const ShadingPoint& point,
                 const Bsdf& bsdf) {
    return emittedRadiance(material, point, frame.shading) +
           ambientReflectance(bsdf) * frame.ambient;
}

// Light l's unshadowed contribution at a point of known normal (Gouraud vertices, flat faces).
Color lightAt(const FrameSetup& frame, const ShadingPoint& point, const Bsdf& bsdf, int l) {
    const auto c = unshadowedLight(*frame.lights[static_cast<std::size_t>(l)], point, bsdf,
                                   frame.camera.toViewer(point.p));
    return c ? c->value : Color(0.0);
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
    raster_detail::VertexBuffer<double> front;  // attributes per vertex, every one written
    std::vector<double> back;                   // the back side's; empty when shared or unused
    std::vector<Color> faceColors;              // flat: per (triangle, side), 1 + lights colours
    std::vector<std::uint8_t> smooth;           // phong: vertex normals differ from the face normal
    VertexUvDerivatives uvDerivatives;          // gouraud with a relief: dpdu, dpdv per vertex
    Cull cull = Cull::None;
    std::vector<std::vector<std::uint32_t>> bins;  // triangles per band of rows, in order
};

// The camera's clip-from-world matrix; near and far (metres) from the bounds unless given.
struct CameraProjection {
    Mat4 clipFromWorld;
    double zNear, zFar;
};

CameraProjection cameraProjection(const ProjectiveCamera& camera, const BoundingSphere& bounds,
                                  const RasterOptions& options) {
    const double distance = glm::length(bounds.center - camera.position);
    const double zFar =
        options.zFar > 0.0 ? options.zFar : (distance + bounds.radius) * 1.01 + 1e-6;
    // An orthographic view may start at the camera's own plane (its rays do too); a
    // perspective one needs a near plane in front of the eye.
    const double nearest = camera.projection == Projection::Orthographic ? 0.0 : zFar * 1e-5;
    const double zNear =
        options.zNear > 0.0 ? options.zNear : std::max(nearest, (distance - bounds.radius) * 0.99);
    if (!(zNear < zFar))
        throw UserError("raster: the near plane (" + std::to_string(zNear) +
                        " m) must be closer than the far plane (" + std::to_string(zFar) + " m)");
    return {camera.clipFromView(zNear, zFar) * camera.viewFromWorld(), zNear, zFar};
}

// One-sided: a closed surface seen from outside (the camera not in its bounds).
bool isOneSided(const RasterMesh& mesh, const Vec3& eye, const RasterOptions& options) {
    if (!options.backFaceCulling || !mesh.closed) return false;
    Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const Vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return glm::any(glm::lessThan(eye, lo)) || glm::any(glm::greaterThan(eye, hi));
}

// Vertex stage: the attributes each shading mode interpolates (Gouraud lights the
// vertices here, per side when both sides can be seen).
void vertexAttributes(const FrameSetup& frame, const RasterMesh& mesh, Shading shading,
                      tbb::task_arena& arena, MeshSetup& setup) {
    const Material& material = frame.material(mesh);
    const std::size_t stride =
        static_cast<std::size_t>(attributeCount(shading, frame.lightCount()));
    const std::size_t n = mesh.positions.size();
    setup.front.resize(n * stride);
    if (shading == Shading::Gouraud && setup.cull == Cull::None) setup.back.resize(n * stride);
    // A relief at the vertices needs their surface frame (the triangles' mean: mesh_tangents.h).
    const bool relief = material.relief.method != ReliefMethod::None && !mesh.uvs.empty();
    if (shading == Shading::Gouraud && relief)
        setup.uvDerivatives = vertexUvDerivatives(mesh.positions, mesh.uvs, mesh.triangles);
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
                        for (int side = 0; side < (setup.back.empty() ? 1 : 2); ++side) {
                            double* out =
                                (side == 0 ? setup.front.data() : setup.back.data()) + v * stride;
                            const Vec3 nv = side == 0 ? mesh.normals[v] : -mesh.normals[v];
                            ShadingPoint point =
                                pointWithNormal(p, nv, vertexUv(mesh, v), vertexColor(mesh, v));
                            const auto vertex = static_cast<unsigned>(v);
                            setExtraUvs(mesh, glm::uvec3(vertex), Vec3(1.0, 0.0, 0.0), point);
                            if (relief) {
                                point.dpdu = setup.uvDerivatives.dpdu[v];
                                point.dpdv = setup.uvDerivatives.dpdv[v];
                                if (!mesh.tangents.empty()) {
                                    point.tangent = mesh.tangents[v];
                                    point.hasTangent = true;
                                }
                                applyRelief(material.relief, frame.scene.textures, point);
                            }
                            const Bsdf bsdf = evalMaterial(material, point, frame.shading);
                            const Color base = unlitColor(frame, material, point, bsdf);
                            out[0] = p.x, out[1] = p.y, out[2] = p.z;
                            out[3] = base.r, out[4] = base.g, out[5] = base.b;
                            for (int l = 0; l < frame.lightCount(); ++l) {
                                const Color c = lightAt(frame, point, bsdf, l);
                                out[6 + 3 * l] = c.r, out[7 + 3 * l] = c.g, out[8 + 3 * l] = c.b;
                            }
                        }
                    }
                }
            });
    });
}

// uv and its derivatives at a fragment of `triangle` (as the tracer's mesh hits), and the
// footprint of pixel (x, y): its corner rays met with the triangle's plane (none for x < 0:
// a face centroid of flat shading).
void fragmentSurfaceFrame(const FrameSetup& frame, const RasterMesh& mesh, int triangle, int x,
                          int y, ShadingPoint& point) {
    const glm::uvec3 tri = mesh.triangles[static_cast<std::size_t>(triangle)];
    TriangleAttributes t;
    t.hasUvs = !mesh.uvs.empty();
    t.hasTangents = !mesh.tangents.empty();
    t.extraUvSets = std::min(static_cast<int>(mesh.extraUvs.size()), kMaxUvSets - 1);
    for (int k = 0; k < 3; ++k) {
        for (int set = 0; set < t.extraUvSets; ++set)
            t.extraUvs[static_cast<std::size_t>(set)][static_cast<std::size_t>(k)] =
                mesh.extraUvs[static_cast<std::size_t>(set)][tri[k]];
        t.positions[static_cast<std::size_t>(k)] = mesh.positions[tri[k]];
        if (t.hasUvs) t.uvs[static_cast<std::size_t>(k)] = mesh.uvs[tri[k]];
        if (t.hasTangents) t.tangents[static_cast<std::size_t>(k)] = mesh.tangents[tri[k]];
    }
    triangleSurfaceFrame(t, triangleBarycentric(t.positions, point.p), point.ng, point);
    if (!frame.footprints || x < 0) return;
    point.footprint = uvFootprint(hitTangentPlane(pixelCorners(frame.camera, x, y), point), point);
}

// Flat shading: one colour per face and side, from the face normal at the centroid.
void faceColors(const FrameSetup& frame, const RasterMesh& mesh, tbb::task_arena& arena,
                MeshSetup& setup) {
    const Material& material = frame.material(mesh);
    const std::size_t perFace = static_cast<std::size_t>(1 + frame.lightCount());
    const int sides = setup.cull == Cull::BackFaces ? 1 : 2;
    setup.faceColors.resize(mesh.triangles.size() * 2 * perFace);
    const bool relief = material.relief.method != ReliefMethod::None;
    arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, mesh.triangles.size(), [&](std::size_t t) {
            const glm::uvec3 tri = mesh.triangles[t];
            const Vec3 centroid =
                (mesh.positions[tri.x] + mesh.positions[tri.y] + mesh.positions[tri.z]) / 3.0;
            const Vec2 uv =
                (vertexUv(mesh, tri.x) + vertexUv(mesh, tri.y) + vertexUv(mesh, tri.z)) / 3.0;
            const Color color =
                (vertexColor(mesh, tri.x) + vertexColor(mesh, tri.y) + vertexColor(mesh, tri.z)) /
                3.0;
            for (int side = 0; side < sides; ++side) {
                const Vec3 nf = side == 0 ? mesh.faceNormals[t] : -mesh.faceNormals[t];
                ShadingPoint point = pointWithNormal(centroid, nf, uv, color);
                setExtraUvs(mesh, tri, Vec3(1.0 / 3.0), point);
                if (relief) {
                    // The face's own frame at its centroid, as a fragment there would have it.
                    fragmentSurfaceFrame(frame, mesh, static_cast<int>(t), -1, -1, point);
                    applyRelief(material.relief, frame.scene.textures, point);
                }
                const Bsdf bsdf = evalMaterial(material, point, frame.shading);
                Color* out =
                    setup.faceColors.data() + (2 * t + static_cast<std::size_t>(side)) * perFace;
                out[0] = unlitColor(frame, material, point, bsdf);
                for (int l = 0; l < frame.lightCount(); ++l)
                    out[1 + l] = lightAt(frame, point, bsdf, l);
            }
        });
    });
}

// Phong shading: which faces have vertex normals that differ from the face (the
// terminator rule of shading/direct_light.h treats those as smooth).
void smoothFaces(const RasterMesh& mesh, MeshSetup& setup) {
    setup.smooth.resize(mesh.triangles.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangles.size(), 16384),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t t = range.begin(); t != range.end(); ++t) {
                              const glm::uvec3 tri = mesh.triangles[t];
                              const Vec3& nf = mesh.faceNormals[t];
                              setup.smooth[t] = mesh.normals[tri.x] != nf ||
                                                mesh.normals[tri.y] != nf ||
                                                mesh.normals[tri.z] != nf;
                          }
                      });
}

// Binning, in triangle order. Triangles entirely outside the frustum and back faces of
// one-sided meshes are dropped here, once, rather than in every band; the counts are made
// here too, so they do not depend on the number of bands. Chunks of triangles are binned in
// parallel and their lists joined in chunk order: the same lists as one pass in order.
void binTriangles(const RasterMesh& mesh, int bandCount, int bandHeight, const PixelRect& window,
                  MeshSetup& setup, RasterStats& stats) {
    const auto bands = static_cast<std::size_t>(bandCount);
    const auto& codes = setup.vertices.outcodes;
    const auto& sv = setup.vertices.screen;
    stats.triangles += static_cast<long long>(mesh.triangles.size());
    constexpr std::size_t kChunk = 32768;
    const std::size_t chunks = (mesh.triangles.size() + kChunk - 1) / kChunk;
    struct ChunkBins {
        std::vector<std::vector<std::uint32_t>> bins;
        long long outside = 0, culled = 0;
    };
    std::vector<ChunkBins> chunkBins(chunks);
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t chunk) {
        ChunkBins& out = chunkBins[chunk];
        out.bins.resize(bands);
        const std::size_t end = std::min(mesh.triangles.size(), (chunk + 1) * kChunk);
        for (std::size_t t = chunk * kChunk; t < end; ++t) {
            const glm::uvec3 tri = mesh.triangles[t];
            const std::uint32_t c0 = codes[tri.x], c1 = codes[tri.y], c2 = codes[tri.z];
            int firstBand = 0, lastBand = bandCount - 1;
            if (c0 & c1 & c2) {
                ++out.outside;
                continue;
            }
            if ((c0 | c1 | c2) == 0) {
                if (setup.cull == Cull::BackFaces &&
                    !(raster_detail::signedArea(sv[tri.x], sv[tri.y], sv[tri.z]) < 0.0)) {
                    ++out.culled;
                    continue;
                }
                const double yMin = std::min({sv[tri.x].y, sv[tri.y].y, sv[tri.z].y});
                const double yMax = std::max({sv[tri.x].y, sv[tri.y].y, sv[tri.z].y});
                const int rowBegin = std::max(window.y0, static_cast<int>(std::ceil(yMin - 0.5)));
                const int rowEnd = std::min(window.y1, static_cast<int>(std::ceil(yMax - 0.5)));
                // Between two rows of pixel centres, or outside the crop's rows.
                if (rowBegin >= rowEnd) continue;
                // The same for columns: a triangle beside the crop covers none of its pixels
                // (with a pixel's margin: a span's ends are edge crossings, which may round
                // past the vertices' x by an ulp).
                const double xMin = std::min({sv[tri.x].x, sv[tri.y].x, sv[tri.z].x});
                const double xMax = std::max({sv[tri.x].x, sv[tri.y].x, sv[tri.z].x});
                if (xMax + 1.0 < window.x0 || xMin - 1.0 > window.x1) continue;
                firstBand = (rowBegin - window.y0) / bandHeight;
                lastBand = (rowEnd - 1 - window.y0) / bandHeight;
            }
            for (int b = firstBand; b <= lastBand; ++b)
                out.bins[static_cast<std::size_t>(b)].push_back(static_cast<std::uint32_t>(t));
        }
    });
    setup.bins.assign(bands, {});
    for (const ChunkBins& c : chunkBins) {
        stats.outside += c.outside;
        stats.culled += c.culled;
    }
    tbb::parallel_for(std::size_t{0}, bands, [&](std::size_t b) {
        std::size_t size = 0;
        for (const ChunkBins& c : chunkBins) size += c.bins[b].size();
        std::vector<std::uint32_t>& bin = setup.bins[b];
        bin.reserve(size);
        for (const ChunkBins& c : chunkBins)
            bin.insert(bin.end(), c.bins[b].begin(), c.bins[b].end());
    });
}

// The fragment shaders. `visibility(l)` is light l's shadow-map value at the fragment.
template <typename Visibility>
Color shadeFlat(const MeshSetup& setup, int lightCount, int triangle, bool front,
                Visibility&& visibility) {
    const std::size_t perFace = static_cast<std::size_t>(1 + lightCount);
    const Color* face = setup.faceColors.data() +
                        (2 * static_cast<std::size_t>(triangle) + (front ? 0 : 1)) * perFace;
    Color L = face[0];
    for (int l = 0; l < lightCount; ++l)
        if (maxComponent(face[1 + l]) > 0.0) L += visibility(l) * face[1 + l];
    return L;
}

template <typename Visibility>
Color shadeGouraud(const double* a, int lightCount, Visibility&& visibility) {
    Color L(a[3], a[4], a[5]);
    for (int l = 0; l < lightCount; ++l) {
        const Color c(a[6 + 3 * l], a[7 + 3 * l], a[8 + 3 * l]);
        if (maxComponent(c) > 0.0) L += visibility(l) * c;
    }
    return L;
}

// Phong: the shading layer at the interpolated normal, as the ray tracer evaluates a hit.
template <typename Visibility>
Color shadePhong(const FrameSetup& frame, const RasterMesh& mesh, const Material& material,
                 const double* a, int triangle, int x, int y, bool front, bool smooth,
                 Visibility&& visibility) {
    ShadingPoint point;
    point.p = point.pSmooth = Vec3(a[0], a[1], a[2]);
    const Vec3 ng = mesh.faceNormals[static_cast<std::size_t>(triangle)];
    point.ng = ng;
    Vec3 ns(a[3], a[4], a[5]);
    const double length = glm::length(ns);
    ns = length > 0.0 ? ns / length : ng;
    point.ns = glm::dot(ns, ng) < 0.0 ? -ns : ns;
    point.front = front;
    point.smooth = smooth;
    if (frame.textured) fragmentSurfaceFrame(frame, mesh, triangle, x, y, point);
    if (!mesh.colors.empty()) {
        const glm::uvec3 tri = mesh.triangles[static_cast<std::size_t>(triangle)];
        const Vec2 b = triangleBarycentric(
            {mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z]}, point.p);
        point.vertexColor = (1.0 - b.x - b.y) * mesh.colors[tri.x] + b.x * mesh.colors[tri.y] +
                            b.y * mesh.colors[tri.z];
    }
    applyRelief(material.relief, frame.scene.textures, point);
    const Vec3 wo = frame.camera.toViewer(point.p);
    const Bsdf bsdf = evalMaterial(material, point, frame.shading);
    return directLight(
        frame.lights, point, bsdf, wo,
        [&](std::size_t l, const LightContribution&) {
            return Color(visibility(static_cast<int>(l)));
        },
        unlitColor(frame, material, point, bsdf));
}

// The longest edge of a triangle, metres (the feature size of the coincidence tolerance).
double longestEdge(const RasterMesh& mesh, int triangle) {
    const glm::uvec3 tri = mesh.triangles[static_cast<std::size_t>(triangle)];
    const Vec3 &a = mesh.positions[tri.x], &b = mesh.positions[tri.y], &c = mesh.positions[tri.z];
    return std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
}

// materialOpacity at a fragment (its uv only where an opacity texture reads it). The vertex
// alpha comes from the scene's mesh: the raster mesh keeps its triangles in order.
double fragmentOpacity(const FrameSetup& frame, const RasterMesh& mesh, const Material& material,
                       const Vec3& p, int triangle, int x, int y) {
    if (!material.partlyTransparent()) return 1.0;
    ShadingPoint point = pointWithNormal(p, mesh.faceNormals[static_cast<std::size_t>(triangle)]);
    point.hasSurfaceFrame = false;
    if (material.opacityTexture >= 0) fragmentSurfaceFrame(frame, mesh, triangle, x, y, point);
    const Object& object = frame.scene.objects[static_cast<std::size_t>(mesh.object)];
    if (material.opacityFromVertexAlpha && object.shape == ShapeType::Mesh &&
        !object.mesh.alphas.empty()) {
        const glm::uvec3 tri = object.mesh.triangles[static_cast<std::size_t>(triangle)];
        const Vec2 b =
            triangleBarycentric({object.mesh.positions[tri.x], object.mesh.positions[tri.y],
                                 object.mesh.positions[tri.z]},
                                p);
        point.vertexAlpha = meshVertexAlpha(object.mesh, triangle, b);
    }
    return materialOpacity(material, point, frame.shading);
}

// Shadow maps: one per direct light, over every mesh that blocks light.
std::vector<std::unique_ptr<ShadowMap>> renderShadowMaps(const FrameSetup& frame,
                                                         const std::vector<RasterMesh>& meshes,
                                                         const BoundingSphere& bounds,
                                                         const RasterOptions& options,
                                                         tbb::task_arena& arena) {
    std::vector<std::unique_ptr<ShadowMap>> maps(frame.lights.size());
    if (!options.shadows || meshes.empty()) return maps;
    std::vector<Caster> casts(meshes.size());
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        const Material& material = frame.material(meshes[m]);
        const GlassMaterial* glass = material.glass();
        casts[m] = glass && glass->shadowTransmission ? Caster::None
                   : material.partlyTransparent()     ? Caster::Coverage
                                                      : Caster::Opaque;
    }
    // A texel of a surface with coverage blocks the light where the surface's opacity there is
    // at least one half (docs/raster.md, "Shadows of cut-outs"): exactly the cut-out of a
    // material with a cutoff, whose opacity is 0 or 1; partly transparent surfaces are
    // thresholded (the tracers pass 1 - opacity; rendererLimitations says so).
    const ShadowCoverage coverage = [&](std::size_t m, int triangle, const Vec3& p) {
        const RasterMesh& mesh = meshes[m];
        return fragmentOpacity(frame, mesh, frame.material(mesh), p, triangle, -1, -1) >= 0.5;
    };
    arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, frame.lights.size(), [&](std::size_t l) {
            // An area light's emitter casts no shadow of its own light (its centroid may be
            // inside it).
            std::vector<Caster> castsHere = casts;
            for (std::size_t m = 0; m < meshes.size(); ++m)
                if (meshes[m].object == frame.lightObject[l]) castsHere[m] = Caster::None;
            maps[l] = std::make_unique<ShadowMap>(*frame.lights[l], meshes, castsHere, bounds,
                                                  options.shadowMaps, coverage);
        });
    });
    return maps;
}

// Fragments of a band that passed the depth test, and those shaded (RasterStats).
struct ShadingCounts {
    long long inFront = 0, shaded = 0;
};

// The fragment in front at a pixel, as far as the band's triangles have been drawn.
struct VisibleFragment {
    std::int32_t mesh = -1;  // -1: no fragment yet
    std::int32_t triangle = 0;
    bool front = true;
};

// The visibility buffer of one band of rows (docs/raster.md, "Shading each pixel once"): the
// plain z-buffer keeps, per pixel, the mesh, triangle, side and interpolated attributes of the
// fragment in front, and the band shades them after its last triangle. Those are the values
// the fragment shader would have been called with when that fragment was drawn, so the image
// is the one shading every fragment that passes the depth test gives, with each pixel shaded
// once instead of once per fragment that passes.
struct VisibilityBuffer {
    std::vector<VisibleFragment> fragments;          // per pixel of the band
    raster_detail::VertexBuffer<double> attributes;  // k per pixel, written where mesh >= 0
    std::size_t stride = 0;

    void reset(std::size_t pixels, int k) {
        fragments.assign(pixels, VisibleFragment{});
        stride = static_cast<std::size_t>(k);
        attributes.resize(pixels * stride);
    }
    void keep(std::size_t pixel, std::int32_t mesh, int triangle, bool front, const double* a) {
        fragments[pixel] = {mesh, triangle, front};
        std::copy(a, a + stride, attributes.data() + pixel * stride);
    }
    const double* attributesAt(std::size_t pixel) const {
        return attributes.data() + pixel * stride;
    }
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
    const PixelRect window = options.crop.value_or(PixelRect::whole(width, height));
    SNELL_CHECK(!window.empty() && PixelRect::whole(width, height).contains(window));
    const int imageWidth = window.width();  // of result.image and the per-pixel buffers
    const ProjectiveCamera camera(scene.camera);
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    RasterResult result;
    RasterStats& stats = result.stats;
    const FrameSetup frame(scene, camera);
    const int lightCount = frame.lightCount();

    // The bounds of every vertex (near and far planes of every view) count to the vertex stage.
    auto stageStart = std::chrono::steady_clock::now();
    double cpuStart = processCpuSeconds();
    const BoundingSphere bounds =
        arena.execute([&] { return meshes.empty() ? BoundingSphere{} : boundingSphere(meshes); });
    const double boundsSeconds = secondsSince(stageStart);
    const double boundsCpuSeconds = processCpuSeconds() - cpuStart;
    stageStart = std::chrono::steady_clock::now();
    cpuStart = processCpuSeconds();
    const std::vector<std::unique_ptr<ShadowMap>> shadowMaps =
        renderShadowMaps(frame, meshes, bounds, options, arena);
    for (const auto& map : shadowMaps)
        if (map) stats.shadowViews += static_cast<int>(map->views().size());
    stats.shadowSeconds = secondsSince(stageStart);
    stats.shadowCpuSeconds = processCpuSeconds() - cpuStart;
    cpuStart = processCpuSeconds();
    const auto drawStart = std::chrono::steady_clock::now() -
                           std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(boundsSeconds));
    stageStart = std::chrono::steady_clock::now();

    const CameraProjection projection = cameraProjection(camera, bounds, options);
    const Mat4& clipFromWorld = projection.clipFromWorld;
    const Mat4 worldFromClip = glm::inverse(clipFromWorld);
    const Viewport screen{width, height};
    const bool perspective = options.interpolation == Interpolation::Perspective;
    const Shading shading = options.shading;
    const int k = attributeCount(shading, lightCount);

    // Bands of the window's rows drawn in parallel; each triangle is binned into the bands it
    // spans.
    const int bandCount = std::max(1, std::min(window.height() / 8, 8 * arena.max_concurrency()));
    const int bandHeight = (window.height() + bandCount - 1) / bandCount;

    // Vertex stage, then triangle setup (culling and binning), each mesh in turn.
    std::vector<MeshSetup> setups(meshes.size());
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        const RasterMesh& mesh = meshes[m];
        MeshSetup& setup = setups[m];
        arena.execute([&] { setup.vertices.transform(clipFromWorld, mesh.positions, screen); });
        const bool singleSided = options.backFaceCulling && !frame.material(mesh).doubleSided;
        setup.cull = singleSided || isOneSided(mesh, camera.position, options) ? Cull::BackFaces
                                                                               : Cull::None;
        vertexAttributes(frame, mesh, shading, arena, setup);
        if (shading == Shading::Flat) faceColors(frame, mesh, arena, setup);
        if (shading == Shading::Phong) arena.execute([&] { smoothFaces(mesh, setup); });
    }
    stats.vertexSeconds = boundsSeconds + secondsSince(stageStart);
    stats.vertexCpuSeconds = boundsCpuSeconds + processCpuSeconds() - cpuStart;
    stageStart = std::chrono::steady_clock::now();
    cpuStart = processCpuSeconds();
    for (std::size_t m = 0; m < meshes.size(); ++m)
        arena.execute(
            [&] { binTriangles(meshes[m], bandCount, bandHeight, window, setups[m], stats); });
    stats.setupSeconds = secondsSince(stageStart);
    stats.setupCpuSeconds = processCpuSeconds() - cpuStart;
    stageStart = std::chrono::steady_clock::now();
    cpuStart = processCpuSeconds();

    // Fill and shade, band by band.
    result.image = Image(window.width(), window.height());
    const std::size_t pixelCount = window.pixelCount();
    // The buffers' index of pixel (x, y) of the full image.
    auto pixelIndex = [&](int x, int y) {
        return static_cast<std::size_t>(y - window.y0) * static_cast<std::size_t>(imageWidth) +
               static_cast<std::size_t>(x - window.x0);
    };
    std::vector<double> depth(pixelCount, std::numeric_limits<double>::infinity());
    if (options.recordCoverage) {
        result.fragmentCount.assign(pixelCount, 0);
        result.objectIds.assign(pixelCount, -1);
        result.triangleIds.assign(pixelCount, -1);
    }
    // Decals (priorities or opacity): the priority-aware depth test replaces the plain one,
    // and partly transparent fragments wait for the end to be blended over the opaque colour,
    // kept in double until then (decal_depth.h).
    const bool decals = usesPriorities(scene) || usesOpacity(scene);
    const Bounds all = sceneBounds(scene);
    const DepthBands bands(camera, all.empty() ? Vec3(0.0) : 0.5 * (all.lo + all.hi),
                           projection.zNear, projection.zFar);
    std::vector<DepthSample> winners(decals ? pixelCount : 0);
    std::vector<std::vector<CoverageFragment>> coverage(decals ? pixelCount : 0);
    std::vector<Color> opaqueColors(decals ? pixelCount : 0);
    // Pixels no triangle covers show what escapes there: the background or the environment.
    arena.execute([&] {
        tbb::parallel_for(window.y0, window.y1, [&](int y) {
            for (int x = window.x0; x < window.x1; ++x) {
                const Color escaped =
                    scene.environment
                        ? escapedRadiance(scene, camera.ray(x + 0.5, y + 0.5).direction,
                                          pixelCorners(camera, x, y))
                        : scene.background;
                result.image.set(x - window.x0, y - window.y0, escaped);
                if (decals) opaqueColors[pixelIndex(x, y)] = escaped;
            }
        });
    });
    std::vector<PipelineStats> bandStats(static_cast<std::size_t>(bandCount));
    std::vector<ShadingCounts> bandCounts(static_cast<std::size_t>(bandCount));

    // The fragment shader of mesh m: the colour of pixel (x, y) seen on `triangle` with the
    // interpolated attributes a.
    auto shadeFragment = [&](std::size_t m, int x, int y, double z, const double* a, int triangle,
                             bool front) {
        const RasterMesh& mesh = meshes[m];
        const MeshSetup& setup = setups[m];
        const Vec3 p(a[0], a[1], a[2]);
        const Vec3 ng = mesh.faceNormals[static_cast<std::size_t>(triangle)];
        const Vec3 sideNormal = front ? ng : -ng;  // geometric normal on the viewer's side
        // Shadows are geometry, not intensities: in screen mode (the lecture's linear
        // interpolation of intensities) the lookup point is still the true surface point seen
        // through the pixel centre, unprojected from its depth, which is affine in screen
        // space in both modes.
        const Vec3 shadowPoint = perspective ? p : pointAtPixel(worldFromClip, screen, x, y, z);
        auto visibility = [&](int l) {
            const ShadowMap* map = shadowMaps[static_cast<std::size_t>(l)].get();
            return map ? map->visibility(shadowPoint, sideNormal) : 1.0;
        };
        switch (shading) {
            case Shading::Flat:
                return shadeFlat(setup, lightCount, triangle, front, visibility);
            case Shading::Gouraud:
                return shadeGouraud(a, lightCount, visibility);
            case Shading::Phong:
                return shadePhong(frame, mesh, frame.material(mesh), a, triangle, x, y, front,
                                  setup.smooth[static_cast<std::size_t>(triangle)] != 0,
                                  visibility);
        }
        return Color(0.0);
    };
    // One visibility buffer per thread, reused band after band.
    tbb::enumerable_thread_specific<VisibilityBuffer> visibilityBuffers;

    auto drawBand = [&](int band) {
        Viewport viewport = screen;
        viewport.topRow = window.y0;
        viewport.firstRow = window.y0 + band * bandHeight;
        viewport.endRow = std::min(window.y1, viewport.firstRow + bandHeight);
        viewport.firstColumn = window.x0;
        viewport.endColumn = window.x1;
        if (viewport.firstRow >= viewport.endRow) return;
        PipelineScratch scratch(k);
        PipelineStats& bandStat = bandStats[static_cast<std::size_t>(band)];
        ShadingCounts& counts = bandCounts[static_cast<std::size_t>(band)];
        // The band's pixel (x, y) in the visibility buffer.
        const std::size_t bandPixels =
            static_cast<std::size_t>(viewport.endRow - viewport.firstRow) *
            static_cast<std::size_t>(imageWidth);
        auto bandIndex = [&](int x, int y) {
            return static_cast<std::size_t>(y - viewport.firstRow) *
                       static_cast<std::size_t>(imageWidth) +
                   static_cast<std::size_t>(x - window.x0);
        };
        VisibilityBuffer* visible = nullptr;
        if (!decals) {
            visible = &visibilityBuffers.local();
            visible->reset(bandPixels, k);
        }
        for (std::size_t m = 0; m < meshes.size(); ++m) {
            const RasterMesh& mesh = meshes[m];
            const MeshSetup& setup = setups[m];
            const Material& material = frame.material(mesh);
            const std::vector<std::uint32_t>& bin = setup.bins[static_cast<std::size_t>(band)];
            const int priority = scene.objects[static_cast<std::size_t>(mesh.object)].priority;
            auto recordWinner = [&](std::size_t pixel, int triangle) {
                if (!options.recordCoverage) return;
                result.objectIds[pixel] = mesh.object;
                result.triangleIds[pixel] = triangle;
            };
            auto fragment = [&](int x, int y, double z, const double* a, int triangle, bool front) {
                const std::size_t pixel = pixelIndex(x, y);
                if (options.recordCoverage) ++result.fragmentCount[pixel];
                if (!decals) {
                    if (!(z < depth[pixel]))
                        return;  // z-buffer: nearest wins, ties keep the first drawn
                    depth[pixel] = z;
                    ++counts.inFront;
                    recordWinner(pixel, triangle);
                    visible->keep(bandIndex(x, y), static_cast<std::int32_t>(m), triangle, front,
                                  a);
                    return;
                }
                // Decals: the priority-aware depth test, and coverage (decal_depth.h).
                const Vec3 p(a[0], a[1], a[2]);
                const auto t = static_cast<std::size_t>(triangle);
                const double alpha = fragmentOpacity(frame, mesh, material, p, triangle, x, y);
                if (!(alpha > 0.0)) return;
                const DepthSample sample{
                    z, bands.ndcBand(p, mesh.faceNormals[t], longestEdge(mesh, triangle)),
                    priority};
                if (!sample.inFront(winners[pixel])) return;
                ++counts.inFront;
                ++counts.shaded;
                const Color L = shadeFragment(m, x, y, z, a, triangle, front);
                if (alpha < 1.0) {
                    coverage[pixel].push_back({sample, alpha, L});
                    return;
                }
                winners[pixel] = sample;
                opaqueColors[pixel] = L;
                recordWinner(pixel, triangle);
                result.image.set(x - window.x0, y - window.y0, L);
            };
            drawTriangles(
                setup.vertices, mesh.triangles, bin.size(), [&](std::size_t i) { return bin[i]; },
                setup.front.data(), setup.back.empty() ? nullptr : setup.back.data(), k,
                perspective, setup.cull, viewport, scratch, bandStat, fragment);
        }
        if (!visible) return;
        // Shade the fragment left in front at each pixel of the band, once.
        for (int y = viewport.firstRow; y < viewport.endRow; ++y)
            for (int x = window.x0; x < window.x1; ++x) {
                const std::size_t local = bandIndex(x, y);
                const VisibleFragment& f = visible->fragments[local];
                if (f.mesh < 0) continue;
                ++counts.shaded;
                const Color L =
                    shadeFragment(static_cast<std::size_t>(f.mesh), x, y, depth[pixelIndex(x, y)],
                                  visible->attributesAt(local), f.triangle, f.front);
                result.image.set(x - window.x0, y - window.y0, L);
            }
    };
    arena.execute([&] { tbb::parallel_for(0, bandCount, [&](int band) { drawBand(band); }); });
    for (std::size_t pixel = 0; pixel < coverage.size(); ++pixel) {
        if (coverage[pixel].empty()) continue;
        const int x = static_cast<int>(pixel % static_cast<std::size_t>(imageWidth));
        const int y = static_cast<int>(pixel / static_cast<std::size_t>(imageWidth));
        result.image.set(x, y,
                         compositeCoverage(coverage[pixel], winners[pixel], opaqueColors[pixel]));
    }
    PipelineStats total;
    for (const PipelineStats& s : bandStats) total.add(s);
    stats.culled += total.culled;  // clipped back faces, counted in the first band
    stats.clipped = total.clipped;
    stats.fragments = total.fragments;
    for (const ShadingCounts& c : bandCounts) {
        stats.inFront += c.inFront;
        stats.shaded += c.shaded;
    }
    stats.fragmentSeconds = secondsSince(stageStart);
    stats.fragmentCpuSeconds = processCpuSeconds() - cpuStart;
    stats.drawSeconds = secondsSince(drawStart);
    return result;
}

}  // namespace snell
