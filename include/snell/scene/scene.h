#pragma once
// The scene as plain data in world space, after parsing, validation and defaults.
//
// One Scene feeds both renderers (ray tracer and rasterizer), so their images are
// comparable pixel for pixel. Materials and lights, with their defaults, live in
// materials/material.h and lights/light.h. Units: metres; angles are stored in radians (scene
// files use degrees); colours are linear Rec.709 RGB. docs/scene-format.md lists
// every key of the file format with its default and unit.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "snell/core/math.h"
#include "snell/lights/light.h"
#include "snell/materials/material.h"
#include "snell/sampling/sampler_type.h"
#include "snell/textures/texture_spec.h"

namespace snell {

// How camera rays leave the camera (camera/camera.h).
enum class Projection {
    Perspective,   // a pinhole: every ray starts at `position`, spread over `verticalFov`
    Orthographic,  // parallel rays along the view, from a window `orthoHeight` metres high
};

// Camera: looking from `position` toward `target`. The image's horizontal extent follows
// its aspect ratio (width / height), for both projections.
struct Camera {
    std::string name;  // for --camera NAME and --list-cameras (may be empty)
    Projection projection = Projection::Perspective;
    Vec3 position{0.0, 1.0, 6.0};        // eye point (orthographic: the window's centre), metres
    Vec3 target{0.0, 1.0, 0.0};          // point looked at, metres
    Vec3 up{0.0, 1.0, 0.0};              // approximate up direction (orthogonalised)
    double verticalFov = radians(40.0);  // perspective: full vertical field of view, radians
    double orthoHeight = 2.0;            // orthographic: full height of the view window, metres
    int width = 640;                     // image width, pixels
    int height = 480;                    // image height, pixels
    int samplesPerPixel = 1;             // stratified jittered samples per pixel (1 = pixel centre)
    SamplerType sampler = SamplerType::Sobol;  // Monte Carlo: where a path's numbers come from
};

const char* toString(Projection);
// "perspective, fov 40 deg" or "orthographic, view 2.667 x 2 m" (width follows the image's aspect).
std::string describeProjection(const Camera&);

enum class ShapeType { Sphere, Box, Quad, Mesh };

// A triangle mesh in world space (the object's transform already applied).
struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;  // per vertex, optional (empty: flat faces)
    std::vector<Vec2> uvs;      // per vertex, optional
    // uv sets 1, 2, ... (TextureSpec::uvSet), each one per vertex (also when `uvs` is
    // empty): only the sets the material's textures read (at most kMaxUvSets - 1), usually none
    std::vector<std::vector<Vec2>> extraUvs;
    // Per vertex, optional, as glTF's TANGENT: xyz the unit tangent along increasing u, w = +-1
    // the handedness, bitangent = w cross(normal, tangent) along increasing v. Normal maps
    // read them (shading/relief.h); scene/mesh_tangents.h makes them from the uvs.
    std::vector<Vec4> tangents;
    // per vertex, optional: linear RGB multiplying the material's base colour (kd and ka of
    // the local terms, baseColor of pbr), interpolated over each triangle like uvs
    std::vector<Color> colors;
    // per vertex, optional: the alpha of glTF's COLOR_0 in [0, 1], read only by a material with
    // opacityFromVertexAlpha (materials/material.h); empty when every vertex is opaque
    std::vector<double> alphas;
    std::vector<glm::uvec3> triangles;
};

// Exact double-precision definitions kept beside the Embree geometry (DESIGN.md, Numerics).
struct Sphere {
    Vec3 center{0.0};
    double radius = 1.0;
};

// An oriented box: centre, three orthonormal axes and half extents along them. A thin
// box is the lecture's thick glass plate.
struct Box {
    Vec3 center{0.0};
    Mat3 axes{1.0};  // columns: the box's local x, y, z axes in world space (unit)
    Vec3 halfExtents{0.5};
};

// A parallelogram: corner + two edge vectors; normal = normalize(cross(edgeU, edgeV)).
struct Quad {
    Vec3 corner{-0.5, 0.0, 0.5};
    Vec3 edgeU{1.0, 0.0, 0.0};
    Vec3 edgeV{0.0, 0.0, -1.0};
};

struct Object {
    std::string name;
    ShapeType shape = ShapeType::Sphere;
    int material = 0;  // index into Scene::materials
    // Decals: where this object's surface coincides with another's (within the coincidence
    // tolerance of docs/numerics.md, "Coincident surfaces"), the higher priority is seen.
    int priority = 0;
    Sphere sphere;
    Box box;
    Quad quad;
    Mesh mesh;  // only for ShapeType::Mesh
};

// An emissive object sampled as a light (lights/area_light.h): the scene's "area" lights, and
// the objects of a material with "light": true. Which emitters each renderer samples is
// decided in lights/area_light.h (areaLightsFor).
struct AreaLight {
    std::string name;
    int object = -1;   // index into Scene::objects: its shape and (emissive) material
    int samples = 16;  // Whitted: stratified shadow rays per shaded point, >= 1
};

