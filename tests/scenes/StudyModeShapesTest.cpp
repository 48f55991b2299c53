// The mode-shape pictures of a frequencies study drawn by the scenes layer:
// one image per mode of each case asked for, each mode a different picture,
// the sheet of them, and bad options or studies refused with their value.
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/Image.h"
#include "flexfold/scenes/StudyModeShapes.h"
#include "support/ImageRegions.h"
#include "support/ScratchDir.h"
#include "support/SmallWing.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const flexfold::test::ScratchDir scratch("flexfold-study-modes-");

// The rows of the mode images' (200 x 150, antialiasing 2) one caption line.
const flexfold::test::PixelBox kCaption = flexfold::test::captionBand(200, 150, 2, 1);

// Mean colour of the w x h block of `img` at (x0, y0).
std::array<double, 3> meanColour(const flexfold::Image& img, int x0, int y0, int w, int h) {
    std::array<double, 3> m = {0, 0, 0};
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            const auto p = img.getPixel(x, y);
            for (int c = 0; c < 3; ++c) m[size_t(c)] += p[size_t(c)];
        }
    for (double& v : m) v /= double(w) * h;
    return m;
}

void writeText(const std::string& p, const std::string& t) {
    std::ofstream out(p, std::ios::binary);
    out << t;
}

flexfold::StudySpec studyIn(const std::string& dir, const std::string& text) {
    writeText(dir + "/wing.toml", flexfold::test::smallWingModelToml(5, 4));
    writeText(dir + "/base.toml", flexfold::test::studyBaseScenarioToml());
    return flexfold::parseStudyText(text, dir + "/study.toml", dir);
}

TEST(StudyModeShapes, EachModeOfTheCasesAskedForIsDrawnAndSheeted) {
    const std::string dir = scratch.freshDir("draw");
    const flexfold::StudySpec spec = studyIn(dir, flexfold::test::smallWingModeShapeStudyToml());
    flexfold::StudyOptions so;
    so.outDir = dir + "/out";
    const flexfold::StudyRunResult r = flexfold::runStudy(spec, so);
    ASSERT_TRUE(r.complete);
    ASSERT_EQ(r.caseIds.size(), 2u);
    flexfold::StudyModeShapeImagesOptions o;
    o.width_px = 200;
    o.height_px = 150;
    std::vector<std::string> heard;
    const auto all = flexfold::renderStudyModeShapes(
        spec, so.outDir, r.caseIds, o,
        [&](const flexfold::StudyModeShapeImages& i) { heard.push_back(i.caseId); });
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(heard, r.caseIds);
    for (const flexfold::StudyModeShapeImages& images : all) {
        const std::string caseDir = so.outDir + "/cases/" + images.caseId;
        // The rigid wing's one coordinate is the root servo; the linear one
        // reports its first two modes.
        const size_t n = images.caseId.rfind("rigid", 0) == 0 ? 1u : 2u;
        ASSERT_EQ(images.modePaths.size(), n) << images.caseId;
        for (size_t k = 0; k < n; ++k) {
            EXPECT_EQ(images.modePaths[k], caseDir + "/mode_" + std::to_string(k + 1) + ".png");
            const flexfold::Image img = flexfold::Image::readPng(images.modePaths[k]);
            EXPECT_EQ(img.width, 200);
            EXPECT_EQ(img.height, 150);
        }
        // The two modes are different pictures below their captions (which
        // differ whatever is drawn: mode number, frequency).
        if (n == 2) {
            const long differ = flexfold::test::countDifferingPixelsOutside(
                flexfold::Image::readPng(images.modePaths[0]),
                flexfold::Image::readPng(images.modePaths[1]), kCaption);
            std::printf("%s: modes 1 and 2 differ in %ld pixels below the caption\n",
                        images.caseId.c_str(), differ);
            EXPECT_GT(differ, 200 * 150 / 100) << "two modes drawn alike in " << images.caseId;
        }
        EXPECT_EQ(images.contactSheet, caseDir + "/modes.png");
        // Two columns of half-size thumbnails (100 x 75) with 4-pixel gaps:
        // 2 x 100 + 3 x 4 = 212 by 75 + 2 x 4 = 83. A thumbnail averages its
        // image's pixels, so its mean colour is the image's; an empty cell is
        // the sheet's light grey.
        const flexfold::Image sheet = flexfold::Image::readPng(images.contactSheet);
        ASSERT_EQ(sheet.width, 212);
        ASSERT_EQ(sheet.height, 83);
        for (size_t k = 0; k < 2; ++k) {
            const std::array<double, 3> cell = meanColour(sheet, 4 + int(k) * 104, 4, 100, 75);
            if (k < n) {
                const flexfold::Image img = flexfold::Image::readPng(images.modePaths[k]);
                const std::array<double, 3> whole = meanColour(img, 0, 0, 200, 150);
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(cell[c], whole[c], 1.0) << k << " " << c;
            } else {
                EXPECT_EQ(cell, (std::array<double, 3>{236, 237, 240})) << images.caseId;
            }
        }
    }

    // Only the cases asked for are drawn.
    fs::remove(so.outDir + "/cases/" + r.caseIds[0] + "/modes.png");
    const auto one = flexfold::renderStudyModeShapes(spec, so.outDir, {r.caseIds[1]}, o);
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].caseId, r.caseIds[1]);
    EXPECT_FALSE(fs::exists(so.outDir + "/cases/" + r.caseIds[0] + "/modes.png"));
}

