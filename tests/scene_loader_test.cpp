// The snell JSON scene format: defaults, conversions and the error messages users see
// (docs/scene-format.md). Expected strings are the documented message formats.
#include "snell/scene/scene_loader.h"

#include <gtest/gtest.h>

#include "snell/core/error.h"

namespace snell {
namespace {

std::string errorOf(const std::string& text) {
    try {
        parseScene(text, "scene.json");
    } catch (const UserError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(SceneLoader, EmptySceneTakesDefaults) {
    const Scene scene = parseScene("{}", "scene.json");
    EXPECT_EQ(scene.camera.width, 640);
    EXPECT_EQ(scene.camera.height, 480);
    EXPECT_NEAR(scene.camera.verticalFov, radians(40.0), 1e-15);
    EXPECT_EQ(scene.model, ReflectionModel::Lecture);
    ASSERT_EQ(scene.materials.size(), 1u);
    EXPECT_EQ(scene.materials[0].name, "default");
    EXPECT_TRUE(scene.objects.empty());
}

TEST(SceneLoader, AnglesAreDegreesInFilesAndRadiansInCode) {
    const Scene scene = parseScene(
        R"({"camera": {"fov": 90}, "lights": [{"type": "spot", "cutoff": 45, "inner_cone": 30, "falloff": "gltf"}]})",
        "scene.json");
    EXPECT_NEAR(scene.camera.verticalFov, kPi / 2, 1e-15);
    EXPECT_NEAR(scene.lights[0].as<SpotLight>()->cutoff, kPi / 4, 1e-15);
    EXPECT_NEAR(scene.lights[0].as<SpotLight>()->innerCone, kPi / 6, 1e-15);
}

TEST(SceneLoader, TransformsApplyScaleThenRotationThenTranslation) {
    const Scene scene = parseScene(R"({"objects": [
        {"type": "sphere", "radius": 0.5, "transform": {"translate": [1, 2, 3], "scale": 2}},
        {"type": "box", "size": [2, 4, 6], "transform": {"rotate": [0, 90, 0], "scale": [1, 0.5, 1]}}]})",
                                   "scene.json");
    EXPECT_EQ(scene.objects[0].sphere.radius, 1.0);
    EXPECT_EQ(scene.objects[0].sphere.center, Vec3(1, 2, 3));
    const Box& box = scene.objects[1].box;
    EXPECT_EQ(box.halfExtents, Vec3(1, 1, 3));
    EXPECT_NEAR(box.axes[0].z, -1.0, 1e-15);  // +90 deg about y takes x to -z
}

// The bounds of an oriented box are the extremes of its 8 corners (here of its
// tessellation); a sphere's are its centre -+ radius.
TEST(SceneLoader, ObjectBoundsEncloseTheExactShapes) {
    const Scene scene = parseScene(R"({"objects": [
        {"type": "box", "size": [1, 2, 3], "transform": {"rotate": [10, 20, 30], "translate": [5, 6, 7]}},
        {"type": "sphere", "center": [1, 2, 3], "radius": 0.5}]})",
                                   "scene.json");
    Bounds corners;
    for (const Vec3& p : tessellateBox(scene.objects[0].box).positions) corners.grow(p);
    const Bounds box = objectBounds(scene.objects[0]);
    EXPECT_NEAR(glm::length(box.lo - corners.lo), 0.0, 1e-14);
    EXPECT_NEAR(glm::length(box.hi - corners.hi), 0.0, 1e-14);
    const Bounds sphere = objectBounds(scene.objects[1]);
    EXPECT_EQ(sphere.lo, Vec3(0.5, 1.5, 2.5));
    EXPECT_EQ(sphere.hi, Vec3(1.5, 2.5, 3.5));
    EXPECT_TRUE(box.touches(box, 0.0));
    EXPECT_FALSE(sphere.touches(box, 0.1));
}

TEST(SceneLoader, SyntaxErrorsGiveLineAndColumn) {
    EXPECT_EQ(errorOf("{\n  \"camera\": {\"fov\": 40,}\n}"),
              "scene.json:2:24: invalid JSON: syntax error while parsing object key - unexpected "
              "'}'; expected string literal");
}

// A number too large for a double is an error, not a crash (nlohmann's out_of_range).
TEST(SceneLoader, OverflowingNumbersAreErrors) {
    EXPECT_EQ(errorOf(R"({"camera": {"fov": 1e999}})"),
              "scene.json: invalid JSON: number overflow parsing '1e999'");
}

TEST(SceneLoader, OutOfRangeValuesNameThePathAndPosition) {
    EXPECT_EQ(errorOf("{\"lights\": [{\"type\": \"point\"}, {\"type\": \"ambient\"},\n {\"type\": "
                      "\"spot\", \"cutoff\": -5}]}"),
              "scene.json:2:29: lights[2].cutoff: expected a number of degrees in (0, 90], got -5");
}