// Recursion limits of the Whitted tracer.
struct TraceLimits {
    int maxDepth = 8;               // bounces of mirror reflection / refraction
    double minContribution = 1e-4;  // stop a branch whose throughput falls below this
};

// An equirectangular (lat-long) map of the radiance arriving from every direction: in map
// space, direction d has u = 0.5 + atan2(d.x, -d.z) / (2 pi) and v = 1 - acos(d.y) / pi (the
// image centre is -z, the top row +y); shading/environment.h.
struct EnvironmentMap {
    int texture = -1;        // index into Scene::textures
    double intensity = 1.0;  // scale of the map's values, radiance W/(sr m^2) per unit
    Mat3 worldFromMap{1.0};  // rotation (the scene's "rotate", degrees X then Y then Z)
};

struct Scene {
    std::string source;  // file name, or "<default>"
    Camera camera;       // the camera rendered
    // Every camera the file defines, in file order (glTF: the node walk), for --camera and
    // --list-cameras; `camera` is a copy of one of them (a file without cameras lists the
    // default one it got).
    std::vector<Camera> cameras;
    ReflectionModel model = ReflectionModel::Lecture;
    Color background{0.0};  // radiance of rays that escape, RGB (unless an environment)
    std::optional<EnvironmentMap> environment;  // replaces the background
    double outsideIor = 1.0;                    // index of the medium around every object
    TraceLimits limits;
    std::vector<Material> materials;
    std::vector<Object> objects;
    std::vector<Light> lights;
    std::vector<AreaLight> areaLights;  // at most one per object
    std::vector<TextureSpec> textures;  // referenced by materials (ColorSlot) and the environment
};

// An axis-aligned box in world space, metres.
struct Bounds {
    Vec3 lo{std::numeric_limits<double>::infinity()};
    Vec3 hi{-std::numeric_limits<double>::infinity()};

    void grow(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void grow(const Bounds& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    bool empty() const { return !(lo.x <= hi.x); }
    // Whether the two boxes overlap or lie within `margin` of each other.
    bool touches(const Bounds& b, double margin) const {
        return lo.x <= b.hi.x + margin && b.lo.x <= hi.x + margin && lo.y <= b.hi.y + margin &&
               b.lo.y <= hi.y + margin && lo.z <= b.hi.z + margin && b.lo.z <= hi.z + margin;
    }
};

// Whether two boxes lie within rounding of each other, with a margin far above any rounding:
// 1e-4 of the pair's size plus its distance from `frameOrigin` (the BVH's float frame). Which
// objects can have coincident faces (touching dielectrics, decals on walls).
bool mayCoincide(const Bounds& a, const Bounds& b, const Vec3& frameOrigin);

Bounds objectBounds(const Object& object);
// The bounds of every object (empty without objects).
Bounds sceneBounds(const Scene& scene);

// Adds `part`'s materials, textures and objects (and its lights, when `withLights`) to `scene`,
// with the part's material and texture indices moved past the scene's own; object names get
// "prefix/" when `prefix` is not empty. The part's camera, environment and settings are not
// taken. Every index a Scene holds into its own arrays is renumbered here, in one place.
void appendModel(Scene& scene, Scene part, const std::string& prefix, bool withLights);

// Makes Scene::cameras[i] the rendered camera, for `which` = the index i or a camera's name
// (snell render --camera N|NAME); a UserError lists the cameras when none matches.
void selectCamera(Scene& scene, const std::string& which);
// The vertex colour of a mesh at barycentrics (b1, b2) of a triangle; 1 without colours.
inline Color meshVertexColor(const Mesh& mesh, int triangle, const Vec2& barycentric) {
    if (mesh.colors.empty()) return Color(1.0);
    const glm::uvec3 tri = mesh.triangles[static_cast<std::size_t>(triangle)];
    return (1.0 - barycentric.x - barycentric.y) * mesh.colors[tri.x] +
           barycentric.x * mesh.colors[tri.y] + barycentric.y * mesh.colors[tri.z];
}

// The vertex alpha of a mesh at barycentrics (b1, b2) of a triangle; 1 without alphas.
inline double meshVertexAlpha(const Mesh& mesh, int triangle, const Vec2& barycentric) {
    if (mesh.alphas.empty()) return 1.0;
    const glm::uvec3 tri = mesh.triangles[static_cast<std::size_t>(triangle)];
    return (1.0 - barycentric.x - barycentric.y) * mesh.alphas[tri.x] +
           barycentric.x * mesh.alphas[tri.y] + barycentric.y * mesh.alphas[tri.z];
}

const char* toString(ShapeType);

// Tessellation shared by mesh generators and the rasterizer: a UV sphere of
// `rings` x `segments` quads (2 triangles each, fans at the poles), smooth normals.
Mesh tessellateSphere(const Sphere& sphere, int rings, int segments);
// The 12 triangles of a box, 4 separate vertices per face with the face normal, so
// faces stay flat; triangle 2k and 2k+1 are face k (order: -x, +x, -y, +y, -z, +z).
Mesh tessellateBox(const Box& box);
// The 2 triangles of a quad.
Mesh tessellateQuad(const Quad& quad);

}  // namespace snell
