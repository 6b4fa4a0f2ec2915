#include "snell/scene/memory_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>

#include "snell/core/error.h"
#include "snell/image/film.h"
#include "snell/textures/texture.h"

namespace snell {

namespace {

// Bytes per pixel, texel, vertex and triangle of the buffers named in each item.
constexpr std::uint64_t kImageBytes = 3 * sizeof(float);  // Image: linear RGB float
constexpr std::uint64_t kPngBytes = 3;                    // sRGB bytes handed to the encoder
// progressive.cpp: the Welford statistics, the next sample index and the pass's count.
constexpr std::uint64_t kFilmBytes =
    sizeof(PixelStats) + sizeof(std::uint64_t) + sizeof(std::uint32_t);
constexpr std::uint64_t kFilmFileBytes = 10 * sizeof(float);  // writeFilm's 10 channels
constexpr std::uint64_t kMeshVertexBytes = 2 * sizeof(Vec3) + sizeof(Vec2);  // position, normal, uv
constexpr std::uint64_t kTriangleIndexBytes = sizeof(glm::uvec3);
constexpr std::uint64_t kEmbreeVertexBytes = 3 * sizeof(float);  // RTC_FORMAT_FLOAT3
constexpr std::uint64_t kBvhBytesPerPrimitive = 128;             // estimate, see the header
// Raster: RasterMesh (position, normal, uv), Phong's 6 attribute doubles, the clip position,
// outcode and screen vertex of the vertex stage.
constexpr std::uint64_t kRasterVertexBytes = 64 + 48 + 32 + 4 + 40;
// Triangle, face normal, band bin entry and smooth flag.
constexpr std::uint64_t kRasterTriangleBytes = 12 + 24 + 4 + 1;
constexpr std::uint64_t kRasterDepthBytes = sizeof(double);  // z-buffer
constexpr std::uint64_t kShadowTexelBytes = sizeof(float);

struct GeometryCount {
    std::uint64_t vertices = 0, triangles = 0, spheres = 0;
    std::uint64_t extraUvs = 0;  // uvs of the meshes' further sets (Mesh::extraUvs)
};

// Vertices and triangles of the scene's own meshes (already in memory).
GeometryCount sceneGeometry(const Scene& scene) {
    GeometryCount count;
    for (const Object& object : scene.objects) {
        switch (object.shape) {
            case ShapeType::Mesh:
                count.vertices += object.mesh.positions.size();
                count.triangles += object.mesh.triangles.size();
                for (const std::vector<Vec2>& set : object.mesh.extraUvs)
                    count.extraUvs += set.size();
                break;
            case ShapeType::Box:
                count.vertices += 8, count.triangles += 12;
                break;
            case ShapeType::Quad:
                count.vertices += 4, count.triangles += 2;
                break;
            case ShapeType::Sphere:
                ++count.spheres;
                break;
        }
    }
    return count;
}

std::string perUnit(const std::string& name, std::uint64_t count, const std::string& unit,
                    std::uint64_t bytesEach, const std::string& detail) {
    return name + ": " + std::to_string(count) + " " + unit + " x " + std::to_string(bytesEach) +
           " B (" + detail + ")";
}

}  // namespace

std::uint64_t MemoryEstimate::total() const {
    std::uint64_t sum = 0;
    for (const MemoryItem& item : items) sum += item.bytes;
    return sum;
}

std::uint64_t MemoryEstimate::toAllocate() const {
    std::uint64_t sum = 0;
    for (const MemoryItem& item : items)
        if (!item.held) sum += item.bytes;
    return sum;
}

MemoryEstimate estimateMemory(const Scene& scene, const RenderShape& shape) {
    MemoryEstimate estimate;
    auto add = [&](std::string what, std::uint64_t bytes, bool held = false) {
        if (bytes > 0) estimate.items.push_back({std::move(what), bytes, held});
    };
    const std::uint64_t pixels = shape.pixels > 0
                                     ? shape.pixels
                                     : static_cast<std::uint64_t>(scene.camera.width) *
                                           static_cast<std::uint64_t>(scene.camera.height);

    // Film and output.
    switch (shape.renderer) {
        case Renderer::Whitted:
            add(perUnit("image", pixels, "pixels", kImageBytes, "RGB float"), pixels * kImageBytes);
            if (!shape.exrOutput)
                add(perUnit("png encoding", pixels, "pixels", kPngBytes, "sRGB bytes"),
                    pixels * kPngBytes);
            break;
        case Renderer::MonteCarlo: {
            add(perUnit("film", pixels, "pixels", kFilmBytes,
                        "Welford mean, M2 and count in double, sample indices"),
                pixels * kFilmBytes);
            add(perUnit("image", pixels, "pixels", kImageBytes, "the film's mean, RGB float"),
                pixels * kImageBytes);
            if (shape.exrOutput)
                add(perUnit("statistics channels", pixels, "pixels", kFilmFileBytes,
                            "the .exr's mean, mean_lo, M2 and n channels"),
                    pixels * kFilmFileBytes);
            else
                add(perUnit("png encoding", pixels, "pixels", kPngBytes, "sRGB bytes"),
                    pixels * kPngBytes);
            if (shape.reference)
                add(perUnit("reference image", pixels, "pixels", kImageBytes, "RGB float"),
                    pixels * kImageBytes);
            break;
        }
        case Renderer::Raster:
            add(perUnit("image and z-buffer", pixels, "pixels", kImageBytes + kRasterDepthBytes,
                        "RGB float, double depth"),
                pixels * (kImageBytes + kRasterDepthBytes + (shape.exrOutput ? 0 : kPngBytes)));
            break;
    }

    // Textures, decoded when the scene was loaded: every level and the area tables, once per
    // image however many textures share its texels (scene/scene_textures.h).
    std::uint64_t textureBytes = 0;
    int textureCount = 0;
    std::set<const TexelPyramid*> counted;
    for (const TextureSpec& spec : scene.textures) {
        if (!spec.texels) continue;
        ++textureCount;
        if (counted.insert(spec.texels->texels().get()).second)
            textureBytes += spec.texels->bytes();
    }
    add("textures: " + std::to_string(textureCount) + " decoded, " +
            std::to_string(counted.size()) +
            " distinct images (4 floats a texel, mip levels, footprint tables), loaded",
        textureBytes, true);

    // Geometry: the scene's meshes, then the renderer's own copy.
    const GeometryCount geometry = sceneGeometry(scene);
    add(perUnit("meshes", geometry.vertices, "vertices", kMeshVertexBytes,
                "position, normal, uv; loaded") +
            " + " + std::to_string(geometry.triangles) + " triangles x " +
            std::to_string(kTriangleIndexBytes) + " B" +
            (geometry.extraUvs > 0
                 ? " + " + std::to_string(geometry.extraUvs) + " uvs of further sets x " +
                       std::to_string(sizeof(Vec2)) + " B"
                 : std::string()),
        geometry.vertices * kMeshVertexBytes + geometry.triangles * kTriangleIndexBytes +
            geometry.extraUvs * sizeof(Vec2),
        true);
    if (shape.renderer == Renderer::Raster) {
        const std::uint64_t rings = static_cast<std::uint64_t>(shape.tessellation.sphereRings);
        const std::uint64_t segments =
            static_cast<std::uint64_t>(shape.tessellation.sphereSegments);
        const std::uint64_t vertices =
            geometry.vertices + geometry.spheres * (rings + 1) * (segments + 1);
        const std::uint64_t triangles =
            geometry.triangles + geometry.spheres * 2 * rings * segments;
        add(perUnit("raster meshes", vertices, "vertices", kRasterVertexBytes,
                    "tessellation and vertex stage") +
                " + " + std::to_string(triangles) + " triangles x " +
                std::to_string(kRasterTriangleBytes) + " B",
            vertices * kRasterVertexBytes + triangles * kRasterTriangleBytes);
        if (shape.shadows) {
            const std::uint64_t size = static_cast<std::uint64_t>(shape.shadowMapSize);
            std::uint64_t texels = 0;
            for (const Light& light : scene.lights) {
                if (light.type() == LightType::Point) texels += 6 * (size / 2) * (size / 2);
                if (light.type() == LightType::Spot || light.type() == LightType::Distant)
                    texels += size * size;
            }
            add(perUnit("shadow maps", texels, "texels", kShadowTexelBytes, "float depth"),
                texels * kShadowTexelBytes);
        }
    } else {
        const std::uint64_t primitives = geometry.triangles + geometry.spheres;
        add(perUnit("Embree geometry", geometry.vertices, "vertices", kEmbreeVertexBytes,
                    "float3") +
                " + " + std::to_string(geometry.triangles) + " triangles x 12 B",
            geometry.vertices * kEmbreeVertexBytes + geometry.triangles * 12 +
                geometry.spheres * 16);
        add(perUnit("BVH", primitives, "primitives", kBvhBytesPerPrimitive,
                    "estimate, build scratch included"),
            primitives * kBvhBytesPerPrimitive);
    }
    return estimate;
}

std::optional<std::uint64_t> availableMemory() {
    std::optional<std::uint64_t> available;
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    std::uint64_t kilobytes = 0;
    std::string unit;
    while (meminfo >> key >> kilobytes >> unit) {
        if (key == "MemAvailable:") {
            available = kilobytes * 1024;
            break;
        }
    }
    if (!available) {
        const long pages = sysconf(_SC_AVPHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
        if (pages > 0 && pageSize > 0)
            available = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize);
    }
    // A container's limit (cgroup v2) can be far below the machine's free memory.
    std::ifstream maxFile("/sys/fs/cgroup/memory.max"),
        currentFile("/sys/fs/cgroup/memory.current");
    std::string maxText;
    std::uint64_t current = 0;
    if (maxFile >> maxText && maxText != "max" && currentFile >> current) {
        std::uint64_t limit = 0;
        std::istringstream(maxText) >> limit;
        const std::uint64_t left = limit > current ? limit - current : 0;
        if (!available || left < *available) available = left;
    }
    return available;
}

std::string formatBytes(std::uint64_t bytes) {
    char text[32];
    if (bytes >= 1000000000ULL)
        std::snprintf(text, sizeof text, "%.2f GB", static_cast<double>(bytes) / 1e9);
    else if (bytes >= 1000000ULL)
        std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / 1e6);
    else
        std::snprintf(text, sizeof text, "%.1f kB", static_cast<double>(bytes) / 1e3);
    return text;
}