TEST(SceneLoader, UnknownKeysAreErrorsListingTheKnownOnes) {
    const std::string message = errorOf(R"({"camera": {"fvo": 40}})");
    EXPECT_NE(message.find("scene.json:1:13: camera.fvo: unknown key \"fvo\" (known: "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("fov"), std::string::npos);
}

TEST(SceneLoader, WrongTypesAreErrors) {
    EXPECT_EQ(errorOf(R"({"camera": {"width": "wide"}})"),
              "scene.json:1:22: camera.width: expected an image width in pixels, got \"wide\"");
    EXPECT_EQ(errorOf(R"({"objects": [{"type": "sphere", "center": [0, "a", 0]}]})"),
              "scene.json:1:47: objects[0].center[1]: expected a finite number, got \"a\"");
}

TEST(SceneLoader, UnknownMaterialNamesTheKnownOnes) {
    EXPECT_EQ(errorOf(R"({"materials": {"glass": {"type": "glass"}, "floor": {}},
                         "objects": [{"type": "sphere", "material": "glas"}]})"),
              "scene.json:2:69: objects[0].material: unknown material \"glas\" (known: default, "
              "floor, glass)");
}

TEST(SceneLoader, TextureWrapIsOneModeOrOnePerAxis) {
    const auto wrapOf = [](const std::string& wrap) {
        const Scene scene = parseScene(
            R"({"materials": {"m": {"kd": {"texture": "fbm", "bake": [4, 4], "wrap": )" + wrap +
                R"(}}}, "objects": [{"type": "sphere", "material": "m"}]})",
            "scene.json");
        return scene.textures.at(0).wrap;
    };
    EXPECT_EQ(wrapOf(R"("mirror")"), TextureWrapUv(TextureWrap::Mirror, TextureWrap::Mirror));
    EXPECT_EQ(wrapOf(R"(["repeat", "clamp"])"),
              TextureWrapUv(TextureWrap::Repeat, TextureWrap::Clamp));  // [u, v]
    // Bad values name the file, line and column of the value.
    const std::string head =
        R"({"materials": {"m": {"kd": {"texture": "fbm", "bake": [4, 4], "wrap": )";
    EXPECT_EQ(errorOf(head + R"(["repeat", "tile"]}}}})"),
              "scene.json:1:82: materials.m.kd.wrap[1]: unknown wrap mode \"tile\" (known: clamp, "
              "mirror, repeat)");
    EXPECT_EQ(errorOf(head + R"(["repeat"]}}}})"),
              "scene.json:1:71: materials.m.kd.wrap: expected one wrap mode or two [u, v], got "
              "[\"repeat\"]");
    EXPECT_EQ(errorOf(head + R"("tile"}}}})"),
              "scene.json:1:71: materials.m.kd.wrap: unknown value \"tile\" (known: clamp, mirror, "
              "repeat)");
}

TEST(SceneLoader, MissingFileIsAUserError) {
    try {
        loadScene("/nonexistent/scene.json");
        FAIL();
    } catch (const UserError& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/scene.json: cannot open the scene file");
    }
}

TEST(SceneLoader, InlineMeshesAndGeneratedSpheres) {
    const Scene scene = parseScene(R"({"objects": [
        {"type": "mesh", "positions": [[0,0,0],[1,0,0],[0,1,0],[1,1,0]], "indices": [0,1,2, 2,1,3]},
        {"type": "mesh", "generate": {"shape": "sphere", "rings": 10, "segments": 20}}]})",
                                   "scene.json");
    EXPECT_EQ(scene.objects[0].mesh.triangles.size(), 2u);
    // A UV sphere: 2 triangles per quad except one per quad in the polar rings.
    EXPECT_EQ(scene.objects[1].mesh.triangles.size(), 2u * 10 * 20 - 2 * 20);
    EXPECT_EQ(
        errorOf(
            R"({"objects": [{"type": "mesh", "positions": [[0,0,0],[1,0,0],[0,1,0]], "indices": [0,1,7]}]})"),
        "scene.json:1:87: objects[0].indices[2]: expected a vertex index in [0, 2], got 7");
}

TEST(SceneLoader, DefaultSceneHasTheFourLightTypesAndAMirror) {
    const Scene scene = defaultScene();
    int types[4] = {0, 0, 0, 0};
    for (const Light& l : scene.lights) ++types[static_cast<int>(l.type())];
    for (int t = 0; t < 4; ++t) EXPECT_GE(types[t], 1) << t;
    bool mirror = false;
    for (const Material& m : scene.materials) mirror |= maxComponent(m.mirror()) > 0.5;
    EXPECT_TRUE(mirror);
}

}  // namespace
}  // namespace snell
