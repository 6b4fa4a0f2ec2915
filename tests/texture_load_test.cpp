// Reading texture files (textures/texture.h): channel layouts, the sRGB decode, the default
// colourspace per format, and user errors for missing and corrupt files. The files are
// written here with OpenImageIO, so every expected value is the number that was written.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "snell/core/error.h"
#include "snell/image/image.h"
#include "snell/scene/memory_estimate.h"
#include "snell/scene/scene_loader.h"
#include "snell/textures/texture.h"
#include "test_support.h"

namespace snell {
namespace {

template <class T>
std::string writeFile(const std::string& folder, const std::string& name, int width, int height,
                      int channels, OIIO::TypeDesc type, const std::vector<T>& data) {
    const std::string path = folder + "/" + name;
    auto out = OIIO::ImageOutput::create(path);
    EXPECT_TRUE(out) << OIIO::geterror();
    OIIO::ImageSpec spec(width, height, channels, type);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // write the values as given, not divided by alpha
    EXPECT_TRUE(out->open(path, spec)) << out->geterror();
    EXPECT_TRUE(out->write_image(type, data.data())) << out->geterror();
    out->close();
    return path;
}

// The IEC 61966-2-1 decode written out here, independently of snell's srgbDecode.
double srgbToLinear(double e) {
    return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

class TextureLoad : public ::testing::Test {
  protected:
    void SetUp() override { folder_ = test::makeTempDir(); }
    void TearDown() override { std::filesystem::remove_all(folder_); }
    std::string folder_;
};

TEST_F(TextureLoad, EightBitRgbPngIsDecodedFromSrgbRowZeroAtTheTop) {
    // 2 x 2, row 0 = (red, 128 grey), row 1 = (10, 20, 30), (255, 255, 255).
    const std::vector<std::uint8_t> data = {255, 0, 0, 128, 128, 128, 10, 20, 30, 255, 255, 255};
    const std::string path = writeFile(folder_, "a.png", 2, 2, 3, OIIO::TypeDesc::UINT8, data);
    EXPECT_EQ(textureColorspaceFor(path), TextureColorspace::Srgb);
    const TexelImage image = loadTexelImage(path, TextureColorspace::Srgb);
    ASSERT_EQ(image.width, 2);
    ASSERT_EQ(image.height, 2);
    for (int row = 0; row < 2; ++row) {
        for (int column = 0; column < 2; ++column) {
            const std::size_t k = 3 * (2 * row + column);
            const Color expected(srgbToLinear(data[k] / 255.0), srgbToLinear(data[k + 1] / 255.0),
                                 srgbToLinear(data[k + 2] / 255.0));
            const Color got = image.color(column, row);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 1e-7);
            EXPECT_EQ(image.alpha(column, row), 1.0f);  // no alpha in the file
        }
    }
    // Linear on request: the stored value / 255.
    const TexelImage raw = loadTexelImage(path, TextureColorspace::Linear);
    EXPECT_NEAR(raw.color(1, 0).g, 128.0 / 255.0, 1e-7);
    EXPECT_NEAR(raw.color(0, 1).b, 30.0 / 255.0, 1e-7);
}

TEST_F(TextureLoad, SixteenBitPngIsSrgbAndAlphaStaysLinear) {
    // RGBA 16-bit, one texel: colour decoded, alpha as stored.
    const std::vector<std::uint16_t> data = {1000, 30000, 65535, 32768};
    const std::string path = writeFile(folder_, "b.png", 1, 1, 4, OIIO::TypeDesc::UINT16, data);
    EXPECT_EQ(textureColorspaceFor(path), TextureColorspace::Srgb);
    const TexelImage image = loadTexelImage(path, TextureColorspace::Srgb);
    EXPECT_NEAR(image.color(0, 0).r, srgbToLinear(1000.0 / 65535.0), 1e-7);
    EXPECT_NEAR(image.color(0, 0).g, srgbToLinear(30000.0 / 65535.0), 1e-7);
    EXPECT_NEAR(image.color(0, 0).b, 1.0, 1e-7);
    EXPECT_NEAR(image.alpha(0, 0), 32768.0 / 65535.0, 1e-7);
}

TEST_F(TextureLoad, FloatExrIsLinearAndKeepsValuesAboveOne) {
    const std::vector<float> data = {0.25f, 4.0f, 1e-3f, -0.5f, 0.0f, 100.0f};
    const std::string path = writeFile(folder_, "c.exr", 2, 1, 3, OIIO::TypeDesc::FLOAT, data);
    EXPECT_EQ(textureColorspaceFor(path), TextureColorspace::Linear);
    const TexelImage image = loadTexelImage(path, TextureColorspace::Linear);
    EXPECT_EQ(image.color(0, 0), Color(0.25f, 4.0f, 1e-3f));
    EXPECT_EQ(image.color(1, 0), Color(-0.5f, 0.0f, 100.0f));
    EXPECT_EQ(image.alpha(1, 0), 1.0f);
}

TEST_F(TextureLoad, OneChannelIsGreyAndTwoChannelsAreGreyPlusAlpha) {
    const std::vector<std::uint8_t> grey = {0, 255, 60};
    const std::string greyPath = writeFile(folder_, "g.png", 3, 1, 1, OIIO::TypeDesc::UINT8, grey);
    const TexelImage g = loadTexelImage(greyPath, TextureColorspace::Srgb);
    const double v = srgbToLinear(60.0 / 255.0);
    EXPECT_NEAR(g.color(2, 0).r, v, 1e-7);
    EXPECT_NEAR(g.color(2, 0).g, v, 1e-7);
    EXPECT_NEAR(g.color(2, 0).b, v, 1e-7);
    EXPECT_EQ(g.color(1, 0), Color(1.0));
    EXPECT_EQ(g.alpha(0, 0), 1.0f);

    const std::vector<std::uint8_t> greyAlpha = {60, 51, 255, 0};
    const std::string gaPath =
        writeFile(folder_, "ga.png", 2, 1, 2, OIIO::TypeDesc::UINT8, greyAlpha);
    const TexelImage ga = loadTexelImage(gaPath, TextureColorspace::Srgb);
    EXPECT_NEAR(ga.color(0, 0).g, v, 1e-7);
    EXPECT_NEAR(ga.alpha(0, 0), 51.0 / 255.0, 1e-7);
    EXPECT_EQ(ga.color(1, 0), Color(1.0));
    EXPECT_EQ(ga.alpha(1, 0), 0.0f);
}

// Textures that read one image with one colour space share its texels, whatever their
// filter, wrap and uv transform; another colour space decodes the file again (different
// texels). The memory estimate counts the shared texels once.
TEST_F(TextureLoad, TexturesOfOneImageAndColourSpaceShareTheirTexels) {
    const std::vector<std::uint8_t> pixels = {10, 200, 30, 250, 0, 128};  // 2 x 1 RGB
    writeFile(folder_, "shared.png", 2, 1, 3, OIIO::TypeDesc::UINT8, pixels);
    const std::string texture = R"({"texture": "image", "file": "shared.png")";
    const std::string text = R"({"materials": {
        "a": {"kd": )" + texture + R"(, "filter": "bilinear"}},
        "b": {"kd": )" + texture + R"(, "filter": "trilinear", "wrap": ["clamp", "mirror"],
                     "uv_scale": [2, 3]}},
        "c": {"kd": )" + texture + R"(, "colorspace": "linear", "filter": "footprint"}}},
      "objects": [{"type": "sphere", "material": "a"}, {"type": "sphere", "material": "b"},
                  {"type": "sphere", "material": "c"}]})";
    const Scene scene = parseScene(text, folder_ + "/scene.json");
    ASSERT_EQ(scene.textures.size(), 3u);
    const TextureSpec &a = scene.textures[0], &b = scene.textures[1], &c = scene.textures[2];
    ASSERT_TRUE(a.texels && b.texels && c.texels);
    EXPECT_EQ(a.texels->texels(), b.texels->texels());  // one decode for a and b
    EXPECT_NE(a.texels->texels(), c.texels->texels());  // linear: its own
    // The shared texels carry the pyramid b's trilinear filter needs, and no area tables
    // (neither a nor b reads them); c's have the tables and no pyramid.
    EXPECT_TRUE(a.texels->hasMipmaps());
    EXPECT_FALSE(a.texels->hasAreaTables());
    EXPECT_TRUE(c.texels->hasAreaTables());
    EXPECT_FALSE(c.texels->hasMipmaps());
    // Each keeps its own wrap; the values are the file's, decoded per colour space.
    EXPECT_EQ(a.texels->wrap(), TextureWrap::Repeat);
    EXPECT_EQ(b.texels->wrap(), TextureWrapUv(TextureWrap::Clamp, TextureWrap::Mirror));
    EXPECT_NEAR(lookupTexture(a, {0.25, 0.5}, {}).g, srgbToLinear(200 / 255.0), 1e-6);
    EXPECT_NEAR(lookupTexture(c, {0.25, 0.5}, {}).g, 200 / 255.0, 1e-6);
    // b at u = 0.6: u' = 1.2 clamps to the right texel (a repeat would read the left one).
    EXPECT_NEAR(lookupTexture(b, {0.6, 0.5}, {}).r, srgbToLinear(250 / 255.0), 1e-6);

    const std::uint64_t shared = a.texels->bytes(), own = c.texels->bytes();
    std::uint64_t counted = 0;
    for (const MemoryItem& item : estimateMemory(scene, RenderShape{}).items)
        if (item.what.rfind("textures:", 0) == 0) counted = item.bytes;
    EXPECT_EQ(counted, shared + own);
}

