#include "snell/raster/raster_mesh.h"

#include <cstring>
#include <limits>
#include <unordered_map>

#include "snell/core/error.h"
#include "snell/scene/mesh_tangents.h"

namespace snell {

namespace {

struct Vec3Hash {
    std::size_t operator()(const Vec3& v) const {
        std::uint64_t bits[3];
        std::memcpy(bits, &v, sizeof bits);
        std::uint64_t h = 0x9e3779b97f4a7c15ULL;
        for (std::uint64_t b : bits) h = (h ^ b) * 0x100000001b3ULL + (h >> 29);
        return static_cast<std::size_t>(h);
    }
};

// Index of the first vertex at each vertex's position: positions closer than 1e-9 of the
// mesh's extent get equal ids. Tessellations compute the same point twice in different
// ways (sin(2 pi) is not 0, the poles of a UV sphere), so exact equality is not enough.
std::vector<unsigned> weldPositions(const std::vector<Vec3>& positions) {
    Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const Vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const double extent = positions.empty() ? 1.0 : std::max(maxComponent(hi - lo), 1e-300);
    const double cell = 1e-9 * extent;
    std::unordered_map<Vec3, unsigned, Vec3Hash> first;
    first.reserve(positions.size());
    std::vector<unsigned> id(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const Vec3 key =
            glm::round((positions[i] - lo) / cell) + Vec3(0.0);  // + 0 turns -0 into +0
        id[i] = first.emplace(key, static_cast<unsigned>(i)).first->second;
    }
    return id;
}

Vec3 faceCross(const std::vector<Vec3>& p, const glm::uvec3& t) {
    return glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]);
}

Vec3 unitOr(const Vec3& v, const Vec3& fallback) {
    const double length = glm::length(v);
    return length > 0.0 ? v / length : fallback;
}

}  // namespace

const char* toString(VertexNormals n) {
    switch (n) {
        case VertexNormals::FromMesh:
            return "from mesh";
        case VertexNormals::Average:
            return "average";
        case VertexNormals::AreaWeighted:
            return "area-weighted";
        case VertexNormals::AngleWeighted:
            return "angle-weighted";
    }
    return "?";
}

RasterMesh averageVertexNormals(const std::vector<Vec3>& positions,
                                const std::vector<glm::uvec3>& triangles, VertexNormals weighting,
                                double creaseAngle, const std::vector<Vec2>& uvs,
                                const std::vector<Color>& colors,
                                const std::vector<std::vector<Vec2>>& extraUvs) {
    SNELL_CHECK(weighting != VertexNormals::FromMesh);
    const std::vector<unsigned> weld = weldPositions(positions);
    std::vector<Vec3> faceNormal(triangles.size());
    std::vector<double> faceArea(triangles.size());
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        const Vec3 c = faceCross(positions, triangles[f]);
        faceArea[f] = 0.5 * glm::length(c);
        faceNormal[f] = unitOr(c, Vec3(0.0));
    }
    // Faces around each welded position (compressed adjacency).
    std::vector<unsigned> start(positions.size() + 1, 0);
    for (const glm::uvec3& t : triangles)
        for (int c = 0; c < 3; ++c) ++start[weld[t[c]] + 1];
    for (std::size_t i = 0; i < positions.size(); ++i) start[i + 1] += start[i];
    std::vector<unsigned> fill(start.begin(), start.end() - 1);
    std::vector<std::pair<unsigned, int>> corners(3 * triangles.size());  // (face, corner)
    for (std::size_t f = 0; f < triangles.size(); ++f)
        for (int c = 0; c < 3; ++c)
            corners[fill[weld[triangles[f][c]]]++] = {static_cast<unsigned>(f), c};

    auto cornerAngle = [&](unsigned f, int c) {
        const glm::uvec3& t = triangles[f];
        const Vec3 a = positions[t[(c + 1) % 3]] - positions[t[c]];
        const Vec3 b = positions[t[(c + 2) % 3]] - positions[t[c]];
        const double la = glm::length(a), lb = glm::length(b);
        if (la == 0.0 || lb == 0.0) return 0.0;
        return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
    };

    const double cosCrease = std::cos(creaseAngle);
    RasterMesh out;
    out.triangles.resize(triangles.size());
    out.faceNormals = faceNormal;
    const bool withUvs = !uvs.empty(), withColors = !colors.empty();
    // Per welded position: the output vertices made there, as (normal, uv, colour, vertex).
    struct Made {
        Vec3 normal;
        Vec2 uv;
        Color color;
        unsigned vertex;
        unsigned source;  // the input vertex it was made from (for the further uv sets)
    };
    // Further uv sets tell vertices apart too.
    const auto sameExtraUvs = [&](unsigned a, unsigned b) {
        for (const std::vector<Vec2>& set : extraUvs)
            if (set[a] != set[b]) return false;
        return true;
    };
    out.extraUvs.resize(extraUvs.size());
    std::vector<std::vector<Made>> vertexCache(positions.size());
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        for (int c = 0; c < 3; ++c) {
            const unsigned p = weld[triangles[f][c]];
            Vec3 sum(0.0);
            int k = 0;
            for (unsigned i = start[p]; i < start[p + 1]; ++i) {
                const auto [g, gc] = corners[i];
                if (glm::dot(faceNormal[g], faceNormal[f]) < cosCrease) continue;
                double w = 1.0;
                if (weighting == VertexNormals::AreaWeighted) w = faceArea[g];
                if (weighting == VertexNormals::AngleWeighted) w = cornerAngle(g, gc);
                sum += w * faceNormal[g];
                ++k;
            }
            // The lecture's N_v = (N_1 + ... + N_k) / k, then normalised.
            const Vec3 n = unitOr(k > 0 ? sum / static_cast<double>(k) : sum, faceNormal[f]);
            const Vec2 uv = withUvs ? uvs[triangles[f][c]] : Vec2(0.0);
            const Color color = withColors ? colors[triangles[f][c]] : Color(1.0);
            auto& cache = vertexCache[p];
            unsigned vertex = 0;
            bool found = false;
            for (const Made& made : cache) {
                if (made.normal == n && made.uv == uv && made.color == color &&
                    sameExtraUvs(made.source, triangles[f][c])) {
                    vertex = made.vertex;
                    found = true;
                    break;
                }
            }
            if (!found) {
                vertex = static_cast<unsigned>(out.positions.size());
                out.positions.push_back(positions[triangles[f][c]]);
                out.normals.push_back(n);
                if (withUvs) out.uvs.push_back(uv);
                if (withColors) out.colors.push_back(color);
                for (std::size_t set = 0; set < extraUvs.size(); ++set)
                    out.extraUvs[set].push_back(extraUvs[set][triangles[f][c]]);
                cache.push_back({n, uv, color, vertex, triangles[f][c]});
            }
            out.triangles[f][c] = vertex;
        }
    }
    return out;
}

