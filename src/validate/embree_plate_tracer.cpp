#include "snell/validate/embree_plate_tracer.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "snell/accel/accel.h"
#include "snell/accel/refine.h"
#include "snell/materials/fresnel.h"

namespace snell {

namespace {

// Box face k lies on axis k / 2, on its negative side for even k (tessellateBox's order);
// triangles 2k and 2k + 1 make face k. The plate's faces are the boxes' axis-2 faces.
constexpr int kPlateAxis = 2;
int faceOf(int primitive) {
    return primitive / 2;
}
Vec3 faceNormal(const Box& box, int face) {
    return (face % 2 == 0 ? -1.0 : 1.0) * box.axes[face / 2];
}

Vec3 toFloat(const Vec3& v) {
    return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

bool samePlate(const Plate& a, const Plate& b) {
    return a.center == b.center && a.normal == b.normal && a.thickness == b.thickness &&
           a.ior == b.ior && a.outsideIor == b.outsideIor;
}

// One plate as a Scene with one glass box, its Accel, and the float triangles Embree holds.
struct PlateScene {
    Plate plate;
    double halfSide = 0.0;
    Scene scene;
    std::unique_ptr<Accel> accel;
    Mesh floatMesh;  // tessellateBox in the BVH frame, rounded to float (as Embree has it)

    PlateScene(const Plate& p, double side) : plate(p), halfSide(side) {
        const Frame frame = Frame::fromNormal(glm::normalize(p.normal));
        GlassMaterial plateGlass;
        plateGlass.ior = p.ior;
        Material glass = makeMaterial(plateGlass);
        glass.name = "plate";
        scene.source = "<validation plate>";
        scene.outsideIor = p.outsideIor;
        scene.materials.push_back(glass);
        Object box;
        box.name = "plate";
        box.shape = ShapeType::Box;
        box.material = 0;
        box.box.center = p.center;
        box.box.axes = Mat3(frame.s, frame.t, frame.n);
        box.box.halfExtents = Vec3(side, side, 0.5 * p.thickness);
        scene.objects.push_back(box);
        accel = std::make_unique<Accel>(scene);
        floatMesh = tessellateBox(box.box);
        for (Vec3& v : floatMesh.positions) v = toFloat(v - accel->frameOrigin());
    }
    const Object& object() const { return scene.objects[0]; }
    // Normal of a float triangle, outward (the float tracer's geometric normal).
    Vec3 floatNormal(int primitive) const {
        const glm::uvec3 tri = floatMesh.triangles[static_cast<std::size_t>(primitive)];
        const Vec3& v0 = floatMesh.positions[tri.x];
        return glm::normalize(
            glm::cross(floatMesh.positions[tri.y] - v0, floatMesh.positions[tri.z] - v0));
    }
};

TracedPlatePath failed(const std::string& why, bool entryTIR = false) {
    TracedPlatePath path;
    path.failure = why;
    path.entryTIR = entryTIR;
    return path;
}

// Checks that a hit is a plate face (not a side face) and not the face the ray left.
std::string checkFace(const std::optional<RayHit>& hit, int leftFace, const char* what) {
    if (!hit) return std::string("missed the plate at the ") + what;
    const int face = faceOf(hit->primitive);
    if (face / 2 != kPlateAxis) return std::string("left through a side face at the ") + what;
    if (face == leftFace)
        return std::string("hit the face it left (self-intersection) at the ") + what;
    return {};
}

// The plate face a ray crosses next, by the exact double planes: the face whose outward
// normal opposes d when entering, the one along d when leaving. Used when Embree's float32
// answer contradicts the exact geometry, as it can at 89.999 degrees, where the front face
// subtends too small an angle for a float triangle test (docs/validation.md).
std::optional<RayHit> exactPlateFace(const Box& localBox, const Vec3& from, const Vec3& d,
                                     bool entering) {
    const double along = glm::dot(localBox.axes[kPlateAxis], d);
    if (along == 0.0) return std::nullopt;
    const bool positiveFace = entering ? along < 0.0 : along > 0.0;
    const int face = 2 * kPlateAxis + (positiveFace ? 1 : 0);
    const double planeOffset = localBox.halfExtents[kPlateAxis];
    const double t =
        ((positiveFace ? planeOffset : -planeOffset) - glm::dot(localBox.axes[kPlateAxis], from)) /
        along;
    if (!(t > 0.0)) return std::nullopt;
    return RayHit{t, 0, 2 * face, Vec2(0.0)};
}

TracedPlatePath traceRefined(const PlateScene& ps, const Vec3& origin, const Vec3& d) {
    const Plate& plate = ps.plate;
    const Accel& accel = *ps.accel;
    const Object& object = ps.object();
    // The plate relative to its own centre, so distances keep their digits far from the origin.
    Object local = object;
    local.box.center = Vec3(0.0);
    const Vec3 originLocal = origin - plate.center;
    const double featureSize = 2.0 * ps.halfSide;

    auto first = accel.intersect(origin, d, std::numeric_limits<double>::infinity());
    const bool entryConsistent =
        checkFace(first, -1, "entry").empty() &&
        glm::dot(faceNormal(object.box, faceOf(first->primitive)), d) < 0.0;
    if (!entryConsistent) first = exactPlateFace(local.box, originLocal, d, true);
    if (auto why = checkFace(first, -1, "entry"); !why.empty()) return failed(why);
    const int entryFace = faceOf(first->primitive);
    const Vec3 nFront = faceNormal(object.box, entryFace);  // outward: on the incoming side
    const double t1 = refineDistance(local, first->primitive, originLocal, d, first->t);
    const Vec3 entryFromOrigin = t1 * d;
    const Vec3 entryLocal = originLocal + entryFromOrigin;
    const Vec3 entry = origin + entryFromOrigin;

    const double eta = plate.ior / plate.outsideIor;
    const auto inside = refract(-d, nFront, eta);
    if (!inside) return failed("total internal reflection at the entry face", true);

    const Vec3 o2 = accel.spawnOrigin(entry, nFront, *inside, featureSize);
    auto second = accel.intersect(o2, *inside, std::numeric_limits<double>::infinity());
    double tApprox = 0.0;
    if (checkFace(second, entryFace, "exit").empty()) {
        // From the exact entry point, not the offset origin Embree started from.
        tApprox = second->t + glm::dot(o2 - entry, *inside);
    } else {
        second = exactPlateFace(local.box, entryLocal, *inside, false);
        if (auto why = checkFace(second, entryFace, "exit"); !why.empty()) return failed(why);
        tApprox = second->t;
    }
    const double t2 = refineDistance(local, second->primitive, entryLocal, *inside, tApprox);
    const Vec3 exitFromEntry = t2 * *inside;
    const Vec3 nBack = faceNormal(object.box, faceOf(second->primitive));  // outward
    const auto out = refract(-*inside, -nBack, 1.0 / eta);
    if (!out) return failed("total internal reflection at the exit face (a rounding artefact)");

    TracedPlatePath path;
    path.ok = true;
    path.entry = entry;
    path.exit = plate.center + (entryLocal + exitFromEntry);
    path.exitDir = *out;
    path.entryFromOrigin = entryFromOrigin;
    path.exitFromEntry = exitFromEntry;
    return path;
}

TracedPlatePath traceFloat(const PlateScene& ps, const Vec3& origin, const Vec3& dir) {
    const Plate& plate = ps.plate;
    const Accel& accel = *ps.accel;
    const double featureSize = 2.0 * ps.halfSide;
    const Vec3 d = toFloat(dir);

    const auto first = accel.intersect(origin, d, std::numeric_limits<double>::infinity());
    if (auto why = checkFace(first, -1, "entry"); !why.empty()) return failed(why);
    const int entryFace = faceOf(first->primitive);
    const Vec3 nFront = ps.floatNormal(first->primitive);
    if (glm::dot(nFront, d) >= 0.0) return failed("entered through the back of a face");
    const Vec3 entryFromOrigin = first->t * d;
    const Vec3 entry = origin + entryFromOrigin;

    const double eta = static_cast<float>(plate.ior) / static_cast<float>(plate.outsideIor);
    const auto inside = refract(-glm::normalize(d), nFront, eta);
    if (!inside) return failed("total internal reflection at the entry face", true);
    const Vec3 d2 = toFloat(*inside);

    const Vec3 o2 = accel.spawnOrigin(entry, nFront, d2, featureSize);
    const auto second = accel.intersect(o2, d2, std::numeric_limits<double>::infinity());
    if (auto why = checkFace(second, entryFace, "exit"); !why.empty()) return failed(why);
    const Vec3 exitFromEntry = (o2 - entry) + second->t * d2;
    const Vec3 nBack = ps.floatNormal(second->primitive);
    const auto out = refract(-glm::normalize(d2), -nBack, 1.0 / eta);
    if (!out) return failed("total internal reflection at the exit face (float32 near grazing)");

    TracedPlatePath path;
    path.ok = true;
    path.entry = entry;
    path.exit = entry + exitFromEntry;
    path.exitDir = glm::normalize(toFloat(*out));
    path.entryFromOrigin = entryFromOrigin;
    path.exitFromEntry = exitFromEntry;
    return path;
}

}  // namespace

PlateTracer embreePlateTracer(const EmbreePlateOptions& options) {
    struct Cache {
        std::mutex mutex;
        std::unique_ptr<PlateScene> last;
    };
    auto cache = std::make_shared<Cache>();
    return [options, cache](const Plate& plate, const Vec3& origin,
                            const Vec3& dir) -> TracedPlatePath {
        if (const auto problems = validatePlate(plate); !problems.empty())
            return failed("invalid plate: " + problems[0]);
        const Vec3 d = glm::normalize(dir);
        // Size the plate from where the ray starts and the analytic path enters and leaves it,
        // rounded up to a power of two so that rays through one plate share one BVH.
        const PlatePath analytic = tracePlateAnalytic(plate, origin, d);
        if (!analytic.hit) return failed("the ray does not meet the plate");
        const Vec3 n = glm::normalize(plate.normal);
        auto lateral = [&](const Vec3& p) {
            const Vec3 r = p - plate.center;
            return glm::length(r - glm::dot(r, n) * n);
        };
        // The origin too: a grazing ray must run above the face, not in from the side.
        double reach = std::max({plate.thickness, lateral(origin), lateral(analytic.entry)});
        if (!analytic.entryTIR) reach = std::max(reach, lateral(analytic.exit));
        const double halfSide = options.lateralMargin * std::exp2(std::ceil(std::log2(reach)));

        std::lock_guard<std::mutex> lock(cache->mutex);
        if (!cache->last || !samePlate(cache->last->plate, plate) ||
            cache->last->halfSide != halfSide)
            cache->last = std::make_unique<PlateScene>(plate, halfSide);
        return options.mode == PlateTraceMode::Refined ? traceRefined(*cache->last, origin, d)
                                                       : traceFloat(*cache->last, origin, dir);
    };
}

}  // namespace snell