// With both hinges locked the modes are the plate's own and nothing else
// moves: two modes drawn alike would be one picture below the caption.
// (With the root on its servo, above, the inner panel turns from mode to
// mode, so those pictures differ even without the plate.)
TEST(StudyModeShapes, ThePlateIsDrawnInEachModesOwnShape) {
    const std::string dir = scratch.freshDir("locked");
    const flexfold::StudySpec spec = studyIn(dir, R"(
study = "frequencies"
scenario = "base.toml"
fidelities = ["linear"]
[frequencies]
fold_angles_deg = [30.0]
root_hinge = "locked"
fold_hinge = "locked"
reported_modes = 2
)");
    flexfold::StudyOptions so;
    so.outDir = dir + "/out";
    const flexfold::StudyRunResult r = flexfold::runStudy(spec, so);
    ASSERT_TRUE(r.complete);
    flexfold::StudyModeShapeImagesOptions o;
    o.width_px = 200;
    o.height_px = 150;
    const auto all = flexfold::renderStudyModeShapes(spec, so.outDir, r.caseIds, o);
    ASSERT_EQ(all.size(), 1u);
    ASSERT_EQ(all[0].modePaths.size(), 2u);
    const long differ = flexfold::test::countDifferingPixelsOutside(
        flexfold::Image::readPng(all[0].modePaths[0]),
        flexfold::Image::readPng(all[0].modePaths[1]), kCaption);
    std::printf("%s: modes 1 and 2 differ in %ld pixels below the caption\n", all[0].caseId.c_str(),
                differ);
    EXPECT_GT(differ, 200 * 150 / 100) << "two modes drawn alike in " << all[0].caseId;
}

TEST(StudyModeShapes, BadSizesAndOtherStudiesAreRefusedBeforeDrawing) {
    const std::string dir = scratch.freshDir("bad");
    const flexfold::StudySpec spec = studyIn(dir, flexfold::test::smallWingModeShapeStudyToml());
    for (const auto& size : std::vector<std::pair<int, int>>{{8, 150}, {200, 9000}}) {
        flexfold::StudyModeShapeImagesOptions o;
        o.width_px = size.first;
        o.height_px = size.second;
        try {
            flexfold::renderStudyModeShapes(spec, dir + "/out", {"linear_fold30deg"}, o);
            FAIL() << "size " << size.first << "x" << size.second << " accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr("mode image size " + std::to_string(size.first) + "x" +
                                            std::to_string(size.second)));
            EXPECT_THAT(e.what(), HasSubstr("16..8192"));
        }
    }
    EXPECT_FALSE(fs::exists(dir + "/out"));
    const flexfold::StudySpec sweep = studyIn(dir, R"(
study = "torque-sweep"
scenario = "base.toml"
[torque]
frequencies_Hz = [1.0]
end_s = 0.2
window_start_s = 0.1
)");
    try {
        flexfold::renderStudyModeShapes(sweep, dir + "/out", {}, {});
        FAIL() << "a torque sweep was drawn as mode shapes";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("study = \"torque-sweep\" has no mode shapes"));
    }
    // A case of a study that has not run: its case.json is missing.
    EXPECT_THROW(
        flexfold::renderStudyModeShapes(spec, dir + "/never-run", {"linear_fold30deg"}, {}),
        std::invalid_argument);
}

}  // namespace
