// What a glTF file may make snell read (src/scene/gltf_resources.h): files in its own
// folder only (absolute URIs, "..", percent-encoded "..", symbolic links out are refused
// unless allowExternalUris), valid base64 data URIs, sizes held to kMaxGltfBytes, a GLB
// container whose chunks fit. Files are hand-built in temporary folders.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gltf_test_files.h"
#include "snell/core/error.h"
#include "snell/scene/gltf_loader.h"
#include "test_support.h"

namespace snell {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

#define EXPECT_CONTAINS(text, part) \
    EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text)

void writeFile(const fs::path& path, const std::string& bytes) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << bytes;
}

// The triangle with its buffer read from `uri` instead of a data URI.
json triangleWithBufferUri(const std::string& uri) {
    json doc = test::triangle();
    doc["buffers"][0]["uri"] = uri;
    return doc;
}

// A folder holding model/model.gltf (whose buffer URI is `uri`) and, beside model/,
// outside.bin holding the triangle's real buffer: a URI that reaches it escapes.
struct Layout {
    fs::path root = test::makeTempDir();
    fs::path gltf = root / "model" / "model.gltf";
    explicit Layout(const std::string& uri) {
        writeFile(root / "outside.bin", test::triangleBytes());
        writeFile(gltf, triangleWithBufferUri(uri).dump());
    }
};

std::string importError(const std::string& path, GltfImportOptions options = {}) {
    try {
        importGltfScene(path, options);
    } catch (const UserError& e) {
        return e.what();
    }
    return "";
}

TEST(GltfResources, ABufferFileInTheFolderOrBelowLoads) {
    const fs::path root = test::makeTempDir();
    writeFile(root / "bin" / "tri angle.bin", test::triangleBytes());
    writeFile(root / "model.gltf", triangleWithBufferUri("bin/tri%20angle.bin").dump());
    const Scene scene = importGltfScene((root / "model.gltf").string()).scene;
    ASSERT_EQ(scene.objects.size(), 1u);
    EXPECT_EQ(scene.objects[0].mesh.triangles.size(), 1u);
}

TEST(GltfResources, AbsoluteUrisAreRefusedUnlessAllowed) {
    const Layout layout("outside.bin");  // rewritten with the absolute path below
    const std::string absolute = (layout.root / "outside.bin").string();
    writeFile(layout.gltf, triangleWithBufferUri(absolute).dump());
    const std::string e = importError(layout.gltf.string());
    EXPECT_CONTAINS(e, "model.gltf: buffers[0].uri: absolute URI \"" + absolute + "\" refused");
    EXPECT_CONTAINS(e, "may only read files in its own folder");
    EXPECT_CONTAINS(e, "--allow-external-uris allows it");
    EXPECT_EQ(e.find("bytes"), std::string::npos) << "no size of a refused file is revealed";
    // With the option the file is read.
    EXPECT_EQ(importGltfScene(layout.gltf.string(), {true}).scene.objects.size(), 1u);
    // /etc/passwd and file:// URIs are absolute too.
    writeFile(layout.gltf, triangleWithBufferUri("/etc/passwd").dump());
    EXPECT_CONTAINS(importError(layout.gltf.string()), "absolute URI \"/etc/passwd\" refused");
    writeFile(layout.gltf, triangleWithBufferUri("file:///etc/passwd").dump());
    EXPECT_CONTAINS(importError(layout.gltf.string()), "absolute URI \"file:///etc/passwd\"");
}

TEST(GltfResources, DotDotEscapesAreRefusedUnlessAllowed) {
    for (const std::string uri :
         {"../outside.bin", "%2e%2e/outside.bin", "sub/../../outside.bin", "..%2Foutside.bin"}) {
        SCOPED_TRACE(uri);
        const Layout layout(uri);
        EXPECT_CONTAINS(importError(layout.gltf.string()),
                        "buffers[0].uri: URI \"" + uri + "\" leads outside the folder");
        if (uri.find("sub/") == std::string::npos) {  // sub/ does not exist
            EXPECT_EQ(importGltfScene(layout.gltf.string(), {true}).scene.objects.size(), 1u);
        }
    }
}

