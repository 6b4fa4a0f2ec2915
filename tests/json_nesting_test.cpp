// Deeply nested JSON (src/scene/json_locations.h, checkJsonNesting): 30 000 nested arrays
// in a scene once overflowed the stack in the recursive position scanner (and took 3 GB
// for its paths); in a glTF file, in tinygltf's recursive reading of extras. Both must be
// a UserError at file:line:column with the limit in the message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scene/json_locations.h"
#include "snell/core/error.h"
#include "snell/scene/gltf_loader.h"
#include "snell/scene/scene_loader.h"
#include "test_support.h"

namespace snell {
namespace {

std::string nestedArrays(int depth) {
    return std::string(static_cast<std::size_t>(depth), '[') +
           std::string(static_cast<std::size_t>(depth), ']');
}

UserError sceneError(const std::string& text) {
    try {
        parseScene(text, "deep.json");
    } catch (const UserError& e) {
        return e;
    }
    ADD_FAILURE() << "no error";
    return UserError("");
}

TEST(JsonNesting, ThirtyThousandNestedArraysAreASceneError) {
    // {"objects": [[[...: the root object is depth 1, the first '[' (column 13) depth 2,
    // so the 257th level is the '[' at column 13 + 255.
    const UserError e = sceneError("{\"objects\": " + nestedArrays(30000) + "}");
    EXPECT_EQ(e.where().file, "deep.json");
    EXPECT_EQ(e.where().line, 1);
    EXPECT_EQ(e.where().column, 268);
    EXPECT_EQ(std::string(e.what()),
              "deep.json:1:268: arrays and objects nested more than 256 deep (snell's limit)");
}

TEST(JsonNesting, NestedObjectsOnManyLinesGiveTheLine) {
    std::string text = "{\"camera\":\n";
    for (int i = 0; i < 1000; ++i) text += " {\"a\":\n";
    text += "1" + std::string(1001, '}');
    const UserError e = sceneError(text);
    EXPECT_EQ(e.where().line, 257);  // the 256th {"a": line holds level 257
    EXPECT_EQ(e.where().column, 2);
}

TEST(JsonNesting, TheLimitItselfAndBracketsInStringsAreFine) {
    // 256 levels: not a nesting error (the scene reader then finds the wrong type).
    const UserError e = sceneError("{\"objects\": " + nestedArrays(255) + "}");
    EXPECT_EQ(std::string(e.what()).find("nested"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("objects[0]: expected an object"), std::string::npos)
        << e.what();
    // Brackets and escaped quotes inside strings are text, not nesting.
    const std::string name = "\\\"" + std::string(1000, '[') + "\\\\";
    const Scene scene = parseScene("{\"materials\": {\"" + name +
                                       "\": {}}, \"objects\": [{\"type\": \"sphere\", "
                                       "\"material\": \"" +
                                       name + "\"}]}",
                                   "strings.json");
    const std::string expected = "\"" + std::string(1000, '[') + "\\";
    ASSERT_EQ(scene.objects.size(), 1u);
    EXPECT_EQ(scene.materials.at(static_cast<std::size_t>(scene.objects[0].material)).name,
              expected);
    EXPECT_NO_THROW(checkJsonNesting(nestedArrays(256), "x"));
    EXPECT_THROW(checkJsonNesting(nestedArrays(257), "x"), UserError);
    EXPECT_NO_THROW(checkJsonNesting(std::string(100000, ']') + "\"[[[", "x"));  // invalid: safe
}

TEST(JsonNesting, DeepGltfExtrasAreAnErrorNotACrash) {
    const std::string path = test::makeTempDir() + "/deep.gltf";
    std::ofstream(path) << "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": []}],\n"
                           "\"extras\": "
                        << nestedArrays(100000) << "}";
    try {
        importGltfScene(path);
        FAIL() << "no error";
    } catch (const UserError& e) {
        EXPECT_EQ(std::string(e.what()), path +
                                             ":2:266: arrays and objects nested more than 256 "
                                             "deep (snell's limit)");
    }
}

TEST(JsonNesting, CliReportsDeepScenesOnce) {
    const std::string path = test::makeTempDir() + "/deep.json";
    std::ofstream(path) << "{\"objects\": " << nestedArrays(30000) << "}";
    const test::CommandResult r = test::runSnell("info '" + path + "'");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_EQ(r.output, "snell: error: " + path +
                            ":1:268: arrays and objects nested more than 256 deep (snell's "
                            "limit)\n");
}

}  // namespace
}  // namespace snell
