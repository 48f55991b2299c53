// The frames of a scenario run drawn by the scenes layer: one per 1/fps s,
// the camera the [frames] table names, the video (its frames counted by
// ffprobe; skipped without ffmpeg, a failure in CI) and contact sheet after
// the run, and [frames] settings the renderer refuses reported with their
// value.
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/Image.h"
#include "flexfold/scenes/ScenarioRenderer.h"
#include "flexfold/wing/Scenario.h"
#include "support/ImageRegions.h"
#include "support/ScratchDir.h"
#include "support/TestSupport.h"
#include "support/VideoProbe.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kSource = FLEXFOLD_SOURCE_DIR;

flexfold::ScenarioSpec shortScenario(const std::string& frames) {
    return flexfold::parseScenarioText(
        "model = \"" + kSource +
            "/examples/models/section3-wing.toml\"\nfidelity = \"linear\"\nmodes = 3\n"
            "duration_s = 0.2\nreport_interval_s = 0.01\n[integrator]\naccuracy = 1e-6\n"
            "[hinges.root]\nmode = \"locked\"\n[hinges.fold]\nmode = \"free\"\n"
            "[hinges.fold.torque]\nkind = \"constant\"\namplitude_N_m = 0.5\n"
            "[frames]\nwidth_px = 160\nheight_px = 120\nantialiasing = 1\nfps = 10\n" +
            frames,
        "scenes-test.toml", kSource);
}

const flexfold::test::ScratchDir scratch("flexfold-scenes-");

// The rows of the frames' (160 x 120, no antialiasing) two caption lines.
const flexfold::test::PixelBox kCaption = flexfold::test::captionBand(160, 120, 1, 2);