TEST(GltfResources, SymbolicLinksOutOfTheFolderAreRefused) {
    const Layout layout("link.bin");
    fs::create_symlink(layout.root / "outside.bin", layout.gltf.parent_path() / "link.bin");
    const std::string e = importError(layout.gltf.string());
    EXPECT_CONTAINS(e, "buffers[0].uri: URI \"link.bin\" resolves through a symbolic link to ");
    EXPECT_CONTAINS(e, "outside.bin, outside the folder");
    // A link that stays inside the folder is fine.
    const Layout inside("inner/link.bin");
    writeFile(inside.gltf.parent_path() / "real.bin", test::triangleBytes());
    fs::create_directories(inside.gltf.parent_path() / "inner");
    fs::create_symlink("../real.bin", inside.gltf.parent_path() / "inner" / "link.bin");
    EXPECT_EQ(importGltfScene(inside.gltf.string()).scene.objects.size(), 1u);
}

TEST(GltfResources, ImageUrisFollowTheSameRule) {
    json doc = test::triangle();
    doc["images"] = {{{"uri", "../../secret.png"}}};
    const fs::path path = fs::path(test::makeTempDir()) / "model.gltf";
    writeFile(path, doc.dump());
    EXPECT_CONTAINS(importError(path.string()),
                    "images[0].uri: URI \"../../secret.png\" leads outside the folder");
}

TEST(GltfResources, OnlyRegularFilesAreRead) {
    const fs::path root = test::makeTempDir();
    fs::create_directories(root / "folder.bin");
    writeFile(root / "model.gltf", triangleWithBufferUri("folder.bin").dump());
    EXPECT_CONTAINS(importError((root / "model.gltf").string()),
                    "buffers[0].uri: " + (root / "folder.bin").string() + " is not a regular file");
    // A FIFO would block a reader forever.
    ASSERT_EQ(mkfifo((root / "pipe.bin").c_str(), 0600), 0);
    writeFile(root / "model.gltf", triangleWithBufferUri("pipe.bin").dump());
    EXPECT_CONTAINS(importError((root / "model.gltf").string()), "is not a regular file");
    // Nor is the glTF file itself opened when it is not a regular file.
    ASSERT_EQ(mkfifo((root / "pipe.gltf").c_str(), 0600), 0);
    EXPECT_CONTAINS(importError((root / "pipe.gltf").string()),
                    "pipe.gltf: cannot open the glTF file: not a file");
}

TEST(GltfResources, BadBase64DataUrisAreErrors) {
    const fs::path path = fs::path(test::makeTempDir()) / "model.gltf";
    for (const auto& [payload, at] :
         std::vector<std::pair<std::string, std::string>>{{"AAAA!AAA", "character 4 of 8"},
                                                          {"AA AA", "character 2 of 5"},
                                                          {"AAAAA", "character 5 of 5"},
                                                          {"AA=A", "character 2 of 4"}}) {
        SCOPED_TRACE(payload);
        json doc = test::triangle();
        doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + payload;
        writeFile(path, doc.dump());
        EXPECT_CONTAINS(importError(path.string()),
                        "buffers[0].uri: data URI: invalid base64 at " + at);
    }
    json doc = test::triangle();
    doc["images"] = {{{"uri", "data:image/png;base64,iVBOR#w0KGgo="}}};
    writeFile(path, doc.dump());
    EXPECT_CONTAINS(importError(path.string()), "images[0].uri: data URI: invalid base64 at");
    doc = test::triangle();
    doc["buffers"][0]["uri"] = "data:application/octet-stream,%00%01";
    writeFile(path, doc.dump());
    EXPECT_CONTAINS(importError(path.string()), "only base64 data URIs are supported");
}

