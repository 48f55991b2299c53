// renderPlateModeShapes (flexfold/render/PlateModeShapes.h): the mode images
// and the contact sheet of `flexfold render-modes`.
#include "flexfold/io/ModelFile.h"
#include "flexfold/render/Image.h"
#include "flexfold/render/PlateModeShapes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace flexfold;
using ::testing::HasSubstr;

std::shared_ptr<const PlateModel> section4Plate() {
    const PlateModelSpec spec = loadPlateModelFile(std::string(FLEXFOLD_SOURCE_DIR) +
                                                   "/examples/models/section4-outer-plate.toml");
    return std::make_shared<PlateModel>(spec.planform, spec.material, spec.options);
}

// Pixels that differ between two images of the same size.
long differingPixels(const Image& a, const Image& b) {
    long n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) n += a.getPixel(x, y) != b.getPixel(x, y);
    return n;
}

TEST(PlateModeShapes, OneImagePerModeAndAContactSheet) {
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("flexfold-mode-shapes-" + std::to_string(::getpid())))
                                .string();
    std::filesystem::remove_all(dir);
    PlateModeShapeImagesOptions o;
    o.numModes = 3;
    o.width_px = 160;
    o.height_px = 120;
    std::vector<std::string> heard;
    const PlateModeShapeImages r = renderPlateModeShapes(
        section4Plate(), dir, o, [&](const std::string& p) { heard.push_back(p); });
    ASSERT_EQ(r.modePaths.size(), 3u);
    EXPECT_EQ(heard, r.modePaths);
    std::vector<Image> img;
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(r.modePaths[size_t(i)], dir + "/mode_" + std::to_string(i + 1) + ".png");
        img.push_back(Image::readPng(r.modePaths[size_t(i)]));
        EXPECT_EQ(img.back().width, 160);
        EXPECT_EQ(img.back().height, 120);
    }
    // Different modes are different pictures (not one pose drawn three times).
    EXPECT_GT(differingPixels(img[0], img[1]), 160 * 120 / 50);
    EXPECT_GT(differingPixels(img[1], img[2]), 160 * 120 / 50);
    // A larger amplitude draws the same mode differently.
    PlateModeShapeImagesOptions big = o;
    big.numModes = 1;
    big.amplitudeFraction = 0.45;
    const PlateModeShapeImages r2 = renderPlateModeShapes(section4Plate(), dir + "/big", big);
    EXPECT_GT(differingPixels(img[0], Image::readPng(r2.modePaths[0])), 160 * 120 / 100);
    // The sheet: two columns of half-size thumbnails, so wider than one
    // thumbnail and no wider than the images side by side with margins.
    EXPECT_EQ(r.contactSheet, dir + "/modes.png");
    const Image sheet = Image::readPng(r.contactSheet);
    EXPECT_GE(sheet.width, 2 * 80);
    EXPECT_LE(sheet.width, 2 * 160);
    std::filesystem::remove_all(dir);
}

TEST(PlateModeShapes, BadOptionsAreRefusedWithTheValue) {
    const auto model = section4Plate();
    auto refused = [&](PlateModeShapeImagesOptions o, const std::vector<std::string>& parts) {
        try {
            o.validate(*model);
            ADD_FAILURE() << "accepted";
        } catch (const std::invalid_argument& e) {
            for (const std::string& p : parts) EXPECT_THAT(e.what(), HasSubstr(p));
        }
    };
    PlateModeShapeImagesOptions o;
    o.width_px = 8;
    refused(o, {"8x360", "16..8192"});
    o = {};
    o.height_px = 9000;
    refused(o, {"480x9000", "16..8192"});
    o = {};
    o.numModes = 0;
    refused(o, {"mode count 0", "1..12"});
    o.numModes = 13;
    refused(o, {"mode count 13", "1..12"});
    o = {};
    o.amplitudeFraction = 0;
    refused(o, {"amplitude", "(0, 1]"});
    EXPECT_THROW(renderPlateModeShapes(nullptr, "/tmp/x", PlateModeShapeImagesOptions()),
                 std::invalid_argument);
}

}  // namespace