TEST(ScenarioRenderer, DrawsAFramePerIntervalThenTheSheet) {
    const std::string out = scratch.freshDir("frames");
    flexfold::ScenarioRun run(shortScenario(""));
    flexfold::ScenarioRenderer frames(run, out + "/frames", "short");
    EXPECT_EQ(frames.getNumFrames(), 0);
    flexfold::ScenarioRunOptions o;
    o.outDir = out;
    flexfold::ScenarioResult res = run.run(o);
    ASSERT_TRUE(res.complete) << res.failure;
    // TimeStepper reports at 0, 0.1 and 0.2 s.
    ASSERT_EQ(frames.getNumFrames(), 3);
    res.render = frames.getOutputs();
    EXPECT_EQ(res.render.frames.value(), 3);
    EXPECT_EQ(res.render.framesFolder.value(), out + "/frames");
    for (const std::string& p : frames.getFramePaths()) {
        const flexfold::Image img = flexfold::Image::readPng(p);
        EXPECT_EQ(img.width, 160);
        EXPECT_EQ(img.height, 120);
    }
    // The plate swings and bends under the fold torque: the first and last
    // frames differ below their two caption lines (time, hinge angles and
    // tip deflection), which change with every frame whatever is drawn.
    const auto paths = frames.getFramePaths();
    const long moved = flexfold::test::countDifferingPixelsOutside(
        flexfold::Image::readPng(paths.front()), flexfold::Image::readPng(paths.back()), kCaption);
    std::printf("first and last frames differ in %ld pixels below the caption\n", moved);
    EXPECT_GT(moved, 160 * 120 / 100);  // 1 % of the frame

    std::ostringstream log;
    frames.assemble(out, res.render, log);
    ASSERT_TRUE(res.render.contactSheet.has_value());
    EXPECT_EQ(*res.render.contactSheet, out + "/contact-sheet.png");
    // Four columns of thumbnails min(320, 160) = 160 px wide with 4-pixel
    // gaps: 4 x 160 + 5 x 4 = 660 by 120 + 2 x 4 = 128. At the frames' own
    // size each thumbnail is its frame, pixel for pixel, in order; the fourth
    // column and the gaps are the sheet's light grey.
    const flexfold::Image sheet = flexfold::Image::readPng(*res.render.contactSheet);
    ASSERT_EQ(sheet.width, 660);
    ASSERT_EQ(sheet.height, 128);
    const std::array<std::uint8_t, 3> grey = {236, 237, 240};
    long wrong = 0, notGrey = 0;
    for (int i = 0; i < 4; ++i) {
        const int x0 = 4 + i * 164;
        if (i < 3) {
            const flexfold::Image frame = flexfold::Image::readPng(paths[size_t(i)]);
            for (int y = 0; y < 120; ++y)
                for (int x = 0; x < 160; ++x)
                    wrong += sheet.getPixel(x0 + x, 4 + y) != frame.getPixel(x, y);
        } else {
            for (int y = 0; y < 128; ++y)
                for (int x = x0 - 4; x < 660; ++x) notGrey += sheet.getPixel(x, y) != grey;
        }
        for (int y = 0; y < 128; ++y) notGrey += sheet.getPixel(x0 - 4, y) != grey;  // the gap
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_EQ(notGrey, 0);
    // The videos: without ffmpeg none is made (and the test is skipped, a
    // failure in CI); with it each holds the three frames at 10 fps, 0.3 s.
    const bool ffmpeg = !flexfold::findFfmpeg().empty();
    EXPECT_EQ(res.render.videoMp4.has_value(), ffmpeg);
    EXPECT_EQ(res.render.videoGif.has_value(), ffmpeg);
    FLEXFOLD_REQUIRE_TOOL(ffmpeg && flexfold::test::ffprobeIsAvailable(),
                          "ffmpeg and ffprobe (Debian package ffmpeg) not installed");
    ASSERT_TRUE(res.render.videoMp4.has_value());
    ASSERT_TRUE(res.render.videoGif.has_value());
    EXPECT_EQ(*res.render.videoMp4, out + "/short.mp4");
    EXPECT_EQ(*res.render.videoGif, out + "/short.gif");
    for (const auto& file : {std::make_pair(*res.render.videoMp4, "h264"),
                             std::make_pair(*res.render.videoGif, "gif")}) {
        const flexfold::test::VideoProbe v = flexfold::test::probeVideo(file.first);
        ASSERT_TRUE(v.ok) << v.message;
        EXPECT_EQ(v.codec, file.second);
        EXPECT_EQ(v.width, 160) << file.first;
        EXPECT_EQ(v.height, 120) << file.first;
        EXPECT_EQ(v.frames, 3) << file.first;
        EXPECT_NEAR(v.duration_s, 3 / 10.0, 0.005) << file.first;
    }
}

// A state drawn by hand is drawn as the run's report draws it: the initial
// state gives the run's first frame, pixel for pixel.
TEST(ScenarioRenderer, AFrameDrawnByHandIsTheFrameOfTheRun) {
    const std::string out = scratch.freshDir("by-hand");
    flexfold::ScenarioRun integrated(shortScenario(""));
    const flexfold::ScenarioRenderer reported(integrated, out + "/reported", "short");
    flexfold::ScenarioRunOptions o;
    o.outDir = out;
    ASSERT_TRUE(integrated.run(o).complete);

    flexfold::ScenarioRun posed(shortScenario(""));
    const flexfold::ScenarioRenderer byHand(posed, out + "/by-hand", "short");
    byHand.drawFrame(posed.getInitialState());
    ASSERT_EQ(byHand.getNumFrames(), 1);
    const flexfold::Image first = flexfold::Image::readPng(byHand.getFramePaths()[0]);
    EXPECT_TRUE(first == flexfold::Image::readPng(reported.getFramePaths()[0]));
    // The same pose at another time differs in its caption only: the band
    // the other tests leave out holds the whole caption.
    SimTK::State later = posed.getInitialState();
    later.setTime(0.15);
    byHand.drawFrame(later);
    ASSERT_EQ(byHand.getNumFrames(), 2);
    const flexfold::Image second = flexfold::Image::readPng(byHand.getFramePaths()[1]);
    EXPECT_GT(flexfold::test::countDifferingPixelsInside(first, second, kCaption), 0);
    EXPECT_EQ(flexfold::test::countDifferingPixelsOutside(first, second, kCaption), 0);
}

// The frame reporter joins the System's topology, so it must come before
// the run fixes it by taking its initial state.
TEST(ScenarioRenderer, MadeAfterTheInitialStateIsRefused) {
    const std::string out = scratch.freshDir("late");
    flexfold::ScenarioRun run(shortScenario(""));
    run.getInitialState();
    try {
        flexfold::ScenarioRenderer frames(run, out + "/frames", "short");
        FAIL() << "a renderer was added to a System whose topology was fixed";
    } catch (const std::logic_error& e) {
        EXPECT_THAT(e.what(), HasSubstr("before the run takes its initial state"));
    }
    // The run itself is untouched.
    flexfold::ScenarioRunOptions o;
    o.outDir = out;
    EXPECT_TRUE(run.run(o).complete);
}

TEST(ScenarioRenderer, AssemblingBeforeAnyFrameIsRefused) {
    const std::string out = scratch.freshDir("no-frames");
    flexfold::ScenarioRun run(shortScenario(""));
    const flexfold::ScenarioRenderer frames(run, out + "/frames", "short");
    flexfold::ScenarioRenderOutputs outputs;
    std::ostringstream log;
    try {
        frames.assemble(out, outputs, log);
        FAIL() << "assembled a video of no frames";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("no frame was drawn in " + out + "/frames"));
    }
    EXPECT_FALSE(outputs.contactSheet.has_value());
    EXPECT_FALSE(fs::exists(out + "/contact-sheet.png"));
}