TEST(GltfResources, HugeDeclaredSizesAreRefusedBeforeAllocating) {
    const fs::path path = fs::path(test::makeTempDir()) / "model.gltf";
    json doc = test::triangle();
    doc["buffers"][0]["byteLength"] = std::uint64_t{0x180000000000};
    writeFile(path, doc.dump());
    EXPECT_CONTAINS(importError(path.string()),
                    "buffers[0].byteLength: 26388279066624 bytes would bring the buffers to more "
                    "than snell's limit of 4 GiB");
    // Two buffers of 3 GiB each: the total counts.
    doc = test::triangle();
    doc["buffers"][0]["byteLength"] = std::uint64_t{3} << 30;
    doc["buffers"].push_back({{"byteLength", std::uint64_t{3} << 30}, {"uri", "b.bin"}});
    writeFile(path, doc.dump());
    EXPECT_CONTAINS(importError(path.string()), "buffers[1].byteLength: 3221225472 bytes");
    // Written as a float, the same.
    doc = test::triangle();
    doc["buffers"][0]["byteLength"] = 1e15;
    writeFile(path, doc.dump());
    EXPECT_CONTAINS(importError(path.string()), "buffers[0].byteLength: 1000000000000000 bytes");
}

TEST(GltfResources, AFileAboveTheLimitIsRefusedBeforeReading) {
    const fs::path root = test::makeTempDir();
    writeFile(root / "model.gltf", triangleWithBufferUri("big.bin").dump());
    writeFile(root / "big.bin", "");
    std::error_code error;
    fs::resize_file(root / "big.bin", (std::uint64_t{5} << 30), error);  // sparse: no disk used
    if (error) GTEST_SKIP() << "cannot make a 5 GiB sparse file here: " << error.message();
    EXPECT_CONTAINS(importError((root / "model.gltf").string()),
                    "buffers[0].uri: " + (root / "big.bin").string() +
                        " (5368709120 bytes) would bring the data read to more than snell's "
                        "limit of 4 GiB");
    fs::remove(root / "big.bin");
}

TEST(GltfResources, GlbFromMemoryAndItsContainerChecks) {
    json doc = test::triangle();
    doc["buffers"][0].erase("uri");  // the BIN chunk
    const std::string good = test::glb(doc, test::triangleBytes());
    EXPECT_EQ(importGltfFromMemory(good, "mem.glb", true).scene.objects.size(), 1u);
    const auto error = [](const std::string& bytes) {
        try {
            importGltfFromMemory(bytes, "mem.glb", true);
        } catch (const UserError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    // The BIN chunk claims 8 bytes more than the file has: tinygltf 2.7 alone would copy
    // them from past the end of the data.
    std::string longBin = good;
    const std::size_t binHeader = 20 + (good.size() - 20 - 8 - 44);
    longBin[binHeader] = static_cast<char>(44 + 8);
    EXPECT_CONTAINS(error(longBin), "mem.glb: invalid GLB: the second chunk (52 bytes) runs past");
    EXPECT_CONTAINS(error(good.substr(0, good.size() - 4)), "the header says");
    EXPECT_CONTAINS(error("glTF"), "shorter than a GLB header");
    std::string v1 = good;
    v1[4] = 1;
    EXPECT_CONTAINS(error(v1), "version 1, snell reads version 2");
    // A .gltf from memory resolves URIs against the name's folder.
    EXPECT_CONTAINS(
        [&] {
            try {
                importGltfFromMemory(triangleWithBufferUri("../x.bin").dump(), "/tmp/m.gltf",
                                     false);
            } catch (const UserError& e) {
                return std::string(e.what());
            }
            return std::string();
        }(),
        "/tmp/m.gltf: buffers[0].uri: URI \"../x.bin\" leads outside the folder: a glTF file "
        "may only read files in its own folder (/tmp)");
}

TEST(GltfResources, CliRefusesExternalUrisUnlessAllowed) {
    const Layout layout("../outside.bin");
    test::CommandResult r = test::runSnell("info '" + layout.gltf.string() + "'");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_CONTAINS(r.output, "snell: error: ");
    EXPECT_CONTAINS(r.output, "leads outside the folder");
    r = test::runSnell("info --allow-external-uris '" + layout.gltf.string() + "'");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    const std::string out = (layout.root / "out.png").string();
    r = test::runSnell("render '" + layout.gltf.string() + "' --width 8 --height 8 -o '" + out +
                       "'");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_FALSE(fs::exists(out));
    r = test::runSnell("render --allow-external-uris '" + layout.gltf.string() +
                       "' --width 8 --height 8 -o '" + out + "'");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace snell