void checkMemory(const MemoryEstimate& estimate, std::uint64_t budget,
                 const std::string& budgetName, const std::string& overrideOption) {
    const std::uint64_t needed = estimate.toAllocate();
    if (needed <= budget) return;
    std::vector<MemoryItem> largest = estimate.items;
    std::sort(largest.begin(), largest.end(),
              [](const MemoryItem& a, const MemoryItem& b) { return a.bytes > b.bytes; });
    std::string parts;
    for (std::size_t i = 0; i < std::min<std::size_t>(3, largest.size()); ++i)
        parts += (i ? "; " : "") + largest[i].what + " = " + formatBytes(largest[i].bytes);
    throw UserError("the render needs an estimated " + formatBytes(needed) +
                    " of memory, more than the " + formatBytes(budget) + " " + budgetName +
                    " (largest: " + parts + "); make the image smaller, or give " + overrideOption +
                    " to render anyway");
}

void printMemoryEstimate(std::ostream& os, const MemoryEstimate& estimate) {
    for (const MemoryItem& item : estimate.items)
        os << "    " << formatBytes(item.bytes) << "  " << item.what << "\n";
    os << "    " << formatBytes(estimate.total()) << "  in all";
    if (estimate.toAllocate() != estimate.total())
        os << " (" << formatBytes(estimate.toAllocate()) << " still to allocate)";
    os << "\n";
}

}  // namespace snell