// The wing's own camera looks along (-0.45, -1.25, 0.65) at a point half way
// out the span, a little behind the hinge line and above it, fitted to the
// scene; any other name is the render layer's camera of that name.
TEST(ScenarioRenderer, TheFoldCameraLooksAtTheWingFromBehindInboardAndAbove) {
    flexfold::ScenarioSpec spec = shortScenario("camera = \"fold\"\n");
    flexfold::ScenarioRun run(spec);
    const flexfold::FlexiblePlate& plate = run.getWing().getOuterPlate();
    const flexfold::Camera fold = flexfold::makeScenarioCamera(spec, plate);
    EXPECT_TRUE(fold.getAutoFit());
    EXPECT_DOUBLE_EQ(fold.getFitMargin(), 1.15);
    EXPECT_NEAR(fold.getVerticalFieldOfView(), 28 * SimTK::Pi / 180, 1e-12);
    EXPECT_EQ(fold.getUpAxis(), SimTK::ZAxis);
    const SimTK::Vec3 dir = fold.getViewDirection();
    const SimTK::Vec3 expected =
        SimTK::Vec3(-0.45, -1.25, 0.65) / std::sqrt(0.45 * 0.45 + 1.25 * 1.25 + 0.65 * 0.65);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(dir[k], expected[k], 1e-12) << k;

    spec.frames.camera = "top";
    const flexfold::Camera top = flexfold::makeScenarioCamera(spec, plate);
    EXPECT_EQ(top.getKind(), flexfold::Camera::Kind::Top);
    spec.frames.camera = "sideways";
    try {
        flexfold::makeScenarioCamera(spec, plate);
        FAIL() << "an unknown camera name was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("sideways"));
    }
}

// Settings the scenario reader cannot see are the renderer's to refuse: a
// frame size outside its range is named, before anything is drawn.
TEST(ScenarioRenderer, AFrameSizeTheRendererRefusesIsNamed) {
    const std::string out = scratch.freshDir("bad-size");
    flexfold::ScenarioSpec spec = shortScenario("");
    spec.frames.width_px = 0;
    flexfold::ScenarioRun run(spec);
    try {
        flexfold::ScenarioRenderer frames(run, out + "/frames", "short");
        FAIL() << "a 0-pixel-wide frame was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("image size 0 x 120"));
    }
    EXPECT_FALSE(fs::exists(out + "/frames"));
}

}  // namespace
