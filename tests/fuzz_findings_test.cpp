// Every finding of the fuzz targets (tests/fuzz, docs/fuzzing.md) as a regression test of
// the normal suite: a readable reconstruction of each, and the saved inputs themselves
// (tests/fuzz/regressions/<target>/), each of which must now be a UserError.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "snell/core/error.h"
#include "snell/image/film.h"
#include "snell/image/image.h"
#include "snell/scene/gltf_loader.h"
#include "snell/scene/scene_loader.h"
#include "test_support.h"

namespace snell {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(SNELL_SOURCE_DIR) / "tests" / "fuzz" / "regressions";

std::string slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// A 2 x 1 film EXR whose sample-count channel holds `n` (the other channels valid).
std::string filmWithSampleCount(float n) {
    const std::vector<std::string> channels = {
        "R",         "G",         "B",         "film.mean_lo.R", "film.mean_lo.G", "film.mean_lo.B",
        "film.M2.R", "film.M2.G", "film.M2.B", "film.n"};
    std::vector<float> data(2 * channels.size(), 0.0f);
    data[9] = 4.0f;
    data[19] = n;
    const std::string path = test::makeTempDir() + "/part.exr";
    writeExrChannels(path, 2, 1, channels, data);
    return path;
}

// fuzz_film, crash-d71b8843: a sample count of 1.4e25 (a whole number as a float) was
// converted to uint32, undefined behaviour (UBSan: "outside the range of representable
// values").
TEST(FuzzFindings, FilmSampleCountsBeyondUint32AreErrors) {
    for (float n : {1.40858e25f, 4294967296.0f, std::numeric_limits<float>::infinity()}) {
        SCOPED_TRACE(n);
        try {
            readFilm(filmWithSampleCount(n));
            FAIL() << "no error";
        } catch (const UserError& e) {
            EXPECT_NE(std::string(e.what()).find("not a whole number in [0, 2^32)"),
                      std::string::npos)
                << e.what();
        }
    }
    EXPECT_EQ(readFilm(filmWithSampleCount(4294967040.0f)).pixel(1).n, 4294967040u);
}

// fuzz_film, oom-34ec92ab: a mutated channel list left an attribute declaring 1.9 GB in a
// 1 KB file, and OpenEXR allocated it before reading (out of memory at 2 GB). The header
// is now checked against the file first (tests/exr_header_test.cpp).
TEST(FuzzFindings, SavedInputsAreUserErrors) {
    int inputs = 0;
    for (const std::string target : {"film", "scene", "gltf"}) {
        if (!fs::is_directory(kRegressions / target)) continue;
        for (const auto& entry : fs::directory_iterator(kRegressions / target)) {
            SCOPED_TRACE(entry.path().string());
            ++inputs;
            if (target == "film") {
                EXPECT_THROW(readFilm(entry.path().string()), UserError);
            } else if (target == "scene") {
                EXPECT_THROW(parseScene(slurp(entry.path()), "fuzz.json"), UserError);
            } else {
                const std::string bytes = slurp(entry.path());
                EXPECT_THROW(importGltfFromMemory(bytes, "/nonexistent-snell-fuzz/fuzz.gltf",
                                                  bytes.rfind("glTF", 0) == 0),
                             UserError);
            }
        }
    }
    EXPECT_GE(inputs, 2);
}

}  // namespace
}  // namespace snell