TEST_F(TextureLoad, MissingFileIsAUserErrorNamingIt) {
    const std::string path = folder_ + "/nothing-here.png";
    try {
        loadTexelImage(path, TextureColorspace::Srgb);
        FAIL() << "no error";
    } catch (const UserError& e) {
        EXPECT_EQ(e.where().file, path);
        EXPECT_NE(std::string(e.what()).find("cannot read the texture"), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(textureColorspaceFor(path), UserError);
}

TEST_F(TextureLoad, CorruptFilesAreUserErrorsNotCrashes) {
    // A valid PNG cut after its header, an EXR of random bytes after the magic number, and a
    // text file with an image extension.
    std::vector<std::uint8_t> data(64 * 64 * 3);
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 37);
    const std::string png = writeFile(folder_, "cut.png", 64, 64, 3, OIIO::TypeDesc::UINT8, data);
    std::filesystem::resize_file(png, 100);
    const std::string exr = folder_ + "/noise.exr";
    {
        std::ofstream out(exr, std::ios::binary);
        const unsigned char magic[4] = {0x76, 0x2f, 0x31, 0x01};
        out.write(reinterpret_cast<const char*>(magic), 4);
        for (int i = 0; i < 4000; ++i) out.put(static_cast<char>((i * 7919) & 0xff));
    }
    const std::string text = folder_ + "/text.jpg";
    std::ofstream(text) << "not an image\n";
    const std::vector<std::string> paths = {png, exr, text};
    for (const std::string& path : paths) {
        try {
            loadTexelImage(path, TextureColorspace::Srgb);
            ADD_FAILURE() << path << " loaded";
        } catch (const UserError& e) {
            EXPECT_EQ(e.where().file, path);
        }
    }
}

}  // namespace
}  // namespace snell