bool isClosedSurface(const std::vector<Vec3>& positions, const std::vector<glm::uvec3>& triangles) {
    if (triangles.empty()) return false;
    const std::vector<unsigned> weld = weldPositions(positions);
    // Directed edge -> count; a closed, consistently wound surface has each directed
    // edge once and its reverse once.
    std::unordered_map<std::uint64_t, int> directed;
    directed.reserve(3 * triangles.size());
    auto key = [](unsigned a, unsigned b) { return (static_cast<std::uint64_t>(a) << 32) | b; };
    for (const glm::uvec3& t : triangles) {
        for (int c = 0; c < 3; ++c) {
            const unsigned a = weld[t[c]], b = weld[t[(c + 1) % 3]];
            if (a == b) continue;  // degenerate edge (e.g. at a pole)
            if (++directed[key(a, b)] > 1) return false;
        }
    }
    for (const auto& [edge, count] : directed) {
        const unsigned a = static_cast<unsigned>(edge >> 32),
                       b = static_cast<unsigned>(edge & 0xffffffffu);
        if (!directed.count(key(b, a))) return false;
    }
    return true;
}

std::vector<RasterMesh> tessellateScene(const Scene& scene, const TessellationOptions& options) {
    std::vector<RasterMesh> meshes;
    meshes.reserve(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& object = scene.objects[i];
        Mesh mesh;
        bool closed = false;
        switch (object.shape) {
            case ShapeType::Sphere:
                mesh = tessellateSphere(object.sphere, options.sphereRings, options.sphereSegments);
                closed = true;
                break;
            case ShapeType::Box:
                mesh = tessellateBox(object.box);
                closed = true;
                break;
            case ShapeType::Quad:
                mesh = tessellateQuad(object.quad);
                break;
            case ShapeType::Mesh:
                mesh = object.mesh;
                closed = isClosedSurface(mesh.positions, mesh.triangles);
                break;
        }
        RasterMesh raster;
        if (options.normals == VertexNormals::FromMesh && !mesh.normals.empty()) {
            raster.positions = std::move(mesh.positions);
            raster.normals = std::move(mesh.normals);
            raster.uvs = std::move(mesh.uvs);
            raster.extraUvs = std::move(mesh.extraUvs);
            raster.tangents = std::move(mesh.tangents);
            raster.colors = std::move(mesh.colors);
            raster.triangles = std::move(mesh.triangles);
            raster.faceNormals.reserve(raster.triangles.size());
            for (const glm::uvec3& t : raster.triangles)
                raster.faceNormals.push_back(unitOr(faceCross(raster.positions, t), Vec3(0.0)));
        } else {
            const VertexNormals weighting = options.normals == VertexNormals::FromMesh
                                                ? VertexNormals::Average
                                                : options.normals;
            raster = averageVertexNormals(mesh.positions, mesh.triangles, weighting,
                                          options.creaseAngle, mesh.uvs, mesh.colors,
                                          mesh.extraUvs);
            // New vertices, new normals: their tangents are made again from the uvs.
            if (!mesh.tangents.empty() && !raster.uvs.empty())
                raster.tangents = generateTangents(raster.positions, raster.normals, raster.uvs,
                                                   raster.triangles);
        }
        raster.object = static_cast<int>(i);
        raster.material = object.material;
        raster.closed = closed;
        meshes.push_back(std::move(raster));
    }
    return meshes;
}

}  // namespace snell
